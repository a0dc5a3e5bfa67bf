import { Service } from './Service';
import { DataObject } from '../data/object/DataObject';
import { AbsolutePosition } from '../data/position/AbsolutePosition';
import { ReferenceSpace } from '../data/space/ReferenceSpace';
import { TimeUnit } from '../units';
import { PositionUnavailableError, ServiceNotFoundError } from '../utils/errors';

/** Options of {@link LocationBasedService.getCurrentPosition}, as in the Geolocation API. */
export interface PositionOptions {
    /** Accept a stored position at most this old (ms). Default 0: never a stored one, always a fresh one. */
    maximumAge?: number;
    /** Give up after this long (ms) with a PositionUnavailableError. Default Infinity. */
    timeout?: number;
    /** Return the position in this reference space. Default: the global space. */
    referenceSpace?: ReferenceSpace;
}

/** Options of {@link LocationBasedService.watchPosition}. */
export interface WatchOptions {
    /** Also pull the model's sources every `interval` ms. Default: only report positions as they are stored. */
    interval?: number;
    /** Report positions in this reference space. */
    referenceSpace?: ReferenceSpace;
}

/** A position callback; `error` is set instead when a watch fails. */
export type PositionCallback = (position?: AbsolutePosition, error?: Error) => void;

/**
 * A Geolocation-API-style interface on a model (pull and push location-based services):
 * `getCurrentPosition` answers from the stored position when it is recent enough or pulls a
 * fresh one; `watchPosition` reports every new stored position of an object. Time comes from
 * the model's TimeService.
 *
 * @example
 * ```ts
 * const lbs = new LocationBasedService();
 * const model = await ModelBuilder.create().addService(lbs).from(source).to().build();
 * const p = await lbs.getCurrentPosition('phone', { maximumAge: 1000, timeout: 5000 });
 * const id = lbs.watchPosition('phone', (pos) => console.log(pos));
 * lbs.clearWatch(id);
 * ```
 */
export class LocationBasedService extends Service {
    private _watches = new Map<number, () => void>();
    private _nextWatch = 1;

    constructor() {
        super();
        this.on('destroy', () => {
            for (const stop of this._watches.values()) stop();
            this._watches.clear();
        });
    }

    private service() {
        const s = this.model?.findDataService(DataObject);
        if (!s) throw new ServiceNotFoundError('LocationBasedService must be added to a built model');
        return s;
    }

    private inSpace(p: AbsolutePosition, space?: ReferenceSpace): AbsolutePosition {
        return space ? space.transform(p) : p;
    }

    /**
     * The current position of an object (by instance or uid).
     * @throws PositionUnavailableError when no position arrives within `timeout`
     */
    public async getCurrentPosition(object: DataObject | string, options: PositionOptions = {}): Promise<AbsolutePosition> {
        const uid = typeof object === 'string' ? object : object.uid;
        const service = this.service();
        const time = this.model!.timeService;
        const stored = await service.findByUID(uid);
        const maxAge = time.toUnit(options.maximumAge ?? 0, TimeUnit.MILLISECOND);
        if (stored?.position && maxAge > 0 && time.now() - stored.position.timestamp <= maxAge)
            return this.inSpace(stored.position, options.referenceSpace);
        return new Promise<AbsolutePosition>((resolve, reject) => {
            let timer: unknown;
            const onInsert = (insertedUID: string, value: DataObject) => {
                if (insertedUID !== uid || !value.position) return;
                finish();
                resolve(this.inSpace(value.position, options.referenceSpace));
            };
            const finish = () => {
                service.off('insert', onInsert);
                if (timer !== undefined) time.clearTimeout(timer);
            };
            service.on('insert', onInsert);
            if (options.timeout !== undefined && Number.isFinite(options.timeout)) {
                timer = time.setTimeout(
                    () => {
                        finish();
                        reject(new PositionUnavailableError(`No position of "${uid}" within ${options.timeout} ms`));
                    },
                    options.timeout,
                    TimeUnit.MILLISECOND,
                );
            }
            this.model!.pull().catch((e) => {
                finish();
                reject(new PositionUnavailableError(`Pulling a position of "${uid}" failed: ${(e as Error).message}`, e));
            });
        });
    }

    /** Report every new position of an object; returns an id for {@link clearWatch}. */
    public watchPosition(object: DataObject | string, callback: PositionCallback, options: WatchOptions = {}): number {
        const uid = typeof object === 'string' ? object : object.uid;
        const service = this.service();
        const onInsert = (insertedUID: string, value: DataObject) => {
            if (insertedUID === uid && value.position) callback(this.inSpace(value.position, options.referenceSpace));
        };
        service.on('insert', onInsert);
        let stopInterval: (() => void) | undefined;
        if (options.interval !== undefined) {
            stopInterval = this.model!.timeService.setInterval(
                () => this.model!.pull().catch((e) => callback(undefined, e)),
                options.interval,
                TimeUnit.MILLISECOND,
            );
        }
        const id = this._nextWatch++;
        this._watches.set(id, () => {
            service.off('insert', onInsert);
            stopInterval?.();
        });
        return id;
    }

    /** Stop a watch. */
    public clearWatch(id: number): void {
        this._watches.get(id)?.();
        this._watches.delete(id);
    }
}

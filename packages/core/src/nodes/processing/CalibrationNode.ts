import { ProcessingNode } from '../ProcessingNode';
import { NodeOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { CalibrationService } from '../../services/CalibrationService';
import { InvalidValueError, ServiceNotFoundError } from '../../utils/errors';

/** Options of a {@link CalibrationNode}. */
export interface CalibrationNodeOptions<S, C, In extends DataFrame = DataFrame> extends NodeOptions {
    /** Key of the calibration in the CalibrationService (needed to fit or apply a stored calibration). */
    key?: string;
    /** The CalibrationService class to use (default: the model's first CalibrationService). */
    service?: abstract new (...args: any[]) => CalibrationService;
    /**
     * `offline`: collect samples and fit the calibration; `online`: apply the stored calibration.
     * Default `online`.
     */
    mode?: 'offline' | 'online';
    /** Offline: turn a frame into a sample (undefined: no sample in this frame). */
    collect?: (frame: In) => S | undefined;
    /** Offline: fit a calibration on the samples so far. */
    fit?: (samples: S[]) => C;
    /** Offline: refit and store after every `every` samples (default 1: after each). */
    every?: number;
    /** Online: apply the calibration to a frame. Frames pass unchanged while none is stored. */
    apply?: (frame: In, calibration: C) => In | void;
}

/**
 * Connects the offline stage to the online stage (the paper's functional requirement): in
 * `offline` mode it collects samples from passing frames, fits a calibration and stores it in
 * the model's CalibrationService; in `online` mode it applies the stored calibration. The same
 * key joins the two, in one model or in separate runs with a persistent service.
 *
 * @example
 * ```ts
 * // offline: learn how the toy's own coordinates map onto the camera's
 * new CalibrationNode({
 *   key: 'sphero/space', mode: 'offline',
 *   collect: (f) => ({ own: f.getObjectByUID('own').position.toVector3(), seen: f.source.position.toVector3() }),
 *   fit: (pairs) => fitSimilarity2D(pairs.map((p) => p.own), pairs.map((p) => p.seen)),
 * });
 * ```
 */
export class CalibrationNode<S = any, C = any, In extends DataFrame = DataFrame> extends ProcessingNode<In, In> {
    declare public options: CalibrationNodeOptions<S, C, In>;
    protected samples: S[] = [];
    protected calibration?: C;

    protected service?: CalibrationService;

    /** @throws {InvalidValueError} In offline mode without a `key` to store the calibration under */
    constructor(options: CalibrationNodeOptions<S, C, In>) {
        super(options);
        if (options.mode === 'offline' && typeof options.key !== 'string') {
            throw new InvalidValueError('An offline CalibrationNode needs the key to store its calibration under');
        }
        this.on('build', async () => {
            const type = options.service ?? CalibrationService;
            const service = this.model!.findService(type);
            if (!service)
                throw new ServiceNotFoundError(`CalibrationNode needs a ${type.name} (ModelBuilder.addService(new ${type.name}()))`);
            this.service = service;
            if ((options.mode ?? 'online') === 'online' && options.key !== undefined) {
                this.calibration = await service.load<C>(options.key);
                service.on('insert', (uid: string, data: any) => {
                    if (uid === options.key) this.calibration = data.data;
                });
            }
        });
    }

    /** The samples collected so far (offline). */
    public get sampleCount(): number {
        return this.samples.length;
    }

    /** The calibration in use (online) or last fitted (offline). */
    public get current(): C | undefined {
        return this.calibration;
    }

    public async process(frame: In, _options?: PushOptions): Promise<In | undefined> {
        // a running calibration (CalibrationService.start) holds the frame back
        if (this.service?.intercept(frame)) return undefined;
        const o = this.options;
        if ((o.mode ?? 'online') === 'offline') {
            const sample = o.collect?.(frame);
            if (sample !== undefined) {
                this.samples.push(sample);
                if (o.fit && this.samples.length % (o.every ?? 1) === 0) await this.fitNow();
            }
            return frame;
        }
        if (this.calibration !== undefined && o.apply) return (o.apply(frame, this.calibration) as In) ?? frame;
        return frame;
    }

    /** Fit on the samples collected so far and store the result. */
    public async fitNow(): Promise<C | undefined> {
        if (!this.options.fit || this.samples.length === 0) return undefined;
        this.calibration = this.options.fit(this.samples.slice());
        await this.service!.store(this.options.key!, this.calibration, this.samples.length);
        return this.calibration;
    }
}

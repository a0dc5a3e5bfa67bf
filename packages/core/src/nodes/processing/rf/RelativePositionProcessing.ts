import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../../ObjectProcessingNode';
import { PushOptions } from '../../../graph/options';
import { DataFrame } from '../../../data/DataFrame';
import { DataObject } from '../../../data/object/DataObject';
import { RelativePosition } from '../../../data/position/RelativePosition';
import { Unit } from '../../../units';

/** Options shared by the nodes that work on relative positions to reference objects. */
export interface RelativePositionProcessingOptions extends ObjectProcessingNodeOptions {
    /**
     * Which objects of a frame to position. Default: the frame's source; when the source has no
     * relative positions (a frame from a scanner or a file), the frame's objects that have some.
     */
    objectFilter?: (object: DataObject, frame: DataFrame) => boolean;
    /**
     * Ignore relative positions older than this, measured from the frame's `createdTimestamp`,
     * in the model's TimeService unit (milliseconds by default). Sources merge stored relative
     * positions into new frames, so this keeps stale ranges out. Default Infinity (use all).
     */
    maxAge?: number;
}

type Constructor<T> = abstract new (...args: any[]) => T;

/** The frame's source; when it has no relative positions, the objects that have some (else the source). */
function defaultObjects(object: DataObject, frame: DataFrame): boolean {
    const has = (o: DataObject) => o.getRelativePositions().length > 0;
    const source = frame.source;
    if (source !== undefined && (has(source) || !frame.getObjects().some(has))) return object.uid === source.uid;
    return has(object);
}

/**
 * The base of the positioning nodes that work on an object's relative positions to reference
 * objects (beacons, anchors, landmarks): multilateration, triangulation, RSSI ranging,
 * fingerprinting and cell identification. It provides
 * - the default object filter (the frame's source, else the objects with relative positions),
 * - reference lookup: a reference object is taken from the frame when the frame holds it with
 *   a position, else from the model's DataObjectService (`findByUID`), once per frame,
 * - warnings logged once per node and cause through the model's logger.
 *
 * @example
 * ```ts
 * class NearestBeaconNode extends RelativePositionProcessing<RelativeDistance> {
 *   public async processObject(object: DataObject, frame: DataFrame): Promise<DataObject> {
 *     const rels = this.relativePositionsOf(object, RelativeDistance, frame);
 *     const refs = await this.findReferences(frame, rels.map((r) => r.referenceObjectUID));
 *     // ... use refs.get(uid).getPosition()
 *     return object;
 *   }
 * }
 * ```
 */
export abstract class RelativePositionProcessing<
    Rel extends RelativePosition = RelativePosition,
    In extends DataFrame = DataFrame,
> extends ObjectProcessingNode<In> {
    declare public options: RelativePositionProcessingOptions;
    /** Causes already warned about (each is logged once per node). */
    protected warned: Set<string> = new Set();
    private _caches: WeakMap<DataFrame, Map<string, DataObject | null>> = new WeakMap();

    constructor(options: RelativePositionProcessingOptions = {}) {
        super({ ...options, objectFilter: options.objectFilter ?? defaultObjects });
    }

    public async process(frame: In, options?: PushOptions): Promise<In> {
        const cache = new Map<string, DataObject | null>();
        this._caches.set(frame, cache);
        try {
            return await super.process(frame, options);
        } finally {
            if (this._caches.get(frame) === cache) this._caches.delete(frame);
        }
    }

    /**
     * The relative positions of one kind an object holds, without those older than `maxAge`.
     * @param type the class of relative position (RelativeDistance, RelativeRSSI, ...)
     */
    protected relativePositionsOf<R extends Rel>(object: DataObject, type: Constructor<R>, frame: DataFrame): R[] {
        const maxAge = this.options.maxAge ?? Infinity;
        const now = frame.createdTimestamp;
        return object
            .getRelativePositions()
            .filter((r): r is R => r instanceof type && (maxAge === Infinity || !(now - r.timestamp > maxAge)));
    }

    /**
     * The reference objects with the given uids that have a position: from the frame when it
     * holds one with a position, else from the model's DataObjectService. Lookups are cached for
     * the frame being processed. Unknown objects (and, with `requirePosition`, objects without a
     * position) are left out of the map.
     */
    protected async findReferences(frame: DataFrame, uids: string[], requirePosition = true): Promise<Map<string, DataObject>> {
        let cache = this._caches.get(frame);
        if (!cache) {
            cache = new Map();
            this._caches.set(frame, cache);
        }
        const out = new Map<string, DataObject>();
        const service = this.model?.findDataService(DataObject);
        for (const uid of uids) {
            if (out.has(uid)) continue;
            let object = cache.get(uid);
            if (object === undefined) {
                const inFrame = frame.getObjectByUID(uid);
                if (inFrame && inFrame.getPosition()) object = inFrame;
                else object = (service ? ((await service.findByUID(uid)) as DataObject | undefined) : undefined) ?? inFrame ?? null;
                cache.set(uid, object);
            }
            if (object && (!requirePosition || object.getPosition())) out.set(uid, object);
        }
        return out;
    }

    /**
     * Log a warning through the model's logger, once per node and cause; later occurrences of the
     * same cause are logged at the `debug` level.
     */
    protected warnOnce(cause: string, message: string, data?: unknown): void {
        const text = `${this.constructor.name} "${this.name}": ${message}`;
        const first = !this.warned.has(cause);
        this.warned.add(cause);
        if (this.model) this.model.logger(first ? 'warn' : 'debug', text, data);
        else if (first) console.warn(`[openhps] ${text}`);
    }

    /** The accuracy of a relative position as a number in `unit` (falls back to its raw value when it cannot convert). */
    protected static accuracyOf(relative: RelativePosition, unit: Unit): number {
        const accuracy = relative.accuracy;
        const value = accuracy.valueOf();
        try {
            return accuracy.unit && accuracy.unit !== unit ? accuracy.unit.convert(value, unit) : value;
        } catch {
            return value;
        }
    }
}

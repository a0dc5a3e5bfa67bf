import { Node } from '../graph/Node';
import { NodeOptions, PullOptions, PushOptions } from '../graph/options';
import { DataFrame } from '../data/DataFrame';
import { DataObject } from '../data/object/DataObject';
import { deepClone } from '../utils/deepClone';
import { InvalidValueError } from '../utils/errors';

/** Options of a {@link SourceNode}. */
export interface SourceNodeOptions extends NodeOptions {
    /**
     * Merge the frame's objects with their stored versions (DataObjectService) before pushing,
     * so a frame carries the last known position without a feedback loop. Default true.
     */
    persistence?: boolean;
    /** The object this source produces data for, when it is not given as the first argument. */
    source?: DataObject;
}

/**
 * A node that produces frames: pull-based (implement {@link onPull}, called for every pull) or
 * push-based (call `this.push(frame)` whenever data arrives; `onPull` resolves `undefined`).
 * Before a frame leaves the source, each of its objects is replaced by a fresh copy merged with
 * the stored version of that object, so no two in-flight frames share an object. A frame without
 * a source or objects (`new DataFrame()`, a tick that triggers the nodes after it) passes as it is.
 *
 * @example
 * ```ts
 * export class PullBasedSource extends SourceNode<DataFrame> {
 *   public onPull(): Promise<DataFrame> {
 *     return Promise.resolve(new DataFrame(this.source));
 *   }
 * }
 * ```
 */
export abstract class SourceNode<Out extends DataFrame = DataFrame> extends Node<Out, Out> {
    protected _source?: DataObject;
    declare public options: SourceNodeOptions;

    constructor(source?: DataObject, options: SourceNodeOptions = {}) {
        super(options);
        this._source = source;
    }

    /** The object this source produces data for (the tracking actor). */
    public get source(): DataObject | undefined {
        return this._source ?? this.options.source;
    }

    public set source(object: DataObject | undefined) {
        this._source = object;
    }

    /** A source answers pulls: `model.pull()` reaches it. */
    public get answersPull(): boolean {
        return true;
    }

    /**
     * Produce a frame for a pull; resolve `undefined` when there is no data (nothing is pushed).
     */
    public abstract onPull(options?: PullOptions): Promise<Out | Out[] | undefined>;

    /** Calls {@link onPull} `options.count` times (default once), stopping at the first "no data". */
    protected async handlePull(options: PullOptions): Promise<void> {
        const count = options.count ?? 1;
        if (!(count >= 1)) throw new InvalidValueError(`Invalid pull count ${count}`);
        for (let i = 0; i < count; i++) {
            const frame = await this.onPull(options);
            if (frame === undefined || frame === null) return;
            await this.push(frame as Out | Out[]);
        }
    }

    protected async handlePush(frame: Out | Out[], options: PushOptions): Promise<void> {
        if (Array.isArray(frame)) {
            await Promise.all(frame.map((f) => this.prepare(f)));
        } else {
            await this.prepare(frame);
        }
        this.forward(frame, options);
    }

    /** Give the frame its source (the node's source when it has none) and merge its objects. */
    protected async prepare(frame: Out): Promise<void> {
        if (frame.source === undefined && this.source !== undefined) frame.source = this.source;
        const objects = frame.getObjects();
        const merge = this.options.persistence !== false;
        const service = merge ? this.model?.findDataService(DataObject) : undefined;
        const sourceUID = frame.source?.uid;
        for (let i = 0; i < objects.length; i++) {
            const object = objects[i];
            let copy = deepClone(object);
            if (service) {
                const stored = await this.model!.findDataService(object)?.findByUID(object.uid);
                if (stored) copy = SourceNode.mergeObject(copy, stored);
            }
            if (object.uid === sourceUID) frame.source = copy;
            else frame.addObject(copy);
        }
    }

    /**
     * Merge a new object with its stored version: fields the new object leaves undefined are taken
     * from the stored one, and stored relative positions it does not replace are kept.
     */
    public static mergeObject<T extends DataObject>(object: T, stored: DataObject): T {
        if (stored === undefined || stored === null) return object;
        if (object.position === undefined && stored.position !== undefined) object.position = stored.position;
        if (object.displayName === undefined) object.displayName = stored.displayName;
        if (object.parentUID === undefined) object.parentUID = stored.parentUID;
        const mine = object.getRelativePositions();
        for (const rel of stored.getRelativePositions()) {
            if (!mine.some((m) => m.referenceObjectUID === rel.referenceObjectUID && m.constructor === rel.constructor)) {
                object.addRelativePosition(rel);
            }
        }
        return object;
    }
}

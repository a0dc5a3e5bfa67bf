import { SourceNode, SourceNodeOptions } from '../SourceNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { PullOptions } from '../../graph/options';
import { InvalidValueError, ServiceNotFoundError } from '../../utils/errors';

/** Pull options a {@link HistorySourceNode} reads. */
export interface HistoryPullOptions extends PullOptions {
    /** The uids of the stored objects to push. */
    requestedObjects?: string[];
}

/**
 * A source that pushes stored objects on request: `model.pull({ requestedObjects: [uid, ...] })`
 * loads those objects from the model's data object service and pushes them as one frame (uids
 * that are not stored are left out). A pull without `requestedObjects`, or for objects none of
 * which is stored, pushes nothing.
 *
 * @example
 * ```ts
 * const model = await ModelBuilder.create().from(new HistorySourceNode()).via(...).to(...).build();
 * await model.pull({ requestedObjects: ['phone'] });
 * ```
 */
export class HistorySourceNode<Out extends DataFrame = DataFrame> extends SourceNode<Out> {
    private frameType?: new () => Out;

    /** @param options source options; `frameType` makes frames of another DataFrame class */
    constructor(options: SourceNodeOptions & { frameType?: new () => Out } = {}) {
        super(undefined, options);
        this.frameType = options.frameType;
    }

    /**
     * A frame with the requested stored objects, or undefined.
     * @throws InvalidValueError when requestedObjects is not an array of strings
     */
    public async onPull(options: HistoryPullOptions = {}): Promise<Out | undefined> {
        const uids = options.requestedObjects;
        if (uids === undefined) return undefined;
        if (!Array.isArray(uids) || uids.some((u) => typeof u !== 'string')) {
            throw new InvalidValueError('requestedObjects must be an array of object uids');
        }
        const service = this.model?.findDataService(DataObject);
        if (!service) throw new ServiceNotFoundError('HistorySourceNode needs a data object service in its model');
        const objects = (await Promise.all(uids.map((uid) => service.findByUID(uid)))).filter((o): o is DataObject => o !== undefined);
        if (objects.length === 0) return undefined;
        const frame = this.frameType ? new this.frameType() : (new DataFrame() as Out);
        for (const o of objects) frame.addObject(o);
        return frame;
    }
}

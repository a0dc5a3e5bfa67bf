import { Node } from '../graph/Node';
import { NodeOptions, PushOptions, CompletedEvent } from '../graph/options';
import { DataFrame } from '../data/DataFrame';
import { DataFrameService } from '../services/DataFrameService';
import { TrajectoryService } from '../services/TrajectoryService';
import { ServiceNotFoundError } from '../utils/errors';

/** Options of a {@link SinkNode}. */
export interface SinkNodeOptions extends NodeOptions {
    /** Store the frame's objects in their data services. Default true. */
    persistence?: boolean;
    /** Emit `completed` upstream after handling a frame. Default true. */
    completedEvent?: boolean;
}

/**
 * The end of a flow: it stores every object of a received frame in the matching data service
 * (DataObjectService by default; also the frame in a DataFrameService and positions in a
 * TrajectoryService when the model has them), calls {@link onPush}, and then emits
 * `completed` ({ frameUID, objectUIDs }) upstream.
 *
 * @example
 * ```ts
 * class PrintSink extends SinkNode<DataFrame> {
 *   public onPush(frame: DataFrame): void { console.log(frame.source.getPosition()); }
 * }
 * ```
 */
export abstract class SinkNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    declare public options: SinkNodeOptions;

    constructor(options: SinkNodeOptions = {}) {
        super(options);
    }

    /** Handle a frame that reached this sink. */
    public abstract onPush(frame: In | In[], options?: PushOptions): Promise<void> | void;

    protected async handlePush(frame: In | In[], options: PushOptions): Promise<void> {
        const frames = Array.isArray(frame) ? frame : [frame];
        // what is stored carries the time of this model, also if it was created after an await
        const time = this.model?.timeService;
        if (time !== undefined) for (let i = 0; i < frames.length; i++) frames[i].stamp(time);
        if (this.options.persistence !== false) {
            for (const f of frames) await this.persist(f);
        }
        await this.onPush(frame, options);
        if (this.options.completedEvent !== false) {
            for (const f of frames) {
                const event: CompletedEvent = { frameUID: f.uid, objectUIDs: f.getObjects().map((o) => o.uid) };
                this.emitUpstream('completed', event);
            }
        }
    }

    /** Store a frame's objects (and the frame and positions, when the model has those services). */
    protected async persist(frame: In): Promise<void> {
        const model = this.model;
        if (!model) return;
        const objects = frame.getObjects();
        for (let i = 0; i < objects.length; i++) {
            const object = objects[i];
            const service = model.findDataService(object);
            if (!service) throw new ServiceNotFoundError(`No data service stores ${object.constructor.name} (object ${object.uid})`);
            await service.insert(object.uid, object);
        }
        const frames = model.findService(DataFrameService);
        if (frames) await frames.insert(frame.uid, frame);
        const trajectories = model.findService(TrajectoryService);
        const bind = trajectories?.options;
        if (bind && bind.autoBind !== false) {
            for (const object of objects) {
                if (object.position && (!bind.dataService || object instanceof bind.dataService))
                    await trajectories!.append(object.uid, object.position);
            }
        }
    }
}

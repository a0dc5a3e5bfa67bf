import { CompletedEvent, DataFrame, DataService, PushOptions, SinkNode, SinkNodeOptions } from '@openhps/core';
import { ClusterError } from './ClusterError';
import { FrameReceipt } from './FrameReceipt';

/** Options of a {@link ClusterSinkNode}. */
export interface ClusterSinkNodeOptions<In extends DataFrame = DataFrame> extends SinkNodeOptions {
    /** Store a frame (called once per frame uid, before its receipt is written). Default: nothing beyond the objects. */
    store?: (frame: In) => Promise<void> | void;
    /** What the receipt keeps about the frame (`FrameReceipt.data`), e.g. the estimate. Default nothing. */
    receipt?: (frame: In) => unknown;
}

/**
 * The idempotent end of a clustered model: a frame is stored (its objects in their data
 * services, `store`, then a {@link FrameReceipt} by frame uid) only when it has no receipt yet;
 * a frame processed a second time (its replica died before acknowledging it) is not stored
 * again but still completes, so it is acknowledged. Needs a DataService of FrameReceipt on a
 * driver all replicas share.
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .addService(new DataService(new PostgresDataServiceDriver(FrameReceipt, { connection })))
 *   .from(new ClusterSourceNode({ url }))
 *   .to(new ClusterSinkNode({ receipt: (f) => f.source.position?.toVector3().toArray() }));
 * ```
 */
export class ClusterSinkNode<In extends DataFrame = DataFrame> extends SinkNode<In> {
    declare public options: ClusterSinkNodeOptions<In>;
    /** Frames stored. */
    public stored = 0;
    /** Frames that had a receipt already (processed twice, stored once). */
    public duplicates = 0;

    constructor(options: ClusterSinkNodeOptions<In> = {}) {
        super(options);
        this.on('build', () => {
            if (!this.model!.findDataService(FrameReceipt))
                throw new ClusterError(
                    'INVALID_OPTIONS',
                    'ClusterSinkNode needs a DataService of FrameReceipt (on a driver the replicas share)',
                );
        });
    }

    /** Nothing beyond {@link handlePush}. */
    public onPush(_frame: In | In[], _options?: PushOptions): void {
        return;
    }

    protected async handlePush(frame: In | In[], _options: PushOptions): Promise<void> {
        const frames = Array.isArray(frame) ? frame : [frame];
        const model = this.model!;
        const receipts = model.findDataService<DataService<string, FrameReceipt>>(FrameReceipt)!;
        const time = model.timeService;
        for (const f of frames) {
            f.stamp(time);
            if (await receipts.findByUID(f.uid)) {
                this.duplicates++;
            } else {
                if (this.options.persistence !== false) await this.persist(f);
                if (this.options.store) await this.options.store(f);
                const objectUIDs = f.getObjects().map((o) => o.uid);
                await receipts.insert(f.uid, new FrameReceipt(f.uid, objectUIDs, time.now(), this.options.receipt?.(f)));
                this.stored++;
            }
            if (this.options.completedEvent !== false) {
                const event: CompletedEvent = { frameUID: f.uid, objectUIDs: f.getObjects().map((o) => o.uid) };
                this.emitUpstream('completed', event);
            }
        }
    }
}

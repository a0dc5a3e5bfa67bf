import { Node } from '../../graph/Node';
import { NodeOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { TimeUnit } from '../../units';

/** Options of a {@link TimeSyncNode}. */
export interface TimeSyncOptions extends NodeOptions {
    /** How long a frame is held so that older frames from slower sources can overtake it. Default 50. */
    window?: number;
    /** Unit of `window`. Default milliseconds. */
    windowUnit?: TimeUnit;
    /** What to do with a frame older than one already released: `drop` (default) or `pass`. */
    late?: 'drop' | 'pass';
}

/**
 * Puts frames from several sources back in time order: each frame is held until `window` after
 * its `createdTimestamp`, then frames are released sorted by timestamp. Use it before nodes that
 * assume monotonic time (dead reckoning, filters) when sources have different latencies.
 * RxJS has no such operator: it is a reorder buffer on the frames' own timestamps (a frame created
 * at `t` leaves at `t + window` of the model's time, or at once if that has passed).
 *
 * ```
 * frames (created at): a0 b1 c3
 * arriving:            ---c-a-b--------  (c at 3, a at 5, b at 7)
 * timeSync(window 6):  ------ab-c------  (a at 6, b at 7, c at 9)
 * ```
 * (one character is one unit of time)
 *
 * @example
 * ```ts
 * GraphBuilder.create().from("imu", "camera").timeSync({ window: 30 }).via(new VelocityProcessingNode()).to();
 * ```
 */
export class TimeSyncNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    declare public options: TimeSyncOptions;
    protected held: { frame: In; options: PushOptions }[] = [];
    protected released = -Infinity;
    protected timer?: unknown;

    constructor(options: TimeSyncOptions = {}) {
        super({ breaksCycles: true, ...options });
        this.on('destroy', () => this.timer !== undefined && this.model?.timeService.clearTimeout(this.timer));
    }

    protected handlePush(frame: In | In[], options: PushOptions): void {
        for (const f of Array.isArray(frame) ? frame : [frame]) {
            if (f.createdTimestamp < this.released && this.options.late !== 'pass') {
                this.emit('drop', f);
                continue;
            }
            let i = this.held.length;
            while (i > 0 && this.held[i - 1].frame.createdTimestamp > f.createdTimestamp) i--;
            this.held.splice(i, 0, { frame: f, options });
        }
        this.release();
    }

    protected release(): void {
        const time = this.model!.timeService;
        const window = time.toUnit(this.options.window ?? 50, this.options.windowUnit ?? TimeUnit.MILLISECOND);
        const now = time.now();
        while (this.held.length > 0 && this.held[0].frame.createdTimestamp + window <= now) {
            const { frame, options } = this.held.shift()!;
            this.released = Math.max(this.released, frame.createdTimestamp);
            this.forward(frame, options);
        }
        if (this.timer !== undefined) time.clearTimeout(this.timer);
        this.timer = undefined;
        if (this.held.length > 0) {
            this.timer = time.setTimeout(
                () => {
                    this.timer = undefined;
                    this.release();
                },
                this.held[0].frame.createdTimestamp + window - now,
            );
        }
    }
}

import { Node } from '../../graph/Node';
import { NodeOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { TimeUnit } from '../../units';
import { InvalidValueError } from '../../utils/errors';

/** Options of a {@link DebounceNode}. */
export interface DebounceOptions extends NodeOptions {
    /**
     * `leading` (default): pass the first frame, then drop the frames that follow within the
     * interval. `trailing`: hold frames and push only the last one once the interval passed
     * without a new frame.
     */
    mode?: 'leading' | 'trailing';
}

/**
 * Limits a burst of frames to one per interval, on the model's TimeService (so it runs on
 * virtual time in tests). Can break a feedback cycle.
 *
 * In RxJS terms: the default `leading` mode passes the first frame and drops the ones that follow
 * within `interval`, which RxJS calls `throttleTime(interval)` (not `debounceTime`). The
 * `trailing` mode holds frames and passes the last one once `interval` went by without a new
 * frame: RxJS's `debounceTime(interval)`. Leading is the default because a trailing debounce
 * starves a feedback loop that keeps feeding it (nothing ever leaves).
 *
 * ```
 * frames:              ab-c--------d-e-------
 * debounce(5):         a-----------d---------   (leading; RxJS throttleTime(5))
 * debounce(5) trailing --------c----------e--   (RxJS debounceTime(5))
 * ```
 * (one character is one unit of time)
 *
 * @example
 * ```ts
 * GraphBuilder.create().from("merged").debounce(10, TimeUnit.MILLISECOND).to("feedback");
 * new DebounceNode(10, TimeUnit.MILLISECOND, { mode: 'trailing' }); // the last frame of each burst
 * ```
 * @see {@link ThrottleNode} to keep every frame but space them out
 * @see {@link SampleNode} for the latest frame at a fixed rate
 */
export class DebounceNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    declare public options: DebounceOptions;
    protected last?: number;
    protected pending?: { frame: In | In[]; options: PushOptions };
    protected timer?: unknown;
    protected interval: number;

    /**
     * @param interval the interval (default 100)
     * @param unit its unit (default milliseconds)
     */
    constructor(
        interval = 100,
        protected unit: TimeUnit = TimeUnit.MILLISECOND,
        options: DebounceOptions = {},
    ) {
        super({ breaksCycles: true, ...options });
        if (!(interval >= 0)) throw new InvalidValueError(`Debounce interval must be >= 0 (got ${interval})`);
        this.interval = interval;
        this.on('destroy', () => this.timer !== undefined && this.model?.timeService.clearTimeout(this.timer));
    }

    protected handlePush(frame: In | In[], options: PushOptions): void {
        const time = this.model!.timeService;
        const interval = time.toUnit(this.interval, this.unit);
        if (this.options.mode === 'trailing') {
            this.pending = { frame, options };
            if (this.timer !== undefined) time.clearTimeout(this.timer);
            this.timer = time.setTimeout(() => {
                this.timer = undefined;
                const p = this.pending!;
                this.pending = undefined;
                this.forward(p.frame, p.options);
            }, interval);
            return;
        }
        const now = time.now();
        if (this.last !== undefined && now - this.last < interval) {
            this.emit('drop', frame);
            return;
        }
        this.last = now;
        this.forward(frame, options);
    }
}

import { Node } from '../../graph/Node';
import { NodeOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { TimeUnit } from '../../units';
import { InvalidValueError } from '../../utils/errors';

/** Options of a {@link ThrottleNode}. */
export interface ThrottleOptions extends NodeOptions {
    /** Frames waiting at most (the oldest is dropped beyond it). Default 100. */
    maxQueued?: number;
}

/**
 * A rate limiter: frames leave at least `interval` apart, in order; frames that arrive faster
 * wait (up to `maxQueued`, then the oldest waiting frame is dropped). Unlike a debounce no frame
 * is dropped while the queue has room. Uses the model's TimeService. Can break a feedback cycle.
 *
 * In RxJS terms this is not `throttleTime` (which drops; that is {@link DebounceNode} here) but a
 * spacing queue, `concatMap((f) => concat(of(f), timer(interval).pipe(ignoreElements())))`.
 *
 * ```
 * frames:       abc-------d-
 * throttle(3):  a--b--c---d-
 * ```
 * (one character is one unit of time)
 *
 * @example
 * ```ts
 * .throttle(50, TimeUnit.MILLISECOND) // at most 20 frames per second
 * new ThrottleNode()                    // one frame at a time through the nodes after it
 * ```
 * @see {@link DebounceNode} to drop the frames of a burst instead
 */
export class ThrottleNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    declare public options: ThrottleOptions;
    protected waiting: { frame: In | In[]; options: PushOptions }[] = [];
    protected next = -Infinity;
    protected timer?: unknown;

    /**
     * @param interval Least time between two frames. Without it (upstream 1.x's `new ThrottleNode()`)
     *  the node lets one frame at a time through: the next leaves when the nodes after it have
     *  handled the previous one (the others wait in order, as with `concurrency: 1, overflow: 'queue'`).
     * @throws {InvalidValueError} For an interval that is given but not > 0
     */
    constructor(
        protected interval?: number,
        protected unit: TimeUnit = TimeUnit.MILLISECOND,
        options: ThrottleOptions = {},
    ) {
        super(
            interval === undefined
                ? { breaksCycles: true, concurrency: 1, overflow: 'queue', queueSize: options.maxQueued ?? 1000, ...options }
                : { breaksCycles: true, ...options },
        );
        if (interval !== undefined && !(interval > 0)) {
            throw new InvalidValueError(`Throttle interval must be > 0 (got ${interval})`);
        }
        this.on('destroy', () => this.timer !== undefined && this.model?.timeService.clearTimeout(this.timer));
    }

    protected handlePush(frame: In | In[], options: PushOptions): void | Promise<void> {
        if (this.interval === undefined) return this.forwardAndWait(frame, options);
        this.waiting.push({ frame, options });
        if (this.waiting.length > (this.options.maxQueued ?? 100)) this.emit('drop', this.waiting.shift()!.frame);
        this.release();
    }

    protected release(): void {
        const time = this.model!.timeService;
        const now = time.now();
        while (this.waiting.length > 0 && now >= this.next) {
            const item = this.waiting.shift()!;
            this.next = now + time.toUnit(this.interval!, this.unit);
            this.forward(item.frame, item.options);
        }
        if (this.waiting.length > 0 && this.timer === undefined) {
            this.timer = time.setTimeout(() => {
                this.timer = undefined;
                this.release();
            }, this.next - now);
        }
    }
}

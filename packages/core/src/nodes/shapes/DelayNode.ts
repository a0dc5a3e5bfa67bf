import { Node } from '../../graph/Node';
import { NodeOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { TimeUnit } from '../../units';
import { InvalidValueError } from '../../utils/errors';

/**
 * Pushes every frame on after a fixed delay on the model's TimeService. Can break a cycle.
 * RxJS calls it `delay(duration)`.
 *
 * ```
 * frames:    a-b---c---
 * delay(3):  ---a-b---c
 * ```
 * (one character is one unit of time)
 *
 * @example
 * ```ts
 * .delay(5, TimeUnit.MILLISECOND)
 * ```
 * @see {@link ThrottleNode} to space frames out instead of shifting them all
 */
export class DelayNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    protected timers = new Set<unknown>();

    constructor(
        protected duration: number,
        protected unit: TimeUnit = TimeUnit.MILLISECOND,
        options: NodeOptions = {},
    ) {
        super({ breaksCycles: true, ...options });
        if (!(duration >= 0)) throw new InvalidValueError(`Delay must be >= 0 (got ${duration})`);
        this.on('destroy', () => {
            for (const t of this.timers) this.model?.timeService.clearTimeout(t);
            this.timers.clear();
        });
    }

    protected handlePush(frame: In | In[], options: PushOptions): void {
        const handle = this.model!.timeService.setTimeout(
            () => {
                this.timers.delete(handle);
                this.forward(frame, options);
            },
            this.duration,
            this.unit,
        );
        this.timers.add(handle);
    }
}

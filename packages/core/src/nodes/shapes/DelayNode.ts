import { Node } from '../../graph/Node';
import { NodeOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { TimeUnit } from '../../units';

/**
 * Pushes every frame on after a fixed delay on the model's TimeService. Can break a cycle.
 *
 * @example
 * ```ts
 * .delay(5, TimeUnit.MILLISECOND)
 * ```
 */
export class DelayNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    protected timers = new Set<unknown>();

    constructor(
        protected duration: number,
        protected unit: TimeUnit = TimeUnit.MILLISECOND,
        options: NodeOptions = {},
    ) {
        super({ breaksCycles: true, ...options });
        if (!(duration >= 0)) throw new RangeError(`Delay must be >= 0 (got ${duration})`);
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

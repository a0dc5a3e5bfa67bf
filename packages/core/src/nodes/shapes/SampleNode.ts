import { Node } from '../../graph/Node';
import { NodeOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { TimeUnit } from '../../units';
import { InvalidValueError } from '../../utils/errors';

/**
 * Samples a stream: every `interval`, pushes the latest frame received since the previous
 * sample (nothing when none arrived). Intermediate frames are dropped. Uses the TimeService.
 * RxJS calls it `sampleTime(interval)`.
 *
 * ```
 * frames:     a-b---c--d----
 * sample(4):  ----b---c---d-
 * ```
 * (one character is one unit of time)
 *
 * @example
 * ```ts
 * .sample(100, TimeUnit.MILLISECOND) // 10 Hz out of a faster sensor
 * ```
 * @see {@link DebounceNode} for the first (or last) frame of each burst
 */
export class SampleNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    protected latest?: { frame: In | In[]; options: PushOptions };
    protected stop?: () => void;

    constructor(
        protected interval: number,
        protected unit: TimeUnit = TimeUnit.MILLISECOND,
        options: NodeOptions = {},
    ) {
        super({ breaksCycles: true, ...options });
        if (!(interval > 0)) throw new InvalidValueError(`Sample interval must be > 0 (got ${interval})`);
        this.on('ready', () => {
            this.stop = this.model!.timeService.setInterval(() => this.tick(), this.interval, this.unit);
        });
        this.on('destroy', () => this.stop?.());
    }

    protected handlePush(frame: In | In[], options: PushOptions): void {
        if (this.latest) this.emit('drop', this.latest.frame);
        this.latest = { frame, options };
    }

    protected tick(): void {
        const l = this.latest;
        this.latest = undefined;
        if (l) this.forward(l.frame, l.options);
    }
}

import { Node } from '../../graph/Node';
import { NodeOptions, PullOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { TimeUnit } from '../../units';
import { InvalidValueError } from '../../utils/errors';

/** Options of a {@link TimedPullNode}. */
export interface TimedPullOptions extends NodeOptions {
    /** Skip a tick while the previous pull has not resolved yet. Default true. */
    throttlePull?: boolean;
}

/**
 * Pulls the nodes before it at a fixed interval (on the model's TimeService), so pull-based
 * sources produce at that rate; pushed frames pass through. Named `TimedPull` in the paper.
 * In RxJS terms: `interval(period).pipe(exhaustMap(() => pull()))` (with `throttlePull: false`,
 * `mergeMap`: a tick does not wait for the previous pull).
 *
 * ```
 * ticks of TimedPull(3):  ---p--p--p--
 * ```
 * (one character is one unit of time; `p` is a pull of the nodes before it)
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .addNode(new WorkerNode("video.ts", { poolSize: 4, name: "video" }))
 *   .from("video")
 *   .via(new TimedPull(1, TimeUnit.MILLISECOND))
 *   .to(sink)
 * ```
 */
export class TimedPullNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    declare public options: TimedPullOptions;
    protected stop?: () => void;
    protected busy = false;

    constructor(
        protected interval: number,
        protected unit: TimeUnit = TimeUnit.MILLISECOND,
        options: TimedPullOptions = {},
    ) {
        super(options);
        if (!(interval > 0)) throw new InvalidValueError(`Pull interval must be > 0 (got ${interval})`);
        this.on('ready', () => {
            this.stop = this.model!.timeService.setInterval(() => this.tick(), this.interval, this.unit);
        });
        this.on('destroy', () => this.stop?.());
    }

    protected tick(): void {
        if (this.busy && this.options.throttlePull !== false) return;
        this.busy = true;
        super
            .handlePull({} as PullOptions)
            .catch((e) => this.emitUpstream('error', this.wrapError(e)))
            .finally(() => (this.busy = false));
    }
}

/** The paper's name of {@link TimedPullNode}: `new TimedPull(1, TimeUnit.MILLISECOND)`. */
export class TimedPull<In extends DataFrame = DataFrame> extends TimedPullNode<In> {}

import { Node } from '../../graph/Node';
import { NodeOptions, PullOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';

/** Options of a {@link MemoryBufferNode}. */
export interface MemoryBufferOptions extends NodeOptions {
    /** Maximum number of frames kept; the oldest is dropped beyond it. Default Infinity. */
    capacity?: number;
}

/**
 * Holds pushed frames in memory and hands out the oldest on each pull (a pull with nothing
 * buffered is forwarded upstream). Decouples a fast producer from a consumer that pulls.
 *
 * @example
 * ```ts
 * .buffer().via(new TimedPull(100, TimeUnit.MILLISECOND)) // one buffered frame every 100 ms
 * ```
 */
export class MemoryBufferNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    protected frames: In[] = [];
    declare public options: MemoryBufferOptions;

    constructor(options: MemoryBufferOptions = {}) {
        super({ breaksCycles: true, ...options });
    }

    /** Number of buffered frames. */
    public get size(): number {
        return this.frames.length;
    }

    /** A buffer answers pulls with its oldest frame: `model.pull()` reaches it. */
    public get answersPull(): boolean {
        return true;
    }

    protected handlePush(frame: In | In[]): void {
        for (const f of Array.isArray(frame) ? frame : [frame]) {
            this.frames.push(f);
            if (this.frames.length > (this.options.capacity ?? Infinity)) this.emit('drop', this.frames.shift());
        }
    }

    protected async handlePull(options: PullOptions): Promise<void> {
        const frame = this.frames.shift();
        if (frame) this.forward(frame, options as PushOptions);
        else await super.handlePull(options);
    }
}

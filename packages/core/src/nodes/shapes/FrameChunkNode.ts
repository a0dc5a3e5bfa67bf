import { Node } from '../../graph/Node';
import { NodeOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { TimeUnit } from '../../units';
import { InvalidValueError } from '../../utils/errors';

/**
 * Groups frames into arrays of `size` frames, pushed on as one array. With a timeout, a
 * partial chunk is pushed when no chunk was completed for that long.
 * RxJS calls it `bufferCount(size)`; with the timeout it is close to `bufferTime(timeout, null,
 * size)`, except that the time counts from the first frame of a chunk, not in fixed windows.
 *
 * ```
 * frames:          abc-d---------
 * chunk(3, 4):     --x-----y-----   (x = [a,b,c] at 2; y = [d] at 8, 4 after d)
 * ```
 * (one character is one unit of time)
 *
 * @example
 * ```ts
 * .chunk(10, 100, TimeUnit.MILLISECOND) // arrays of 10 frames, or fewer after 100 ms
 * ```
 */
export class FrameChunkNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    protected buffer: In[] = [];
    protected timer?: unknown;

    constructor(
        protected size: number,
        protected timeout?: number,
        protected timeoutUnit: TimeUnit = TimeUnit.MILLISECOND,
        options: NodeOptions = {},
    ) {
        super({ breaksCycles: true, ...options });
        if (!(size >= 1)) throw new InvalidValueError(`Chunk size must be at least 1 (got ${size})`);
        this.on('destroy', () => this.stopTimer());
    }

    protected handlePush(frame: In | In[], options: PushOptions): void {
        for (const f of Array.isArray(frame) ? frame : [frame]) {
            this.buffer.push(f);
            if (this.buffer.length >= this.size) this.flush(options);
        }
        if (this.buffer.length > 0 && this.timeout !== undefined && this.timer === undefined && this.model) {
            this.timer = this.model.timeService.setTimeout(
                () => {
                    this.timer = undefined;
                    this.flush(options);
                },
                this.timeout,
                this.timeoutUnit,
            );
        }
    }

    /** Push the frames collected so far. */
    public flush(options: PushOptions = {}): void {
        this.stopTimer();
        if (this.buffer.length === 0) return;
        const chunk = this.buffer.splice(0, this.size);
        this.forward(chunk as unknown as In[], options);
    }

    private stopTimer(): void {
        if (this.timer !== undefined && this.model) this.model.timeService.clearTimeout(this.timer);
        this.timer = undefined;
    }
}

import { SinkNode, SinkNodeOptions } from '../SinkNode';
import { PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';

/** Options of a {@link CallbackSinkNode}. */
export interface CallbackSinkNodeOptions extends SinkNodeOptions {
    /**
     * Call the callback once per push with the frames as an array (a single frame becomes a
     * one-element array). Default false: the callback gets one frame at a time, and a batch
     * pushed as an array is handed over frame by frame, in order.
     */
    batch?: boolean;
}

/**
 * A sink that calls a function for every frame (after storing its objects).
 *
 * The callback gets one frame (`(frame: In) => ...`); with `{ batch: true }` it gets every push as
 * an array (`(frames: In[]) => ...`).
 *
 * @example
 * ```ts
 * .to(new CallbackSinkNode((frame: DataFrame) => console.log(frame.source.getPosition())))
 * .to(new CallbackSinkNode((frames: DataFrame[]) => console.log(frames.length), { batch: true }))
 * ```
 */
export class CallbackSinkNode<In extends DataFrame = DataFrame> extends SinkNode<In> {
    declare public options: CallbackSinkNodeOptions;
    protected callback: (frame: any, options?: PushOptions) => void | Promise<void>;

    /** A sink whose callback gets one frame at a time (a pushed batch is handed over frame by frame). */
    constructor(
        callback?: (frame: In, options?: PushOptions) => void | Promise<void>,
        options?: CallbackSinkNodeOptions & { batch?: false },
    );
    /** A sink whose callback gets every push as an array of frames. */
    constructor(
        callback: (frames: In[], options?: PushOptions) => void | Promise<void>,
        options: CallbackSinkNodeOptions & { batch: true },
    );
    constructor(
        callback: (frame: any, options?: PushOptions) => void | Promise<void> = () => undefined,
        options: CallbackSinkNodeOptions = {},
    ) {
        super(options);
        this.callback = callback;
    }

    public async onPush(frame: In | In[], options?: PushOptions): Promise<void> {
        if (this.options.batch === true) {
            await this.callback(Array.isArray(frame) ? frame : [frame], options);
            return;
        }
        if (!Array.isArray(frame)) {
            await this.callback(frame, options);
            return;
        }
        for (const f of frame) await this.callback(f, options);
    }
}

import { SinkNode, SinkNodeOptions } from '@openhps/core';
import type { VideoWriter } from '../video/VideoWriter';
import { createVideoWriter } from '../video/openVideo';
import { OpenCV } from '../OpenCV';
import { ImageFrame } from './ImageFrame';

/** Options of a {@link VideoSink}. */
export interface VideoSinkOptions extends SinkNodeOptions {
    /** Frames per second of the file. Default 30. */
    fps?: number;
    /** Codec: lossless `ffv1` (default) or `mjpeg`. */
    codec?: 'ffv1' | 'mjpeg';
}

/**
 * Writes the images of the frames it receives to a video file (the size of the first frame),
 * through the backend's VideoWriter or `ffmpeg`. Closed on destroy.
 *
 * @example
 * ```ts
 * .to(new VideoSink('out/warped.mkv', { fps: 30 }))
 * ```
 */
export class VideoSink<In extends ImageFrame = ImageFrame> extends SinkNode<In> {
    declare public options: VideoSinkOptions;
    protected writer?: Promise<VideoWriter>;

    constructor(
        protected file: string,
        options: VideoSinkOptions = {},
    ) {
        super(options);
        this.on('destroy', async () => {
            if (this.writer) await (await this.writer).close();
        });
    }

    public async onPush(frame: In | In[]): Promise<void> {
        for (const f of Array.isArray(frame) ? frame : [frame]) {
            if (!this.writer) {
                const backend = await OpenCV.load();
                const opts = {
                    width: f.width,
                    height: f.height,
                    fps: this.options.fps ?? 30,
                    codec: this.options.codec ?? ('ffv1' as const),
                };
                this.writer = Promise.resolve(createVideoWriter(f.image.backend ?? backend, this.file, opts));
            }
            await (await this.writer).write(f.image);
        }
    }
}

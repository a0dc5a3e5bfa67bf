import * as fs from 'fs';
import type { VideoCapture } from '@u4/opencv4nodejs';
import { VideoSourceError } from '../../errors/VideoSourceError';
import type { VideoReader } from '../../video/VideoReader';
import { describeCvError } from '../checks';
import type { NativeBackend } from './NativeBackend';
import { NativeImage } from './NativeImage';

/**
 * Frames from OpenCV's own VideoCapture (files through OpenCV's FFmpeg backend, V4L2 devices).
 * Reads run on libuv's thread pool (`readAsync`), one at a time.
 */
export class NativeVideoCapture implements VideoReader {
    readonly source: string;
    readonly width: number;
    readonly height: number;
    readonly fps: number;
    readonly frameCount: number | undefined;
    private _framesRead = 0;
    private cap: VideoCapture | undefined;
    private queue: Promise<unknown> = Promise.resolve();
    private readonly isFile: boolean;

    /**
     * Opens `source`.
     * @param backend the native backend
     * @param source a file path, a device path (`/dev/video2`) or a device index
     * @throws VideoSourceError `NOT_FOUND` for a missing file or device (a device index OpenCV cannot open), `CORRUPT` when OpenCV cannot open a file
     */
    constructor(
        private readonly backend: NativeBackend,
        source: string | number,
    ) {
        this.source = String(source);
        this.isFile = typeof source === 'string' && !source.includes('://') && !source.startsWith('/dev/');
        if (typeof source === 'string' && !source.includes('://') && !fs.existsSync(source)) {
            throw new VideoSourceError('NOT_FOUND', `video file or device not found: ${source}`, this.source);
        }
        if (typeof source === 'string' && fs.existsSync(source) && fs.statSync(source).isDirectory()) {
            throw new VideoSourceError('CORRUPT', `${source} is a directory, not a video`, this.source);
        }
        const cv = backend.cv;
        let cap: VideoCapture;
        try {
            cap = new cv.VideoCapture(source as string);
        } catch (e) {
            const code = typeof source === 'number' ? 'NOT_FOUND' : 'CORRUPT';
            throw new VideoSourceError(code, `OpenCV cannot open ${this.source}: ${firstLine(e)}`, this.source, { cause: e });
        }
        this.width = cap.get(cv.CAP_PROP_FRAME_WIDTH);
        this.height = cap.get(cv.CAP_PROP_FRAME_HEIGHT);
        if (!(this.width > 0 && this.height > 0)) {
            cap.release();
            // a device index OpenCV cannot open is a device that is not there
            if (typeof source === 'number') throw new VideoSourceError('NOT_FOUND', `video device ${source} not found`, this.source);
            throw new VideoSourceError('CORRUPT', `OpenCV opened ${this.source} but found no video frames`, this.source);
        }
        const fps = cap.get(cv.CAP_PROP_FPS);
        this.fps = fps > 0 ? fps : NaN;
        const count = cap.get(cv.CAP_PROP_FRAME_COUNT);
        this.frameCount = count > 0 ? Math.round(count) : undefined;
        this.cap = cap;
    }

    /** Number of frames returned so far. */
    get framesRead(): number {
        return this._framesRead;
    }

    /** The next frame, or `undefined` at the end of the stream. */
    read(): Promise<NativeImage | undefined> {
        const next = this.queue.then(() => this.readOne());
        this.queue = next.catch(() => undefined);
        return next;
    }

    /** Stops and frees the source or finishes the file; safe to call twice. */
    async close(): Promise<void> {
        await this.queue;
        if (this.cap) this.cap.release();
        this.cap = undefined;
    }

    /** Iterates over the remaining frames, closing at the end or on `break`. */
    async *[Symbol.asyncIterator](): AsyncIterator<NativeImage> {
        try {
            for (let frame = await this.read(); frame; frame = await this.read()) yield frame;
        } finally {
            await this.close();
        }
    }

    private async readOne(): Promise<NativeImage | undefined> {
        if (!this.cap) return undefined;
        let mat;
        try {
            mat = await this.cap.readAsync();
        } catch (e) {
            this.cap.release();
            this.cap = undefined;
            throw new VideoSourceError('CORRUPT', `decoding ${this.source} failed: ${firstLine(e)}`, this.source, { cause: e });
        }
        if (!mat || mat.empty) {
            this.cap.release();
            this.cap = undefined;
            // VideoCapture just stops at a cut; the container's frame count (an estimate for some
            // formats, hence the slack) tells a truncated file from a finished one.
            const expected = this.frameCount;
            if (this.isFile && expected !== undefined && this._framesRead < expected * 0.98 - 1) {
                throw new VideoSourceError(
                    'TRUNCATED',
                    `${this.source} ended after ${this._framesRead} of ${expected} frames (truncated?)`,
                    this.source,
                );
            }
            return undefined;
        }
        this._framesRead++;
        return new NativeImage(this.backend, mat);
    }
}

function firstLine(e: unknown): string {
    return describeCvError(e).trim().split('\n')[0];
}

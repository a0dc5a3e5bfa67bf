import type { Mat } from '@u4/opencv4nodejs';
import { MatImage } from '../CvImage';
import type { Channels } from '../RawImage';
import { ImageTypeError } from '../../errors/ImageTypeError';
import type { NativeBackend } from './NativeBackend';

/**
 * An image of the native backend: a wrapper around OpenCV's own `cv.Mat`, available as
 * {@link mat} for anything this package does not wrap.
 */
export class NativeImage extends MatImage<Mat> {
    readonly backend: NativeBackend;
    // Pixels the Mat points into without a copy (see NativeBackend.fromRaw): kept alive with it.
    private _keepAlive: Uint8Array | undefined;

    /**
     * @param backend the owning backend
     * @param mat the OpenCV matrix (8-bit, 1, 3 or 4 channels)
     * @param keepAlive a buffer `mat` points into, kept alive as long as this image
     */
    constructor(backend: NativeBackend, mat: Mat, keepAlive?: Uint8Array) {
        super();
        this.backend = backend;
        this._mat = mat;
        this._keepAlive = keepAlive;
    }

    /** The underlying `cv.Mat` (do not use it after {@link release}). */
    get mat(): Mat {
        if (!this._mat) throw new ImageTypeError('the image has been released', 'image');
        // A borrowed buffer transferred to another thread is detached: OpenCV must not touch it.
        if (this._keepAlive && this._keepAlive.buffer.byteLength === 0) {
            throw new ImageTypeError('the pixels of this image were transferred to another thread', 'image');
        }
        return this._mat;
    }

    /** Interleaved channels per pixel. */
    get channels(): Channels {
        return this.mat.channels as Channels;
    }

    /** A deep copy (same backend). */
    clone(): NativeImage {
        return new NativeImage(this.backend, this.mat.copy());
    }

    /** Frees the pixels now. */
    release(): void {
        if (!this._mat) return;
        this._mat.release(); // a Mat borrowing a buffer only drops its pointer
        this._mat = undefined;
        this._keepAlive = undefined;
    }
}

import type { Mat } from '@techstark/opencv-js';
import { MatImage } from '../CvImage';
import type { Channels } from '../RawImage';
import { ImageTypeError } from '../../errors/ImageTypeError';
import type { WasmBackend } from './WasmBackend';

// Frees the WASM memory of images that were never released (a safety net, not a schedule).
// (FinalizationRegistry is ES2021; the package targets ES2020, so it is looked up at run time.)
interface Registry<T> {
    register(target: object, held: T, token?: object): void;
    unregister(token: object): void;
}
const Registry = (globalThis as { FinalizationRegistry?: new <T>(cleanup: (held: T) => void) => Registry<T> }).FinalizationRegistry;
const finalizer =
    typeof Registry === 'function'
        ? new Registry<Mat>((mat) => {
              try {
                  mat.delete();
              } catch {
                  // already deleted
              }
          })
        : undefined;

/**
 * An image of the WASM backend: a wrapper around an OpenCV.js `cv.Mat` with the `Mat`-like
 * methods of the native binding (`findContours`, ...), so the paper's listing runs unchanged.
 * Call {@link release} when done: the pixels live on the WASM heap.
 */
export class WasmImage extends MatImage<Mat> {
    readonly backend: WasmBackend;

    /**
     * @param backend the owning backend
     * @param mat the OpenCV.js matrix (8-bit, 1, 3 or 4 channels); this image owns it
     */
    constructor(backend: WasmBackend, mat: Mat) {
        super();
        this.backend = backend;
        this._mat = mat;
        finalizer?.register(this, mat, this);
    }

    /** The underlying OpenCV.js `cv.Mat` (owned by this image; do not `delete()` it yourself). */
    get mat(): Mat {
        if (!this._mat) throw new ImageTypeError('the image has been released', 'image');
        return this._mat;
    }

    /** Interleaved channels per pixel. */
    get channels(): Channels {
        return this.mat.channels() as Channels;
    }

    /** A deep copy (same backend). */
    clone(): WasmImage {
        // (embind's own `clone()` only duplicates the JS handle; OpenCV.js names the deep copy `mat_clone`)
        return new WasmImage(this.backend, (this.mat as unknown as { mat_clone(): Mat }).mat_clone());
    }

    /** Frees the pixels now. */
    release(): void {
        if (!this._mat) return;
        finalizer?.unregister(this);
        this._mat.delete();
        this._mat = undefined;
    }
}

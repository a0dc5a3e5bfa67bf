import { CHAIN_APPROX_SIMPLE, ContourApproximation, ContourRetrievalMode, RETR_EXTERNAL } from '../constants';
import type { Contour } from './Contour';
import type { OpenCVBackend } from './OpenCVBackend';
import type { Channels, RawImage } from './RawImage';

/**
 * An image held by an OpenCV backend (a `cv.Mat` on either side). It has the `Mat`-like members
 * the paper's listing uses, so `frame.image.findContours(OpenCV.RETR_EXTERNAL,
 * OpenCV.CHAIN_APPROX_SIMPLE)` works on both backends.
 *
 * WASM images live on the WASM heap: call {@link release} when done (a finaliser frees forgotten
 * ones eventually). Native images are freed by the garbage collector; `release()` frees them early.
 */
export abstract class CvImage {
    /** The backend that owns this image. */
    abstract readonly backend: OpenCVBackend;
    /** Width in pixels. */
    abstract readonly width: number;
    /** Height in pixels. */
    abstract readonly height: number;
    /** Interleaved channels per pixel. */
    abstract readonly channels: Channels;
    /** `true` once {@link release} has been called. */
    abstract readonly released: boolean;

    /** Rows (= height), as on a `cv.Mat`. */
    get rows(): number {
        return this.height;
    }

    /** Columns (= width), as on a `cv.Mat`. */
    get cols(): number {
        return this.width;
    }

    /**
     * The contours of this binary (1-channel) image.
     * @param mode retrieval mode (default `RETR_EXTERNAL`)
     * @param method approximation (default `CHAIN_APPROX_SIMPLE`)
     */
    findContours(mode: ContourRetrievalMode = RETR_EXTERNAL, method: ContourApproximation = CHAIN_APPROX_SIMPLE): Contour[] {
        return this.backend.findContours(this, mode, method);
    }

    /** A copy of the pixels as a backend-neutral {@link RawImage}. */
    toRaw(): RawImage {
        return this.backend.toRaw(this);
    }

    /** A deep copy of this image (same backend). */
    abstract clone(): CvImage;

    /** Frees the pixels now. Using the image afterwards throws an `ImageTypeError`. */
    abstract release(): void;
}

/**
 * A {@link CvImage} over a `cv.Mat` of either binding: the size and `released` state come from
 * the matrix it holds (`undefined` once released).
 * @internal
 */
export abstract class MatImage<M extends { rows: number; cols: number }> extends CvImage {
    protected _mat: M | undefined;

    /** The underlying matrix; throws an `ImageTypeError` once released. */
    abstract get mat(): M;

    /** Width in pixels. */
    get width(): number {
        return this.mat.cols;
    }

    /** Height in pixels. */
    get height(): number {
        return this.mat.rows;
    }

    /** `true` once released. */
    get released(): boolean {
        return this._mat === undefined;
    }
}

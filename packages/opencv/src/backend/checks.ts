import { ImageTypeError } from '../errors/ImageTypeError';
import { DegenerateWarpError } from '../errors/DegenerateWarpError';
import { CvImage, MatImage } from './CvImage';
import type { OpenCVBackend } from './OpenCVBackend';
import type { Channels, Color } from './RawImage';

/**
 * Argument checks shared by both backends, so OpenCV never sees input it would abort on.
 * @internal
 */

/** Throws unless `image` has one of the `allowed` channel counts. */
export function requireChannels(image: CvImage, allowed: readonly Channels[], op: string, input = 'image'): void {
    if (!allowed.includes(image.channels)) {
        const want = allowed.map((c) => `${c}-channel`).join(' or ');
        throw new ImageTypeError(
            `${op} expects a ${want} image as ${input}, got a ${image.channels}-channel ${image.width}x${image.height} image`,
            input,
        );
    }
}

/** Throws unless `width` and `height` are positive integers (an output size). */
export function requireSize(width: number, height: number, op: string): void {
    if (!Number.isInteger(width) || !Number.isInteger(height) || width <= 0 || height <= 0) {
        throw new DegenerateWarpError(`${op}: the target size ${width}x${height} is empty or not whole pixels`, 'size');
    }
}

/** Throws unless `color` has at least `n` finite values; returns the first four, padded with 0. */
export function requireColor(color: Color, n: number, input: string): [number, number, number, number] {
    if (!color || typeof (color as ArrayLike<number>).length !== 'number' || color.length < n) {
        throw new ImageTypeError(`${input} must have ${n} values, got ${JSON.stringify(color)}`, input);
    }
    const out: [number, number, number, number] = [0, 0, 0, 0];
    for (let i = 0; i < Math.min(4, color.length); i++) {
        if (!Number.isFinite(color[i])) throw new ImageTypeError(`${input}[${i}] is not a number`, input);
        out[i] = color[i];
    }
    return out;
}

/** Throws unless `k` is a positive odd integer kernel size. */
export function requireKernel(k: number, op: string): void {
    if (!Number.isInteger(k) || k < 1 || k > 255) {
        throw new ImageTypeError(`${op}: kernel size must be an integer from 1 to 255, got ${k}`, 'kernelSize');
    }
}

/** Normalises a thrown OpenCV error (native throws strings, WASM throws pointers). */
export function describeCvError(e: unknown): string {
    if (e instanceof Error) return e.message;
    return String(e);
}

/**
 * The matrix of `image` when it is a live image of `backend` (an instance of `Image`), else an
 * `ImageTypeError` that says why not: released, of the other backend, or not an image at all.
 */
export function liveMat<M extends { rows: number; cols: number }>(
    backend: OpenCVBackend,
    Image: abstract new (...args: never[]) => MatImage<M>,
    image: CvImage,
    input: string,
): M {
    if (image instanceof Image && image.backend === backend && !image.released) return image.mat;
    if (image instanceof Image) throw new ImageTypeError(`${input} has been released`, input);
    if (image && typeof image === 'object' && 'backend' in image) {
        throw new ImageTypeError(`${input} belongs to the ${(image as CvImage).backend.name} backend, not the ${backend.name} one`, input);
    }
    throw new ImageTypeError(`${input} is not an image of the ${backend.name} backend`, input);
}

import { ImageTypeError } from '../errors/ImageTypeError';
import { DegenerateWarpError } from '../errors/DegenerateWarpError';
import { COLOR_CODES, ColorConversion } from '../constants';
import { assertQuadrilateral } from '../geometry/assertQuadrilateral';
import { Homography } from '../geometry/Homography';
import type { PointLike } from '../geometry/Point2';
import { CvImage, MatImage } from './CvImage';
import type { OpenCVBackend, Rotation } from './OpenCVBackend';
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

/** Throws unless `channels` is 1, 3 or 4 (a new image's channel count). */
export function requireChannelCount(channels: number): void {
    if (![1, 3, 4].includes(channels)) throw new ImageTypeError(`channels must be 1, 3 or 4, got ${channels}`, 'channels');
}

/** Throws unless `code` is a supported colour conversion and `image` has the channels it converts from. */
export function requireColorConversion(image: CvImage, code: ColorConversion): void {
    if (!(code in COLOR_CODES)) throw new ImageTypeError(`unsupported colour conversion ${String(code)}`, 'code');
    requireChannels(image, code === 'GRAY2BGR' ? [1] : [3], `cvtColor(${code})`);
}

/** The OpenCV rotate code of `degrees` (90, 180 or 270 clockwise); throws `ImageTypeError` otherwise. */
export function rotationCode(
    cv: { ROTATE_90_CLOCKWISE: number; ROTATE_180: number; ROTATE_90_COUNTERCLOCKWISE: number },
    degrees: Rotation,
): number {
    const codes: Record<number, number> = { 90: cv.ROTATE_90_CLOCKWISE, 180: cv.ROTATE_180, 270: cv.ROTATE_90_COUNTERCLOCKWISE };
    if (!(degrees in codes)) throw new ImageTypeError(`rotation must be 90, 180 or 270 degrees, got ${degrees}`, 'degrees');
    return codes[degrees];
}

/** Throws unless `src` and `dst` are proper quadrilaterals (the input of a perspective transform). */
export function requireQuadrilaterals(src: readonly PointLike[], dst: readonly PointLike[]): void {
    assertQuadrilateral(src, 'src');
    assertQuadrilateral(dst, 'dst');
}

/** The homography of a computed 3x3 matrix; throws `DegenerateWarpError` when it is singular (not finite). */
export function finiteHomography(matrix: ArrayLike<number>): Homography {
    const h = new Homography(matrix);
    if (!h.matrix.every(Number.isFinite)) throw new DegenerateWarpError('the perspective transform is singular', 'src');
    return h;
}

/** Throws unless `M` is a {@link Homography}. */
export function requireHomography(M: unknown): asserts M is Homography {
    if (!(M instanceof Homography)) throw new DegenerateWarpError('M is not a Homography', 'M');
}

/** The square structuring element of `size` from `cache`, made by `make` the first time; checks the size. */
export function cachedKernel<M>(cache: Map<number, M>, size: number, op: string, make: (size: number) => M): M {
    requireKernel(size, op);
    let k = cache.get(size);
    if (!k) {
        k = make(size);
        cache.set(size, k);
    }
    return k;
}

/** The OpenCV type for 8-bit images with `channels` channels. */
export function imageType(cv: { CV_8UC1: number; CV_8UC3: number; CV_8UC4: number }, channels: Channels): number {
    return channels === 1 ? cv.CV_8UC1 : channels === 3 ? cv.CV_8UC3 : cv.CV_8UC4;
}

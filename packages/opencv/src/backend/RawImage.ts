import { ImageTypeError } from '../errors/ImageTypeError';

/** Number of interleaved 8-bit channels: 1 (gray or mask), 3 (BGR or HSV) or 4 (BGRA). */
export type Channels = 1 | 3 | 4;

/**
 * Backend-neutral pixels: `width * height * channels` bytes, row-major, interleaved, no padding,
 * channel order BGR (OpenCV's). This is what crosses threads (as a transferred buffer) and what
 * ffmpeg decodes to.
 */
export interface RawImage {
    /** Width in pixels. */
    readonly width: number;
    /** Height in pixels. */
    readonly height: number;
    /** Interleaved channels per pixel. */
    readonly channels: Channels;
    /** The pixels (`width * height * channels` bytes). */
    readonly data: Uint8Array;
}

/**
 * A colour or bound as three channel values, in the image's channel order (BGR, or HSV after
 * `cvtColor('BGR2HSV')`, OpenCV ranges: H 0-180, S and V 0-255). For 1-channel images only the
 * first value is used.
 */
export type Color = readonly [number, number, number] | readonly number[];

/**
 * Checks that `raw` is a well-formed {@link RawImage} and returns it.
 * @param raw the candidate
 * @param input name of the input, used in the error
 * @throws ImageTypeError when it is not
 */
export function assertRawImage(raw: unknown, input = 'image'): RawImage {
    const r = raw as Partial<RawImage> | null | undefined;
    if (!r || typeof r !== 'object') throw new ImageTypeError(`${input} is not an image (got ${describe(raw)})`, input);
    const { width, height, channels, data } = r;
    if (!Number.isInteger(width) || !Number.isInteger(height) || (width as number) <= 0 || (height as number) <= 0) {
        throw new ImageTypeError(`${input} has an invalid size ${String(width)}x${String(height)}`, input);
    }
    if (channels !== 1 && channels !== 3 && channels !== 4) {
        throw new ImageTypeError(`${input} has ${String(channels)} channels; expected 1, 3 or 4`, input);
    }
    if (!(data instanceof Uint8Array)) throw new ImageTypeError(`${input}.data is not a Uint8Array`, input);
    const expected = (width as number) * (height as number) * channels;
    if (data.length !== expected) {
        throw new ImageTypeError(`${input} has ${data.length} bytes; ${width}x${height}x${channels} needs ${expected}`, input);
    }
    return r as RawImage;
}

// what a value that is not an object is (assertRawImage's first check lets every other object through)
function describe(x: unknown): string {
    return x === null ? 'null' : typeof x;
}

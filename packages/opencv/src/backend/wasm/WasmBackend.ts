import type { Mat } from '@techstark/opencv-js';
import { COLOR_CODES, ColorConversion, ContourApproximation, ContourRetrievalMode } from '../../constants';
import { PngCodec } from '../../codec/PngCodec';
import { OpenCVError } from '../../errors/OpenCVError';
import { Homography } from '../../geometry/Homography';
import type { PointLike } from '../../geometry/Point2';
import * as check from '../checks';
import type { Contour, Moments } from '../Contour';
import type { CvImage } from '../CvImage';
import type { BackendName, OpenCVBackend, Rotation } from '../OpenCVBackend';
import { assertRawImage, Channels, Color, RawImage } from '../RawImage';
import { loadWasmOpenCV, WasmCv } from './loadWasmOpenCV';
import { WasmContour } from './WasmContour';
import { WasmImage } from './WasmImage';

const SHIFT = 8; // fractional bits for sub-pixel drawing
const ONE = 1 << SHIFT;

/**
 * The WASM backend: OpenCV.js (`@techstark/opencv-js`, OpenCV 4.12), for browsers and for
 * machines without the native build. Single-threaded; no video I/O of its own (files and cameras go
 * through `FfmpegVideoReader` in Node). Release images when done: they live on the WASM heap.
 */
export class WasmBackend implements OpenCVBackend {
    readonly name: BackendName = 'wasm';
    readonly version: string;
    readonly hasVideoCapture = false;
    readonly hasVideoWriter = false;
    /** The OpenCV.js module, for anything this package does not wrap. */
    readonly cv: WasmCv;
    private readonly kernels = new Map<number, Mat>();
    private static loading: Promise<WasmBackend> | undefined;

    private constructor(cv: WasmCv) {
        this.cv = cv;
        const m = /Version control:\s*(\S+)/.exec(cv.getBuildInformation());
        this.version = m ? m[1] : 'unknown';
    }

    /**
     * The WASM backend, once OpenCV.js has initialised (loaded once).
     * @throws BackendUnavailableError when OpenCV.js cannot be loaded
     */
    static load(): Promise<WasmBackend> {
        if (!WasmBackend.loading) {
            WasmBackend.loading = loadWasmOpenCV().then(({ cv }) => new WasmBackend(cv));
            WasmBackend.loading.catch(() => (WasmBackend.loading = undefined));
        }
        return WasmBackend.loading;
    }

    /** `true` when `value` is a live image of this backend. */
    isImage(value: unknown): value is WasmImage {
        return value instanceof WasmImage && value.backend === this && !value.released;
    }

    /** The `cv.Mat` of `image`, after checking that it is a live image of this backend. */
    matOf(image: CvImage, input = 'image'): Mat {
        return check.liveMat(this, WasmImage, image, input);
    }

    /** Copies raw pixels onto the WASM heap. */
    fromRaw(raw: RawImage): WasmImage {
        assertRawImage(raw);
        const mat = new this.cv.Mat(raw.height, raw.width, this.type(raw.channels));
        mat.data.set(raw.data);
        return new WasmImage(this, mat);
    }

    /** A copy of the pixels of `image`. */
    toRaw(image: CvImage): RawImage {
        const mat = this.matOf(image);
        return { width: mat.cols, height: mat.rows, channels: mat.channels() as Channels, data: new Uint8Array(mat.data) };
    }

    /** A new image filled with `fill` (default black). */
    create(width: number, height: number, channels: Channels, fill: Color = [0, 0, 0]): WasmImage {
        check.requireSize(width, height, 'create');
        check.requireChannelCount(channels);
        const c = check.requireColor(fill, 1, 'fill');
        return new WasmImage(this, new this.cv.Mat(height, width, this.type(channels), this.scalar(c)));
    }

    /** The transformation mapping `src` onto `dst` (four points each); throws `DegenerateWarpError`. */
    getPerspectiveTransform(src: readonly PointLike[], dst: readonly PointLike[]): Homography {
        check.requireQuadrilaterals(src, dst);
        const cv = this.cv;
        const s = cv.matFromArray(
            4,
            1,
            cv.CV_32FC2,
            src.flatMap((p) => [p.x, p.y]),
        );
        const d = cv.matFromArray(
            4,
            1,
            cv.CV_32FC2,
            dst.flatMap((p) => [p.x, p.y]),
        );
        let m: Mat | undefined;
        try {
            m = this.call('getPerspectiveTransform', 'src', () => cv.getPerspectiveTransform(s, d));
            return check.finiteHomography(m.data64F);
        } finally {
            s.delete();
            d.delete();
            m?.delete();
        }
    }

    /** `image` warped through `M` into `width` x `height` (bilinear, black border). */
    warpPerspective(image: CvImage, M: Homography, width: number, height: number): WasmImage {
        const mat = this.matOf(image);
        check.requireSize(width, height, 'warpPerspective');
        check.requireHomography(M);
        const cv = this.cv;
        const m = cv.matFromArray(3, 3, cv.CV_64F, Array.from(M.matrix));
        try {
            return this.produce('warpPerspective', (dst) =>
                cv.warpPerspective(mat, dst, m, new cv.Size(width, height), cv.INTER_LINEAR, cv.BORDER_CONSTANT, new cv.Scalar(0, 0, 0, 0)),
            );
        } finally {
            m.delete();
        }
    }

    /** Colour conversion; throws `ImageTypeError` for the wrong number of channels. */
    cvtColor(image: CvImage, code: ColorConversion): WasmImage {
        const mat = this.matOf(image);
        check.requireColorConversion(image, code);
        return this.produce('cvtColor', (dst) => this.cv.cvtColor(mat, dst, COLOR_CODES[code]));
    }

    /** 1-channel mask of the pixels within `[min, max]` (inclusive). */
    inRange(image: CvImage, min: Color, max: Color): WasmImage {
        const mat = this.matOf(image);
        check.requireChannels(image, [1, 3], 'inRange');
        const n = image.channels;
        const cv = this.cv;
        // 4x1 CV_64F matrices are what OpenCV treats as a Scalar bound (no full-size bound images).
        const lo = cv.matFromArray(4, 1, cv.CV_64F, check.requireColor(min, n, 'min'));
        const hi = cv.matFromArray(4, 1, cv.CV_64F, check.requireColor(max, n, 'max'));
        try {
            return this.produce('inRange', (dst) => cv.inRange(mat, lo, hi, dst));
        } finally {
            lo.delete();
            hi.delete();
        }
    }

    /** Erosion with a square kernel. */
    erode(image: CvImage, kernelSize = 3, iterations = 1): WasmImage {
        const mat = this.matOf(image);
        const k = this.kernel(kernelSize, 'erode');
        const cv = this.cv;
        return this.produce('erode', (dst) =>
            cv.erode(mat, dst, k, new cv.Point(-1, -1), iterations, cv.BORDER_CONSTANT, cv.morphologyDefaultBorderValue()),
        );
    }

    /** Dilation with a square kernel. */
    dilate(image: CvImage, kernelSize = 3, iterations = 1): WasmImage {
        const mat = this.matOf(image);
        const k = this.kernel(kernelSize, 'dilate');
        const cv = this.cv;
        return this.produce('dilate', (dst) =>
            cv.dilate(mat, dst, k, new cv.Point(-1, -1), iterations, cv.BORDER_CONSTANT, cv.morphologyDefaultBorderValue()),
        );
    }

    /** Box blur with a square kernel. */
    blur(image: CvImage, kernelSize: number): WasmImage {
        const mat = this.matOf(image);
        check.requireKernel(kernelSize, 'blur');
        const cv = this.cv;
        return this.produce('blur', (dst) => cv.blur(mat, dst, new cv.Size(kernelSize, kernelSize)));
    }

    /** Resized to `width` x `height` (bilinear). */
    resize(image: CvImage, width: number, height: number): WasmImage {
        const mat = this.matOf(image);
        check.requireSize(width, height, 'resize');
        const cv = this.cv;
        return this.produce('resize', (dst) => cv.resize(mat, dst, new cv.Size(width, height), 0, 0, cv.INTER_LINEAR));
    }

    /** Rotated clockwise by 90, 180 or 270 degrees. */
    rotate(image: CvImage, degrees: Rotation): WasmImage {
        const mat = this.matOf(image);
        const cv = this.cv;
        const code = check.rotationCode(cv, degrees);
        return this.produce('rotate', (dst) => cv.rotate(mat, dst, code));
    }

    /** Contours of a 1-channel image; throws `ImageTypeError` otherwise. */
    findContours(image: CvImage, mode: ContourRetrievalMode, method: ContourApproximation): Contour[] {
        const mat = this.matOf(image);
        check.requireChannels(image, [1], 'findContours');
        const cv = this.cv;
        const contours = new cv.MatVector();
        const hierarchy = new cv.Mat();
        try {
            this.call('findContours', 'image', () => cv.findContours(mat, contours, hierarchy, mode, method));
            const out: Contour[] = [];
            for (let i = 0; i < contours.size(); i++) {
                const c = contours.get(i);
                try {
                    const m = cv.moments(c, false) as Moments;
                    const r = cv.boundingRect(c);
                    out.push(
                        new WasmContour(
                            cv.contourArea(c, false),
                            Int32Array.from(c.data32S),
                            { ...m },
                            {
                                x: r.x,
                                y: r.y,
                                width: r.width,
                                height: r.height,
                            },
                        ),
                    );
                } finally {
                    c.delete();
                }
            }
            return out;
        } finally {
            contours.delete();
            hierarchy.delete();
        }
    }

    /** Fills polygons (sub-pixel vertices). */
    fillPoly(image: CvImage, polygons: readonly (readonly PointLike[])[], color: Color): void {
        const mat = this.matOf(image);
        const cv = this.cv;
        const vec = new cv.MatVector();
        const mats: Mat[] = [];
        try {
            for (const poly of polygons) {
                const m = cv.matFromArray(
                    poly.length,
                    1,
                    cv.CV_32SC2,
                    poly.flatMap((p) => [Math.round(p.x * ONE), Math.round(p.y * ONE)]),
                );
                mats.push(m);
                vec.push_back(m);
            }
            const c = this.scalar(check.requireColor(color, 1, 'color'));
            this.call('fillPoly', 'image', () => cv.fillPoly(mat, vec, c, cv.LINE_8, SHIFT));
        } finally {
            mats.forEach((m) => m.delete());
            vec.delete();
        }
    }

    /** Draws a circle (filled when `thickness < 0`). */
    circle(image: CvImage, center: PointLike, radius: number, color: Color, thickness = -1): void {
        const mat = this.matOf(image);
        const cv = this.cv;
        const c = new cv.Point(Math.round(center.x * ONE), Math.round(center.y * ONE));
        const s = this.scalar(check.requireColor(color, 1, 'color'));
        this.call('circle', 'image', () => cv.circle(mat, c, Math.round(radius * ONE), s, thickness, cv.LINE_8, SHIFT));
    }

    /** Draws a rectangle (filled when `thickness < 0`). */
    rectangle(image: CvImage, p1: PointLike, p2: PointLike, color: Color, thickness = -1): void {
        const mat = this.matOf(image);
        const cv = this.cv;
        const a = new cv.Point(Math.round(p1.x * ONE), Math.round(p1.y * ONE));
        const b = new cv.Point(Math.round(p2.x * ONE), Math.round(p2.y * ONE));
        const s = this.scalar(check.requireColor(color, 1, 'color'));
        this.call('rectangle', 'image', () => cv.rectangle(mat, a, b, s, thickness, cv.LINE_8, SHIFT));
    }

    /** Lossless PNG via {@link PngCodec} (OpenCV.js has no `imencode`). */
    encodePng(image: CvImage): Uint8Array {
        return PngCodec.encode(this.toRaw(image));
    }

    /** Decodes a PNG via {@link PngCodec}; throws `ImageTypeError` for other bytes. */
    decodePng(bytes: Uint8Array): WasmImage {
        return this.fromRaw(PngCodec.decode(bytes));
    }

    /** The OpenCV type for 8-bit images with `channels` channels. */
    type(channels: Channels): number {
        return check.imageType(this.cv, channels);
    }

    private scalar(c: readonly number[]) {
        return new this.cv.Scalar(c[0], c[1] ?? 0, c[2] ?? 0, c[3] ?? 0);
    }

    private kernel(size: number, op: string): Mat {
        return check.cachedKernel(this.kernels, size, op, (n) => this.cv.getStructuringElement(this.cv.MORPH_RECT, new this.cv.Size(n, n)));
    }

    // Runs an OpenCV.js function writing into a fresh Mat, which is freed if it throws.
    private produce(op: string, fn: (dst: Mat) => void): WasmImage {
        const dst = new this.cv.Mat();
        try {
            this.call(op, 'image', () => fn(dst));
        } catch (e) {
            dst.delete();
            throw e;
        }
        return new WasmImage(this, dst);
    }

    // OpenCV.js throws C++ exceptions as numbers (pointers): turn them into typed errors.
    private call<T>(op: string, input: string, fn: () => T): T {
        try {
            return fn();
        } catch (e) {
            if (e instanceof OpenCVError) throw e;
            let msg = String(e);
            if (typeof e === 'number') {
                try {
                    msg = (this.cv as unknown as { exceptionFromPtr(p: number): { msg: string } }).exceptionFromPtr(e).msg;
                } catch {
                    // keep the number
                }
            }
            throw new OpenCVError(`${op} failed: ${msg}`, input, { cause: e });
        }
    }
}

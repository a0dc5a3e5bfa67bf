import type { Mat } from '@u4/opencv4nodejs';
import { COLOR_CODES, ColorConversion, ContourApproximation, ContourRetrievalMode } from '../../constants';
import { ImageTypeError } from '../../errors/ImageTypeError';
import { OpenCVError } from '../../errors/OpenCVError';
import { Homography } from '../../geometry/Homography';
import type { PointLike } from '../../geometry/Point2';
import type { VideoReader } from '../../video/VideoReader';
import type { VideoWriter, VideoWriterOptions } from '../../video/VideoWriter';
import * as check from '../checks';
import type { Contour } from '../Contour';
import type { CvImage } from '../CvImage';
import type { BackendName, OpenCVBackend, Rotation } from '../OpenCVBackend';
import { assertRawImage, Channels, Color, RawImage } from '../RawImage';
import { isPng } from '../../codec/isPng';
import { loadNativeOpenCV, NativeCv } from './loadNativeOpenCV';
import { NativeImage } from './NativeImage';
import { NativeVideoCapture } from './NativeVideoCapture';
import { NativeVideoWriter } from './NativeVideoWriter';

const SHIFT = 8; // fractional bits for sub-pixel drawing
const ONE = 1 << SHIFT;

/**
 * The native backend: OpenCV through `@u4/opencv4nodejs`, built against the system's libopencv.
 * Fast, multi-threaded unless {@link setThreads} says otherwise, with VideoCapture/VideoWriter.
 */
export class NativeBackend implements OpenCVBackend {
    readonly name: BackendName = 'native';
    readonly version: string;
    readonly hasVideoCapture: boolean;
    readonly hasVideoWriter: boolean;
    /** The `@u4/opencv4nodejs` module, for anything this package does not wrap. */
    readonly cv: NativeCv;
    private readonly kernels = new Map<number, Mat>();
    private readonly matrices = new WeakMap<Homography, Mat>();
    private static instance: NativeBackend | undefined;

    private constructor(cv: NativeCv) {
        this.cv = cv;
        this.version = `${cv.version.major}.${cv.version.minor}.${cv.version.revision}`;
        this.hasVideoCapture = typeof cv.VideoCapture === 'function';
        this.hasVideoWriter = typeof cv.VideoWriter === 'function';
    }

    /**
     * The native backend (loaded once).
     * @throws BackendUnavailableError when the addon is missing or was not built
     */
    static load(): NativeBackend {
        if (!NativeBackend.instance) NativeBackend.instance = new NativeBackend(loadNativeOpenCV());
        return NativeBackend.instance;
    }

    /** Number of threads OpenCV uses (`cv.setNumThreads`); 1 for single-threaded processing. */
    setThreads(n: number): void {
        this.cv.setNumThreads(n);
    }

    /** `true` when `value` is a live image of this backend. */
    isImage(value: unknown): value is NativeImage {
        return value instanceof NativeImage && value.backend === this && !value.released;
    }

    /** The `cv.Mat` of `image`, after checking that it is a live image of this backend. */
    matOf(image: CvImage, input = 'image'): Mat {
        return check.liveMat(this, NativeImage, image, input);
    }

    /** Wraps a `cv.Mat` (8-bit, 1, 3 or 4 channels) as an image of this backend. */
    wrap(mat: Mat): NativeImage {
        if (!(mat instanceof this.cv.Mat) || mat.empty) throw new ImageTypeError('not a non-empty cv.Mat', 'mat');
        if (mat.depth !== this.cv.CV_8U || ![1, 3, 4].includes(mat.channels)) {
            throw new ImageTypeError(`expected an 8-bit Mat with 1, 3 or 4 channels, got type ${mat.type}`, 'mat');
        }
        return new NativeImage(this, mat);
    }

    /** Wraps raw pixels without copying (the image keeps the buffer alive). */
    fromRaw(raw: RawImage): NativeImage {
        assertRawImage(raw);
        const { width, height, channels, data } = raw;
        const buf = Buffer.isBuffer(data) ? data : Buffer.from(data.buffer, data.byteOffset, data.byteLength);
        // (rows, cols, type, data) makes a Mat that points into `buf` without copying it.
        const mat = new this.cv.Mat(height, width, this.type(channels), buf);
        return new NativeImage(this, mat, buf);
    }

    /** A copy of the pixels of `image`. */
    toRaw(image: CvImage): RawImage {
        const mat = this.matOf(image);
        const data = mat.getData();
        return { width: mat.cols, height: mat.rows, channels: mat.channels as Channels, data };
    }

    /** A new image filled with `fill` (default black). */
    create(width: number, height: number, channels: Channels, fill: Color = [0, 0, 0]): NativeImage {
        check.requireSize(width, height, 'create');
        check.requireChannelCount(channels);
        const c = check.requireColor(fill, 1, 'fill');
        const cv = this.cv;
        // (a fill value in the constructor is set pixel by pixel, ~30x slower than setTo)
        const mat = new cv.Mat(height, width, this.type(channels));
        mat.setTo(channels === 1 ? c[0] : channels === 3 ? new cv.Vec3(c[0], c[1], c[2]) : new cv.Vec4(c[0], c[1], c[2], c[3]));
        return new NativeImage(this, mat);
    }

    /** The transformation mapping `src` onto `dst` (four points each); throws `DegenerateWarpError`. */
    getPerspectiveTransform(src: readonly PointLike[], dst: readonly PointLike[]): Homography {
        check.requireQuadrilaterals(src, dst);
        const cv = this.cv;
        const m = this.call('getPerspectiveTransform', 'src', () =>
            cv.getPerspectiveTransform(
                src.map((p) => new cv.Point2(p.x, p.y)),
                dst.map((p) => new cv.Point2(p.x, p.y)),
            ),
        );
        const h = check.finiteHomography(m.getDataAsArray().flat());
        this.matrices.set(h, m);
        return h;
    }

    /** `image` warped through `M` into `width` x `height` (bilinear, black border). */
    warpPerspective(image: CvImage, M: Homography, width: number, height: number): NativeImage {
        const mat = this.matOf(image);
        check.requireSize(width, height, 'warpPerspective');
        check.requireHomography(M);
        let m = this.matrices.get(M);
        if (!m) {
            m = new this.cv.Mat(M.toRows(), this.cv.CV_64F);
            this.matrices.set(M, m);
        }
        const cv = this.cv;
        const out = this.call('warpPerspective', 'image', () =>
            mat.warpPerspective(m as Mat, new cv.Size(width, height), cv.INTER_LINEAR, cv.BORDER_CONSTANT, new cv.Vec3(0, 0, 0)),
        );
        return new NativeImage(this, out);
    }

    /** Colour conversion; throws `ImageTypeError` for the wrong number of channels. */
    cvtColor(image: CvImage, code: ColorConversion): NativeImage {
        const mat = this.matOf(image);
        check.requireColorConversion(image, code);
        return new NativeImage(
            this,
            this.call('cvtColor', 'image', () => mat.cvtColor(COLOR_CODES[code])),
        );
    }

    /** 1-channel mask of the pixels within `[min, max]` (inclusive). */
    inRange(image: CvImage, min: Color, max: Color): NativeImage {
        const mat = this.matOf(image);
        check.requireChannels(image, [1, 3], 'inRange');
        const n = image.channels;
        const lo = check.requireColor(min, n, 'min');
        const hi = check.requireColor(max, n, 'max');
        const cv = this.cv;
        const out = this.call('inRange', 'image', () =>
            n === 1 ? mat.inRange(lo[0], hi[0]) : mat.inRange(new cv.Vec3(lo[0], lo[1], lo[2]), new cv.Vec3(hi[0], hi[1], hi[2])),
        );
        return new NativeImage(this, out);
    }

    /** Erosion with a square kernel. */
    erode(image: CvImage, kernelSize = 3, iterations = 1): NativeImage {
        const mat = this.matOf(image);
        const k = this.kernel(kernelSize, 'erode');
        const cv = this.cv;
        return new NativeImage(
            this,
            this.call('erode', 'image', () => mat.erode(k, new cv.Point2(-1, -1), iterations)),
        );
    }

    /** Dilation with a square kernel. */
    dilate(image: CvImage, kernelSize = 3, iterations = 1): NativeImage {
        const mat = this.matOf(image);
        const k = this.kernel(kernelSize, 'dilate');
        const cv = this.cv;
        return new NativeImage(
            this,
            this.call('dilate', 'image', () => mat.dilate(k, new cv.Point2(-1, -1), iterations)),
        );
    }

    /** Box blur with a square kernel. */
    blur(image: CvImage, kernelSize: number): NativeImage {
        const mat = this.matOf(image);
        check.requireKernel(kernelSize, 'blur');
        const cv = this.cv;
        return new NativeImage(
            this,
            this.call('blur', 'image', () => mat.blur(new cv.Size(kernelSize, kernelSize))),
        );
    }

    /** Resized to `width` x `height` (bilinear). */
    resize(image: CvImage, width: number, height: number): NativeImage {
        const mat = this.matOf(image);
        check.requireSize(width, height, 'resize');
        const cv = this.cv;
        return new NativeImage(
            this,
            this.call('resize', 'image', () => mat.resize(new cv.Size(width, height), 0, 0, cv.INTER_LINEAR)),
        );
    }

    /** Rotated clockwise by 90, 180 or 270 degrees. */
    rotate(image: CvImage, degrees: Rotation): NativeImage {
        const mat = this.matOf(image);
        const cv = this.cv;
        const code = check.rotationCode(cv, degrees);
        return new NativeImage(
            this,
            this.call('rotate', 'image', () => mat.rotate(code)),
        );
    }

    /** Contours of a 1-channel image; throws `ImageTypeError` otherwise. */
    findContours(image: CvImage, mode: ContourRetrievalMode, method: ContourApproximation): Contour[] {
        const mat = this.matOf(image);
        check.requireChannels(image, [1], 'findContours');
        return this.call('findContours', 'image', () => mat.findContours(mode, method)) as unknown as Contour[];
    }

    /** Fills polygons (sub-pixel vertices). */
    fillPoly(image: CvImage, polygons: readonly (readonly PointLike[])[], color: Color): void {
        const mat = this.matOf(image);
        const cv = this.cv;
        const pts = polygons.map((poly) => poly.map((p) => new cv.Point2(Math.round(p.x * ONE), Math.round(p.y * ONE))));
        this.call('fillPoly', 'image', () => mat.drawFillPoly(pts, this.vec(color), cv.LINE_8, SHIFT));
    }

    /** Draws a circle (filled when `thickness < 0`). */
    circle(image: CvImage, center: PointLike, radius: number, color: Color, thickness = -1): void {
        const mat = this.matOf(image);
        const cv = this.cv;
        const c = new cv.Point2(Math.round(center.x * ONE), Math.round(center.y * ONE));
        this.call('circle', 'image', () => mat.drawCircle(c, Math.round(radius * ONE), this.vec(color), thickness, cv.LINE_8, SHIFT));
    }

    /** Draws a rectangle (filled when `thickness < 0`). */
    rectangle(image: CvImage, p1: PointLike, p2: PointLike, color: Color, thickness = -1): void {
        const mat = this.matOf(image);
        const cv = this.cv;
        const a = new cv.Point2(Math.round(p1.x * ONE), Math.round(p1.y * ONE));
        const b = new cv.Point2(Math.round(p2.x * ONE), Math.round(p2.y * ONE));
        this.call('rectangle', 'image', () => mat.drawRectangle(a, b, this.vec(color), thickness, cv.LINE_8, SHIFT));
    }

    /** Lossless PNG via OpenCV's `imencode`. */
    encodePng(image: CvImage): Uint8Array {
        const mat = this.matOf(image);
        return this.call('encodePng', 'image', () => this.cv.imencode('.png', mat));
    }

    /** Decodes a PNG via OpenCV's `imdecode`; throws `ImageTypeError` for other bytes. */
    decodePng(bytes: Uint8Array): NativeImage {
        if (!isPng(bytes)) throw new ImageTypeError('the bytes are not a PNG image', 'png');
        const buf = Buffer.isBuffer(bytes) ? bytes : Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength);
        let mat: Mat;
        try {
            mat = this.cv.imdecode(buf, this.cv.IMREAD_UNCHANGED);
        } catch (e) {
            throw new ImageTypeError(`the PNG could not be decoded: ${check.describeCvError(e)}`, 'png', { cause: e });
        }
        if (!mat || mat.empty) throw new ImageTypeError('the PNG could not be decoded (corrupt or truncated)', 'png');
        if (mat.depth !== this.cv.CV_8U || ![1, 3, 4].includes(mat.channels)) {
            throw new ImageTypeError(`only 8-bit gray, RGB and RGBA PNGs are supported (got Mat type ${mat.type})`, 'png');
        }
        return new NativeImage(this, mat);
    }

    /** OpenCV's VideoCapture on a file or device. */
    openVideoCapture(source: string | number): VideoReader {
        return new NativeVideoCapture(this, source);
    }

    /** OpenCV's VideoWriter. */
    openVideoWriter(path: string, options: VideoWriterOptions): VideoWriter {
        return new NativeVideoWriter(this, path, options);
    }

    /** The OpenCV type for 8-bit images with `channels` channels. */
    type(channels: Channels): number {
        return check.imageType(this.cv, channels);
    }

    private vec(color: Color) {
        const c = check.requireColor(color, 1, 'color');
        return new this.cv.Vec3(c[0], c[1], c[2]);
    }

    private kernel(size: number, op: string): Mat {
        return check.cachedKernel(this.kernels, size, op, (n) => this.cv.getStructuringElement(this.cv.MORPH_RECT, new this.cv.Size(n, n)));
    }

    // Native OpenCV throws plain strings: turn what slips through the checks into a typed error.
    private call<T>(op: string, input: string, fn: () => T): T {
        try {
            return fn();
        } catch (e) {
            if (e instanceof OpenCVError) throw e;
            throw new OpenCVError(`${op} failed: ${check.describeCvError(e)}`, input, { cause: e });
        }
    }
}

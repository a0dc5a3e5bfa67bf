import { expect } from 'chai';
import {
    assertRawImage, BACKEND_ENV, BackendUnavailableError, CHAIN_APPROX_NONE, CHAIN_APPROX_SIMPLE, CvImage, Homography, ImageTypeError, loadBackend,
    NativeBackend, OpenCVError, Point2, RawImage, RETR_EXTERNAL, RETR_LIST, WasmBackend, WasmImage,
} from '../src';
import { describeEachBackend } from './backends';

function countNonZero(img: CvImage): number {
    return img.toRaw().data.reduce((n, v) => n + (v ? 1 : 0), 0);
}

function errorOf(fn: () => unknown): { message: string; input: string } | undefined {
    try {
        fn();
    } catch (e) {
        expect(e).to.be.instanceOf(OpenCVError);
        return { message: (e as Error).message, input: (e as ImageTypeError).input as string };
    }
    return undefined;
}


/** A Rect's four fields (the native backend returns OpenCV's own Rect class). */
const plain = (r: { x: number; y: number; width: number; height: number }) => ({ x: r.x, y: r.y, width: r.width, height: r.height });
describeEachBackend('backend operations in detail', (backend) => {
    /** A 40x30 mask with a 10x10 square at (10, 10) and a 10x10 ring (2 px wide) at (25, 5). */
    function shapes(): CvImage {
        const b = backend();
        const img = b.create(40, 30, 1);
        b.rectangle(img, new Point2(10, 10), new Point2(19, 19), [255]);
        b.rectangle(img, new Point2(25, 5), new Point2(34, 14), [255]);
        b.rectangle(img, new Point2(27, 7), new Point2(32, 12), [0]);
        return img;
    }

    it('contours: retrieval mode and approximation are passed on; area, points, moments and bounding box of each', () => {
        const img = shapes();
        const outer = img.findContours(RETR_EXTERNAL, CHAIN_APPROX_SIMPLE);
        expect(outer).to.have.length(2);
        const square = outer.find((c) => c.boundingRect().x === 10)!;
        expect(square.area).to.equal(81);
        expect(square.numPoints).to.equal(4);
        expect(square.getPoints().map((p) => [p.x, p.y]).sort()).to.deep.equal([[10, 10], [10, 19], [19, 10], [19, 19]].sort());
        expect(plain(square.boundingRect())).to.deep.equal({ x: 10, y: 10, width: 10, height: 10 });
        const m = square.moments();
        expect([m.m00, m.m10 / m.m00, m.m01 / m.m00]).to.deep.equal([81, 14.5, 14.5]);
        const ring = outer.find((c) => c.boundingRect().x === 25)!;
        expect(plain(ring.boundingRect())).to.deep.equal({ x: 25, y: 5, width: 10, height: 10 });
        // every boundary pixel: 4 sides of 10 pixels, corners once
        expect(img.findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE).map((c) => c.numPoints).sort()).to.deep.equal([36, 36]);
        // the hole of the ring is a contour of its own when all contours are listed
        expect(img.findContours(RETR_LIST, CHAIN_APPROX_SIMPLE)).to.have.length(3);
        expect(img.findContours().map((c) => c.numPoints)).to.deep.equal(outer.map((c) => c.numPoints));
        img.release();
    });

    it('erode and dilate take a 3x3 kernel and one iteration by default', () => {
        const b = backend();
        const img = b.create(40, 30, 1);
        b.rectangle(img, new Point2(10, 10), new Point2(19, 19), [255]);
        expect([countNonZero(b.erode(img)), countNonZero(b.dilate(img))]).to.deep.equal([64, 144]);
        expect([countNonZero(b.erode(img, 5)), countNonZero(b.dilate(img, 5))]).to.deep.equal([36, 196]);
        expect(() => b.dilate(img, 0)).to.throw(ImageTypeError);
        img.release();
    });

    it('circles and rectangles are filled by default, outlines for a positive thickness', () => {
        const b = backend();
        const filled = b.create(40, 40, 1);
        b.rectangle(filled, new Point2(10, 10), new Point2(19, 19), [255]);
        const outline = b.create(40, 40, 1);
        b.rectangle(outline, new Point2(10, 10), new Point2(19, 19), [255], 1);
        expect([countNonZero(filled), countNonZero(outline)]).to.deep.equal([100, 36]);
        const disc = b.create(40, 40, 1);
        b.circle(disc, new Point2(20, 20), 8, [255]);
        const ring = b.create(40, 40, 1);
        b.circle(ring, new Point2(20, 20), 8, [255], 1);
        expect(countNonZero(disc)).to.be.within(190, 215); // pi 8^2 = 201
        expect(countNonZero(ring)).to.be.within(40, 70); // 2 pi 8 = 50
        expect(ring.toRaw().data[20 * 40 + 20]).to.equal(0);
        [filled, outline, disc, ring].forEach((i) => i.release());
    });

    it('a new image is black by default and filled with every channel of the fill colour', () => {
        const b = backend();
        const black = b.create(3, 2, 4);
        expect(Array.from(black.toRaw().data)).to.deep.equal(new Array(24).fill(0));
        const bgr = b.create(2, 1, 3, [7, 8, 9]);
        expect(Array.from(bgr.toRaw().data)).to.deep.equal([7, 8, 9, 7, 8, 9]);
        const bgra = b.create(1, 1, 4, [1, 2, 3, 4]);
        expect(Array.from(bgra.toRaw().data)).to.deep.equal([1, 2, 3, 4]);
        const drawn = b.create(3, 1, 3);
        b.fillPoly(drawn, [[new Point2(0, 0), new Point2(2, 0), new Point2(2, 0.5), new Point2(0, 0.5)]], [11, 12, 13]);
        expect(Array.from(drawn.toRaw().data)).to.deep.equal([11, 12, 13, 11, 12, 13, 11, 12, 13]);
        expect(errorOf(() => b.create(2, 2, 2 as 3))).to.deep.equal({ message: 'channels must be 1, 3 or 4, got 2', input: 'channels' });
        [black, bgr, bgra, drawn].forEach((i) => i.release());
    });

    it('inRange on 1 and 3 channels, inclusive at both bounds; not on 4', () => {
        const b = backend();
        const gray = b.fromRaw({ width: 5, height: 1, channels: 1, data: Uint8Array.from([9, 10, 15, 20, 21]) });
        expect(Array.from(b.inRange(gray, [10], [20]).toRaw().data)).to.deep.equal([0, 255, 255, 255, 0]);
        const bgr = b.fromRaw({ width: 3, height: 1, channels: 3, data: Uint8Array.from([10, 20, 30, 10, 20, 31, 9, 20, 30]) });
        expect(Array.from(b.inRange(bgr, [10, 20, 30], [10, 20, 30]).toRaw().data)).to.deep.equal([255, 0, 0]);
        const bgra = b.create(2, 2, 4);
        expect(errorOf(() => b.inRange(bgra, [0, 0, 0], [1, 1, 1]))!.input).to.equal('image');
        [gray, bgr, bgra].forEach((i) => i.release());
    });

    it('warpPerspective is bilinear with a black border; resize is bilinear', () => {
        const b = backend();
        const img = b.fromRaw({ width: 2, height: 1, channels: 1, data: Uint8Array.from([0, 200]) });
        // scale by 2 around the origin: pixel x of the output samples x / 2 of the input
        const scaled = b.warpPerspective(img, new Homography([2, 0, 0, 0, 1, 0, 0, 0, 1]), 6, 1).toRaw().data;
        expect(Array.from(scaled)).to.deep.equal([0, 100, 200, 100, 0, 0]);
        const bgr = b.create(2, 2, 3, [50, 60, 70]);
        const shifted = b.warpPerspective(bgr, new Homography([1, 0, 2, 0, 1, 0, 0, 0, 1]), 4, 2).toRaw().data;
        expect(Array.from(shifted.subarray(0, 6))).to.deep.equal([0, 0, 0, 0, 0, 0]); // nothing maps there: black
        expect(Array.from(shifted.subarray(6, 9))).to.deep.equal([50, 60, 70]);
        const wide = b.resize(b.fromRaw({ width: 2, height: 1, channels: 1, data: Uint8Array.from([0, 200]) }), 4, 1).toRaw().data;
        expect(Array.from(wide)).to.deep.equal([0, 50, 150, 200]);
        [img, bgr].forEach((i) => i.release());
    });

    it('a released image can be released again; refusals name the input', () => {
        const b = backend();
        const img = b.create(2, 2, 1);
        img.release();
        img.release();
        expect(img.released).to.equal(true);
        expect(errorOf(() => b.toRaw(img))).to.deep.equal({ message: 'image has been released', input: 'image' });
        expect(errorOf(() => b.toRaw({} as CvImage))).to.deep.equal({ message: `image is not an image of the ${b.name} backend`, input: 'image' });
        const other = { backend: { name: b.name === 'wasm' ? 'native' : 'wasm' } } as unknown as CvImage;
        expect(errorOf(() => b.blur(other, 3))).to.deep.equal({
            message: `image belongs to the ${b.name === 'wasm' ? 'native' : 'wasm'} backend, not the ${b.name} one`,
            input: 'image',
        });
    });
});

describeEachBackend('backend refusals name the operation and the input', (backend) => {
    it('each operation checks its arguments under its own name', () => {
        const b = backend();
        const gray = b.create(6, 4, 1);
        const bgr = b.create(6, 4, 3);
        const bgra = b.create(6, 4, 4);
        const M = new Homography([1, 0, 0, 0, 1, 0, 0, 0, 1]);
        const size = (op: string, w: number, h: number) => ({ message: `${op}: the target size ${w}x${h} is empty or not whole pixels`, input: 'size' });
        const kernel = (op: string, k: number) => ({ message: `${op}: kernel size must be an integer from 1 to 255, got ${k}`, input: 'kernelSize' });
        const channels = (op: string, want: string, got: CvImage) => ({
            message: `${op} expects a ${want} image as image, got a ${got.channels}-channel 6x4 image`, input: 'image',
        });
        expect(errorOf(() => b.create(0, 2, 1))).to.deep.equal(size('create', 0, 2));
        expect(errorOf(() => b.create(2, 2, 3, []))).to.deep.equal({ message: 'fill must have 1 values, got []', input: 'fill' });
        expect(errorOf(() => b.create(2, 2, 3, ['x' as unknown as number]))).to.deep.equal({ message: 'fill[0] is not a number', input: 'fill' });
        expect(errorOf(() => b.warpPerspective(bgr, M, 3, 0))).to.deep.equal(size('warpPerspective', 3, 0));
        expect(errorOf(() => b.resize(bgr, 0, 3))).to.deep.equal(size('resize', 0, 3));
        expect(errorOf(() => b.inRange(bgra, [0, 0, 0], [1, 1, 1]))).to.deep.equal(channels('inRange', '1-channel or 3-channel', bgra));
        expect(errorOf(() => b.inRange(bgr, [0, 0, 0], [1]))).to.deep.equal({ message: 'max must have 3 values, got [1]', input: 'max' });
        expect(errorOf(() => b.findContours(bgr, RETR_EXTERNAL, CHAIN_APPROX_SIMPLE))).to.deep.equal(channels('findContours', '1-channel', bgr));
        expect(errorOf(() => b.erode(gray, 0))).to.deep.equal(kernel('erode', 0));
        expect(errorOf(() => b.dilate(gray, 256))).to.deep.equal(kernel('dilate', 256));
        expect(errorOf(() => b.blur(gray, 2.5))).to.deep.equal(kernel('blur', 2.5));
        expect(errorOf(() => b.circle(gray, new Point2(1, 1), 1, []))).to.deep.equal({ message: 'color must have 1 values, got []', input: 'color' });
        expect(errorOf(() => b.rectangle(gray, new Point2(1, 1), new Point2(2, 2), [NaN]))).to.deep.equal({ message: 'color[0] is not a number', input: 'color' });
        expect(errorOf(() => b.fillPoly(gray, [[new Point2(1, 1), new Point2(2, 1), new Point2(2, 2)]], []))).to.deep.equal({ message: 'color must have 1 values, got []', input: 'color' });
        expect(b.isImage({ backend: b, width: 6, height: 4, channels: 3, released: false })).to.equal(false);
        [gray, bgr, bgra].forEach((i) => i.release());
    });

    it('erosion and dilation are centred on the kernel', () => {
        const b = backend();
        const img = b.create(40, 30, 1);
        b.rectangle(img, new Point2(10, 10), new Point2(19, 19), [255]);
        const box = (i: CvImage) => plain(i.findContours()[0].boundingRect());
        expect(box(b.erode(img, 5))).to.deep.equal({ x: 12, y: 12, width: 6, height: 6 });
        expect(box(b.dilate(img, 5))).to.deep.equal({ x: 8, y: 8, width: 14, height: 14 });
        img.release();
    });
});

describe('WasmImage', () => {
    it('its matrix is refused once released, naming the image', async () => {
        const b = (await loadBackend({ backend: 'wasm', log: false })) as WasmBackend;
        const img = b.create(2, 2, 3) as WasmImage;
        expect(img.mat.rows).to.equal(2);
        img.release();
        expect(errorOf(() => img.mat)).to.deep.equal({ message: 'the image has been released', input: 'image' });
        expect(errorOf(() => img.channels)).to.deep.equal({ message: 'the image has been released', input: 'image' });
    });
});

describe('assertRawImage', () => {
    const data = (n: number) => new Uint8Array(n);
    it('accepts a well-formed image and returns it', () => {
        const raw: RawImage = { width: 2, height: 3, channels: 4, data: data(24) };
        expect(assertRawImage(raw)).to.equal(raw);
        expect(assertRawImage({ width: 1, height: 1, channels: 1, data: data(1) }, 'frame').width).to.equal(1);
    });

    it('names what is wrong and the input', () => {
        const cases: [unknown, string][] = [
            [null, 'img is not an image (got null)'],
            [undefined, 'img is not an image (got undefined)'],
            [42, 'img is not an image (got number)'],
            ['x', 'img is not an image (got string)'],
            [{ width: 1.5, height: 2, channels: 1, data: data(3) }, 'img has an invalid size 1.5x2'],
            [{ width: 2, height: 1.5, channels: 1, data: data(3) }, 'img has an invalid size 2x1.5'],
            [{ width: 0, height: 2, channels: 1, data: data(0) }, 'img has an invalid size 0x2'],
            [{ width: 2, height: 0, channels: 1, data: data(0) }, 'img has an invalid size 2x0'],
            [{ width: -1, height: 2, channels: 1, data: data(0) }, 'img has an invalid size -1x2'],
            [{ height: 2, channels: 1, data: data(0) }, 'img has an invalid size undefinedx2'],
            [{ width: 2, height: 2, channels: 2, data: data(8) }, 'img has 2 channels; expected 1, 3 or 4'],
            [{ width: 2, height: 2, channels: 3, data: [1, 2] }, 'img.data is not a Uint8Array'],
            [{ width: 2, height: 2, channels: 3, data: data(13) }, 'img has 13 bytes; 2x2x3 needs 12'],
        ];
        for (const [raw, message] of cases) {
            let err: unknown;
            try {
                assertRawImage(raw, 'img');
            } catch (e) {
                err = e;
            }
            expect(err, message).to.be.instanceOf(ImageTypeError);
            expect([(err as Error).message, (err as ImageTypeError).input]).to.deep.equal([message, 'img']);
        }
        const arrays = [[], Object.create(null)].map((x) => {
            try {
                assertRawImage(x);
            } catch (e) {
                return [(e as Error).message, (e as ImageTypeError).input];
            }
        });
        expect(arrays).to.deep.equal([
            ['image has an invalid size undefinedxundefined', 'image'],
            ['image has an invalid size undefinedxundefined', 'image'],
        ]);
    });
});

describe('loadBackend in this process', () => {
    let saved: string | undefined;
    beforeEach(() => (saved = process.env[BACKEND_ENV]));
    afterEach(() => {
        if (saved === undefined) delete process.env[BACKEND_ENV];
        else process.env[BACKEND_ENV] = saved;
    });

    async function failure(p: Promise<unknown>): Promise<BackendUnavailableError> {
        const e = await p.then(
            () => undefined,
            (x: unknown) => x,
        );
        expect(e).to.be.instanceOf(BackendUnavailableError);
        return e as BackendUnavailableError;
    }

    it('an unknown name, from the option or from the environment, is a typed error naming where it came from', async function () {
        this.timeout(60000);
        delete process.env[BACKEND_ENV];
        const opt = await failure(loadBackend({ backend: 'gpu' as 'wasm', log: false }));
        expect([opt.message, opt.input]).to.deep.equal(['unknown OpenCV backend "gpu" (option backend); use native, wasm or auto', 'backend']);
        process.env[BACKEND_ENV] = ' GPU ';
        const env = await failure(loadBackend({ log: false }));
        expect([env.message, env.input]).to.deep.equal([`unknown OpenCV backend "gpu" (${BACKEND_ENV}); use native, wasm or auto`, BACKEND_ENV]);
        // the option wins over the variable
        expect(await loadBackend({ backend: 'wasm', log: false })).to.be.instanceOf(WasmBackend);
    });

    it('the variable is read trimmed and in any case; auto falls back to WASM when native does not load', async function () {
        this.timeout(60000);
        const wasm = await loadBackend({ backend: 'wasm', log: false });
        process.env[BACKEND_ENV] = ' WASM ';
        expect(await loadBackend({ log: false })).to.equal(wasm);
        process.env[BACKEND_ENV] = '';
        const auto = await loadBackend({ log: false });
        let native: NativeBackend | undefined; // asked of the native backend itself, not of loadBackend
        try {
            native = NativeBackend.load();
        } catch {
            native = undefined;
        }
        expect(auto).to.equal(native ?? wasm);
        expect(await loadBackend({ backend: 'auto', log: false })).to.equal(auto);
        // forced native: that backend or an error, never WASM
        process.env[BACKEND_ENV] = 'native';
        if (native) expect(await loadBackend({ log: false })).to.equal(native);
        else expect((await failure(loadBackend({ log: false }))).message).to.contain('the native OpenCV backend (@u4/opencv4nodejs) is not available');
        if (native) expect(await loadBackend({ backend: 'native', log: false })).to.equal(native);
        else await failure(loadBackend({ backend: 'native', log: false }));
    });
});

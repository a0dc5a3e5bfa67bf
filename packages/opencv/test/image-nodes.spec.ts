import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import {
    Absolute2DPosition, CallbackSinkNode, DataFrame, DataObject, DataSerializer, LengthUnit, ModelBuilder, VirtualTimeService,
} from '@openhps/core';
import {
    BlobDetectionNode, BlurNode, CameraObject, colorMask, CvImage, DilateNode, ErodeNode, findBlobs, FloorScene, ImageFrame,
    ImageSink, ImageTransformNode, ImageTypeError, OpenCV, PngCodec, Point2, RawImage, rectangleTransform, RegionTracker, ResizeNode, RotateNode,
    VideoFrame, VideoSource, VideoSourceError,
} from '../src';
import { describeEachBackend } from './backends';

function countNonZero(img: CvImage): number {
    return img.toRaw().data.reduce((n, v) => n + (v ? 1 : 0), 0);
}

const REGION = { x: 4, y: 5, width: 20, height: 10, fullWidth: 100, fullHeight: 80 };

describeEachBackend('image processing nodes', (backend) => {
    /** A 40x30 mask with a 10x10 square of 255 at (10, 10). */
    function square(): CvImage {
        const img = backend().create(40, 30, 1, [0]);
        backend().rectangle(img, new Point2(10, 10), new Point2(19, 19), [255]);
        return img;
    }

    it('erode, dilate and blur the frame image with their default kernels and release the old image', () => {
        const cases: [string, { process(f: ImageFrame): ImageFrame }, number][] = [
            ['ErodeNode()', new ErodeNode(), 64],
            ['ErodeNode(5)', new ErodeNode(5), 36],
            ['ErodeNode(3, 2)', new ErodeNode(3, 2), 36],
            ['DilateNode()', new DilateNode(), 144],
            ['DilateNode(5)', new DilateNode(5), 196],
            ['DilateNode(3, 2)', new DilateNode(3, 2), 196],
        ];
        for (const [what, node, nonZero] of cases) {
            const old = square();
            const frame = new ImageFrame(new DataObject('cam'), old);
            expect(node.process(frame), what).to.equal(frame);
            expect(countNonZero(frame.image), what).to.equal(nonZero);
            expect(old.released, `${what} releases the input`).to.equal(true);
            frame.release();
        }
        // a single white pixel spreads over the kernel: 5x5 by default
        for (const [node, n] of [[new BlurNode(), 25], [new BlurNode(3), 9]] as const) {
            const img = backend().create(21, 21, 1, [0]);
            backend().rectangle(img, new Point2(10, 10), new Point2(10, 10), [255]);
            const frame = new ImageFrame(new DataObject('cam'), img);
            node.process(frame);
            expect(countNonZero(frame.image)).to.equal(n);
            frame.release();
        }
    });

    it('resize and rotate make the image whole again (no region)', () => {
        const raw: RawImage = { width: 3, height: 2, channels: 1, data: Uint8Array.from([1, 2, 3, 4, 5, 6]) };
        const frame = new ImageFrame(new DataObject('cam'), backend().fromRaw(raw));
        frame.region = REGION;
        new RotateNode(90).process(frame);
        expect(frame.region).to.equal(undefined);
        expect(Array.from(frame.image.toRaw().data)).to.deep.equal([4, 1, 5, 2, 6, 3]);
        frame.region = REGION;
        new ResizeNode(4, 6).process(frame);
        expect(frame.region).to.equal(undefined);
        expect([frame.width, frame.height]).to.deep.equal([4, 6]);
        frame.release();
    });

    it('a node that returns the same image does not release it', () => {
        class Identity extends ErodeNode {
            public processImage(image: CvImage): CvImage {
                return image;
            }
        }
        const img = square();
        const frame = new ImageFrame(new DataObject('cam'), img);
        new Identity().process(frame);
        expect(frame.image).to.equal(img);
        expect(img.released).to.equal(false);
        frame.release();
        expect(img.released).to.equal(true);
    });

    it('refuse frames without an image, naming the node', () => {
        const node = new ErodeNode(3, 1, { name: 'eroder' });
        for (const f of [new DataFrame(new DataObject('x')), new ImageFrame(new DataObject('x'))]) {
            let err: unknown;
            try {
                node.process(f as ImageFrame);
            } catch (e) {
                err = e;
            }
            expect(err).to.be.instanceOf(ImageTypeError);
            expect((err as ImageTypeError).input).to.equal('eroder');
            expect((err as Error).message).to.equal('ErodeNode needs a frame with an image');
        }
    });
});

describeEachBackend('BlobDetectionNode', (backend) => {
    /** A 100x80 mask with discs of radius 10 at (30, 20) and radius 5 at (70, 60). */
    function mask(discs: [number, number, number][] = [[30, 20, 10], [70, 60, 5]]): CvImage {
        const img = backend().create(100, 80, 1, [0]);
        for (const [x, y, r] of discs) backend().circle(img, new Point2(x, y), r, [255]);
        return img;
    }
    const pos = (o: DataObject | undefined) => o?.getPosition() as Absolute2DPosition | undefined;

    it("positions the frame's source by default, in centimetres, with accuracy sqrt(area) and the frame's time", () => {
        const frame = new ImageFrame(new DataObject('cam'), mask());
        frame.createdTimestamp = 1234;
        const node = new BlobDetectionNode();
        expect(node.process(frame)).to.equal(frame);
        const p = pos(frame.source)!;
        expect(p.x).to.be.closeTo(30, 0.1);
        expect(p.y).to.be.closeTo(20, 0.1);
        expect(p.unit).to.equal(LengthUnit.CENTIMETER);
        const area = Math.PI * 100;
        expect(p.accuracy.valueOf()).to.be.closeTo(Math.sqrt(area), 0.3);
        expect(p.accuracy.unit).to.equal(LengthUnit.CENTIMETER);
        expect(p.timestamp).to.equal(1234);
        expect(frame.getObjects()).to.have.length(1);
        expect(node.misses).to.equal(0);
        frame.release();
    });

    it('a target uid: the object of the frame when there is one, else a new one added; several blobs as uid-i', () => {
        const existing = new DataObject('ball');
        const frame = new ImageFrame(new DataObject('cam'), mask());
        frame.addObject(existing);
        new BlobDetectionNode({ target: 'ball', unit: LengthUnit.METER }).process(frame);
        expect(frame.getObjectByUID('ball')).to.equal(existing);
        expect(pos(existing)!.unit).to.equal(LengthUnit.METER);
        expect(pos(existing)!.accuracy.unit).to.equal(LengthUnit.METER);
        expect(pos(frame.source)).to.equal(undefined);

        const two = new ImageFrame(new DataObject('cam'), mask([[30, 20, 10], [70, 60, 5], [85, 10, 3]]));
        new BlobDetectionNode({ target: 'ball', maxCount: 2 }).process(two);
        expect(two.getObjects().map((o) => o.uid)).to.deep.equal(['cam', 'ball', 'ball-1']);
        expect(pos(two.getObjectByUID('ball'))!.x).to.be.closeTo(30, 0.1);
        expect(pos(two.getObjectByUID('ball-1'))!.x).to.be.closeTo(70, 0.2);
        [frame, two].forEach((f) => f.release());
    });

    it('a target function, and area limits', () => {
        const chosen = new DataObject('chosen');
        const frame = new ImageFrame(new DataObject('cam'), mask());
        const seen: DataFrame[] = [];
        new BlobDetectionNode({ target: (f) => (seen.push(f), chosen), maxArea: 200 }).process(frame);
        expect(seen).to.deep.equal([frame]);
        // the big disc (314 px²) is over maxArea
        expect(pos(chosen)!.x).to.be.closeTo(70, 0.2);
        expect(pos(chosen)!.y).to.be.closeTo(60, 0.2);
        const small = new ImageFrame(new DataObject('cam'), mask());
        new BlobDetectionNode({ minArea: 200 }).process(small);
        expect(pos(small.source)!.x).to.be.closeTo(30, 0.1);
        [frame, small].forEach((f) => f.release());
    });

    it('a frame without a blob is dropped (counted as a miss), or passed on with dropEmpty false', () => {
        const dropping = new BlobDetectionNode();
        const keeping = new BlobDetectionNode({ dropEmpty: false });
        expect(dropping.breaksCycles).to.equal(true);
        expect(keeping.breaksCycles).to.equal(false);
        const f1 = new ImageFrame(new DataObject('cam'), mask([]));
        const f2 = new ImageFrame(new DataObject('cam'), mask([]));
        expect(dropping.process(f1)).to.equal(undefined);
        expect(keeping.process(f2)).to.equal(f2);
        expect(pos(f2.source)).to.equal(undefined);
        expect([dropping.misses, keeping.misses]).to.deep.equal([1, 1]);
        [f1, f2].forEach((f) => f.release());
    });

    it('refuses frames without a mask or without a source to position, naming the node', () => {
        const node = new BlobDetectionNode({ name: 'blobs' });
        const errors = [new DataFrame(new DataObject('x')), new ImageFrame(new DataObject('x')), new ImageFrame(undefined, mask())].map(
            (f) => {
                try {
                    node.process(f as ImageFrame);
                } catch (e) {
                    return e as ImageTypeError;
                }
            },
        );
        errors.forEach((e) => expect(e).to.be.instanceOf(ImageTypeError));
        expect(errors.map((e) => [e!.message, e!.input])).to.deep.equal([
            ['BlobDetectionNode needs a frame with a mask image', 'blobs'],
            ['BlobDetectionNode needs a frame with a mask image', 'blobs'],
            ['BlobDetectionNode: the frame has no source to position', 'blobs'],
        ]);
    });
});

describeEachBackend('ImageFrame', (backend) => {
    function image(): CvImage {
        const data = new Uint8Array(6 * 4 * 3);
        for (let i = 0; i < data.length; i++) data[i] = (i * 7) & 255;
        return backend().fromRaw({ width: 6, height: 4, channels: 3, data });
    }
    const bytes = (img: CvImage) => Array.from(img.toRaw().data);

    afterEach(() => (ImageFrame.serialization = 'raw'));

    it('without an image: no size, nothing serialised, an ImageTypeError when asked for one', () => {
        const frame = new ImageFrame(new DataObject('cam'));
        expect([frame.hasImage, frame.width, frame.height, frame.serializedImage]).to.deep.equal([false, 0, 0, undefined]);
        expect(frame.image).to.equal(undefined);
        let err: ImageTypeError | undefined;
        try {
            frame.imageOn(backend());
        } catch (e) {
            err = e as ImageTypeError;
        }
        expect([err!.constructor.name, err!.message, err!.input]).to.deep.equal(['ImageTypeError', 'the frame has no image', 'image']);
        frame.serializedImage = undefined;
        expect(frame.hasImage).to.equal(false);
    });

    it('imageOn gives the image itself on its own backend, a decoded one after deserialisation', () => {
        const img = image();
        const frame = new ImageFrame(new DataObject('cam'), img);
        expect(frame.imageOn(backend())).to.equal(img);
        for (const format of ['raw', 'png'] as const) {
            ImageFrame.serialization = format;
            const s = frame.serializedImage!;
            expect([s.format, s.width, s.height, s.channels]).to.deep.equal([format, 6, 4, 3]);
            const copy = new ImageFrame();
            copy.serializedImage = s;
            expect([copy.hasImage, copy.width, copy.height]).to.deep.equal([true, 6, 4]);
            const a = copy.imageOn(backend());
            const b = copy.imageOn(backend());
            expect(a).to.not.equal(b); // decoded afresh each time, the frame keeps the bytes
            expect(bytes(a)).to.deep.equal(bytes(img));
            // serialised again without decoding: the same bytes and format
            const again = copy.serializedImage!;
            expect([again.format, again.width, again.height]).to.deep.equal([format, 6, 4]);
            expect(Array.from(again.data)).to.deep.equal(Array.from(s.data));
            [a, b].forEach((i) => i.release());
        }
        frame.release();
    });

    it("a deserialised frame's image is decoded on the default backend on first use", async () => {
        const loaded = await OpenCV.load({ log: false });
        const img = loaded.fromRaw(image().toRaw());
        const json = DataSerializer.serialize(new ImageFrame(new DataObject('cam'), img));
        const copy = DataSerializer.deserialize<ImageFrame>(JSON.parse(JSON.stringify(json)));
        const first = copy.image;
        expect(first.backend).to.equal(loaded);
        expect(copy.image).to.equal(first);
        expect(bytes(first)).to.deep.equal(bytes(img));
        // the decoded image is the frame's own now: setting another one replaces it
        const other = loaded.create(2, 2, 1);
        copy.image = other;
        expect(copy.serializedImage!.width).to.equal(2);
        [img, first].forEach((i) => i.release());
        copy.release();
    });

    it('reads base64 bytes, and refuses other data or a wrong length', () => {
        const raw = image().toRaw();
        const b64 = Buffer.from(raw.data).toString('base64');
        for (const data of [b64, { __bytes: b64 }]) {
            const frame = new ImageFrame();
            frame.serializedImage = { format: 'raw', width: 6, height: 4, channels: 3, data: data as unknown as Uint8Array };
            expect(Array.from(frame.imageOn(backend()).toRaw().data)).to.deep.equal(Array.from(raw.data));
        }
        const png = new ImageFrame();
        png.serializedImage = { format: 'png', width: 6, height: 4, channels: 3, data: Buffer.from(PngCodec.encode(raw)).toString('base64') as unknown as Uint8Array };
        expect(Array.from(png.imageOn(backend()).toRaw().data)).to.deep.equal(Array.from(raw.data));
        for (const data of [42, null, { __bytes: 42 }]) {
            const frame = new ImageFrame();
            let err: ImageTypeError | undefined;
            try {
                frame.serializedImage = { format: 'raw', width: 6, height: 4, channels: 3, data: data as unknown as Uint8Array };
            } catch (e) {
                err = e as ImageTypeError;
            }
            expect([err!.constructor.name, err!.message, err!.input]).to.deep.equal(['ImageTypeError', 'serialised image data is not base64 bytes', 'image']);
        }
        const short = new ImageFrame();
        let err: ImageTypeError | undefined;
        try {
            short.serializedImage = { format: 'raw', width: 6, height: 4, channels: 3, data: raw.data.subarray(1) };
        } catch (e) {
            err = e as ImageTypeError;
        }
        expect(err).to.be.instanceOf(ImageTypeError);
        expect([err!.message, err!.input]).to.deep.equal(['serialised image has 71 bytes, 6x4x3 needs 72', 'image']);
        expect(short.hasImage).to.equal(false);
    });

    it('clones with its own copy of the image (or of the raw bytes), and releases everything', () => {
        const img = image();
        const frame = new ImageFrame(new DataObject('cam'), img);
        frame.region = REGION;
        const copy = frame.clone();
        expect(copy.image).to.not.equal(img);
        expect(bytes(copy.image)).to.deep.equal(bytes(img));
        expect(frame.image).to.equal(img);
        expect(copy.region).to.deep.equal(REGION);
        copy.image.release();
        expect(img.released).to.equal(false);

        const raw = new ImageFrame(new DataObject('cam'));
        raw.serializedImage = { format: 'raw', width: 6, height: 4, channels: 3, data: img.toRaw().data };
        const rawCopy = raw.clone();
        const s = raw.serializedImage!;
        (s.data as Uint8Array)[0] = 99;
        expect(rawCopy.imageOn(backend()).toRaw().data[0]).to.equal(0);
        expect(raw.serializedImage!.data[0]).to.equal(99);

        frame.release();
        expect([img.released, frame.hasImage]).to.deep.equal([true, false]);
        raw.release();
        expect(raw.hasImage).to.equal(false);
        const png = new ImageFrame();
        png.serializedImage = { format: 'png', width: 6, height: 4, channels: 3, data: PngCodec.encode(image().toRaw()) };
        png.release();
        expect([png.hasImage, png.width]).to.deep.equal([false, 0]);
    });

    it('a PNG serialised again without decoding keeps its channel count', () => {
        ImageFrame.serialization = 'png';
        const gray = backend().create(5, 3, 1, [40]);
        const copy = new ImageFrame();
        copy.serializedImage = new ImageFrame(new DataObject('cam'), gray).serializedImage;
        const again = copy.serializedImage!;
        expect([again.format, again.width, again.height, again.channels]).to.deep.equal(['png', 5, 3, 1]);
        expect(copy.imageOn(backend()).channels).to.equal(1);
        gray.release();
    });

    it('setting the image drops the deserialised bytes', () => {
        const frame = new ImageFrame();
        frame.serializedImage = { format: 'png', width: 6, height: 4, channels: 3, data: PngCodec.encode(image().toRaw()) };
        const other = backend().create(3, 2, 1, [7]);
        frame.image = other;
        expect(frame.imageOn(backend())).to.equal(other);
        const s = frame.serializedImage!;
        expect([s.format, s.width, s.height, s.channels, Array.from(s.data)]).to.deep.equal(['raw', 3, 2, 1, [7, 7, 7, 7, 7, 7]]);
        frame.release();
    });

    it('a camera object keeps its calibration through serialisation', () => {
        const cam = new CameraObject('cam');
        Object.assign(cam, { width: 1920, height: 1080, fps: 30, intrinsics: [1000, 0, 960, 0, 1000, 540, 0, 0, 1], distortion: [0.1, -0.2, 0, 0, 0.05] });
        const copy = DataSerializer.deserialize<CameraObject>(JSON.parse(JSON.stringify(DataSerializer.serialize(cam))));
        expect(copy).to.be.instanceOf(CameraObject);
        expect([copy.width, copy.height, copy.fps, copy.intrinsics, copy.distortion]).to.deep.equal([
            1920, 1080, 30, [1000, 0, 960, 0, 1000, 540, 0, 0, 1], [0.1, -0.2, 0, 0, 0.05],
        ]);
        const vf = new VideoFrame(cam, undefined, 7, 25);
        const vcopy = DataSerializer.deserialize<VideoFrame>(JSON.parse(JSON.stringify(DataSerializer.serialize(vf))));
        expect([vcopy.frameIndex, vcopy.fps]).to.deep.equal([7, 25]);
        expect([new VideoFrame().frameIndex, new VideoFrame().fps]).to.deep.equal([0, undefined]);
    });
});

describeEachBackend('VideoSource of frames given in code', (backend) => {
    const raw = (v: number): RawImage => ({ width: 4, height: 2, channels: 3, data: new Uint8Array(24).fill(v) });

    async function collect(source: VideoSource, pulls: number, time = new VirtualTimeService()) {
        const frames: VideoFrame[] = [];
        const model = await ModelBuilder.create()
            .addService(time)
            .from(source)
            .to(new CallbackSinkNode((f) => void frames.push(f as VideoFrame), { persistence: false }))
            .build();
        for (let i = 0; i < pulls; i++) await model.pull();
        await model.whenIdle();
        return { frames, model, time };
    }

    it('a list: a copy of every image per frame, stream timestamps at fps, then the end', async () => {
        const img = backend().create(4, 2, 3, [5, 6, 7]);
        const source = new VideoSource(new CameraObject('cam'), { backend: backend(), fps: 20 }).load([img, raw(9)]);
        let ends = 0;
        source.on('end', () => ends++);
        const time = new VirtualTimeService({ start: 1000 });
        const { frames, model } = await collect(source, 4, time);
        expect(frames[0].source).to.not.equal(frames[1].source); // each frame its own copy of the camera
        expect(frames.map((f) => [f.frameIndex, f.fps, f.createdTimestamp, f.source!.uid])).to.deep.equal([
            [0, 20, 1000, 'cam'],
            [1, 20, 1050, 'cam'],
        ]);
        expect(frames[0].image).to.not.equal(img);
        expect(Array.from(frames[0].image.toRaw().data.subarray(0, 3))).to.deep.equal([5, 6, 7]);
        expect(Array.from(frames[1].image.toRaw().data.subarray(0, 3))).to.deep.equal([9, 9, 9]);
        expect([source.framesRead, source.isEnded, ends, img.released]).to.deep.equal([2, true, 1, false]);
        await model.destroy();
        img.release();
    });

    it('a provider: its images as they are (raw ones converted), 30 fps by default, clock timestamps', async () => {
        const given: CvImage[] = [];
        const source = new VideoSource(new CameraObject('cam'), { backend: backend(), timestamps: 'clock' }).load((i, b) => {
            expect(b).to.equal(backend());
            if (i === 0) return raw(3);
            if (i > 2) return undefined;
            const img = b.create(4, 2, 3, [i, i, i]);
            given.push(img);
            return img;
        });
        const time = new VirtualTimeService({ start: 500 });
        const frames: VideoFrame[] = [];
        const model = await ModelBuilder.create().addService(time).from(source)
            .to(new CallbackSinkNode((f) => void frames.push(f as VideoFrame), { persistence: false })).build();
        await model.pull();
        await time.advance(40);
        await model.pull();
        await model.pull();
        await model.pull();
        await model.whenIdle();
        expect(frames.map((f) => [f.frameIndex, f.fps, f.createdTimestamp])).to.deep.equal([
            [0, 30, 500],
            [1, 30, 540],
            [2, 30, 540],
        ]);
        expect(frames[0].image.toRaw().data[0]).to.equal(3);
        expect(frames[1].image).to.equal(given[0]);
        expect(source.isEnded).to.equal(true);
        await model.destroy();
    });

    it('plays at fps on the model clock, and stop() pauses it', async () => {
        const source = new VideoSource(new CameraObject('cam'), { backend: backend(), fps: 10 }).load((i, b) => (i < 100 ? b.create(4, 2, 3) : undefined));
        const time = new VirtualTimeService();
        const frames: VideoFrame[] = [];
        const model = await ModelBuilder.create().addService(time).from(source)
            .to(new CallbackSinkNode((f) => { frames.push(f as VideoFrame); (f as VideoFrame).release(); }, { persistence: false })).build();
        await time.advance(500);
        expect(frames).to.have.length(0); // no autoPlay
        source.play();
        source.play(); // already playing: no second timer
        await time.advance(1000);
        expect(frames).to.have.length(11); // at 0, 100, ..., 1000 ms
        // stream time: index / fps from the start, not from when play() was called
        expect(frames.map((f) => f.createdTimestamp)).to.deep.equal(Array.from({ length: 11 }, (_, i) => i * 100));
        source.stop();
        await time.advance(1000);
        expect(frames).to.have.length(11);
        await model.destroy();
    });

    it('a provider that throws stops playing and reports the error upstream; playing again resumes', async () => {
        let thrown = false;
        const source = new VideoSource(new CameraObject('cam'), { backend: backend(), autoPlay: true, fps: 10 }).load((i, b) => {
            if (i === 2 && !thrown) {
                thrown = true;
                throw new Error('camera unplugged');
            }
            return i < 4 ? b.create(4, 2, 3) : undefined;
        });
        const errors: Error[] = [];
        const time = new VirtualTimeService();
        const frames: VideoFrame[] = [];
        const model = await ModelBuilder.create().addService(time).from(source)
            .to(new CallbackSinkNode((f) => void frames.push(f as VideoFrame), { persistence: false })).build();
        model.on('error', (e: Error) => errors.push(e));
        await time.advance(1000);
        expect(frames).to.have.length(2);
        expect(errors).to.have.length(1);
        expect(errors[0].message).to.contain('camera unplugged');
        source.play();
        await time.advance(1000);
        expect(frames.map((f) => f.frameIndex)).to.deep.equal([0, 1, 2, 3]);
        expect(source.isEnded).to.equal(true);
        await model.destroy();
    });

    it('autoPlay to the end of a list: every frame once, no error; destroy stops playing', async () => {
        const camera = new CameraObject('cam');
        const other = new CameraObject('other');
        const time = new VirtualTimeService();
        const source = new VideoSource(camera, { source: other, autoPlay: true, fps: 10, throttleRead: true }).load([raw(1), raw(2), raw(3)]);
        const frames: VideoFrame[] = [];
        const errors: unknown[] = [];
        const model = await ModelBuilder.create().addService(time).from(source)
            .to(new CallbackSinkNode((f) => void frames.push(f as VideoFrame), { persistence: false })).build();
        model.on('error', (e: unknown) => errors.push(e));
        await time.advance(1000);
        // throttleRead with a sink that keeps up drops nothing
        expect([frames.length, source.framesDropped, errors.length, source.isEnded]).to.deep.equal([3, 0, 0, true]);
        expect(frames[0].source!.uid).to.equal('other');
        expect(frames[0].image.backend).to.equal(await OpenCV.load({ log: false })); // no backend option: the default one
        source.play(); // ended: nothing more
        await time.advance(1000);
        expect(frames).to.have.length(3);
        await model.destroy();

        const endless = new VideoSource(camera, { backend: backend(), autoPlay: true, fps: 10 }).load((_, b) => b.create(4, 2, 3));
        const seen: VideoFrame[] = [];
        const time2 = new VirtualTimeService();
        const m2 = await ModelBuilder.create().addService(time2).from(endless)
            .to(new CallbackSinkNode((f) => void seen.push(f as VideoFrame), { persistence: false })).build();
        await time2.advance(200);
        expect(seen).to.have.length(3);
        await m2.destroy();
        await time2.advance(1000);
        expect(seen).to.have.length(3);
    });

    it('a node after the source that fails is reported upstream as an error', async () => {
        const source = new VideoSource(new CameraObject('cam'), { backend: backend(), autoPlay: true, fps: 10 }).load([raw(1), raw(2)]);
        const time = new VirtualTimeService();
        const errors: Error[] = [];
        const model = await ModelBuilder.create().addService(time).from(source)
            .to(new CallbackSinkNode(() => { throw new Error('sink broke'); }, { persistence: false })).build();
        model.on('error', (e: Error) => errors.push(e));
        await time.advance(1000);
        expect(errors.length).to.be.at.least(1);
        expect(errors.every((e) => e.message.includes('sink broke'))).to.equal(true);
        await model.destroy();
    });

    it('a device index is opened as a device, and one that is not there is NOT_FOUND', async () => {
        let err: unknown;
        try {
            await ModelBuilder.create().from(new VideoSource(new CameraObject(), { backend: backend() }).load(97)).to().build();
        } catch (e) {
            err = e;
        }
        while (err && !(err instanceof VideoSourceError)) err = (err as { cause?: unknown }).cause;
        expect(err).to.be.instanceOf(VideoSourceError);
        expect([(err as VideoSourceError).code, (err as VideoSourceError).input]).to.deep.equal(['NOT_FOUND', '97']);
    });

    it('nothing loaded is a VideoSourceError when the model is built', async () => {
        let err: unknown;
        try {
            await ModelBuilder.create().from(new VideoSource(new CameraObject(), { backend: backend() })).to().build();
        } catch (e) {
            err = e;
        }
        expect(String(err)).to.contain('VideoSource has nothing to read: call load(path | device | frames)');
        let cause: unknown = err;
        while (cause && !(cause instanceof VideoSourceError)) cause = (cause as { cause?: unknown }).cause;
        expect([(cause as VideoSourceError).code, (cause as VideoSourceError).input]).to.deep.equal(['NOT_FOUND', 'VideoSource']);
    });
});

describeEachBackend('ImageSink', (backend) => {
    it('writes every image as <prefix><n>.png', async () => {
        const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-imagesink-'));
        try {
            const sink = new ImageSink(dir, 'mask-');
            const model = await ModelBuilder.create().from().to(sink).build();
            const images = [1, 2, 3].map((v) => backend().create(5, 3, 1, [v * 10]));
            await model.push(new ImageFrame(new DataObject('cam'), images[0]));
            await model.push([new ImageFrame(new DataObject('cam'), images[1]), new ImageFrame(new DataObject('cam'), images[2])]);
            expect(sink.written).to.equal(3);
            expect(fs.readdirSync(dir).sort()).to.deep.equal(['mask-0.png', 'mask-1.png', 'mask-2.png']);
            for (let i = 0; i < 3; i++) {
                const back = PngCodec.decode(fs.readFileSync(path.join(dir, `mask-${i}.png`)));
                expect([back.width, back.height, back.channels, back.data[0]]).to.deep.equal([5, 3, 1, (i + 1) * 10]);
            }
            await model.destroy();
            const dflt = new ImageSink(dir);
            const m2 = await ModelBuilder.create().from().to(dflt).build();
            await m2.push(new ImageFrame(new DataObject('cam'), images[0]));
            expect(fs.existsSync(path.join(dir, 'frame-0.png'))).to.equal(true);
            await m2.destroy();
            images.forEach((i) => i.release());
        } finally {
            fs.rmSync(dir, { recursive: true, force: true });
        }
    });

    it('refuses a path that is a file or is not there', async () => {
        const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-imagesink-'));
        try {
            const file = path.join(dir, 'not-a-folder');
            fs.writeFileSync(file, 'x');
            await expect(ModelBuilder.create().from().to(new ImageSink(file)).build()).to.be.rejectedWith(`ImageSink: folder "${file}" does not exist`);
            const missing = path.join(dir, 'missing');
            await expect(ModelBuilder.create().from().to(new ImageSink(missing)).build()).to.be.rejectedWith(`ImageSink: folder "${missing}" does not exist`);
        } finally {
            fs.rmSync(dir, { recursive: true, force: true });
        }
    });
});

describe('FloorScene options', () => {
    it('takes its sizes, markers and colours from the options, the paper\'s otherwise', () => {
        const d = new FloorScene();
        expect([d.frameWidth, d.frameHeight, d.floorWidth, d.floorHeight, d.markerRadius, d.discRadius]).to.deep.equal([1920, 1080, 1040, 800, 16, 24]);
        expect(d.colors).to.deep.equal({ background: FloorScene.BACKGROUND, floor: FloorScene.FLOOR, marker: FloorScene.MARKER, disc: FloorScene.DISC });
        expect(d.markers.map((p) => [p.x, p.y])).to.deep.equal(FloorScene.PAPER_MARKERS.map((p) => [p.x, p.y]));
        const markers = [new Point2(10, 10), new Point2(90, 12), new Point2(95, 70), new Point2(5, 75)];
        const colors = { background: [1, 2, 3], floor: [4, 5, 6], marker: [7, 8, 9], disc: [10, 11, 12] };
        const s = new FloorScene({ frameWidth: 100, frameHeight: 80, floorWidth: 50, floorHeight: 40, markers, markerRadius: 3, discRadius: 4, colors });
        expect([s.frameWidth, s.frameHeight, s.floorWidth, s.floorHeight, s.markerRadius, s.discRadius]).to.deep.equal([100, 80, 50, 40, 3, 4]);
        expect(s.colors).to.deep.equal(colors);
        expect(s.markers).to.not.equal(markers);
        expect(s.project({ x: 50, y: 40 }).x).to.be.closeTo(95, 1e-9);
        expect(s.cameraToFloor.apply({ x: 5, y: 75 }).y).to.be.closeTo(40, 1e-9);
        const half = FloorScene.scaled(0.5, { floorWidth: 50 });
        expect([half.frameWidth, half.frameHeight, half.floorWidth, half.markers[2].x]).to.deep.equal([960, 540, 50, 1899 / 2]);
        const line = d.linePath(11);
        expect([line(0)!.x, line(10)!.x, line(5)!.y]).to.deep.equal([1040 * 0.15, 1040 * 0.85, 400]);
        expect(d.linePath(1)(0)!.x).to.equal(1040 * 0.15);
    });
});

describeEachBackend('FloorScene rendering', (backend) => {
    it('draws the disc in the given colour at the projected floor position, one disc or several', () => {
        const s = new FloorScene({ frameWidth: 200, frameHeight: 120, markers: [new Point2(20, 10), new Point2(180, 10), new Point2(190, 110), new Point2(10, 110)], floorWidth: 100, floorHeight: 60, markerRadius: 4, discRadius: 5 });
        const at = (img: CvImage, p: { x: number; y: number }) => {
            const r = img.toRaw();
            const i = (Math.round(p.y) * r.width + Math.round(p.x)) * 3;
            return Array.from(r.data.subarray(i, i + 3));
        };
        const none = s.render(backend());
        const empty = s.render(backend(), []);
        expect(Buffer.from(none.toRaw().data).equals(Buffer.from(empty.toRaw().data))).to.equal(true);
        expect(at(none, s.project({ x: 50, y: 30 }))).to.deep.equal(Array.from(FloorScene.FLOOR));
        const top = s.renderTopDown(backend());
        expect(top.toRaw().data.subarray(0, 3)).to.deep.equal(Uint8Array.from(FloorScene.MARKER));
        expect(at(top, { x: 50, y: 30 })).to.deep.equal(Array.from(FloorScene.FLOOR));
        expect(Array.from(top.toRaw().data).some((v, i) => i % 3 === 0 && v === FloorScene.DISC[0])).to.equal(false);
        [none, empty, top].forEach((i) => i.release());
        const one = s.render(backend(), { x: 50, y: 30 });
        expect(at(one, s.project({ x: 50, y: 30 }))).to.deep.equal(Array.from(FloorScene.DISC));
        expect(at(one, { x: 1, y: 1 })).to.deep.equal(Array.from(FloorScene.BACKGROUND));
        expect(at(one, s.project({ x: 25, y: 30 }))).to.deep.equal(Array.from(FloorScene.FLOOR));
        expect(at(one, s.project({ x: 1, y: 1 }))).to.deep.equal(Array.from(FloorScene.MARKER));
        const two = s.renderTopDown(backend(), [{ x: 20, y: 20 }, { x: 80, y: 40 }]);
        expect([at(two, { x: 20, y: 20 }), at(two, { x: 80, y: 40 }), at(two, { x: 50, y: 30 })]).to.deep.equal([
            Array.from(FloorScene.DISC), Array.from(FloorScene.DISC), Array.from(FloorScene.FLOOR),
        ]);
        const single = s.renderTopDown(backend(), { x: 50, y: 30 });
        expect(at(single, { x: 50, y: 30 })).to.deep.equal(Array.from(FloorScene.DISC));
        // a circle of 5 px: not 6
        expect(at(single, { x: 50, y: 36 })).to.deep.equal(Array.from(FloorScene.FLOOR));
        expect(at(single, { x: 50, y: 34 })).to.deep.equal(Array.from(FloorScene.DISC));
        [one, two, single].forEach((i) => i.release());
    });

    it('writes one rendering per frame along the path, and closes the writer even when a write fails', async () => {
        const s = FloorScene.scaled(0.1, { discRadius: 30 });
        const written: Uint8Array[] = [];
        let closed = 0;
        const writer = {
            path: 'memory',
            framesWritten: 0,
            async write(img: CvImage) {
                written.push(img.toRaw().data);
            },
            async close() {
                closed++;
            },
        };
        const positions = await s.writeVideo(backend(), writer, 3, (i) => (i === 1 ? undefined : { x: 100 * (i + 1), y: 400 }));
        expect(positions.map((p) => p && [p.x, p.y])).to.deep.equal([[100, 400], undefined, [300, 400]]);
        expect([written.length, closed]).to.deep.equal([3, 1]);
        // each frame is the rendering of its disc, and the one without a disc has none
        const expected = [s.render(backend(), [{ x: 100, y: 400 }]), s.render(backend(), []), s.render(backend(), [{ x: 300, y: 400 }])];
        expected.forEach((img, i) => expect(Buffer.from(written[i]).equals(Buffer.from(img.toRaw().data)), `frame ${i}`).to.equal(true));
        expected.forEach((img) => img.release());
        const line = await s.writeVideo(backend(), writer);
        expect(line).to.have.length(30);
        expect(line[29]!.x).to.be.closeTo(1040 * 0.85, 1e-9);
        const failing = { ...writer, write: async () => Promise.reject(new Error('disk full')) };
        await expect(s.writeVideo(backend(), failing, 2)).to.be.rejectedWith('disk full');
        expect(closed).to.equal(3);
    });
});

describe('OpenCV.load', () => {
    it('loads the default backend once and gives it as OpenCV.backend', async () => {
        const a = OpenCV.load({ log: false });
        expect(OpenCV.load()).to.equal(a);
        const b = await a;
        expect(OpenCV.backend).to.equal(b);
        expect(OpenCV.loadBackend).to.be.a('function');
        expect([OpenCV.Point2, OpenCV.Vec2, OpenCV.Homography].map((c) => c.name)).to.deep.equal(['Point2', 'Vec2', 'Homography']);
        expect([OpenCV.RETR_LIST, OpenCV.RETR_CCOMP, OpenCV.RETR_TREE, OpenCV.CHAIN_APPROX_NONE]).to.deep.equal([1, 2, 3, 1]);
        expect(OpenCV.COLOR_CODES).to.deep.equal({ BGR2GRAY: 6, GRAY2BGR: 8, BGR2RGB: 4, BGR2HSV: 40, HSV2BGR: 54 });
    });
});

describeEachBackend('pipeline checks name the input', (backend) => {
    function error(fn: () => unknown): { type: string; message: string; input: string } {
        try {
            fn();
        } catch (e) {
            return { type: (e as Error).constructor.name, message: (e as Error).message, input: (e as ImageTypeError).input };
        }
        return { type: 'none', message: '', input: '' };
    }

    it('colorMask and findBlobs: what the image is, before the backend sees it', () => {
        const gray = backend().create(32, 16, 1);
        const bgr = backend().create(8, 4, 3);
        expect(error(() => colorMask(gray, [0, 0, 0], [1, 1, 1]))).to.deep.equal({
            type: 'ImageTypeError', message: 'colorMask expects a 3-channel BGR image, got a 1-channel 32x16 image', input: 'image',
        });
        for (const x of [undefined, 'frame.png', {}]) {
            expect(error(() => colorMask(x as unknown as CvImage, [0, 0, 0], [1, 1, 1]))).to.deep.equal({ type: 'ImageTypeError', message: 'colorMask expects an image', input: 'image' });
            expect(error(() => findBlobs(x as unknown as CvImage))).to.deep.equal({ type: 'ImageTypeError', message: 'findBlobs expects a mask image', input: 'mask' });
        }
        expect(error(() => findBlobs(bgr))).to.deep.equal({ type: 'ImageTypeError', message: 'findBlobs expects a 1-channel mask, got a 3-channel image', input: 'mask' });
        expect(error(() => findBlobs(gray, { minArea: 10, maxArea: 5 }))).to.deep.equal({ type: 'RangeError', message: 'minArea (10) must not exceed maxArea (5)', input: undefined });
        // the HSV image made on the way is released, also when inRange throws
        const mask = colorMask(bgr, [0, 0, 0], [180, 255, 255]);
        expect(mask.channels).to.equal(1);
        [gray, bgr, mask].forEach((i) => i.release());
    });

    it('findBlobs keeps areas equal to the limits, and skips contours without area', () => {
        const mask = backend().create(40, 30, 1, [0]);
        backend().rectangle(mask, new Point2(5, 5), new Point2(14, 14), [255]); // contour area 9 x 9 = 81
        backend().rectangle(mask, new Point2(30, 20), new Point2(30, 20), [255]); // a single pixel: area 0, no centroid
        expect(findBlobs(mask).map((b) => [b.x, b.y, b.area])).to.deep.equal([[9.5, 9.5, 81]]);
        expect(findBlobs(mask, { minArea: 81, maxArea: 81 })).to.have.length(1);
        expect(findBlobs(mask, { minArea: 81.5 })).to.have.length(0);
        expect(findBlobs(mask, { maxArea: 80.5 })).to.have.length(0);
        mask.release();
    });

    it('a warp to a rectangle that is empty or not whole pixels is a DegenerateWarpError naming the size', () => {
        const img = backend().create(8, 8, 3);
        const src = FloorScene.PAPER_MARKERS;
        for (const [w, h] of [[0, 10], [10, 0], [-4, 10], [10, -4], [12.5, 10], [10, 12.5]]) {
            const want = { type: 'DegenerateWarpError', message: `the target rectangle ${w}x${h} is empty or not whole pixels`, input: 'size' };
            expect(error(() => rectangleTransform(img, src, w, h)), `${w}x${h}`).to.deep.equal(want);
            expect(error(() => new ImageTransformNode({ src: [...src], width: w, height: h })), `node ${w}x${h}`).to.deep.equal(want);
        }
        expect(rectangleTransform(img, src, 1, 1).matrix).to.have.length(9);
        expect(() => new ImageTransformNode({ src: [...src], width: 1, height: 1 })).to.not.throw();
        const bad = error(() => new ImageTransformNode({ src: [src[0], src[0], src[1], src[2]], width: 10, height: 10 }));
        expect([bad.type, bad.input]).to.deep.equal(['DegenerateWarpError', 'src']);
        img.release();
    });
});

describe('RegionTracker bookkeeping', () => {
    // a blob of area 9 pi has a radius of 3, and 1 pixel of antialiasing: r = 4
    const AREA = 9 * Math.PI;
    const region = { x: 10, y: 20, width: 30, height: 40, fullWidth: 100, fullHeight: 100 };

    it('a detection touching an inner edge of the region is dropped; inside, or at the edge of the whole image, it is kept', () => {
        const cases: [string, number, number, typeof region, boolean][] = [
            ['inside', 25, 40, region, true],
            ['left edge', 14, 40, region, false],
            ['just inside the left edge', 14.01, 40, region, true],
            ['top edge', 25, 24, region, false],
            ['just inside the top edge', 25, 24.01, region, true],
            ['right edge', 36, 40, region, false],
            ['just inside the right edge', 35.99, 40, region, true],
            ['bottom edge', 25, 56, region, false],
            ['just inside the bottom edge', 25, 55.99, region, true],
            ['left edge of the image', 3, 40, { ...region, x: 0 }, true],
            ['top edge of the image', 25, 3, { ...region, y: 0 }, true],
            ['right edge of the image', 97, 40, { ...region, x: 70 }, true],
            ['bottom edge of the image', 25, 97, { ...region, y: 60 }, true],
            ['a bigger blob inside', 25, 40, { ...region, x: 20 }, false],
        ];
        for (const [what, x, y, r, kept] of cases) {
            const tracker = new RegionTracker({ radius: 5 });
            expect(tracker.found(x, y, what === 'a bigger blob inside' ? 16 * AREA : AREA, r), what).to.equal(kept);
            expect(tracker.edgeDrops, what).to.equal(kept ? 0 : 1);
            // a kept detection centres the next region on it; a dropped one makes the next frame whole
            expect(tracker.next(100, 100) === undefined, what).to.equal(!kept);
        }
    });

    it('the next region is the square around the last detection, clipped; the whole image when it covers it', () => {
        const tracker = new RegionTracker({ radius: 1 });
        expect(tracker.radius).to.equal(1);
        expect(tracker.found(5.7, 2.2, 1)).to.equal(true);
        expect(tracker.next(20, 10)).to.deep.equal({ x: 4, y: 1, width: 3, height: 3 });
        const big = new RegionTracker({ radius: 10 });
        big.found(5, 5, 1);
        expect(big.next(8, 30)).to.deep.equal({ x: 0, y: 0, width: 8, height: 16 }); // all the width, not all the height
        expect(big.next(30, 8)).to.deep.equal({ x: 0, y: 0, width: 16, height: 8 });
        expect(big.next(8, 8)).to.equal(undefined); // the square covers the image: processed whole
        const right = new RegionTracker({ radius: 10 });
        right.found(15, 5, 1);
        expect(right.next(20, 8)).to.deep.equal({ x: 5, y: 0, width: 15, height: 8 }); // all the height, not all the width
        const low = new RegionTracker({ radius: 10 });
        low.found(5, 15, 1);
        expect(low.next(8, 20)).to.deep.equal({ x: 0, y: 5, width: 8, height: 15 });
        expect([big.wholeFrames, big.regionFrames]).to.deep.equal([1, 2]);
        big.lost();
        expect(big.next(30, 30)).to.equal(undefined);
        expect(big.wholeFrames).to.equal(2);
    });
});

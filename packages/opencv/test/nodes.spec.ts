import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import {
    ModelBuilder, VirtualTimeService, CallbackSinkNode, DataFrame, DataObject, Absolute2DPosition, LengthUnit, DataSerializer, GraphBuilder,
    ReferenceSpace, Euler, AngleUnit, NodeError,
} from '@openhps/core';
import {
    VideoSource, CameraObject, ImageTransformNode, ColorMaskProcessing, BlobDetectionNode, VideoFrame, ImageFrame, FloorScene, OpenCV,
    DegenerateWarpError, ImageTypeError, VideoSourceError, ErodeNode, ImageSink, createVideoWriter,
} from '../src';
import { describeEachBackend, dist, useFfmpeg } from './backends';

useFfmpeg();

describeEachBackend('OpenHPS video nodes', (backend) => {
    const scene = () => FloorScene.scaled(0.5, { discRadius: 12 });

    it('the listing pipeline (warp, mask, blob, video space) puts the ball where the floor says, in cm', async () => {
        const s = scene();
        const floorPoints = [{ x: 200, y: 150 }, { x: 520, y: 400 }, { x: 900, y: 700 }];
        const time = new VirtualTimeService();
        const out: DataFrame[] = [];
        const videoSpace = new ReferenceSpace().translation(1040, 800).rotation(new Euler(180, 180, 0, 'ZXY', AngleUnit.DEGREE)).scale(4, 4);
        const model = await ModelBuilder.create()
            .addService(time)
            .from(new VideoSource(new CameraObject('cam'), { backend: backend(), fps: 30 }).load((i, b) => (i < floorPoints.length ? s.render(b, [floorPoints[i]]) : undefined)))
            .via(new ImageTransformNode({ src: s.markers.map((p) => new OpenCV.Point2(p.x, p.y)), width: 1040, height: 800 }))
            .via(new ColorMaskProcessing({ minRange: [90, 50, 50], maxRange: [140, 255, 255] }))
            .via(new ErodeNode(3, 1))
            .via(new BlobDetectionNode({ target: 'ball' }))
            .convertFromSpace(videoSpace)
            .to(new CallbackSinkNode((f) => { out.push(f as DataFrame); }))
            .build();
        for (let i = 0; i < 4; i++) await model.pull();
        await model.whenIdle();
        expect(out).to.have.length(3);
        out.forEach((f, i) => {
            const p = f.getObjectByUID('ball')!.position as Absolute2DPosition;
            expect(p.unit).to.equal(LengthUnit.CENTIMETER);
            // floor pixel (u, v) is (260 - u/4, 200 - v/4) cm
            expect(dist(p.toVector3(), { x: 260 - floorPoints[i].x / 4, y: 200 - floorPoints[i].y / 4 })).to.be.lessThan(0.25);
            // accuracy sqrt(area), scaled by the space
            expect(p.accuracy.valueOf()).to.be.closeTo(Math.sqrt(Math.PI * 12 * 12 * 4) / 4, 1.5);
            expect(f.createdTimestamp).to.equal(Math.round((i * 1000) / 30));
        });
        await model.destroy();
    });

    it('a video source reads every frame of a 30-frame file, then stops with an end event', async () => {
        const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-vs-'));
        try {
            const file = path.join(dir, 'ball.mkv');
            const s = scene();
            await s.writeVideo(backend(), createVideoWriter(backend(), file, { width: s.frameWidth, height: s.frameHeight, fps: 30 }), 30, (i: number) => ({ x: 100 + i * 20, y: 400 }));
            const time = new VirtualTimeService();
            const frames: VideoFrame[] = [];
            const source = new VideoSource(new CameraObject('cam'), { backend: backend(), autoPlay: true, fps: 30 }).load(file);
            let ended = false;
            source.on('end', () => (ended = true));
            const model = await ModelBuilder.create().addService(time).from(source)
                .to(new CallbackSinkNode((f) => { frames.push(f as VideoFrame); }, { persistence: false })).build();
            await time.advance(2000);
            expect(frames).to.have.length(30);
            expect(frames.map((f) => f.frameIndex)).to.deep.equal(Array.from({ length: 30 }, (_, i) => i));
            expect(frames[0].width).to.equal(s.frameWidth);
            expect(ended).to.equal(true);
            await model.destroy();
        } finally {
            fs.rmSync(dir, { recursive: true, force: true });
        }
    });

    it('throttleRead drops frames while the graph is still busy with the previous one', async () => {
        const s = scene();
        const time = new VirtualTimeService();
        let release!: () => void;
        const gate = new Promise<void>((r) => (release = r));
        let handled = 0;
        const source = new VideoSource(new CameraObject('cam'), { backend: backend(), autoPlay: true, fps: 30, throttleRead: true })
            .load((i, b) => (i < 60 ? s.render(b, []) : undefined));
        let drops = 0;
        source.on('drop', (f: VideoFrame) => {
            drops++;
            expect(f.hasImage).to.equal(false); // released when dropped
        });
        const model = await ModelBuilder.create().addService(time).from(source)
            .to(new CallbackSinkNode(async () => { handled++; await gate; }, { persistence: false })).build();
        await time.advance(1000, undefined, { idle: false });
        expect(handled).to.equal(1);
        expect(source.framesDropped).to.be.greaterThan(25);
        expect(drops).to.equal(source.framesDropped);
        release();
        await model.whenIdle();
        await model.destroy();
    });

    it('frames serialise with their image, raw (exact) or PNG', async () => {
        const img = scene().render(backend(), [{ x: 300, y: 300 }]);
        const frame = new ImageFrame(new CameraObject('cam'), img);
        for (const format of ['raw', 'png'] as const) {
            ImageFrame.serialization = format;
            const json = JSON.parse(JSON.stringify(DataSerializer.serialize(frame)));
            const copy = DataSerializer.deserialize<ImageFrame>(json);
            expect(copy).to.be.instanceOf(ImageFrame);
            expect(copy.source).to.be.instanceOf(CameraObject);
            const a = copy.imageOn(backend()).toRaw(), b = img.toRaw();
            expect([a.width, a.height, a.channels]).to.deep.equal([b.width, b.height, b.channels]);
            expect(Buffer.from(a.data).equals(Buffer.from(b.data))).to.equal(true);
        }
        ImageFrame.serialization = 'raw';
    });

    it('bad input: degenerate warp points, frames without images, missing files and folders', async () => {
        expect(() => new ImageTransformNode({ src: [{ x: 0, y: 0 }, { x: 1, y: 1 }, { x: 2, y: 2 }, { x: 3, y: 3 }], width: 10, height: 10 }))
            .to.throw(DegenerateWarpError);
        const model = await ModelBuilder.create().from().via(new ColorMaskProcessing({ minRange: [0, 0, 0], maxRange: [1, 1, 1] })).to().build();
        await expect(model.push(new DataFrame(new DataObject('x')))).to.be.rejectedWith(NodeError, /needs a frame with an image/);
        await model.destroy();
        await expect(ModelBuilder.create().from(new VideoSource(new CameraObject(), { backend: backend() }).load('/nonexistent/video.mkv')).to().build())
            .to.be.rejectedWith(/nonexistent/);
        await expect(ModelBuilder.create().from().to(new ImageSink('/nonexistent/folder')).build()).to.be.rejectedWith(/does not exist/);
        expect(ImageTypeError).to.be.a('function');
        expect(VideoSourceError).to.be.a('function');
        expect(GraphBuilder).to.be.a('function');
    });
});

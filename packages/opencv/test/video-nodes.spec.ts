import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { CallbackSinkNode, DataObject, ModelBuilder, VirtualTimeService } from '@openhps/core';
import { CameraObject, FfmpegVideoReader, ImageFrame, probeVideo, VideoFrame, VideoSink, VideoSource, VideoSourceError } from '../src';
import { describeEachBackend, useFfmpeg } from './backends';

useFfmpeg();

describeEachBackend('VideoSink and VideoSource on files', (backend, name) => {
    let dir: string;
    beforeEach(() => (dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-videonodes-'))));
    afterEach(() => dir && fs.rmSync(dir, { recursive: true, force: true }));

    /** Five 48x32 frames, frame i filled with (10 i, 20, 30). */
    const frames = () => Array.from({ length: 5 }, (_, i) => new ImageFrame(new DataObject('cam'), backend().create(48, 32, 3, [10 * i, 20, 30])));

    it('writes the frames it receives (lossless ffv1 at 30 fps by default), closed when the model is destroyed', async function () {
        this.timeout(30000);
        const file = path.join(dir, 'out.mkv');
        const model = await ModelBuilder.create().from().to(new VideoSink(file)).build();
        const [first, ...rest] = frames();
        await model.push(first);
        await model.push(rest);
        await model.destroy();
        const info = await probeVideo(file);
        expect([info.width, info.height, info.fps, info.codec]).to.deep.equal([48, 32, 30, 'ffv1']);
        const reader = await FfmpegVideoReader.open(file, { backend: backend() });
        const firstPixels: number[][] = [];
        for await (const img of reader) {
            firstPixels.push(Array.from(img.toRaw().data.subarray(0, 3)));
            img.release();
        }
        expect(firstPixels).to.deep.equal([0, 1, 2, 3, 4].map((i) => [10 * i, 20, 30]));
    });

    it('takes the fps and codec options', async function () {
        this.timeout(30000);
        const file = path.join(dir, 'out.avi');
        const model = await ModelBuilder.create().from().to(new VideoSink(file, { fps: 12, codec: 'mjpeg' })).build();
        await model.push(frames());
        await model.destroy();
        const info = await probeVideo(file);
        expect([info.width, info.height, info.fps, info.codec]).to.deep.equal([48, 32, 12, 'mjpeg']);
    });

    it("a file's frame rate is the source's default fps, and timestamps follow it", async function () {
        this.timeout(30000);
        const file = path.join(dir, 'in.mkv');
        const model = await ModelBuilder.create().from().to(new VideoSink(file, { fps: 25 })).build();
        await model.push(frames());
        await model.destroy();
        const read: VideoFrame[] = [];
        const source = new VideoSource(new CameraObject('cam'), { backend: backend(), ffmpegPath: process.env.FFMPEG_PATH }).load(file);
        const time = new VirtualTimeService();
        const m2 = await ModelBuilder.create().addService(time).from(source)
            .to(new CallbackSinkNode((f) => void read.push(f as VideoFrame), { persistence: false })).build();
        expect(source.options.fps).to.equal(25);
        for (let i = 0; i < 6; i++) await m2.pull();
        await m2.whenIdle();
        expect(read.map((f) => [f.frameIndex, f.fps, f.createdTimestamp])).to.deep.equal([0, 1, 2, 3, 4].map((i) => [i, 25, i * 40]));
        expect(Array.from(read[3].image.toRaw().data.subarray(0, 3))).to.deep.equal([30, 20, 30]);
        expect(source.isEnded).to.equal(true);
        await m2.destroy();
    });

    it('a given fps wins over the file\'s; destroying the model closes the file', async function () {
        this.timeout(30000);
        const file = path.join(dir, 'in.mkv');
        const model = await ModelBuilder.create().from().to(new VideoSink(file, { fps: 25 })).build();
        await model.push(frames());
        await model.destroy();
        class Source extends VideoSource {
            get file() {
                return this.reader!;
            }
        }
        const source = new Source(new CameraObject('cam'), { backend: backend(), fps: 10 }).load(file);
        const read: VideoFrame[] = [];
        const m2 = await ModelBuilder.create().addService(new VirtualTimeService()).from(source)
            .to(new CallbackSinkNode((f) => void read.push(f as VideoFrame), { persistence: false })).build();
        await m2.pull();
        await m2.pull();
        await m2.whenIdle();
        expect(read.map((f) => [f.frameIndex, f.fps, f.createdTimestamp])).to.deep.equal([[0, 10, 0], [1, 10, 100]]);
        const reader = source.file;
        expect(reader.framesRead).to.equal(2);
        await m2.destroy();
        expect(await reader.read()).to.equal(undefined); // closed: the three frames left are not read
        expect(reader.framesRead).to.equal(2);
    });

    it('a sink that got no frame writes no file and closes cleanly', async () => {
        const file = path.join(dir, 'none.mkv');
        const model = await ModelBuilder.create().from().to(new VideoSink(file)).build();
        await model.destroy();
        expect(fs.existsSync(file)).to.equal(false);
    });

    // the native backend reads files with its own VideoCapture; ffmpeg is used only without one
    if (name === 'wasm') it('a missing ffmpeg given as the ffmpegPath option fails the build with FFMPEG_MISSING', async function () {
        this.timeout(30000);
        const file = path.join(dir, 'in.mkv');
        const model = await ModelBuilder.create().from().to(new VideoSink(file)).build();
        await model.push(frames());
        await model.destroy();
        const saved = process.env.FFPROBE_PATH;
        process.env.FFPROBE_PATH = '/nonexistent/ffprobe';
        try {
            let err: unknown;
            try {
                await ModelBuilder.create().from(new VideoSource(new CameraObject(), { backend: backend(), ffmpegPath: '/nonexistent/ffmpeg' }).load(file)).to().build();
            } catch (e) {
                err = e;
            }
            while (err && !(err instanceof VideoSourceError)) err = (err as { cause?: unknown }).cause;
            expect((err as VideoSourceError).code).to.equal('FFMPEG_MISSING');
        } finally {
            if (saved === undefined) delete process.env.FFPROBE_PATH;
            else process.env.FFPROBE_PATH = saved;
        }
    });
});

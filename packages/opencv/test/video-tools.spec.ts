import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { FfmpegVideoReader, FfmpegVideoWriter, FloorScene, ImageTypeError, isVideoDevice, loadBackend, probeVideo, VideoSourceError } from '../src';
import { parseFfmpegInfo } from '../src/video/parseFfmpegInfo';
import { ffmpegPath, ffprobePath, firstError, missingOr } from '../src/video/runFfmpeg';
import { checkFrame, checkWriterOptions } from '../src/video/checkWriterOptions';
import { ffmpegInput } from '../src/video/probeVideo';
import { useFfmpeg } from './backends';

useFfmpeg();

/** Sets environment variables for the duration of `fn`. */
function withEnv<T>(env: Record<string, string | undefined>, fn: () => T): T {
    const saved = Object.fromEntries(Object.keys(env).map((k) => [k, process.env[k]]));
    const set = (e: Record<string, string | undefined>) => {
        for (const [k, v] of Object.entries(e)) {
            if (v === undefined) delete process.env[k];
            else process.env[k] = v;
        }
    };
    set(env);
    try {
        return fn();
    } finally {
        set(saved);
    }
}

describe('parseFfmpegInfo', () => {
    const input = (stream: string, duration = 'Duration: 00:00:01.00, start: 0.000000, bitrate: 10 kb/s') =>
        [`Input #0, matroska,webm, from 'a.mkv':`, `  ${duration}`, `  Stream #0:0: Audio: aac, 48000 Hz`, `  Stream #0:1: Video: ${stream}`, ''].join('\n');

    it('reads size, rate, duration and codec of the first video stream', () => {
        expect(parseFfmpegInfo(input('ffv1 (FFV1 / 0x31564646), bgr0(pc), 640x480, SAR 1:1 DAR 4:3, 30 fps, 30 tbr, 1k tbn'))).to.deep.equal({
            width: 640, height: 480, fps: 30, frameCount: 30, frameCountExact: false, codec: 'ffv1',
        });
        // an hour, minutes and a fraction; a rate that is not whole
        const long = parseFfmpegInfo(input('h264 (High), yuv420p, 1920x1080 [SAR 1:1 DAR 16:9], 29.97 fps, 29.97 tbr', 'Duration: 01:02:03.50, start: 0'))!;
        expect([long.width, long.height, long.fps, long.frameCount, long.codec]).to.deep.equal([1920, 1080, 29.97, Math.round(3723.5 * 29.97), 'h264']);
    });

    it('takes the rate from tbr without fps, and leaves what is not there unknown', () => {
        const tbr = parseFfmpegInfo(input('mjpeg, yuvj420p(pc), 320x240, 25 tbr, 25 tbn'))!;
        expect([tbr.fps, tbr.frameCount]).to.deep.equal([25, 25]);
        const noRate = parseFfmpegInfo(input('rawvideo, bgr24, 320x240'))!;
        expect([noRate.width, noRate.fps, noRate.frameCount]).to.deep.equal([320, NaN, undefined]);
        const noDuration = parseFfmpegInfo(input('rawvideo, bgr24, 320x240, 10 fps', 'Duration: N/A, bitrate: N/A'))!;
        expect([noDuration.fps, noDuration.frameCount]).to.deep.equal([10, undefined]);
        const zero = parseFfmpegInfo(input('rawvideo, bgr24, 320x240, 0 fps', 'Duration: 00:00:00.00'))!;
        expect([zero.fps, zero.frameCount]).to.deep.equal([NaN, undefined]);
        expect(parseFfmpegInfo(input(', 320x240, 10 fps'))!.codec).to.equal('unknown');
        // a rate without a length, a length without a rate: no count
        expect(parseFfmpegInfo(input('rawvideo, bgr24, 320x240, 10 fps', 'Duration: 00:00:00.00'))!.frameCount).to.equal(undefined);
        expect(parseFfmpegInfo(input('rawvideo, bgr24, 320x240, 0 fps', 'Duration: 00:00:02.00'))!.frameCount).to.equal(undefined);
        // whole seconds, and fractions of more than one digit
        expect(parseFfmpegInfo(input('rawvideo, bgr24, 320x240, 10 fps', 'Duration: 00:00:02, start: 0'))!.frameCount).to.equal(20);
        expect(parseFfmpegInfo(input('rawvideo, bgr24, 320x240, 100 fps', 'Duration: 00:00:01.25, start: 0'))!.frameCount).to.equal(125);
        // streams numbered past 9
        expect(parseFfmpegInfo('  Stream #0:12: Video: ffv1, bgr0, 32x16, 5 fps\n')!.width).to.equal(32);
        expect(parseFfmpegInfo('  Stream #12:0: Video: ffv1, bgr0, 32x16, 5 fps\n')!.width).to.equal(32);
    });

    it('no video stream, or one without a size (or of size 0): undefined', () => {
        expect(parseFfmpegInfo('Input #0\n  Stream #0:0: Audio: aac, 48000 Hz\n')).to.equal(undefined);
        expect(parseFfmpegInfo(input('ffv1, bgr0'))).to.equal(undefined);
        expect(parseFfmpegInfo(input('ffv1, bgr0, 0x480, 30 fps'))).to.equal(undefined);
        expect(parseFfmpegInfo(input('ffv1, bgr0, 640x0, 30 fps'))).to.equal(undefined);
        // a size must be followed by a space, a comma, a bracket or the end of the line
        expect(parseFfmpegInfo(input('ffv1 (0x640x480a), bgr0, 640x480'))!.width).to.equal(640);
        expect(parseFfmpegInfo(input('ffv1, 640x480a, bgr0'))).to.equal(undefined);
        expect(parseFfmpegInfo(input('ffv1, bgr0, 64x48[SAR 1:1]'))!.height).to.equal(48);
    });
});

describe('ffmpeg and ffprobe paths, errors', () => {
    it('ffmpegPath: the option, else FFMPEG_PATH, else ffmpeg', () => {
        withEnv({ FFMPEG_PATH: '/opt/ff/ffmpeg' }, () => {
            expect(ffmpegPath('/my/ffmpeg')).to.equal('/my/ffmpeg');
            expect(ffmpegPath()).to.equal('/opt/ff/ffmpeg');
            expect(ffmpegPath('')).to.equal('/opt/ff/ffmpeg');
        });
        withEnv({ FFMPEG_PATH: undefined }, () => expect(ffmpegPath()).to.equal('ffmpeg'));
    });

    it('ffprobePath: FFPROBE_PATH, else the ffprobe beside a given ffmpeg when there is one, else ffprobe', () => {
        const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-ffprobe-'));
        try {
            const ffmpeg = path.join(dir, 'ffmpeg');
            withEnv({ FFPROBE_PATH: '/x/ffprobe', FFMPEG_PATH: ffmpeg }, () => expect(ffprobePath()).to.equal('/x/ffprobe'));
            withEnv({ FFPROBE_PATH: undefined, FFMPEG_PATH: undefined }, () => {
                expect(ffprobePath()).to.equal('ffprobe');
                expect(ffprobePath(ffmpeg)).to.equal(undefined); // nothing beside it
                fs.writeFileSync(path.join(dir, 'ffprobe'), '');
                expect(ffprobePath(ffmpeg)).to.equal(path.join(dir, 'ffprobe'));
                // a name without "ffmpeg" in it has no ffprobe beside it (not itself)
                fs.writeFileSync(path.join(dir, 'avconv'), '');
                expect(ffprobePath(path.join(dir, 'avconv'))).to.equal(undefined);
                fs.writeFileSync(path.join(dir, 'FFMPEG.exe'), '');
                fs.writeFileSync(path.join(dir, 'ffprobe.exe'), '');
                expect(ffprobePath(path.join(dir, 'FFMPEG.exe'))).to.equal(path.join(dir, 'ffprobe.exe'));
            });
            withEnv({ FFPROBE_PATH: undefined, FFMPEG_PATH: ffmpeg }, () => expect(ffprobePath()).to.equal(path.join(dir, 'ffprobe')));
        } finally {
            fs.rmSync(dir, { recursive: true, force: true });
        }
    });

    it('firstError: the last non-empty line', () => {
        expect(firstError('a\n  b  \n\n')).to.equal('b');
        expect(firstError(' \n\n')).to.equal('unknown error');
        expect(firstError('')).to.equal('unknown error');
    });

    it('missingOr: FFMPEG_MISSING for ENOENT, else the given code with the reason', () => {
        const enoent = Object.assign(new Error('spawn x ENOENT'), { code: 'ENOENT' });
        const m = missingOr(enoent, '/bin/x', 'read a.mkv', 'a.mkv');
        expect([m.code, m.message, m.input, (m as { cause?: unknown }).cause]).to.deep.equal([
            'FFMPEG_MISSING', '/bin/x is not installed (needed to read a.mkv); install ffmpeg or set FFMPEG_PATH', 'a.mkv', enoent,
        ]);
        const eacces = Object.assign(new Error('spawn x EACCES'), { code: 'EACCES' });
        const c = missingOr(eacces, '/bin/x', 'read a.mkv', 'a.mkv');
        expect([c.code, c.message, (c as { cause?: unknown }).cause]).to.deep.equal(['CORRUPT', '/bin/x could not be started (needed to read a.mkv): spawn x EACCES', eacces]);
        expect(missingOr(eacces, 'x', 'write b.mkv', 'b.mkv', 'WRITE_FAILED').code).to.equal('WRITE_FAILED');
    });

    it('device names: /dev/videoN only, read as a file when it is one', () => {
        expect(isVideoDevice('/dev/video0x')).to.equal(false);
        expect(isVideoDevice('/tmp/dev/video0')).to.equal(false);
        expect(isVideoDevice('/dev/video')).to.equal(false);
        expect(isVideoDevice('/dev/video97')).to.equal(true); // not there: named like one
        expect(ffmpegInput('/tmp/a.mkv')).to.equal('/tmp/a.mkv');
        expect(ffmpegInput('/dev/video97')).to.equal('/dev/video97');
        if (fs.existsSync('/dev/null')) expect(isVideoDevice('/dev/null')).to.equal(false);
    });
});

describe('writer options', () => {
    function err(fn: () => unknown): [string, string, string] {
        try {
            fn();
        } catch (e) {
            if (e instanceof VideoSourceError) expect(e.code).to.equal('WRITE_FAILED');
            return [(e as Error).constructor.name, (e as Error).message, (e as VideoSourceError).input as string];
        }
        return ['none', '', ''];
    }

    it('fills in 30 fps and ffv1, and refuses bad sizes, rates and codecs naming the file', () => {
        expect(checkWriterOptions({ width: 4, height: 2 }, 'a.mkv')).to.deep.equal({ width: 4, height: 2, fps: 30, codec: 'ffv1' });
        expect(checkWriterOptions({ width: 1, height: 1, fps: 0.5, codec: 'mjpeg' }, 'a.mkv')).to.deep.equal({ width: 1, height: 1, fps: 0.5, codec: 'mjpeg' });
        for (const [w, h] of [[0, 2], [4, 0], [-1, 2], [4, -1], [1.5, 2], [4, 2.5]]) {
            expect(err(() => checkWriterOptions({ width: w, height: h }, 'a.mkv')), `${w}x${h}`).to.deep.equal(['VideoSourceError', `invalid frame size ${w}x${h} for a.mkv`, 'a.mkv']);
        }
        for (const fps of [0, -5, NaN, Infinity]) {
            expect(err(() => checkWriterOptions({ width: 4, height: 2, fps }, 'a.mkv')), String(fps)).to.deep.equal(['VideoSourceError', `invalid fps ${fps} for a.mkv`, 'a.mkv']);
        }
        expect(err(() => checkWriterOptions({ width: 4, height: 2, codec: 'h264' as 'ffv1' }, 'a.mkv'))).to.deep.equal(['VideoSourceError', 'unknown codec h264', 'a.mkv']);
        expect(err(() => checkWriterOptions(undefined as never, 'a.mkv'))).to.deep.equal(['VideoSourceError', 'invalid frame size undefinedxundefined for a.mkv', 'a.mkv']);
    });

    it('frames: 3-channel images of the size, raw or of a backend', async () => {
        const opts = { width: 4, height: 2 };
        const raw = (w: number, h: number, c: 1 | 3 | 4) => ({ width: w, height: h, channels: c, data: new Uint8Array(w * h * c) });
        expect(() => checkFrame(raw(4, 2, 3), opts, 'a.mkv')).to.not.throw();
        const msg = (w: number, h: number, c: number) => ['ImageTypeError', `frames of a.mkv must be 3-channel 4x2 BGR images, got ${c}-channel ${w}x${h}`, 'frame'];
        expect(err(() => checkFrame(raw(4, 2, 1), opts, 'a.mkv'))).to.deep.equal(msg(4, 2, 1));
        expect(err(() => checkFrame(raw(5, 2, 3), opts, 'a.mkv'))).to.deep.equal(msg(5, 2, 3));
        expect(err(() => checkFrame(raw(4, 3, 3), opts, 'a.mkv'))).to.deep.equal(msg(4, 3, 3));
        expect(err(() => checkFrame({ width: 4, height: 2, channels: 3, data: new Uint8Array(5) }, opts, 'a.mkv'))[0]).to.equal('ImageTypeError');
        expect(err(() => checkFrame(null as never, opts, 'a.mkv'))).to.deep.equal(['ImageTypeError', 'frame is not an image (got null)', 'frame']);
        expect(err(() => checkFrame(5 as never, opts, 'a.mkv'))).to.deep.equal(['ImageTypeError', 'frame is not an image (got number)', 'frame']);
        const b = await loadBackend({ backend: 'wasm', log: false });
        const img = b.create(4, 2, 3);
        expect(() => checkFrame(img, opts, 'a.mkv')).to.not.throw();
        img.release();
    });
});

describe('ffmpeg reader and writer options (WASM)', function () {
    this.timeout(60000);
    let dir: string;
    let file: string;
    const scene = FloorScene.scaled(1 / 20);
    before(async () => {
        dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-videotools-'));
        file = path.join(dir, 'a.mkv');
        const b = await loadBackend({ backend: 'wasm', log: false });
        await scene.writeVideo(b, new FfmpegVideoWriter(file, { width: scene.frameWidth, height: scene.frameHeight, fps: 15 }), 6);
    });
    after(() => fs.rmSync(dir, { recursive: true, force: true }));

    it('probes the written file: size, rate, count, codec', async () => {
        const info = await probeVideo(file);
        expect([info.width, info.height, info.fps, info.frameCount, info.codec]).to.deep.equal([scene.frameWidth, scene.frameHeight, 15, 6, 'ffv1']);
        const reader = await FfmpegVideoReader.open(file);
        expect([reader.source, reader.width, reader.height, reader.fps, reader.frameCount, reader.codec]).to.deep.equal([
            file, scene.frameWidth, scene.frameHeight, 15, 6, 'ffv1',
        ]);
        await reader.close();
    });

    it('an input format is passed to ffmpeg: the right one reads, a wrong one is CORRUPT', async () => {
        const ok = await FfmpegVideoReader.open(file, { inputFormat: 'matroska' });
        let n = 0;
        while (await ok.readRaw()) n++;
        expect(n).to.equal(6);
        let err: unknown;
        try {
            await FfmpegVideoReader.open(file, { inputFormat: 'mpegts' });
        } catch (e) {
            err = e;
        }
        expect((err as VideoSourceError).code).to.equal('CORRUPT');
    });

    it('read() without a backend is a TypeError; readRaw gives fresh buffers, maxBufferedFrames 0 (taken as 1) still delivers all', async () => {
        const reader = await FfmpegVideoReader.open(file, { maxBufferedFrames: 0 });
        await expect(reader.read()).to.be.rejectedWith(TypeError, 'FfmpegVideoReader.read() needs the backend option; use readRaw() otherwise');
        const frames = [];
        for (let f = await reader.readRaw(); f; f = await reader.readRaw()) frames.push(f);
        expect(frames).to.have.length(6);
        expect(frames[0].data).to.not.equal(frames[1].data);
        expect(frames[0].data.length).to.equal(scene.frameWidth * scene.frameHeight * 3);
        expect(reader.framesRead).to.equal(6);
        expect(reader.framesDropped).to.equal(0);
        await reader.close();
    });

    it('an empty or non-string path is NOT_FOUND', async () => {
        for (const p of ['', 42 as unknown as string]) {
            let err: unknown;
            try {
                await FfmpegVideoReader.open(p);
            } catch (e) {
                err = e;
            }
            expect([(err as VideoSourceError).code, (err as VideoSourceError).message]).to.deep.equal(['NOT_FOUND', `not a video path: ${String(p)}`]);
        }
    });

    it('the writer: frames counted, raw frames accepted, an error for a frame of another kind', async () => {
        const out = path.join(dir, 'raw.mkv');
        const w = new FfmpegVideoWriter(out, { width: 4, height: 2, fps: 5, codec: 'ffv1' });
        expect(w.path).to.equal(out);
        await w.write({ width: 4, height: 2, channels: 3, data: new Uint8Array(24).fill(77) });
        await w.write({ width: 4, height: 2, channels: 3, data: new Uint8Array(24).fill(33) });
        expect(w.framesWritten).to.equal(2);
        expect(() => w.write({ width: 4, height: 2, channels: 1, data: new Uint8Array(8) })).to.throw(ImageTypeError);
        await w.close();
        await w.close();
        const r = await FfmpegVideoReader.open(out);
        expect([r.fps, r.frameCount]).to.deep.equal([5, 2]);
        expect([(await r.readRaw())!.data[0], (await r.readRaw())!.data[5], await r.readRaw()]).to.deep.equal([77, 33, undefined]);
    });

    it('a file ffmpeg cannot write (no container for its extension) is WRITE_FAILED with ffmpeg\'s reason', async () => {
        const out = path.join(dir, 'frames.nosuchformat');
        const w = new FfmpegVideoWriter(out, { width: 4, height: 2 });
        const results = await Promise.allSettled([w.write({ width: 4, height: 2, channels: 3, data: new Uint8Array(24) }), w.close()]);
        const closed = results[1] as PromiseRejectedResult;
        expect(closed.status).to.equal('rejected');
        expect(closed.reason).to.be.instanceOf(VideoSourceError);
        expect([closed.reason.code, closed.reason.input]).to.deep.equal(['WRITE_FAILED', out]);
        expect(closed.reason.message).to.match(/^ffmpeg failed writing .*frames\.nosuchformat: .*(format|Invalid argument)/);
        await expect(w.write({ width: 4, height: 2, channels: 3, data: new Uint8Array(24) })).to.be.rejectedWith(VideoSourceError);
    });

    it('the device options are passed to ffmpeg: a file has no frame size or rate to set, so decoding fails with CORRUPT', async () => {
        for (const [options, option] of [[{ videoSize: '10x10' }, 'video_size'], [{ framerate: 5 }, 'framerate']] as const) {
            const reader = await FfmpegVideoReader.open(file, options);
            let err: unknown;
            try {
                await reader.readRaw();
            } catch (e) {
                err = e;
            }
            expect(err, option).to.be.instanceOf(VideoSourceError);
            expect((err as VideoSourceError).code).to.equal('CORRUPT');
            expect((err as Error).message).to.equal(`decoding ${file} failed (ffmpeg 1): Option ${option} not found. (after 0 frames)`);
            expect(await reader.readRaw()).to.equal(undefined);
        }
    });
});

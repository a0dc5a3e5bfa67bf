import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { paperListings, notVerbatim, compileErrors } from '../../../../test/helpers/listings';
import { ModelBuilder, VirtualTimeService, DataObject, GraphBuilder, Absolute2DPosition, LengthUnit, CallbackSinkNode, DataFrame } from '@openhps/core';
import { FloorScene, loadBackend, createVideoWriter, OpenCV } from '../../src';
import { useFfmpeg } from '../backends';

useFfmpeg();

const DEVICE = '/dev/video2';

describe('the paper\'s video listings', function () {
    this.timeout(120000);
    let dir: string;
    let linked = false;
    const discs = (i: number) => ({ x: 200 + i * 15, y: 300 + i * 5 });

    before(async () => {
        // the listing reads "/dev/video2": a generated floor video stands in for the camera there
        dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-listing-'));
        const file = path.join(dir, 'floor.mkv');
        const backend = await loadBackend({ log: false });
        const scene = new FloorScene();
        await scene.writeVideo(backend, createVideoWriter(backend, file, { width: scene.frameWidth, height: scene.frameHeight, fps: 30 }), 12, discs);
        if (!fs.existsSync(DEVICE)) {
            fs.symlinkSync(file, DEVICE);
            linked = true;
        }
        await OpenCV.load();
    });

    after(() => {
        if (linked) fs.unlinkSync(DEVICE);
        fs.rmSync(dir, { recursive: true, force: true });
    });

    const listings = paperListings();
    if (listings) {
        it('are copied verbatim from the paper', () => {
            // the contour listing declares its class without `export`; the test file exports it to reuse it
            const wrong = ['contour.listing.ts', 'video.listing.ts'].flatMap((f) =>
                notVerbatim(path.join(__dirname, f), listings, (l) => l.replace(/^export class /, 'class ')));
            expect(wrong).to.deep.equal([]);
        });
    }

    it('compile with a real tsc under a non-strict config', () => {
        expect(compileErrors(path.join(__dirname, 'tsconfig.json'), 'packages/opencv/')).to.deep.equal([]);
    });

    it('run on a generated video: the ball\'s floor position, in cm, from every frame', async () => {
        if (!fs.existsSync(DEVICE)) throw new Error(`${DEVICE} is not available and could not be linked`);
        // the listing builds its graph (its nodes) when it loads, and a node belongs to one model: load it
        // afresh for every run (Stryker runs the specs again in one process for every mutant)
        delete require.cache[require.resolve('./video.listing')];
        const shape = (await import('./video.listing')).default as GraphBuilder;
        const time = new VirtualTimeService();
        const model = await ModelBuilder.create().addService(time).addShape(shape).build();
        const stored: { x: number; y: number }[] = [];
        model.on('completed', () => undefined);
        const service = model.findDataService(DataObject)!;
        service.on('insert', (uid: string, object: DataObject) => {
            if (uid === 'sphero_video' && object.position) {
                const v = object.position.toVector3(LengthUnit.CENTIMETER);
                stored.push({ x: v.x, y: v.y });
            }
        });
        await time.advance(1000);
        expect(stored.length).to.equal(12);
        stored.forEach((p, i) => {
            const d = discs(i); // floor pixel -> cm: (260 - u/4, 200 - v/4)
            expect(Math.hypot(p.x - (260 - d.x / 4), p.y - (200 - d.y / 4))).to.be.lessThan(0.5);
        });
        await model.destroy();
        expect(Absolute2DPosition).to.be.a('function');
        expect(CallbackSinkNode).to.be.a('function');
        expect(DataFrame).to.be.a('function');
    });
});

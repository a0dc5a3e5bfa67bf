import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { runDemo, DemoResult, BLIND_SPOTS } from '../../examples/sphero-demo/src/demo';
import { videoSetup } from '../../examples/sphero-demo/src/camera';
import { parseArgs, UsageError } from '../../examples/sphero-demo/src/cli';
import { inBlindSpot, positionAt } from '../../examples/sphero-demo/src/evaluation';

/** The demonstrator, 10 s of the paper's trajectory on virtual time (simulated Sphero and camera). */
describe('the Sphero demonstrator (20 s on virtual time)', function () {
    this.timeout(180000);
    let result: DemoResult;
    let out: string;

    before(async () => {
        out = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-demo-'));
        result = await runDemo({ seed: 7, duration: 20000, out, plots: false, video: await videoSetup('sim', 7) });
    });

    after(() => fs.rmSync(out, { recursive: true, force: true }));

    const est0 = () => result.estimatorRows[0];
    const row = (name: string) => {
        const r = result.rows.find((x) => x.name === name);
        expect(r, name).to.not.equal(undefined);
        return r!;
    };

    it('runs every source through the real protocol and camera, and writes the CSV and the report', () => {
        expect(result.sensorSamples).to.be.within(195, 210); // 10 Hz for about 20.5 s
        expect(result.detections).to.be.greaterThan(580); // 30 fps, the ball always in view
        const csv = fs.readFileSync(path.join(out, 'position.csv'), 'utf8').trim().split('\n');
        expect(csv[0]).to.equal('timestamp,x,y');
        expect(csv.length).to.be.greaterThan(400);
        expect(fs.readFileSync(path.join(out, 'report.md'), 'utf8')).to.contain('| all sources');
    });

    it('the video source is the most accurate single source', () => {
        const video = row('video source only').vsTruth!.avg;
        for (const n of ['input control only', 'internal position only', 'dead reckoning only']) {
            expect(video, n).to.be.lessThan(row(n).vsTruth!.avg);
        }
        expect(video).to.be.lessThan(1.5); // the calibrated mapping: the blob's jitter (0.8 cm per axis) and the pixels
    });

    it('the paper\'s merge of all sources stays near the best single source (a weighted average passes the other sources\' errors through) and far below the non-video ones', () => {
        const nonVideo = Math.min(...['input control only', 'internal position only', 'dead reckoning only'].map((n) => row(n).vsTruth!.avg));
        const video = row('video source only').vsTruth!.avg;
        // with the calibrated camera the video alone (1.08 cm on this seed) is a little better than the merge (1.11 cm)
        expect(row('all sources').vsTruth!.avg).to.be.within(0.8 * video, 1.2 * video);
        expect(row('all sources').vsTruth!.avg).to.be.lessThan(0.5 * nonVideo);
    });

    it('without video the error grows to the dead-reckoning range', () => {
        const all = row('all sources').vsTruth!.avg;
        const noVideo = row('all sources excl. video').vsTruth!.avg;
        const dr = row('dead reckoning only').vsTruth!.avg;
        expect(noVideo).to.be.greaterThan(1.5 * all);
        expect(noVideo).to.be.within(0.5 * dr, 2 * dr);
    });

    it('with a blind spot the fused track degrades inside it and recovers within 1 s after it', () => {
        for (const side of ['left', 'right'] as const) {
            const r = row(`blind spot ${side}`);
            const blind = BLIND_SPOTS[side];
            const truth = result.truth!;
            const errs = (track: { t: number; x: number; y: number }[], inside: boolean) =>
                truth.filter((p, i) => i % 10 === 0 && inBlindSpot(blind, p) === inside).map((p) => {
                    const q = positionAt(track, p.t);
                    return Math.hypot(q.x - p.x, q.y - p.y);
                });
            const mean = (v: number[]) => v.reduce((a, b) => a + b, 0) / v.length;
            const all = row('all sources').track;
            expect(mean(errs(r.track, true)), `${side}: worse inside`).to.be.greaterThan(mean(errs(all, true)));
            expect(r.recovery!.exits, side).to.be.at.least(1);
            expect(r.recovery!.worst, `${side}: recovery ms`).to.be.at.most(1000);
        }
    });

    it('the state estimator (second table) meets issue 18\'s relations: all sources <= 0.6 x the best single source, without video <= 0.6 x the best non-video source, blind spots <= 5 cm and back within 0.5 s', () => {
        const est = (name: string) => {
            const r = result.estimatorRows.find((x) => x.name === name);
            expect(r, `estimator: ${name}`).to.not.equal(undefined);
            return r!;
        };
        expect(result.estimatorRows.map((r) => r.name)).to.deep.equal(['all sources', 'all sources excl. video', 'blind spot left', 'blind spot right']);
        const nonVideo = ['input control only', 'internal position only', 'dead reckoning only'];
        const bestNonVideo = Math.min(...nonVideo.map((n) => row(n).vsTruth!.avg));
        const best = Math.min(bestNonVideo, row('video source only').vsTruth!.avg);
        expect(est('all sources').vsTruth!.avg, 'all sources').to.be.at.most(0.6 * best);
        expect(est('all sources excl. video').vsTruth!.avg, 'without video').to.be.at.most(0.6 * bestNonVideo);
        for (const side of ['left', 'right'] as const) {
            const e = est(`blind spot ${side}`);
            expect(e.vsTruth!.max, `${side}: max error`).to.be.at.most(5);
            expect(e.vsTruth!.max, `${side}: max error against the merge's`).to.be.lessThan(row(`blind spot ${side}`).vsTruth!.max);
            expect(e.recovery!.exits, side).to.be.at.least(1);
            expect(e.recovery!.worst, `${side}: recovery ms`).to.be.at.most(500);
        }
        expect(fs.readFileSync(path.join(out, 'report.md'), 'utf8')).to.contain('## The state estimator');
    });

    it('maps the blobs onto the plane of the ball\'s centre (calibrated camera) and reports the paper\'s floor-plane mapping beside it', () => {
        expect(result.mapping).to.equal('calibrated');
        expect(row('video source only').mapping).to.equal('calibrated');
        expect(result.estimatorRows[0].mapping).to.equal('calibrated');
        const other = result.otherMapping!;
        expect(other.mapping).to.equal('floor-plane');
        expect(other.rows.map((r) => r.name)).to.deep.equal(['video source only', 'all sources (estimator)']);
        // the floor mapping's parallax: 1-3.7 cm further from the camera than the ball's centre
        const floorVideo = other.rows[0].vsTruth!.avg;
        expect(floorVideo).to.be.within(1.5, 3);
        expect(row('video source only').vsTruth!.avg).to.be.lessThan(0.6 * floorVideo);
        // the estimator cannot remove the floor mapping's bias: it stays near that video's
        expect(other.rows[1].vsTruth!.avg).to.be.greaterThan(est0().vsTruth!.avg);
        const report = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
        expect(report).to.contain('video source only [calibrated]');
        expect(report).to.contain('### The other video mapping (floor-plane)');
        expect(report).to.contain('video source only [floor-plane]');
    });

    it('the same seed gives the same CSV byte for byte', async () => {
        const again = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-demo-'));
        try {
            await runDemo({ seed: 7, duration: 20000, out: again, plots: false, variants: false, estimator: false, video: await videoSetup('sim', 7) });
            expect(fs.readFileSync(path.join(again, 'position.csv'))).to.deep.equal(fs.readFileSync(path.join(out, 'position.csv')));
        } finally {
            fs.rmSync(again, { recursive: true, force: true });
        }
    });

    it('rejects unknown flags and bad values with a one-line usage error', () => {
        expect(() => parseArgs(['--frobnicate'])).to.throw(UsageError, /unknown option "--frobnicate"/);
        expect(() => parseArgs(['--sphero', 'usb'])).to.throw(UsageError, /--sphero takes sim, ble or serial:PATH/);
        expect(() => parseArgs(['--duration', '-3'])).to.throw(UsageError, /positive number of seconds/);
        expect(parseArgs(['--seed', '3', '--no-plots', '--sphero', 'serial:/dev/ttyS9'])).to.include({ seed: 3, plots: false, sphero: 'serial:/dev/ttyS9' });
        expect(parseArgs(['--no-estimator'])).to.include({ estimator: false });
        expect(parseArgs(['--floor-plane'])).to.include({ floorPlane: true });
    });
});

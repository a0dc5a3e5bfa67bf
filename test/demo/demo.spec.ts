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
        expect(video).to.be.lessThan(3); // the camera sees the ball's centre 2.1 cm up: a systematic error of 1-3 cm
    });

    it('the fusion of all sources is at least as close to the ground truth as the best single source', () => {
        const best = Math.min(...['input control only', 'internal position only', 'dead reckoning only', 'video source only'].map((n) => row(n).vsTruth!.avg));
        expect(row('all sources').vsTruth!.avg).to.be.at.most(best);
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

    it('the state estimator (second table): closer to the truth than the best single source, and far better in the blind spots', () => {
        const est = (name: string) => {
            const r = result.estimatorRows.find((x) => x.name === name);
            expect(r, `estimator: ${name}`).to.not.equal(undefined);
            return r!;
        };
        expect(result.estimatorRows.map((r) => r.name)).to.deep.equal(['all sources', 'all sources excl. video', 'blind spot left', 'blind spot right']);
        const singles = ['input control only', 'internal position only', 'dead reckoning only', 'video source only'];
        const best = Math.min(...singles.map((n) => row(n).vsTruth!.avg));
        expect(est('all sources').vsTruth!.avg).to.be.lessThan(best);
        for (const side of ['left', 'right'] as const) {
            const e = est(`blind spot ${side}`);
            // the merge's worst error in a blind spot is about 10 cm; the estimator's stays under 0.8 of it
            expect(e.vsTruth!.max, `${side}: max error`).to.be.lessThan(0.8 * row(`blind spot ${side}`).vsTruth!.max);
            expect(e.recovery!.exits, side).to.be.at.least(1);
            expect(e.recovery!.worst, `${side}: recovery ms`).to.be.at.most(500);
        }
        expect(fs.readFileSync(path.join(out, 'report.md'), 'utf8')).to.contain('## The state estimator');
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
    });
});

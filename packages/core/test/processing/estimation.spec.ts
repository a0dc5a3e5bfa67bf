import { expect } from 'chai';
import {
    DataFrame,
    DataObject,
    Absolute2DPosition,
    Absolute3DPosition,
    LinearVelocity,
    AngularVelocity,
    Orientation,
    AngleUnit,
    LengthUnit,
    ModelBuilder,
    CallbackSinkNode,
    VirtualTimeService,
    StateEstimationNode,
    StateEstimationOptions,
    MotionModel2D,
    MotionModel3D,
    MotionModel,
    InvalidValueError,
    UnknownSourceError,
    DataSerializer,
    NodeData,
    NodeDataService,
    Accuracy1D,
} from '../../src';
import { Estimator, estimator } from './helpers';

interface Meas {
    source: string;
    t: number;
    x?: number;
    y?: number;
    accuracy?: number;
    yaw?: number;
    vx?: number;
    vy?: number;
    vyaw?: number;
    /** Applied after setPosition, to smuggle in what the data model refuses (NaN, a negative accuracy). */
    mutate?: (p: Absolute2DPosition) => void;
}

function frame(m: Meas, uid = 'obj'): DataFrame {
    const o = new DataObject(uid);
    const p = new Absolute2DPosition(m.x ?? 0, m.y ?? 0);
    p.timestamp = m.t;
    p.accuracy = m.accuracy ?? 0.1;
    if (m.yaw !== undefined) p.orientation = Orientation.fromEuler({ yaw: m.yaw, unit: AngleUnit.RADIAN });
    p.velocity.linear = new LinearVelocity(m.vx ?? 0, m.vy ?? 0, 0);
    p.velocity.angular = new AngularVelocity(0, 0, m.vyaw ?? 0);
    o.setPosition(p);
    m.mutate?.(o.position as Absolute2DPosition);
    const f = new DataFrame(o);
    f.createdTimestamp = m.t;
    return f;
}

interface Run extends Estimator {
    /** What each push was rejected with. */
    errors: unknown[];
}

/** An estimator with inlets named `sources` (see helpers' estimator); push the measurements in the order given. */
async function run(options: StateEstimationOptions, measurements: Meas[], sources = ['a', 'b']): Promise<Run> {
    const r: Run = { ...(await estimator(options, sources)), errors: [] };
    for (const m of measurements) await r.push(m.source, frame(m)).catch((e: unknown) => void r.errors.push(e));
    return r;
}

/** A seeded generator of standard normal numbers (mulberry32 + Box-Muller). */
function gaussian(seed: number): () => number {
    let a = seed >>> 0;
    const uniform = () => {
        a = (a + 0x6d2b79f5) >>> 0;
        let t = a;
        t = Math.imul(t ^ (t >>> 15), t | 1);
        t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
        return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
    };
    return () => Math.sqrt(-2 * Math.log(1 - uniform())) * Math.cos(2 * Math.PI * uniform());
}

/**
 * The corrected steady-state covariance of the 1D constant-velocity model (F = [[1, T], [0, 1]],
 * H = [1, 0], Q = diag(qx, qv) T, measurement variance r): the prediction's [[a, b], [b, c]]
 * solves b^2 = qv T s, c = a b / (s T) + qv T, a^2 = T b (2 r + a) + qx T s with s = a + r
 * (a by bisection), and the correction gives xx = a r / s, xv = b r / s, vv = c - b^2 / s.
 */
function riccati1D(T: number, r: number, qx: number, qv: number): { xx: number; xv: number; vv: number } {
    const b = (a: number) => Math.sqrt(qv * T * (a + r));
    const f = (a: number) => a * a - T * b(a) * (2 * r + a) - qx * T * (a + r);
    let lo = 0,
        hi = 10;
    for (let i = 0; i < 200; i++) {
        const mid = (lo + hi) / 2;
        if (f(mid) > 0) hi = mid;
        else lo = mid;
    }
    const a = (lo + hi) / 2;
    const s = a + r;
    const c = (a * b(a)) / (s * T) + qv * T;
    return { xx: (a * r) / s, xv: (b(a) * r) / s, vv: c - (b(a) * b(a)) / s };
}

const xy = (source: string, t: number, x: number, y: number, accuracy = 0.1): Meas => ({ source, t, x, y, accuracy });

describe('StateEstimationNode', () => {
    it('converges to the discrete algebraic Riccati solution of the 1D constant-velocity model (to 1e-9)', async () => {
        const T = 0.1; // s between measurements
        const r = 0.1 * 0.1; // measurement variance, m^2
        const qx = 0.01; // process noise of x, m^2/s
        const qv = 0.1; // process noise of vx, (m/s)^2/s
        const expected = riccati1D(T, r, qx, qv);

        const measurements: Meas[] = [];
        const noise = gaussian(7);
        for (let i = 0; i < 600; i++) measurements.push({ source: 'a', t: i * 100, x: 0.1 * noise(), y: 0, accuracy: 0.1 });
        const { node, model } = await run(
            { model: new MotionModel2D({ processNoise: { x: qx, vx: qv } }), inputs: [{ source: 'a', measure: ['x'] }] },
            measurements,
        );
        const st = (await node.getState('obj'))!;
        const ix = node.motionModel.indexOf('x');
        const iv = node.motionModel.indexOf('vx');
        expect(st.covariance[ix][ix]).to.be.closeTo(expected.xx, 1e-9);
        expect(st.covariance[ix][iv]).to.be.closeTo(expected.xv, 1e-9);
        expect(st.covariance[iv][iv]).to.be.closeTo(expected.vv, 1e-9);
        // the numbers themselves: a = 0.0054..., so the steady-state sigma of x is ~5.9 cm
        expect(Math.sqrt(expected.xx)).to.be.within(0.04, 0.08);
        await model.destroy();
    });

    it('tracks a constant-velocity target measured without noise exactly, along a heading (to 1e-12)', async () => {
        const heading = Math.PI / 6;
        const speed = 0.5;
        const truth = (t: number) => ({ x: 1 + speed * Math.cos(heading) * t, y: -2 + speed * Math.sin(heading) * t });
        const ms: Meas[] = [];
        for (let i = 0; i <= 50; i++) {
            const t = i * 0.04;
            ms.push({ source: 'a', t: i * 40, ...truth(t), accuracy: 0.01, yaw: heading, vx: speed, vy: 0 });
        }
        const { out, model } = await run(
            { inputs: [{ source: 'a', measure: ['x', 'y', 'yaw', 'vx', 'vy'], noise: { yaw: 0.01, vx: 0.01, vy: 0.01 } }] },
            ms,
        );
        expect(out.length).to.equal(51);
        out.forEach((f, i) => {
            const p = f.source!.position as Absolute2DPosition;
            const tr = truth(i * 0.04);
            expect(Math.abs(p.x - tr.x), `x at step ${i}`).to.be.lessThan(1e-12);
            expect(Math.abs(p.y - tr.y), `y at step ${i}`).to.be.lessThan(1e-12);
            expect(p.velocity.linear.x).to.be.closeTo(speed, 1e-12);
            expect(p.orientation!.toYawPitchRoll(AngleUnit.RADIAN).yaw).to.be.closeTo(heading, 1e-12);
            expect(p.timestamp).to.equal(i * 40);
        });
        await model.destroy();
    });

    /** Two sources with seeded noise, one every 100 ms alternating, on a target moving at 0.5 m/s along x. */
    function twoSources(seed: number): Meas[] {
        const n = gaussian(seed);
        const ms: Meas[] = [];
        for (let i = 0; i < 20; i++) {
            const t = i * 100;
            const a = i % 2 === 0;
            const sigma = a ? 0.05 : 0.2;
            ms.push(xy(a ? 'a' : 'b', t, 0.5 * (t / 1000) + sigma * n(), sigma * n(), sigma));
        }
        return ms;
    }
    const twoInputs = (historyLength = 1): StateEstimationOptions => ({
        historyLength,
        inputs: [
            { source: 'a', measure: ['x', 'y'] },
            { source: 'b', measure: ['x', 'y'] },
        ],
    });

    it('gives the same state for a late measurement within the history as for in-order arrival (to 1e-12)', async () => {
        const inOrder = twoSources(3);
        // the measurement at 1200 ms arrives after the one at 1500 ms
        const late = inOrder.filter((m) => m.t !== 1200);
        late.splice(
            late.findIndex((m) => m.t === 1500) + 1,
            0,
            inOrder.find((m) => m.t === 1200)!,
        );
        expect(late.map((m) => m.t).slice(11, 16)).to.deep.equal([1100, 1300, 1400, 1500, 1200]);
        const r1 = await run(twoInputs(), inOrder);
        const r2 = await run(twoInputs(), late);
        const s1 = (await r1.node.getState('obj'))!;
        const s2 = (await r2.node.getState('obj'))!;
        expect(r2.node.reordered).to.equal(1);
        expect(r2.drops).to.deep.equal([]);
        expect(s2.t).to.equal(s1.t);
        for (const k of Object.keys(s1.state)) expect(Math.abs(s2.state[k] - s1.state[k]), k).to.be.lessThan(1e-12);
        for (let i = 0; i < s1.covariance.length; i++)
            for (let j = 0; j < s1.covariance.length; j++)
                expect(Math.abs(s2.covariance[i][j] - s1.covariance[i][j])).to.be.lessThan(1e-12);
        // the late frame's output is the re-computed state at the newest time, 1900 ms at the end
        expect(s1.t).to.equal(1900);
        // and it did change something: without the late measurement the state differs
        const r3 = await run(
            twoInputs(),
            inOrder.filter((m) => m.t !== 1200),
        );
        const s3 = (await r3.node.getState('obj'))!;
        expect(Math.abs(s3.state.x - s1.state.x)).to.be.greaterThan(1e-6);
        // a history of 0.2 s is too short for a measurement 0.3 s late: dropped with a drop event and a warning
        const r4 = await run(twoInputs(0.2), late);
        expect(r4.drops.map((d) => [d.reason, d.timestamp])).to.deep.equal([['too-old', 1200]]);
        expect(r4.warnings.length).to.equal(1);
        expect(r4.node.dropped).to.equal(1);
        const s4 = (await r4.node.getState('obj'))!;
        for (const k of Object.keys(s3.state)) expect(s4.state[k]).to.equal(s3.state[k]);
        for (const r of [r1, r2, r3, r4]) await r.model.destroy();
    });

    it('a late measurement re-applies the later ones with their own rejection threshold: the same state as in-order arrival', async () => {
        // b at 500 ms pulls the object to x = -5; then a at 1000 ms (x = 1, threshold 3 sigma) is
        // rejected. Arriving after a, b makes a be re-applied: its threshold must still be 3, not
        // lost on the way through the history (then a would be fused and x pulled towards 1)
        const options: StateEstimationOptions = {
            inputs: [
                { source: 'a', measure: ['x', 'y'], rejectionThreshold: 3 },
                { source: 'b', measure: ['x', 'y'] },
            ],
        };
        const before = [xy('a', 0, 0, 0, 0.1), xy('a', 100, 0, 0, 0.1)];
        const b = xy('b', 500, -5, 0, 0.01);
        const a = xy('a', 1000, 1, 0, 0.1);
        const r1 = await run(options, [...before, b, a]);
        const r2 = await run(options, [...before, a, b]);
        expect(r2.node.reordered).to.equal(1);
        const s1 = (await r1.node.getState('obj'))!;
        const s2 = (await r2.node.getState('obj'))!;
        expect(r1.drops.map((d) => [d.reason, d.timestamp])).to.deep.equal([['rejected', 1000]]); // in order, a is rejected
        expect(r2.drops).to.deep.equal([]); // out of order it was fused first
        for (const k of Object.keys(s1.state)) expect(Math.abs(s2.state[k] - s1.state[k]), k).to.be.lessThan(1e-12);
        for (const r of [r1, r2]) await r.model.destroy();
    });

    it('rejects and counts a measurement 10 sigma off, and accepts one 2 sigma off', async () => {
        const ms: Meas[] = [];
        for (let i = 0; i < 30; i++) ms.push(xy('a', i * 100, 0, 0, 0.1));
        const options: StateEstimationOptions = {
            model: new MotionModel2D({ processNoise: { x: 0.001, y: 0.001, vx: 0.001, vy: 0.001 } }),
            inputs: [{ source: 'a', measure: ['x', 'y'], rejectionThreshold: 5 }],
        };
        const base = await run(options, ms);
        const st = (await base.node.getState('obj'))!;
        // innovation variance of x for a measurement 100 ms later: predicted P_xx + r
        const n = base.node.motionModel;
        const ix = n.indexOf('x'),
            iv = n.indexOf('vx');
        const P = st.covariance;
        const Sxx = P[ix][ix] + 2 * 0.1 * P[ix][iv] + 0.01 * P[iv][iv] + 0.001 * 0.1 + 0.01;
        const sigma = Math.sqrt(Sxx);
        const off = await run(options, [
            ...ms,
            xy('a', 3000, st.state.x + 10 * sigma, 0, 0.1),
            xy('a', 3100, st.state.x + 2 * sigma, 0, 0.1),
        ]);
        expect(off.node.rejected).to.equal(1);
        expect(off.drops.map((d) => [d.reason, d.timestamp])).to.deep.equal([['rejected', 3000]]);
        // after the rejection only the prediction: x did not move towards the outlier
        const outX = off.out.map((f) => (f.source!.position as Absolute2DPosition).x);
        expect(Math.abs(outX[30] - st.state.x)).to.be.lessThan(1e-9);
        // the 2 sigma one is used: the estimate moves towards it (by the gain, P_xx / S of 2 sigma)
        expect(off.node.rejected).to.equal(1);
        expect(outX[31] - st.state.x).to.be.within(0.01, 2 * sigma);
        await base.model.destroy();
        await off.model.destroy();
    });

    it('in differential mode, a source with a constant 1 m bias does not move the estimate', async () => {
        const ms: Meas[] = [];
        for (let i = 0; i < 40; i++) {
            ms.push(xy('a', i * 100, 0, 0, 0.1)); // unbiased absolute source
            ms.push(xy('b', i * 100 + 50, 1, 0, 0.05)); // more precise, but 1 m off
        }
        const inputs = (differential: boolean): StateEstimationOptions => ({
            inputs: [
                { source: 'a', measure: ['x', 'y'] },
                { source: 'b', measure: ['x', 'y'], differential },
            ],
        });
        const diff = await run(inputs(true), ms);
        const abs = await run(inputs(false), ms);
        const xs = diff.out.map((f) => (f.source!.position as Absolute2DPosition).x);
        expect(xs.length).to.equal(80);
        for (const x of xs) expect(Math.abs(x)).to.be.lessThan(1e-12);
        // used as an absolute source, it pulls the estimate most of the way to its bias
        const last = abs.out[abs.out.length - 1].source!.position as Absolute2DPosition;
        expect(last.x).to.be.greaterThan(0.5);
        await diff.model.destroy();
        await abs.model.destroy();
    });

    it('starts unmeasured variables at initialState, and applies every input that matches a source', async () => {
        // a velocity-only source: the position comes from the known start
        const v = await run(
            {
                initialState: { x: 2, y: -1 },
                initialCovariance: { x: 1e-6, y: 1e-6 },
                model: new MotionModel2D({ processNoise: { x: 0, y: 0 } }),
                inputs: [{ source: 'a', measure: ['vx', 'vy'], noise: { vx: 1e-6, vy: 1e-6 } }],
            },
            [
                { source: 'a', t: 0, vx: 1 },
                { source: 'a', t: 1000, vx: 1 },
            ],
        );
        const p = v.out[1].source!.position as Absolute2DPosition;
        expect(p.x).to.be.closeTo(3, 1e-9);
        expect(p.y).to.be.closeTo(-1, 1e-12);
        // one source, two inputs: its position differentially, its yaw absolutely
        const two = await run(
            {
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['x', 'y'], differential: true, noise: { x: 0.001, y: 0.001 } },
                    { source: 'b', measure: ['yaw'], noise: { yaw: 0.001 } },
                ],
            },
            [xy('a', 0, 0, 0), { ...xy('b', 100, 5, 5), yaw: 0 }, { ...xy('b', 200, 5.1, 5), yaw: 0.5 }],
        );
        const st = (await two.node.getState('obj'))!;
        expect(st.state.yaw).to.be.within(0.45, 0.5);
        // 0.1 m in 0.1 s along x, converted with the yaw before this frame's yaw (inputs apply in order)
        expect(st.state.vx).to.be.within(0.5, 1.01);
        expect(Math.abs(st.state.vy)).to.be.lessThan(0.05);
        for (const r of [v, two]) await r.model.destroy();
    });

    it('a control input drives the predicted velocity toward the command: v = u + (v0 - u) exp(-dt / tau), with its process noise (to 1e-12)', async () => {
        const q = 0.02; // the model's vx process noise, (m/s)^2 per s
        const qc = 0.3; // the control's
        const r = await run(
            {
                initialCovariance: { vx: 0.01 },
                model: new MotionModel2D({ processNoise: { vx: q } }),
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['vx'], time: 'frame', control: { timeConstant: 0.5, processNoise: { vx: qc } } },
                ],
            },
            [xy('a', 0, 1, 2), { source: 'b', t: 0, vx: 1 }, { source: 'b', t: 200, vx: 1 }],
        );
        const s = (await r.node.getState('obj'))!;
        const e = Math.exp(-0.2 / 0.5);
        expect(s.t).to.equal(200);
        expect(Math.abs(s.state.vx - (1 - e))).to.be.lessThan(1e-12);
        // the position moves with the step's mean velocity: half of the law's step before the
        // motion model's transition (1 - exp(-0.1 / 0.5)), half after it
        expect(Math.abs(s.state.x - (1 + 0.2 * (1 - Math.exp(-0.1 / 0.5))))).to.be.lessThan(1e-12);
        // P_vx = e^2 P0 + (q + qc) dt
        expect(Math.abs(s.covariance[3][3] - (e * e * 0.01 + (q + qc) * 0.2))).to.be.lessThan(1e-12);
        // with an acceleration limit of 1 m/s^2 the step is 0.2 m/s (the first-order step, 0.33, is limited); Jacobian 1
        const lim = await run(
            {
                initialCovariance: { vx: 0.01 },
                model: new MotionModel2D({ processNoise: { vx: q } }),
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['vx'], time: 'frame', control: { timeConstant: 0.5, accelerationLimit: 1 } },
                ],
            },
            [xy('a', 0, 1, 2), { source: 'b', t: 0, vx: 1 }, { source: 'b', t: 200, vx: 1 }],
        );
        const l = (await lim.node.getState('obj'))!;
        expect(Math.abs(l.state.vx - 0.2)).to.be.lessThan(1e-12);
        // a constant acceleration of 1 m/s^2 over 0.2 s moves the position by a dt^2 / 2 = 0.02 m
        expect(Math.abs(l.state.x - 1.02)).to.be.lessThan(1e-12);
        expect(Math.abs(l.covariance[3][3] - (0.01 + q * 0.2))).to.be.lessThan(1e-12);
        expect(() => new StateEstimationNode({ inputs: [{ source: 'b', measure: ['x'], control: { timeConstant: 1 } }] })).to.throw(
            InvalidValueError,
            'cannot be commanded',
        );
        expect(() => new StateEstimationNode({ inputs: [{ source: 'b', measure: ['vx'], control: { timeConstant: 0 } }] })).to.throw(
            InvalidValueError,
            'timeConstant',
        );
        for (const x of [r, lim]) await x.model.destroy();
    });

    it('a re-predicted interval uses the command that was in force over it, not the newest one (to 1e-12)', async () => {
        // vx commanded to 1 m/s at 0 and to 0 at 1000; a late yaw measurement at 500 re-predicts
        // from the position at 0: over [0, 500] under the command of 0 (v = 1 - exp(-dt / tau))
        const r = await run(
            {
                initialCovariance: { vx: 0.01 },
                model: new MotionModel2D({ processNoise: { vx: 0.02 } }),
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['vx'], time: 'frame', control: { timeConstant: 0.5 } },
                    { source: 'c', measure: ['yaw'], noise: { yaw: 0.01 } },
                ],
            },
            [xy('a', 0, 1, 2), { source: 'b', t: 0, vx: 1 }, { source: 'b', t: 1000, vx: 0 }, { source: 'c', t: 500, yaw: 0 }],
            ['a', 'b', 'c'],
        );
        const s = (await r.node.getState('obj'))!;
        expect(s.t).to.equal(500);
        expect(Math.abs(s.state.vx - (1 - Math.exp(-1)))).to.be.lessThan(1e-12);
        // one step of 0.5 s: the position moves with the velocity after the first half step
        expect(Math.abs(s.state.x - (1 + 0.5 * (1 - Math.exp(-0.5))))).to.be.lessThan(1e-12);
        expect(r.node.reordered).to.equal(1);
        await r.model.destroy();
    });

    it('a commanded yaw is a set point: the yaw rate turns the yaw toward it at most at the limit, then with the time constant (to 1e-12)', async () => {
        const tau = 0.05;
        const limit = Math.PI; // rad/s
        const q = 1e-4; // the model's yaw process noise, rad^2 per s
        const r = await run(
            {
                initialState: { vx: 1 },
                initialCovariance: { yaw: 1e-4, vyaw: 0.01 },
                model: new MotionModel2D({ processNoise: { x: 0, y: 0, yaw: q, vx: 0, vy: 0, vyaw: 1 }, midpoint: true }),
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['yaw'], time: 'frame', control: { timeConstant: tau, accelerationLimit: limit } },
                ],
            },
            [xy('a', 0, 0, 0), { source: 'b', t: 0, yaw: Math.PI / 2 }, { source: 'b', t: 200, yaw: Math.PI / 2 }],
        );
        // 0.2 s at the limit: the yaw turns by 0.2 pi at pi rad/s, on the arc of the midpoint yaw
        const s = (await r.node.getState('obj'))!;
        expect(Math.abs(s.state.yaw - 0.2 * Math.PI)).to.be.lessThan(1e-12);
        expect(Math.abs(s.state.vyaw - Math.PI)).to.be.lessThan(1e-12);
        expect(Math.abs(s.state.x - 0.2 * Math.cos(0.1 * Math.PI))).to.be.lessThan(1e-12);
        expect(Math.abs(s.state.y - 0.2 * Math.sin(0.1 * Math.PI))).to.be.lessThan(1e-12);
        // the rate is the law's, not a state of its own: the yaw's variance only grows by its process noise
        expect(Math.abs(s.covariance[2][2] - (1e-4 + q * 0.2))).to.be.lessThan(1e-12);
        // closer than the limit allows in a step: the first-order law, d = (u - yaw) (1 - exp(-dt / tau))
        const near = await run(
            {
                initialCovariance: { yaw: 1e-4 },
                model: new MotionModel2D({ processNoise: { yaw: q } }),
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['yaw'], time: 'frame', control: { timeConstant: tau, accelerationLimit: limit } },
                ],
            },
            [xy('a', 0, 0, 0), { source: 'b', t: 0, yaw: 0.1 }, { source: 'b', t: 100, yaw: 0.1 }],
        );
        const n = (await near.node.getState('obj'))!;
        const e = Math.exp(-0.1 / tau);
        expect(Math.abs(n.state.yaw - 0.1 * (1 - e))).to.be.lessThan(1e-12);
        expect(Math.abs(n.state.vyaw - (0.1 * (1 - e)) / 0.1)).to.be.lessThan(1e-12);
        expect(Math.abs(n.covariance[2][2] - (e * e * 1e-4 + q * 0.1))).to.be.lessThan(1e-12);
        // the shortest way round: from 0 to -3 rad turns clockwise
        const cw = await run(
            {
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['yaw'], time: 'frame', control: { timeConstant: tau, accelerationLimit: limit } },
                ],
            },
            [xy('a', 0, 0, 0), { source: 'b', t: 0, yaw: -3 }, { source: 'b', t: 100, yaw: -3 }],
        );
        expect(Math.abs((await cw.node.getState('obj'))!.state.yaw + 0.1 * Math.PI)).to.be.lessThan(1e-12);
        expect(
            () =>
                new StateEstimationNode({
                    model: new MotionModel2D(),
                    inputs: [{ source: 'b', measure: ['pitch'], control: { timeConstant: 1 } }],
                }),
        ).to.throw(InvalidValueError, 'is not held by the motion model');
        for (const x of [r, near, cw]) await x.model.destroy();
    });

    it('in differential mode, tracks a constant velocity without lagging by an interval', async () => {
        // only a differential source, started at the known position: its displacement over each
        // interval is fused at the start of the interval, so the position follows it exactly
        const heading = Math.PI / 3;
        const truth = (t: number) => ({ x: 0.4 * Math.cos(heading) * t, y: 0.4 * Math.sin(heading) * t });
        const ms: Meas[] = [];
        for (let i = 0; i <= 20; i++) ms.push({ source: 'a', t: i * 100, ...truth(i * 0.1), accuracy: 0.001 });
        const r = await run(
            {
                initialState: { x: 0, y: 0, yaw: 0.3 },
                initialCovariance: { x: 1e-6, y: 1e-6 },
                model: new MotionModel2D({ processNoise: { x: 0, y: 0, yaw: 0, vx: 0, vy: 0, vyaw: 0 } }),
                inputs: [{ source: 'a', measure: ['x', 'y'], differential: true }],
            },
            ms,
        );
        expect(r.out.length).to.equal(21);
        for (let i = 1; i <= 20; i++) {
            const p = r.out[i].source!.position as Absolute2DPosition;
            const tr = truth(i * 0.1);
            expect(p.timestamp).to.equal(i * 100);
            expect(Math.hypot(p.x - tr.x, p.y - tr.y), `step ${i}`).to.be.lessThan(1e-9);
        }
        // the body-frame velocity is the world velocity seen from the estimated yaw (0.3 rad)
        const st = (await r.node.getState('obj'))!;
        expect(st.state.vx).to.be.closeTo(0.4 * Math.cos(heading - 0.3), 1e-9);
        expect(st.state.vy).to.be.closeTo(0.4 * Math.sin(heading - 0.3), 1e-9);
        expect(r.node.reordered).to.equal(0); // inserting at the interval's start is not a late measurement
        await r.model.destroy();
    });

    it('outputs predictions at a rate between measurements, without changing the state', async () => {
        const { node, model, time, out, push } = await estimator({
            predictionInterval: 100,
            model: new MotionModel2D({ processNoise: { x: 0, y: 0, vx: 0, vy: 0 } }),
            inputs: [{ source: 'a', measure: ['x', 'y', 'vx', 'vy'], noise: { vx: 0.001, vy: 0.001 } }],
        });
        for (let i = 0; i <= 10; i++) await push('a', frame({ source: 'a', t: i * 100, x: i * 0.1, y: 0, accuracy: 0.001, vx: 1 }));
        const measured = out.length;
        await time.advance(300);
        expect(out.length).to.equal(measured + 3);
        const last = out[out.length - 1].source!.position as Absolute2DPosition;
        expect(last.timestamp).to.equal(1300);
        expect(last.x).to.be.closeTo(1.3, 1e-9);
        expect(last.accuracy.valueOf()).to.be.greaterThan((out[measured - 1].source!.position as Absolute2DPosition).accuracy.valueOf());
        expect((await node.getState('obj'))!.t).to.equal(1000); // the predictions are not stored
        await model.destroy();
        expect(() => new StateEstimationNode({ predictionInterval: 0, inputs: [{ source: 'a', measure: ['x'] }] })).to.throw(
            InvalidValueError,
            'predictionInterval',
        );
    });

    it("gives a tracked object that arrives without a position the prediction to the frame's time", async () => {
        const time = new VirtualTimeService();
        const out: DataFrame[] = [];
        const node = new StateEstimationNode({
            model: new MotionModel2D({ processNoise: { x: 0, y: 0, vx: 0, vy: 0 } }),
            inputs: [{ source: () => true, measure: ['x', 'y', 'vx', 'vy'], noise: { vx: 0.001, vy: 0.001 } }],
        });
        const model = await ModelBuilder.create()
            .addService(time)
            .from()
            .via(node)
            .to(new CallbackSinkNode((f) => void out.push(f as DataFrame)))
            .build();
        await model.push(frame({ source: 'a', t: 0, x: 1, y: 2, accuracy: 0.01, vx: 0.5 }));
        const bare = new DataFrame(new DataObject('obj'));
        bare.createdTimestamp = 2000;
        await model.push(bare);
        const unknown = new DataFrame(new DataObject('other'));
        await model.push(unknown);
        const p = out[1].source!.position as Absolute2DPosition;
        expect(p.x).to.be.closeTo(2, 1e-9);
        expect(p.y).to.be.closeTo(2, 1e-9);
        expect(p.timestamp).to.equal(2000);
        expect((p.accuracy as any).x).to.be.greaterThan(0.01); // the prediction's uncertainty
        expect(out[2].source!.position).to.equal(undefined);
        expect((await node.getState('obj'))!.t).to.equal(0); // not stored
        await model.destroy();
    });

    it('gives byte-identical output for the same input on virtual time', async () => {
        const ms = twoSources(11);
        const late = [...ms.slice(0, 5), ms[6], ms[5], ...ms.slice(7)];
        const serialise = async () => {
            const r = await run(twoInputs(), late);
            await r.model.destroy();
            return r.out.map((f) => JSON.stringify(DataSerializer.serialize(f.source!.position)));
        };
        const first = await serialise();
        const second = await serialise();
        expect(first.length).to.equal(20);
        expect(second).to.deep.equal(first);
        expect(first[19]).to.not.equal(JSON.stringify(DataSerializer.serialize(frame(late[19]).source!.position)));
    });

    it('writes position, orientation, velocity and an accuracy from the covariance; keeps its state in the NodeDataService', async () => {
        const ms: Meas[] = [];
        for (let i = 0; i < 10; i++) ms.push(xy('a', i * 100, 0.1 * i, 0, 0.1));
        const r = await run({ inputs: [{ source: 'a', measure: ['x', 'y'] }] }, ms);
        const { out, node, model } = r;
        const p = out[9].source!.position as Absolute2DPosition;
        const st = (await node.getState('obj'))!;
        expect(p.x).to.equal(st.state.x);
        expect(p.velocity.linear.x).to.equal(st.state.vx);
        expect(p.velocity.linear.x).to.be.within(0.5, 1.5);
        expect((p.accuracy as any).x).to.be.closeTo(Math.sqrt(st.covariance[0][0]), 1e-15);
        expect((p.accuracy as any).x).to.be.lessThan(0.1);
        const stored = await r.stored();
        expect(stored.x).to.deep.equal(Object.values(st.state));
        // plain numbers only (no Infinity, no typed arrays): a JSON-storing driver keeps it exactly
        expect(JSON.parse(JSON.stringify(stored))).to.deep.equal(stored);
        expect(await node.getHistoryDepth('obj')).to.equal(10); // 0..900 ms, all within the default 1 s
        await model.destroy();
    });

    it('converts centimetre positions and accuracies to metres and writes back in the position unit', async () => {
        const time = new VirtualTimeService();
        const out: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .addService(time)
            .from('a')
            .estimate({ inputs: [{ source: 'a', measure: ['x', 'y'] }] })
            .to(new CallbackSinkNode((f) => void out.push(f as DataFrame)))
            .build();
        const o = new DataObject('obj');
        const p = new Absolute2DPosition(150, 20, LengthUnit.CENTIMETER);
        p.timestamp = 0;
        p.accuracy = 5;
        o.setPosition(p);
        await model.findNodeByName('a')!.push(new DataFrame(o));
        const q = out[0].source!.position as Absolute2DPosition;
        expect(q.unit).to.equal(LengthUnit.CENTIMETER);
        expect(q.x).to.be.closeTo(150, 1e-9);
        expect((q.accuracy as any).x).to.be.closeTo(5, 1e-9);
        await model.destroy();
    });

    describe('unscented filter (filter: ukf)', () => {
        /** A linear 1D constant-velocity model: the unscented and the extended filter must agree on it exactly. */
        class ConstantVelocity1D extends MotionModel {
            constructor(qx: number, qv: number) {
                super(['x', 'vx'], { processNoise: { x: qx, vx: qv } });
            }
            public transition(x: readonly number[], dt: number): number[] {
                return [x[0] + x[1] * dt, x[1]];
            }
        }

        it('on a linear model it is the Kalman filter: the same Riccati steady state (to 1e-9) and the same estimates as the extended filter (to 1e-8)', async () => {
            const T = 0.1;
            const r = 0.01;
            const qx = 0.01;
            const qv = 0.1;
            const expected = riccati1D(T, r, qx, qv);
            const noise = gaussian(11);
            const measurements: Meas[] = [];
            for (let i = 0; i < 600; i++)
                measurements.push({ source: 'a', t: i * 100, x: 0.3 * i * T + 0.1 * noise(), y: 0, accuracy: 0.1 });
            const runs = await Promise.all(
                (['ekf', 'ukf'] as const).map((filter) =>
                    run({ model: new ConstantVelocity1D(qx, qv), filter, inputs: [{ source: 'a', measure: ['x'] }] }, measurements),
                ),
            );
            const [ekf, ukf] = await Promise.all(runs.map((r) => r.node.getState('obj')));
            expect(ukf!.covariance[0][0]).to.be.closeTo(expected.xx, 1e-9);
            expect(ukf!.covariance[0][1]).to.be.closeTo(expected.xv, 1e-9);
            expect(ukf!.covariance[1][1]).to.be.closeTo(expected.vv, 1e-9);
            // every output of the two filters, not only the last: the same to rounding (the sigma
            // points lie 1e-3 standard deviations from a mean of up to 18 m, which costs digits)
            expect(runs[1].out.length).to.equal(600);
            let dx = 0;
            let dv = 0;
            runs[1].out.forEach((o, i) => {
                const pu = o.source.getPosition() as Absolute2DPosition;
                const pe = runs[0].out[i].source.getPosition() as Absolute2DPosition;
                dx = Math.max(dx, Math.abs(pu.x - pe.x));
                dv = Math.max(dv, Math.abs(pu.velocity.linear!.x - pe.velocity.linear!.x));
            });
            expect(dx).to.be.below(1e-8);
            expect(dv).to.be.below(1e-8);
            expect(ukf!.state.x).to.be.closeTo(ekf!.state.x, 1e-8);
            await Promise.all(runs.map((r) => r.model.destroy()));
        });

        it('through a nonlinear motion the mean is right to second order: heading sd 0.5 rad, 1 m/s for 1 s gives x = 1 - 0.5^2/2 (the EKF says 1)', async () => {
            // yaw ~ N(0, 0.25), vx = 1 m/s exactly: the true E[x] after 1 s is E[cos yaw] = exp(-0.125) = 0.8825,
            // its second-order value 1 - 0.125 = 0.875 and variance 0.25^2 / 2 = 0.03125; the EKF linearises
            // cos at 0 (x = 1, no variance from the heading)
            const sigma2 = 0.25;
            const quiet = { x: 0, y: 0, yaw: 0, vx: 0, vy: 0, vyaw: 0 };
            const result = await Promise.all(
                (['ekf', 'ukf'] as const).map(async (filter) => {
                    const { node, model } = await run(
                        {
                            model: new MotionModel2D({ processNoise: quiet }),
                            filter,
                            inputs: [{ source: 'a', measure: ['vyaw'], noise: { vyaw: 1e-6 } }],
                            initialState: { vx: 1 },
                            initialCovariance: { x: 1e-12, y: 1e-12, yaw: sigma2, vx: 1e-12, vy: 1e-12 },
                        },
                        // a yaw-rate measurement at 0 and 1 s: it says nothing about x
                        [
                            { source: 'a', t: 0, vyaw: 0 },
                            { source: 'a', t: 1000, vyaw: 0 },
                        ],
                    );
                    const st = (await node.getState('obj'))!;
                    await model.destroy();
                    return st;
                }),
            );
            const [ekf, ukf] = result;
            expect(ekf.state.x).to.be.closeTo(1, 1e-12);
            expect(ekf.covariance[0][0]).to.be.closeTo(0, 1e-9);
            // the unscented transform's own 4th-order term is (n + lambda) sigma^4 / 24 = 1.6e-8 here
            expect(ukf.state.x).to.be.closeTo(1 - sigma2 / 2, 1e-7);
            expect(ukf.covariance[0][0]).to.be.closeTo((sigma2 * sigma2) / 2, 1e-6);
            expect(ukf.state.yaw).to.be.closeTo(0, 1e-12);
            expect(ukf.covariance[2][2]).to.be.closeTo(sigma2, 1e-9);
        });

        it('tracks a constant-velocity target measured with 0.1 mm noise to 0.01 mm, and rejects a 10-sigma outlier', async () => {
            const measurements: Meas[] = [];
            for (let i = 0; i < 50; i++) measurements.push(xy('a', i * 100, 0.5 * i * 0.1, -0.2 * i * 0.1, 1e-4));
            measurements.push(xy('a', 5000, 2.5 + 10 * 1e-1, -1, 1e-1));
            const { node, model, drops } = await run(
                {
                    model: new MotionModel2D({ processNoise: { x: 1e-8, y: 1e-8, vx: 1e-4, vy: 1e-4, yaw: 1e-8, vyaw: 1e-8 } }),
                    filter: 'ukf',
                    inputs: [{ source: 'a', measure: ['x', 'y'], rejectionThreshold: 5 }],
                },
                measurements,
            );
            const st = (await node.getState('obj'))!;
            // the outlier is rejected: the state is the prediction to its time, 5 s
            expect(st.state.x).to.be.closeTo(0.5 * 5, 1e-5);
            expect(st.state.y).to.be.closeTo(-0.2 * 5, 1e-5);
            expect(node.rejected).to.equal(1);
            expect(drops.map((d) => d.reason)).to.deep.equal(['rejected']);
            await model.destroy();
        });

        it('refuses unscented options it cannot honour with an InvalidValueError naming the option', () => {
            const inputs = [{ source: 'a', measure: ['x' as const] }];
            expect(() => new StateEstimationNode({ inputs, filter: 'pf' as any })).to.throw(InvalidValueError, /filter/);
            expect(() => new StateEstimationNode({ inputs, filter: 'ukf', unscented: { alpha: 0 } })).to.throw(InvalidValueError, /alpha/);
            expect(() => new StateEstimationNode({ inputs, filter: 'ukf', unscented: { beta: -1 } })).to.throw(InvalidValueError, /beta/);
            expect(() => new StateEstimationNode({ inputs, filter: 'ukf', unscented: { kappa: -6 } })).to.throw(InvalidValueError, /kappa/);
        });
    });

    describe('bad input', () => {
        it('a stored state that is not one of this estimator is dropped with a warning and a reset event; the object starts again', async () => {
            // the NodeDataService may be a database kept from a run with another motion model, or
            // written by something else: a wrong entry length k in the history sent the pruning
            // walk into an endless loop, a command's index past the state grew the state array
            const r = await run({ inputs: [{ source: 'a', measure: ['x', 'y'] }] }, [xy('a', 0, 1, 2), xy('a', 100, 1.1, 2)]);
            const service = r.model.findDataService<NodeDataService>(NodeData)!;
            const good = await r.stored();
            expect(good.x.length).to.equal(6); // x, y, yaw, vx, vy, vyaw
            const cases: [(s: any) => any, string][] = [
                [(s) => void (s.history[2] = NaN), 'the history entry at 0 has k = NaN, w = 0'],
                [(s) => void (s.history[2] = 7), 'the history entry at 0 has k = 7, w = 0'],
                [(s) => void (s.history[2] = 0), 'the history entry at 0 has k = 0, w = 0'],
                [(s) => void (s.history[2] = -1), 'the history entry at 0 has k = -1, w = 0'],
                [(s) => void (s.history[3] = -1), 'the history entry at 0 has k = 2, w = -1'],
                [(s) => void (s.history[3] = 3), 'the history entry at 0 has k = 2, w = 3'],
                [(s) => void (s.history[4] = 6), 'the history entry at 0 names state index 6'],
                [(s) => void (s.history[4] = -1), 'the history entry at 0 names state index -1'],
                [(s) => void (s.history[4] = 0.5), 'the history entry at 0 names state index 0.5'],
                // t, seq, k = 2, w, idx[2], z[2], R[4], then the threshold (-1: none)
                [(s) => void (s.history[12] = 0), 'the history entry at 0 has the rejection threshold 0'],
                [(s) => void (s.history = {}), 'the history is not an array'],
                [
                    (s) => void s.history.pop(),
                    `the history entry at ${good.history.length / 2} ends past the history (${good.history.length} > ${good.history.length - 1})`,
                ],
                [(s) => void (s.history[0] = '0'), 'the history holds "0" at 0'],
                [(s) => void s.x.push(0, 0, 0), 'its state is not 6 numbers'],
                [(s) => void (s.P = s.P.slice(0, 35)), 'its covariance is not 36 numbers'],
                [(s) => void (s.commands = [{ input: 0, t: 0, idx: [1e9], u: [1] }]), 'a command is malformed'],
                [(s) => void (s.commands = [{ input: 1, t: 0, idx: [3], u: [1] }]), 'a command is malformed'],
                [(s) => void (s.references = { 'input:0': { t: 0, vars: 'x', z: [], r: [] } }), 'a reference is malformed'],
                // input 0 is not differential, there is no input 1, and a reference is only kept under input:<i>
                [(s) => void (s.references = { 'input:0': { t: 0, vars: ['x'], z: [1], r: [1] } }), 'its reference "input:0" is not one of a differential input'],
                [(s) => void (s.references = { 'input:1': { t: 0, vars: ['x'], z: [1], r: [1] } }), 'its reference "input:1" is not one of a differential input'],
                [(s) => void (s.references = { 'input:00': { t: 0, vars: ['x'], z: [1], r: [1] } }), 'its reference "input:00" is not one of a differential input'],
                [(s) => void (s.references = { odometry: { t: 0, vars: ['x'], z: [1], r: [1] } }), 'its reference "odometry" is not one of a differential input'],
                [(s) => void (s.references = { 'input:0.5': { t: 0, vars: ['x'], z: [1], r: [1] } }), 'its reference "input:0.5" is not one of a differential input'],
                [(s) => void delete s.initialised, 'its t, seq or initialised is missing'],
                [() => 'state', 'it is "state"'],
            ];
            let t = 100;
            for (const [tamper, problem] of cases) {
                const bad = JSON.parse(JSON.stringify(good));
                const replaced = tamper(bad);
                await service.insertData(r.node.uid, 'obj', replaced ?? bad);
                r.warnings.length = 0;
                r.resets.length = 0;
                t += 100;
                await r.push('a', frame(xy('a', t, 5, 6)));
                expect(r.warnings, problem).to.deep.equal([
                    `StateEstimationNode ${r.node.name}: the stored state of obj is not a state of this estimator (${problem}); starting again`,
                ]);
                expect(r.resets).to.deep.equal([['obj', 'invalid-state']]);
                // initialised from this measurement alone
                const st = (await r.node.getState('obj'))!;
                expect([st.t, st.state.x, st.state.y, st.covariance[0][0]]).to.deep.equal([t, 5, 6, 0.1 ** 2]);
                expect(await r.node.getHistoryDepth('obj')).to.equal(1);
            }
            expect(r.errors).to.deep.equal([]);
            await r.model.destroy();
            // a stored state whose entries measure every variable (k = n) and carry a threshold is well formed
            const all = await run(
                {
                    inputs: [
                        {
                            source: 'a',
                            measure: ['x', 'y', 'yaw', 'vx', 'vy', 'vyaw'],
                            noise: { yaw: 0.01, vx: 0.01, vy: 0.01, vyaw: 0.01 },
                            rejectionThreshold: 100,
                        },
                    ],
                },
                [0, 100, 200].map((t) => ({ source: 'a', t, x: t / 100, y: 0, yaw: 0, accuracy: 0.1 })),
            );
            expect(all.warnings).to.deep.equal([]);
            expect(await all.node.getHistoryDepth('obj')).to.equal(3);
            await all.model.destroy();
        });

        it('drops NaN and infinite measurements and non-positive accuracies with a warning; never emits NaN', async () => {
            const ms: Meas[] = [
                xy('a', 0, 0, 0),
                { ...xy('a', 100, 0, 0), mutate: (p) => (p.x = NaN) },
                { ...xy('a', 200, 0, 0), vx: Infinity },
                xy('a', 300, 0.01, 0, 0),
                { ...xy('a', 400, 0.01, 0), mutate: (p) => (p.accuracy = new Accuracy1D(-1, LengthUnit.METER)) },
                xy('a', 500, 0.02, 0),
            ];
            const r = await run({ inputs: [{ source: 'a', measure: ['x', 'y', 'vx'], noise: { vx: 0.1 } }] }, ms);
            expect(r.errors).to.deep.equal([]);
            expect(r.drops.map((d) => d.reason)).to.deep.equal(['invalid-value', 'invalid-value', 'invalid-noise', 'invalid-noise']);
            expect(r.warnings.length).to.equal(4);
            expect(r.out.length).to.equal(6);
            for (const f of r.out) {
                const p = f.source!.position as Absolute2DPosition;
                expect(Number.isFinite(p.x) && Number.isFinite(p.y) && Number.isFinite(p.accuracy.valueOf())).to.equal(true);
            }
            // the dropped ones leave the state where it was
            expect((r.out[1].source!.position as Absolute2DPosition).x).to.equal(0);
            await r.model.destroy();
        });

        it('rejects a frame from an unconfigured source with an UnknownSourceError, or drops it when asked', async () => {
            const r = await run({ inputs: [{ source: 'a', measure: ['x', 'y'] }] }, [xy('a', 0, 0, 0), xy('b', 100, 5, 5)]);
            expect(r.errors.length).to.equal(1);
            // the graph wraps it in a NodeError naming the node; the cause is the typed error
            const cause = (r.errors[0] as { cause?: unknown }).cause;
            expect(cause).to.be.instanceOf(UnknownSourceError);
            expect((cause as Error).message).to.contain('matches no input');
            const d = await run({ unknownSource: 'drop', inputs: [{ source: 'a', measure: ['x', 'y'] }] }, [
                xy('a', 0, 0, 0),
                xy('b', 100, 5, 5),
            ]);
            expect(d.errors).to.deep.equal([]);
            expect(d.drops.map((x) => x.reason)).to.deep.equal(['unknown-source']);
            expect((d.out[1].source!.position as Absolute2DPosition).x).to.equal(5); // left as it came
            expect((await d.node.getState('obj'))!.state.x).to.equal(0);
            await r.model.destroy();
            await d.model.destroy();
        });

        it('refuses configurations it cannot honour with an InvalidValueError naming the option', () => {
            const bad: Array<[StateEstimationOptions, string]> = [
                [{ inputs: [] }, 'at least one input'],
                [{ inputs: [{ source: 'a', measure: ['yaw'] }] }, 'noise.yaw is required'],
                [{ inputs: [{ source: 'a', measure: ['ax'] }] }, 'cannot be measured'],
                [{ inputs: [{ source: 'a', measure: ['z'] }] }, 'not held by the motion model'],
                [{ inputs: [{ source: 'a', measure: ['x'], noise: { x: -1 } }] }, 'noise.x'],
                [{ inputs: [{ source: 'a', measure: ['x'], differential: true }] }, 'x, y together'],
                [{ inputs: [{ source: 'a', measure: ['x', 'y'], rejectionThreshold: 0 }] }, 'rejectionThreshold'],
                [{ historyLength: -1, inputs: [{ source: 'a', measure: ['x'] }] }, 'historyLength'],
                [{ initialCovariance: { x: 0 }, inputs: [{ source: 'a', measure: ['x'] }] }, 'initialCovariance.x'],
                [{ initialState: { z: 1 }, inputs: [{ source: 'a', measure: ['x'] }] }, 'not a variable of the motion model'],
                [{ initialState: { x: NaN }, inputs: [{ source: 'a', measure: ['x'] }] }, 'initialState.x'],
            ];
            for (const [options, text] of bad) expect(() => new StateEstimationNode(options), text).to.throw(InvalidValueError, text);
            expect(() => new MotionModel2D({ processNoise: { z: 1 } })).to.throw(InvalidValueError, 'z');
            expect(() => new MotionModel2D({ processNoise: { x: NaN } })).to.throw(InvalidValueError, 'processNoise.x');
        });

        it('resets an object whose covariance grows beyond maxVariance, with a reset event and a warning', async () => {
            const e = await estimator({
                maxVariance: 2,
                initialCovariance: { yaw: 0.1, vx: 0.1, vy: 0.1, vyaw: 0.1 },
                model: new MotionModel2D({ processNoise: { vx: 1, vy: 1 } }),
                inputs: [{ source: 'a', measure: ['x', 'y'] }],
            });
            const { node, model, resets, warnings } = e;
            const push = (t: number, x: number) => e.push('a', frame(xy('a', t, x, 0, 0.1)));
            await push(0, 0);
            await push(100, 0.01);
            expect(resets).to.deep.equal([]);
            await push(10_000, 7); // 10 s later: the velocity variance alone has grown past 2
            expect(resets).to.deep.equal([['obj', 'diverged']]);
            expect(warnings.some((w) => w.includes('diverged'))).to.equal(true);
            const st = (await node.getState('obj'))!;
            expect(st.state.x).to.equal(7); // re-initialised from the measurement
            expect(st.covariance[0][0]).to.be.closeTo(0.01, 1e-15);
            expect(st.t).to.equal(10_000);
            await model.destroy();
        });

        it('drops an out-of-order measurement of a differential input', async () => {
            const ms = [xy('a', 0, 0, 0), xy('b', 100, 1, 0), xy('b', 300, 1, 0), xy('b', 200, 1, 0)];
            const r = await run(
                {
                    inputs: [
                        { source: 'a', measure: ['x', 'y'] },
                        { source: 'b', measure: ['x', 'y'], differential: true },
                    ],
                },
                ms,
            );
            expect(r.drops.map((d) => [d.reason, d.timestamp])).to.deep.equal([['out-of-order', 200]]);
            await r.model.destroy();
        });
    });

    describe('motion models', () => {
        it('MotionModel2D: body-frame velocity moves along the yaw; the analytic Jacobian matches central differences', () => {
            const m = new MotionModel2D({ acceleration: true });
            const x = [1, 2, Math.PI / 2, 1, 0.5, 0.3, 0.2, -0.1];
            const next = m.transition(x, 2);
            // p += R(90 deg) (v dt + a dt^2 / 2) = R(90) (2.4, 0.8) = (-0.8, 2.4)
            expect(next[0]).to.be.closeTo(1 - 0.8, 1e-12);
            expect(next[1]).to.be.closeTo(2 + 2.4, 1e-12);
            expect(next[2]).to.be.closeTo(Math.PI / 2 + 0.6, 1e-12);
            expect(next[3]).to.be.closeTo(1.4, 1e-12);
            const analytic = m.jacobian(x, 0.3);
            const numeric = MotionModel.prototype.jacobian.call(m, x, 0.3);
            for (let i = 0; i < analytic.data.length; i++) expect(analytic.data[i]).to.be.closeTo(numeric.data[i], 1e-8);
        });

        it('MotionModel2D with midpoint: a constant turn steps along the exact chord direction; the analytic Jacobian matches central differences', () => {
            const m = new MotionModel2D({ midpoint: true, acceleration: true });
            // 1 m/s with a turn of pi/2 rad/s for 1 s: the arc from (0, 0) ends at (2/pi, 2/pi); its chord points at 45 degrees
            const next = m.transition([0, 0, 0, 1, 0, Math.PI / 2, 0, 0], 1);
            expect(Math.atan2(next[1], next[0])).to.be.closeTo(Math.PI / 4, 1e-12);
            expect(next[0]).to.be.closeTo(Math.SQRT1_2, 1e-12); // the length is v dt = 1 (the chord: 2 sqrt(2) / pi = 0.9003)
            expect(next[2]).to.be.closeTo(Math.PI / 2, 1e-12);
            // without midpoint the step goes along the start yaw
            expect(new MotionModel2D().transition([0, 0, 0, 1, 0, Math.PI / 2], 1).slice(0, 2)).to.deep.equal([1, 0]);
            const x = [1, 2, 0.7, 1, 0.5, 0.3, 0.2, -0.1];
            const analytic = m.jacobian(x, 0.3);
            const numeric = MotionModel.prototype.jacobian.call(m, x, 0.3);
            for (let i = 0; i < analytic.data.length; i++) expect(analytic.data[i]).to.be.closeTo(numeric.data[i], 1e-8);
        });

        it('MotionModel3D: yaw 90 degrees and vx 1 m/s moves +y; pitch up moves +z; a yaw rate turns the yaw', () => {
            const m = new MotionModel3D();
            const s = (o: Record<string, number>) => m.variables.map((v) => o[v] ?? 0);
            const a = m.transition(s({ yaw: Math.PI / 2, vx: 1 }), 1);
            expect(a[0]).to.be.closeTo(0, 1e-12);
            expect(a[1]).to.be.closeTo(1, 1e-12);
            const b = m.transition(s({ pitch: -Math.PI / 6, vx: 2 }), 1); // nose up (ZYX pitch about +y points +x down)
            expect(b[2]).to.be.closeTo(1, 1e-12);
            const c = m.transition(s({ vyaw: 0.5 }), 2);
            expect(c[5]).to.be.closeTo(1, 1e-12);
        });

        it('a 3D estimator fuses 3D positions and writes an Accuracy3D', async () => {
            const time = new VirtualTimeService();
            const out: DataFrame[] = [];
            const model = await ModelBuilder.create()
                .addService(time)
                .from('a')
                .estimate({ model: new MotionModel3D(), inputs: [{ source: 'a', measure: ['x', 'y', 'z'] }] })
                .to(new CallbackSinkNode((f) => void out.push(f as DataFrame)))
                .build();
            for (let i = 0; i < 5; i++) {
                const o = new DataObject('obj');
                const p = new Absolute3DPosition(0, 0, 1 + 0.1 * i);
                p.timestamp = i * 100;
                p.accuracy = 0.05;
                o.setPosition(p);
                await model.findNodeByName('a')!.push(new DataFrame(o));
            }
            const q = out[4].source!.position as Absolute3DPosition;
            expect(q.z).to.be.within(1.3, 1.41);
            expect((q.accuracy as any).z).to.be.lessThan(0.05);
            await model.destroy();
        });
    });
});

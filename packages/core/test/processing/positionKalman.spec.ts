import { expect } from 'chai';
import {
    Absolute2DPosition,
    Absolute3DPosition,
    AngleUnit,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    LengthUnit,
    ModelBuilder,
    NodeData,
    NodeDataService,
    Orientation,
    PositionKalmanFilterNode,
    PositionKalmanFilterOptions,
    TimeUnit,
    VirtualTimeService,
} from '../../src';
import { frameAt, run } from './helpers';

/**
 * The textbook constant-velocity Kalman filter of one axis (state [p, v]; F = [[1, dt], [0, 1]];
 * Q = q [[dt³/3, dt²/2], [dt²/2, dt]]; H = [1, 0]; R = σ²). The node's axes are independent (its
 * noise is isotropic), so the node must match one of these per axis.
 */
class Axis {
    p: number;
    v = 0;
    P: [[number, number], [number, number]];
    constructor(z: number, sigma: number, vSigma: number) {
        this.p = z;
        this.P = [
            [sigma * sigma, 0],
            [0, vSigma * vSigma],
        ];
    }
    predict(dt: number, q: number): void {
        const [[a, b], [, d]] = this.P;
        this.p += dt * this.v;
        const p00 = a + 2 * dt * b + dt * dt * d + (q * dt ** 3) / 3;
        const p01 = b + dt * d + (q * dt ** 2) / 2;
        const p11 = d + q * dt;
        this.P = [
            [p00, p01],
            [p01, p11],
        ];
    }
    /** The innovation's share of the squared Mahalanobis distance. */
    d2(z: number, sigma: number): number {
        return (z - this.p) ** 2 / (this.P[0][0] + sigma * sigma);
    }
    update(z: number, sigma: number): void {
        const [[a, b], [, d]] = this.P;
        const S = a + sigma * sigma;
        const k0 = a / S,
            k1 = b / S;
        const y = z - this.p;
        this.p += k0 * y;
        this.v += k1 * y;
        this.P = [
            [a - k0 * a, b - k0 * b],
            [b - k0 * b, d - k1 * b],
        ];
    }
}

interface Measurement {
    t: number;
    z: number[];
    sigma: number;
    yaw?: number;
}

/** The node's outputs for the measurements, each a frame of object 'tag' made at its time. */
async function filter(
    options: PositionKalmanFilterOptions,
    measurements: Measurement[],
): Promise<{ out: DataFrame[]; node: PositionKalmanFilterNode }> {
    const node = new PositionKalmanFilterNode(options);
    const frames = measurements.map((m) => {
        const p = m.z.length === 2 ? new Absolute2DPosition(m.z[0], m.z[1]) : new Absolute3DPosition(m.z[0], m.z[1], m.z[2]);
        p.timestamp = m.t;
        p.accuracy = m.sigma;
        if (m.yaw !== undefined) p.orientation = Orientation.fromEuler({ yaw: m.yaw, unit: AngleUnit.DEGREE });
        return frameAt(m.t, p, 'tag');
    });
    const { out } = await run(node, frames);
    return { out, node };
}

/** Run the reference filter over the measurements: per step, the positions and the accuracy sqrt(mean position variance). */
function reference(q: number, vSigma: number, measurements: Measurement[]): { x: number[]; accuracy: number; v: number[] }[] {
    let axes: Axis[] = [];
    let t = 0;
    return measurements.map((m, k) => {
        if (k === 0) axes = m.z.map((z) => new Axis(z, m.sigma, vSigma));
        else {
            for (const a of axes) a.predict((m.t - t) / 1000, q);
            m.z.forEach((z, i) => axes[i].update(z, m.sigma));
        }
        t = m.t;
        const accuracy = Math.sqrt(axes.reduce((s, a) => s + a.P[0][0], 0) / axes.length);
        return { x: axes.map((a) => a.p), accuracy, v: axes.map((a) => a.v) };
    });
}

describe('PositionKalmanFilterNode against the textbook filter', () => {
    const steps2D: Measurement[] = [
        { t: 0, z: [0, 0], sigma: 1 },
        { t: 1000, z: [1, 2], sigma: 0.5 },
        { t: 1500, z: [2, 2.5], sigma: 2 },
        { t: 3500, z: [4, 2], sigma: 0.25 },
    ];

    it('2D: every output position and accuracy, with unequal sigmas and time steps', async () => {
        const options = { processNoise: 0.3, initialVelocitySigma: 2 };
        const { out } = await filter(options, steps2D);
        const expected = reference(0.3, 2, steps2D);
        expect(out).to.have.length(steps2D.length);
        out.forEach((f, k) => {
            const v = f.source!.position!.toVector3();
            expect(v.x, `x at step ${k}`).to.be.closeTo(expected[k].x[0], 1e-9);
            expect(v.y, `y at step ${k}`).to.be.closeTo(expected[k].x[1], 1e-9);
            expect(v.z).to.equal(0);
            expect(f.source!.position!.accuracy.valueOf(), `accuracy at step ${k}`).to.be.closeTo(expected[k].accuracy, 1e-9);
        });
    });

    it('3D with the default noise (0.5) and velocity sigma (1), and the velocity written in the body frame', async () => {
        const steps: Measurement[] = [
            { t: 0, z: [0, 0, 1], sigma: 0.5, yaw: 90 },
            { t: 2000, z: [1, 3, 2], sigma: 1, yaw: 90 },
            { t: 2500, z: [1.5, 3.5, 2], sigma: 0.5, yaw: 90 },
        ];
        const { out } = await filter({ updateVelocity: true }, steps);
        const expected = reference(0.5, 1, steps);
        out.forEach((f, k) => {
            const p = f.source!.position!;
            const v = p.toVector3();
            expect(
                [v.x, v.y, v.z].map((c, i) => c - expected[k].x[i]).every((d) => Math.abs(d) < 1e-9),
                `position at step ${k}`,
            ).to.equal(true);
            expect(p.accuracy.valueOf()).to.be.closeTo(expected[k].accuracy, 1e-9);
            // facing +y (yaw 90°): the world velocity (vx, vy, vz) is (vy, -vx, vz) in the body frame
            const [wx, wy, wz] = expected[k].v;
            expect(p.velocity.linear.x, `body vx at step ${k}`).to.be.closeTo(wy, 1e-9);
            expect(p.velocity.linear.y, `body vy at step ${k}`).to.be.closeTo(-wx, 1e-9);
            expect(p.velocity.linear.z).to.be.closeTo(wz, 1e-9);
        });
        expect(expected[2].v[0]).to.not.equal(0); // the check above is not vacuous
        // without updateVelocity the position's own velocity is kept
        const kept = await filter({}, steps);
        expect(kept.out[2].source!.position!.velocity.linear.toArray()).to.eql([0, 0, 0]);
    });

    it('rejects an outlier beyond the Mahalanobis threshold (the prediction is output), resets after maxRejections', async () => {
        const steps: Measurement[] = [
            { t: 0, z: [0, 0], sigma: 1 },
            { t: 1000, z: [1, 0], sigma: 1 },
            { t: 2000, z: [50, 0], sigma: 1 }, // far off
            { t: 3000, z: [60, 0], sigma: 1 }, // far off again: the second rejection resets
        ];
        const { out, node } = await filter({ processNoise: 0.5, mahalanobisThreshold: 9, maxRejections: 2 }, steps);
        const ref = reference(0.5, 1, steps.slice(0, 2));
        // the reference prediction at t = 2 s, and its distance to the outlier
        const axes = [new Axis(0, 1, 1), new Axis(0, 1, 1)];
        for (const a of axes) a.predict(1, 0.5);
        axes[0].update(1, 1);
        axes[1].update(0, 1);
        for (const a of axes) a.predict(1, 0.5);
        expect(axes[0].d2(50, 1) + axes[1].d2(0, 1)).to.be.greaterThan(9);
        expect(out[1].source!.position!.toVector3().x).to.be.closeTo(ref[1].x[0], 1e-9);
        expect(out[2].source!.position!.toVector3().x).to.be.closeTo(axes[0].p, 1e-9); // predicted, not 50
        expect(out[2].source!.position!.accuracy.valueOf()).to.be.closeTo(Math.sqrt((axes[0].P[0][0] + axes[1].P[0][0]) / 2), 1e-9);
        expect(out[3].source!.position!.toVector3().x).to.equal(60); // reset to the measurement
        expect(out[3].source!.position!.accuracy.valueOf()).to.equal(1);
        expect(node.rejected).to.equal(2);
    });

    it('a measurement older than the state is not predicted backwards', async () => {
        const steps: Measurement[] = [
            { t: 0, z: [0, 0], sigma: 1 },
            { t: 1000, z: [1, 1], sigma: 1 },
        ];
        const late = await filter({ processNoise: 0.5 }, [...steps, { t: 1000, z: [1, 1], sigma: 1 }]);
        // the third measurement has dt = 0: a pure update of the second state
        const axes = [new Axis(0, 1, 1), new Axis(0, 1, 1)];
        for (const a of axes) a.predict(1, 0.5);
        axes.forEach((a) => a.update(1, 1));
        axes.forEach((a) => a.update(1, 1));
        expect(late.out[2].source!.position!.accuracy.valueOf()).to.be.closeTo(Math.sqrt(axes[0].P[0][0]), 1e-9);
    });

    it('a 3D measurement after 2D ones restarts the filter at the measurement', async () => {
        const steps: Measurement[] = [
            { t: 0, z: [0, 0], sigma: 1 },
            { t: 1000, z: [5, 5, 5], sigma: 0.5 },
        ];
        const { out } = await filter({}, steps);
        expect(out[1].source!.position!.toVector3().toArray()).to.eql([5, 5, 5]);
        expect(out[1].source!.position!.accuracy.valueOf()).to.equal(0.5);
        expect(out[1].source!.position!.unit).to.equal(LengthUnit.METER);
    });
});

/** A live model around the node, on a virtual clock; push a measurement of object `uid` made at the clock's time. */
async function live(options: PositionKalmanFilterOptions, sink: (f: DataFrame) => void = () => undefined) {
    const time = new VirtualTimeService();
    const node = new PositionKalmanFilterNode(options);
    const out: DataFrame[] = [];
    const model = await ModelBuilder.create()
        .addService(time)
        .from()
        .via(node)
        .to(
            new CallbackSinkNode((f) => {
                out.push(f as DataFrame);
                sink(f as DataFrame);
            }),
        )
        .build();
    const push = async (m: Measurement, ...others: DataObject[]) => {
        const p = new Absolute2DPosition(m.z[0], m.z[1]);
        p.timestamp = m.t;
        p.accuracy = m.sigma;
        const f = frameAt(time.now(), p, 'tag');
        for (const o of others) f.addObject(o);
        await model.push(f);
        await model.whenIdle();
    };
    const state = () => model.findDataService<NodeDataService>(NodeData)!.findData<any>(node.uid, 'tag');
    return { time, node, out, model, push, state };
}

describe('PositionKalmanFilterNode in detail', () => {
    it('an object without a position passes; prediction does not make the node break cycles', async () => {
        const { out } = await run(new PositionKalmanFilterNode(), [frameAt(0)]);
        expect(out[0].source!.position).to.equal(undefined);
        expect(new PositionKalmanFilterNode({ predictionInterval: 100 }).breaksCycles).to.equal(false);
        expect(new PositionKalmanFilterNode().breaksCycles).to.equal(false);
        expect(new PositionKalmanFilterNode({ breaksCycles: true }).breaksCycles).to.equal(true);
        expect(new PositionKalmanFilterNode({ breaksCycles: true, predictionInterval: 100 }).breaksCycles).to.equal(true);
        // the node keeps a copy of its options, with nothing added
        const given = { predictionInterval: 100, processNoise: 0.2 };
        const node = new PositionKalmanFilterNode(given);
        expect(node.options).to.eql({ predictionInterval: 100, processNoise: 0.2 }).and.not.equal(given);
        // without prediction nothing is remembered: outside a model, a frame whose objects are all filtered out just passes
        const frame = frameAt(0, new Absolute2DPosition(1, 2));
        expect(await new PositionKalmanFilterNode({ objectFilter: () => false }).process(frame)).to.equal(frame);
    });

    it('a squared distance equal to the threshold is accepted', async () => {
        // two measurements at the same time (no prediction): S = P + R = diag(2, 2), y = (2, 0), d² = 4 / 2 = 2
        const steps: Measurement[] = [
            { t: 0, z: [0, 0], sigma: 1 },
            { t: 0, z: [2, 0], sigma: 1 },
        ];
        const { out, node } = await filter({ mahalanobisThreshold: 2 }, steps);
        expect(node.rejected).to.equal(0);
        expect(out[1].source!.position!.toVector3().x).to.equal(1); // K = 1 / 2
    });

    it('a reset after maxRejections starts again with the initial velocity sigma', async () => {
        const steps: Measurement[] = [
            { t: 0, z: [0, 0], sigma: 1 },
            { t: 1000, z: [100, 0], sigma: 1 }, // rejected, and with maxRejections 1 the filter restarts here
            { t: 2000, z: [101, 0], sigma: 1 },
        ];
        const { out, node } = await filter(
            { mahalanobisThreshold: 9, maxRejections: 1, initialVelocitySigma: 3, processNoise: 0.5 },
            steps,
        );
        expect(node.rejected).to.equal(1);
        const axes = [new Axis(100, 1, 3), new Axis(0, 1, 3)];
        for (const a of axes) a.predict(1, 0.5);
        axes[0].update(101, 1);
        axes[1].update(0, 1);
        expect(out[2].source!.position!.toVector3().x).to.be.closeTo(axes[0].p, 1e-12);
        expect(out[2].source!.position!.accuracy.valueOf()).to.be.closeTo(Math.sqrt((axes[0].P[0][0] + axes[1].P[0][0]) / 2), 1e-12);
    });

    it('2D velocity without an orientation is the world velocity', async () => {
        const steps: Measurement[] = [
            { t: 0, z: [0, 0], sigma: 1 },
            { t: 1000, z: [1, 2], sigma: 1 },
        ];
        const { out } = await filter({ updateVelocity: true, processNoise: 0.5 }, steps);
        const expected = reference(0.5, 1, steps);
        const v = out[1].source!.position!.velocity.linear;
        expect(v.x).to.be.closeTo(expected[1].v[0], 1e-12);
        expect(v.y).to.be.closeTo(expected[1].v[1], 1e-12);
        expect(v.z).to.equal(0);
        expect(expected[1].v[1]).to.be.greaterThan(0.5);
    });

    it('stores a symmetric 4 x 4 covariance (2D) after updates and rejections', async () => {
        // P - K H P is symmetric in exact arithmetic only: after the second step its (x, vx) entries
        // are b - (a / S) b and b - (b / S) a, which differ in the last bit here (a = 13/6, b = 5/4, S = 19/6)
        const { push, state, model } = await live({ processNoise: 0.5, initialVelocitySigma: 1, mahalanobisThreshold: 9 });
        const steps: Measurement[] = [
            { t: 0, z: [0.3, -1.1], sigma: 1 },
            { t: 1000, z: [0.9, -0.4], sigma: 1 },
            { t: 1370, z: [1.7, 0.2], sigma: 1.9 },
            { t: 1910, z: [2.2, 1.3], sigma: 0.45 },
        ];
        const shape = (P: number[][]) => P.map((r) => r.length);
        for (const m of steps) {
            await push(m);
            const P = (await state()).P as number[][];
            expect(shape(P), `after t = ${m.t}`).to.eql([4, 4, 4, 4]);
            for (let i = 0; i < 4; i++) for (let j = 0; j < 4; j++) expect(P[i][j], `P[${i}][${j}] at t = ${m.t}`).to.equal(P[j][i]);
        }
        await push({ t: 2500, z: [80, 0], sigma: 0.1 }); // rejected: the prediction is stored
        expect(shape((await state()).P)).to.eql([4, 4, 4, 4]);
        await model.destroy();
    });

    it('predicts on a grid of predictionInterval in predictionUnit, from the last measurement, with its process noise', async () => {
        const { time, push, out, state, model } = await live({
            predictionInterval: 0.1,
            predictionUnit: TimeUnit.SECOND,
            processNoise: 0.2,
        });
        await time.setTime(50);
        await push({ t: 50, z: [1, 2], sigma: 1 });
        await time.advance(250); // ticks at 100 (50 ms after the measurement: too soon), 200 and 300
        expect(out.map((f) => f.createdTimestamp)).to.eql([50, 200, 300]);
        // after the prediction at 200 (0.15 s after the measurement): P00 = σ² + dt² σv² + q dt³ / 3
        const axis = new Axis(1, 1, 1);
        axis.predict(0.15, 0.2);
        const predicted = out[1].source!.position!;
        expect(predicted.timestamp).to.equal(200);
        expect(predicted.toVector3().toArray()).to.eql([1, 2, 0]); // no velocity estimated yet
        expect(predicted.accuracy.valueOf()).to.be.closeTo(Math.sqrt(axis.P[0][0]), 1e-12);
        const stored = (await state()) as { P: number[][]; t: number };
        axis.predict(0.1, 0.2);
        expect(stored.t).to.equal(300);
        expect(stored.P.map((r) => r.length)).to.eql([4, 4, 4, 4]);
        expect(stored.P[0][0]).to.be.closeTo(axis.P[0][0], 1e-12);
        expect(stored.P[0][2]).to.be.closeTo(axis.P[0][1], 1e-12);
        expect(stored.P[2][2]).to.be.closeTo(axis.P[1][1], 1e-12);
        expect(time.pendingTimers).to.equal(1); // the prediction's interval
        await model.destroy();
        expect(time.pendingTimers).to.equal(0); // destroying the model stops it
    });

    it('a frame in which the object has no position does not reset its prediction: it is predicted from its last position', async () => {
        const { time, push, out, model } = await live({ predictionInterval: 100 });
        await push({ t: 0, z: [3, 4], sigma: 1 });
        await time.setTime(50);
        await model.push(frameAt(50, undefined, 'tag'));
        await model.whenIdle();
        await time.advance(50); // the tick at 100: 100 ms after the last position
        expect(out.map((f) => f.createdTimestamp)).to.eql([0, 50, 100]);
        expect(out[2].source!.position!.toVector3().toArray()).to.eql([3, 4, 0]);
        await model.destroy();
    });

    it('prediction skips objects it has no state for and objects gone from the frame, and never predicts backwards', async () => {
        // 'ignored' is filtered out (no state), 'gone' is removed from the frame by the sink after the measurement
        const removeGone = (f: DataFrame) => {
            if (f.getObjectByUID('gone')) f.removeObject('gone');
        };
        const { time, out, model } = await live({ predictionInterval: 100, objectFilter: (o) => o.uid !== 'ignored' }, removeGone);
        const positioned = (uid: string, x: number, t: number) => {
            const p = new Absolute2DPosition(x, 0);
            p.timestamp = t;
            return new DataObject(uid).setPosition(p);
        };
        const frame = new DataFrame(positioned('ignored', 5, 0));
        frame.addObject(positioned('gone', 7, 0));
        frame.addObject(positioned('tag', 1, 10000)); // stamped 10 s ahead of the clock
        frame.createdTimestamp = 0;
        await model.push(frame);
        await model.whenIdle();
        await time.advance(100);
        expect(out).to.have.length(2);
        const predicted = out[1];
        expect(predicted.getObjects().map((o) => o.uid)).to.eql(['ignored', 'tag']);
        const tag = predicted.getObjectByUID('tag')!.position!;
        expect(tag.timestamp).to.equal(100);
        expect(tag.toVector3().x).to.equal(1);
        expect(tag.accuracy.valueOf()).to.equal(1); // not predicted back from 10 s to 0.1 s
        await model.destroy();
    });
});

import { expect } from 'chai';
import {
    DataFrame, DataObject, Absolute2DPosition, LinearVelocity, AngularVelocity, Orientation, AngleUnit, LengthUnit,
    VelocityProcessingNode, VelocityCalculationNode, SMAFilterNode, EMAFilterNode, LPFilterNode, HPFilterNode, KalmanFilterNode,
    PositionKalmanFilterNode, AccuracyModifierNode, InvalidValueError, TimeUnit, ModelBuilder, CallbackSinkNode, VirtualTimeService,
} from '../../src';
import { frameAt, run } from './helpers';

describe('VelocityProcessingNode (dead reckoning)', () => {
    it('1 m/s for 1 s with a heading of 90 degrees moves +1 along y', async () => {
        const p = new Absolute2DPosition(0, 0);
        p.timestamp = 0;
        p.orientation = Orientation.fromEuler({ yaw: 90, unit: AngleUnit.DEGREE });
        p.velocity.linear = new LinearVelocity(1, 0, 0);
        const { out } = await run(new VelocityProcessingNode({ accuracyGrowth: 0 }), [frameAt(1000, p)]);
        const q = out[0].source!.position as Absolute2DPosition;
        expect(q.x).to.be.closeTo(0, 1e-12);
        expect(q.y).to.be.closeTo(1, 1e-12);
        expect(q.timestamp).to.equal(1000);
        expect(q.accuracy.valueOf()).to.equal(1);
    });

    it('works in the position unit, turns with the angular velocity along an arc, and grows the accuracy', async () => {
        const p = new Absolute2DPosition(100, 0, LengthUnit.CENTIMETER);
        p.timestamp = 0;
        p.orientation = Orientation.fromEuler({ yaw: 0 });
        p.velocity.linear = new LinearVelocity(Math.PI / 2, 0, 0); // a quarter circle of radius 1 m in 1 s
        p.velocity.angular = new AngularVelocity(0, 0, Math.PI / 2);
        p.accuracy = 10;
        const { out } = await run(new VelocityProcessingNode({ accuracyGrowth: 0.1 }), [frameAt(1000, p)]);
        const q = out[0].source!.position as Absolute2DPosition;
        // midpoint rule over one step: chord of length pi/2 at 45 degrees
        expect(q.x).to.be.closeTo(100 + 100 * (Math.PI / 2) * Math.SQRT1_2, 1e-9);
        expect(q.y).to.be.closeTo(100 * (Math.PI / 2) * Math.SQRT1_2, 1e-9);
        expect(q.orientation!.toYawPitchRoll(AngleUnit.DEGREE).yaw).to.be.closeTo(90, 1e-9);
        expect(q.accuracy.valueOf()).to.be.closeTo(10 + 0.1 * 100 * (Math.PI / 2), 1e-9);
    });

    it('does nothing without a position or with dt <= 0', async () => {
        const p = new Absolute2DPosition(1, 1);
        p.timestamp = 500;
        p.velocity.linear = new LinearVelocity(1, 0, 0);
        const { out } = await run(new VelocityProcessingNode(), [frameAt(500, p), frameAt(600)]);
        expect((out[0].source!.position as Absolute2DPosition).x).to.equal(1);
        expect(out[1].source!.position).to.equal(undefined);
    });
});

describe('VelocityCalculationNode', () => {
    it('derives body-frame linear and angular velocity from successive positions', async () => {
        const a = new Absolute2DPosition(0, 0);
        a.timestamp = 0;
        a.orientation = Orientation.fromEuler({ yaw: 90, unit: AngleUnit.DEGREE });
        const b = new Absolute2DPosition(0, 0.5);
        b.timestamp = 500;
        b.orientation = Orientation.fromEuler({ yaw: 100, unit: AngleUnit.DEGREE });
        const { out } = await run(new VelocityCalculationNode(), [frameAt(0, a), frameAt(500, b)]);
        const v = out[1].source!.position!.velocity;
        // 1 m/s along +y in the world is 1 m/s forward for an object facing +y
        expect(v.linear.x).to.be.closeTo(Math.cos((10 * Math.PI) / 180), 1e-9);
        expect(v.linear.y).to.be.closeTo(-Math.sin((10 * Math.PI) / 180), 1e-9);
        expect(v.angular.z).to.be.closeTo(((10 * Math.PI) / 180) / 0.5, 1e-9);
    });
});

describe('property filters', () => {
    const xs = [1, 2, 3, 4, 5, 6];
    const frames = () => xs.map((x, i) => frameAt(i * 10, new Absolute2DPosition(x, 0)));
    const sel = (o: DataObject) => [{ key: 'x', value: (o.position as Absolute2DPosition).x }];
    const mod = (k: string, v: number, o: DataObject) => { (o.position as any)[k] = v; };
    const xOf = (out: DataFrame[]) => out.map((f) => (f.source!.position as Absolute2DPosition).x);

    it('SMA with taps 3', async () => {
        const { out } = await run(new SMAFilterNode(sel, mod, { taps: 3 }), frames());
        expect(xOf(out)).to.deep.equal([1, 1.5, 2, 3, 4, 5]);
    });

    it('EMA with alpha 0.5', async () => {
        const { out } = await run(new EMAFilterNode(sel, mod, { alpha: 0.5 }), frames());
        expect(xOf(out)).to.deep.equal([1, 1.5, 2.25, 3.125, 4.0625, 5.03125]);
    });

    it('low-pass and high-pass with RC constants', async () => {
        const cutOff = 1, sampleRate = 10;
        const rc = 1 / (2 * Math.PI * cutOff), dt = 1 / sampleRate;
        const a = dt / (rc + dt);
        const lp = xOf((await run(new LPFilterNode(sel, mod, { cutOff, sampleRate }), frames())).out);
        // y[0] = x[0], y[i] = y[i-1] + a (x[i] - y[i-1])
        const expectedLP = [1];
        for (let i = 1; i < xs.length; i++) expectedLP.push(expectedLP[i - 1] + a * (xs[i] - expectedLP[i - 1]));
        expect(lp).to.have.length(xs.length);
        lp.forEach((v, i) => expect(v, `low-pass ${i}`).to.be.closeTo(expectedLP[i], 1e-12));
        expect(lp[1]).to.be.closeTo(1 + a, 1e-12);
        const hp = xOf((await run(new HPFilterNode(sel, mod, { cutOff, sampleRate }), frames())).out);
        // y[0] = 0, y[i] = b (y[i-1] + x[i] - x[i-1])
        const b = rc / (rc + dt);
        const expectedHP = [0];
        for (let i = 1; i < xs.length; i++) expectedHP.push(b * (expectedHP[i - 1] + xs[i] - xs[i - 1]));
        expect(hp).to.have.length(xs.length);
        hp.forEach((v, i) => expect(v, `high-pass ${i}`).to.be.closeTo(expectedHP[i], 1e-12));
        expect(hp[1]).to.be.closeTo(b, 1e-12);
    });

    it('1D Kalman: the first outputs follow the scalar Kalman equations, the gain settles at the Riccati solution', async () => {
        // R = 4, Q = 0.01, A = C = 1: x0 = z0 = 10 with P0 = R; each step predicts P' = P + Q,
        // takes the gain K = P' / (P' + R), updates x += K (z - x) and P = (1 - K) P'.
        const f = [10, 12, 8, 11, 9, 10, 10.5, 9.5].map((x, i) => frameAt(i, new Absolute2DPosition(x, 0)));
        const out = xOf((await run(new KalmanFilterNode(sel, mod, { R: 4, Q: 0.01 }), f)).out);
        expect(out).to.have.length(8);
        expect(out[0]).to.equal(10);
        // K1 = 4.01 / 8.01, so x1 = 10 + 2 K1; P1 = 4 K1 = 2.00250 (the covariance shrank)
        expect(out[1]).to.be.closeTo(10 + (2 * 4.01) / 8.01, 1e-12);
        expect(out[1]).to.be.closeTo(11.001248439450686, 1e-12);
        // K2 = (P1 + Q) / (P1 + Q + R) = 0.33472, pulling x2 towards 8
        expect(out[2]).to.be.closeTo(9.996673594946854, 1e-12);
        const spread = (v: number[]) => Math.max(...v) - Math.min(...v);
        expect(spread(out)).to.be.lessThan(spread([10, 12, 8, 11, 9, 10, 10.5, 9.5]) / 2);

        // steady state: the prior covariance solves P^2 = Q (P + R), so K = P / (P + R) = 0.048766;
        // after 300 constant measurements a step of 1 moves the estimate by exactly K
        const P = (0.01 + Math.sqrt(0.01 ** 2 + 4 * 0.01 * 4)) / 2;
        const steady = [...new Array(300).fill(10), 11].map((x, i) => frameAt(i, new Absolute2DPosition(x, 0)));
        const settled = xOf((await run(new KalmanFilterNode(sel, mod, { R: 4, Q: 0.01 }), steady)).out);
        expect(settled[299]).to.be.closeTo(10, 1e-12);
        expect(settled[300] - settled[299]).to.be.closeTo(P / (P + 4), 1e-9);
        expect(settled[300] - settled[299]).to.be.closeTo(0.0487656, 1e-7);
    });

    it('1D Kalman with a state transition, a control input and a measurement gain', async () => {
        // z = C x with C = 2 (the state is half the measurement); x' = A x + B u with A = 2, B u = 0.5; Q = 0, R = 1
        const options = { R: 1, Q: 0, A: 2, B: 0.5, u: 1, C: 2 };
        const measure = (zs: number[]) => zs.map((z, i) => frameAt(i, new Absolute2DPosition(z, 0)));
        const out = xOf((await run(new KalmanFilterNode(sel, mod, options), measure([20, 42, 85]))).out);
        expect(out[0]).to.equal(10); // x0 = z0 / C, P0 = R / C^2 = 0.25
        // predict x' = 20.5, P' = A P A = 1; K = P' C / (C^2 P' + R) = 0.4; x = 20.5 + 0.4 (42 - 41)
        expect(out[1]).to.be.closeTo(20.9, 1e-12);
        // P = P' - K C P' = 0.2; predict 42.3 with P' = 0.8; K = 1.6 / 4.2; x = 42.3 + K (85 - 84.6)
        expect(out[2]).to.be.closeTo(42.3 + (1.6 / 4.2) * 0.4, 1e-12);
    });

    it('rejects bad options with a clear error', () => {
        expect(() => new SMAFilterNode(sel, mod, { taps: 0 })).to.throw(/taps/);
        expect(() => new EMAFilterNode(sel, mod, { alpha: 2 })).to.throw(/alpha/);
        expect(() => new LPFilterNode(sel, mod, { cutOff: 0, sampleRate: 1 })).to.throw(/cutOff/);
        for (const bad of [{ R: -1 }, { Q: -0.1 }, { C: 0 }, { R: NaN }]) {
            expect(() => new KalmanFilterNode(sel, mod, bad), JSON.stringify(bad)).to.throw(InvalidValueError, 'Kalman filter needs R >= 0, Q >= 0 and C != 0');
        }
        expect(() => new KalmanFilterNode(sel, mod, { R: 0, Q: 0 })).to.not.throw();
    });
});

describe('PositionKalmanFilterNode', () => {
    it('weights measurements by accuracy and rejects outliers beyond the Mahalanobis threshold', async () => {
        const node = new PositionKalmanFilterNode({ processNoise: 0.01 });
        const mk = (t: number, x: number, acc: number) => {
            const p = new Absolute2DPosition(x, 0);
            p.timestamp = t;
            p.accuracy = acc;
            return frameAt(t, p);
        };
        const { out } = await run(node, [mk(0, 0, 0.1), mk(100, 0.02, 0.1), mk(200, 5, 10), mk(300, 0.01, 0.1), mk(400, 50, 0.1)]);
        const x = out.map((f) => (f.source!.position as Absolute2DPosition).x);
        expect(x[0]).to.equal(0);
        // a vague measurement at 5 m barely moves a precise track
        expect(x[2]).to.be.lessThan(0.2);
        // an outlier at 50 m with a claimed accuracy of 10 cm is rejected: the prediction comes out
        expect(Math.abs(x[4])).to.be.lessThan(0.2);
        expect(node.rejected).to.equal(1);
        // after good measurements the track is more precise than one measurement; a rejected one
        // leaves only the prediction, whose uncertainty grew
        const acc = out.map((f) => f.source!.position!.accuracy.valueOf());
        expect(acc[3]).to.be.lessThan(0.1);
        expect(acc[4]).to.be.greaterThan(acc[3]);
    });

    it('predicts on timeouts from the estimated velocity', async () => {
        const time = new VirtualTimeService();
        const node = new PositionKalmanFilterNode({ processNoise: 0.001, predictionInterval: 100, initialVelocitySigma: 10 });
        const out: DataFrame[] = [];
        const model = await ModelBuilder.create().addService(time).from().via(node).to(new CallbackSinkNode((f) => { out.push(f as DataFrame); })).build();
        for (let i = 0; i <= 10; i++) {
            const p = new Absolute2DPosition(i * 0.1, 0); // 1 m/s
            p.timestamp = i * 100;
            p.accuracy = 0.01;
            time.setTime(i * 100);
            await model.push(frameAt(i * 100, p));
            await model.whenIdle();
        }
        const measured = out.length;
        await time.advance(300);
        expect(out.length).to.equal(measured + 3);
        const last = out[out.length - 1].source!.position as Absolute2DPosition;
        expect(last.x).to.be.closeTo(1.3, 0.02);
        expect(last.timestamp).to.equal(1300);
        await model.destroy();
    });
});

describe('AccuracyModifierNode', () => {
    it('sets, scales and clamps accuracies', async () => {
        const p = new Absolute2DPosition(0, 0, LengthUnit.CENTIMETER);
        p.accuracy = 4;
        const { out } = await run(new AccuracyModifierNode({ factor: 3, offset: 1, max: 10 }), [frameAt(0, p)]);
        expect(out[0].source!.position!.accuracy.valueOf()).to.equal(10);
        const q = new Absolute2DPosition(0, 0);
        const r = await run(new AccuracyModifierNode({ value: 5, unit: LengthUnit.CENTIMETER }), [frameAt(0, q)]);
        expect(r.out[0].source!.position!.accuracy.valueIn(LengthUnit.METER)).to.be.closeTo(0.05, 1e-12);
        expect(TimeUnit.SECOND.convert(1, TimeUnit.MILLISECOND)).to.equal(1000);
    });
});

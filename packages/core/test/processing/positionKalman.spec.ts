import { expect } from 'chai';
import {
    Absolute2DPosition,
    Absolute3DPosition,
    AngleUnit,
    DataFrame,
    LengthUnit,
    Orientation,
    PositionKalmanFilterNode,
    PositionKalmanFilterOptions,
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

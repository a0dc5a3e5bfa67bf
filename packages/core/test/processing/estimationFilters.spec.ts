import { expect } from 'chai';
import { DenseMatrix } from '../../src/math/linalg/DenseMatrix';
import { InvalidValueError } from '../../src/utils/errors';
import { MotionModel, MotionModelOptions } from '../../src/nodes/processing/estimation/MotionModel';
import { MotionModel2D } from '../../src/nodes/processing/estimation/MotionModel2D';
import { MotionModel3D, rotationZYX } from '../../src/nodes/processing/estimation/MotionModel3D';
import { StateVariable, wrapAngle } from '../../src/nodes/processing/estimation/StateVariable';
import { ExtendedKalmanFilter } from '../../src/nodes/processing/estimation/ExtendedKalmanFilter';
import { UnscentedKalmanFilter } from '../../src/nodes/processing/estimation/UnscentedKalmanFilter';
import {
    FilterCommand,
    FilterMeasurement,
    angleStep,
    angularComponent,
    commandsAfter,
    commandsBefore,
    halfStep,
    innovation,
    predictMeasurement,
    symmetric,
    wrapState,
} from '../../src/nodes/processing/estimation/StateFilter';

// The filters and motion models on their own, against closed forms computed here.

const PI = Math.PI;

/** Small matrices (arrays of rows) for the expected values. */
function mul(a: number[][], b: number[][]): number[][] {
    return a.map((row) => b[0].map((_, j) => row.reduce((s, v, k) => s + v * b[k][j], 0)));
}
function tr(a: number[][]): number[][] {
    return a[0].map((_, j) => a.map((row) => row[j]));
}
function add(a: number[][], b: number[][]): number[][] {
    return a.map((row, i) => row.map((v, j) => v + b[i][j]));
}
function inv(a: number[][]): number[][] {
    return DenseMatrix.fromArray(a).inverse()!.toArray();
}
function diag(v: number[]): number[][] {
    return v.map((d, i) => v.map((_, j) => (i === j ? d : 0)));
}
function rows(flat: readonly number[], n: number): number[][] {
    return Array.from({ length: flat.length / n }, (_, i) => flat.slice(i * n, i * n + n));
}
function expectClose(actual: readonly number[], expected: readonly number[], tol: number): void {
    expect(actual.length).to.equal(expected.length);
    actual.forEach((v, i) => expect(v, `entry ${i}`).to.be.closeTo(expected[i], tol));
}

/** Elementary rotations and their derivatives. */
function Rx(r: number): number[][] {
    return [
        [1, 0, 0],
        [0, Math.cos(r), -Math.sin(r)],
        [0, Math.sin(r), Math.cos(r)],
    ];
}
function Ry(p: number): number[][] {
    return [
        [Math.cos(p), 0, Math.sin(p)],
        [0, 1, 0],
        [-Math.sin(p), 0, Math.cos(p)],
    ];
}
function Rz(y: number): number[][] {
    return [
        [Math.cos(y), -Math.sin(y), 0],
        [Math.sin(y), Math.cos(y), 0],
        [0, 0, 1],
    ];
}
function dRx(r: number): number[][] {
    return [
        [0, 0, 0],
        [0, -Math.sin(r), -Math.cos(r)],
        [0, Math.cos(r), -Math.sin(r)],
    ];
}
function dRy(p: number): number[][] {
    return [
        [-Math.sin(p), 0, Math.cos(p)],
        [0, 0, 0],
        [-Math.cos(p), 0, -Math.sin(p)],
    ];
}
function dRz(y: number): number[][] {
    return [
        [-Math.sin(y), -Math.cos(y), 0],
        [Math.cos(y), -Math.sin(y), 0],
        [0, 0, 0],
    ];
}
function R3(r: number, p: number, y: number): number[][] {
    return mul(Rz(y), mul(Ry(p), Rx(r)));
}

/** Test models. */
class Identity1D extends MotionModel {
    constructor(variable: StateVariable, options?: MotionModelOptions) {
        super([variable], options);
    }
    public transition(x: readonly number[]): number[] {
        return x.slice();
    }
}
/** x' = 2 x. */
class Double1D extends MotionModel {
    constructor() {
        super(['x']);
    }
    public transition(x: readonly number[]): number[] {
        return [2 * x[0]];
    }
}
/** yaw' = wrap(yaw + 0.05): a transition that wraps its own angle. */
class TurnWrapped extends MotionModel {
    constructor() {
        super(['yaw']);
    }
    public transition(x: readonly number[]): number[] {
        return [wrapAngle(x[0] + 0.05)];
    }
}
/** x' = x^2, recording the lengths of the states it is given. */
class Square1D extends MotionModel {
    public lengths: number[] = [];
    constructor() {
        super(['x'], { processNoise: { x: 0.2 } });
    }
    public transition(x: readonly number[]): number[] {
        this.lengths.push(x.length);
        return [x[0] * x[0]];
    }
}
/** Constant velocity in one dimension, in either order of the variables. */
class ConstantVelocity1D extends MotionModel {
    constructor(order: 'x-first' | 'vx-first') {
        super(order === 'x-first' ? ['x', 'vx'] : ['vx', 'x'], { processNoise: { x: 0.2, vx: 0.1 } });
    }
    public transition(s: readonly number[], dt: number): number[] {
        const ix = this.indexOf('x');
        const iv = this.indexOf('vx');
        const out = s.slice();
        out[ix] = s[ix] + s[iv] * dt;
        return out;
    }
}
/** Yaw first, then body velocities (yaw and velocities constant). */
class YawFirst extends MotionModel {
    constructor(variables: StateVariable[]) {
        super(variables, { processNoise: { yaw: 0.01 } });
    }
    public transition(s: readonly number[]): number[] {
        return s.slice();
    }
}

describe('estimation filters', () => {
    describe('wrapAngle', () => {
        it('keeps angles in (-pi, pi] as they are', () => {
            expect(wrapAngle(0.5)).to.equal(0.5);
            expect(wrapAngle(PI)).to.equal(PI);
            expect(wrapAngle(-3)).to.equal(-3);
        });

        it('maps -pi to pi and wraps angles outside by whole turns', () => {
            expect(wrapAngle(-PI)).to.equal(PI);
            expect(wrapAngle(7)).to.be.closeTo(7 - 2 * PI, 1e-15);
            expect(wrapAngle(-7)).to.be.closeTo(-7 + 2 * PI, 1e-15);
            expect(wrapAngle((3 * PI) / 2)).to.be.closeTo(-PI / 2, 1e-15);
            expect(wrapAngle(20)).to.be.closeTo(20 - 6 * PI, 1e-14);
        });
    });

    describe('MotionModel', () => {
        it('names the variables of the model when a process noise names another one', () => {
            expect(() => new MotionModel2D({ processNoise: { z: 1 } })).to.throw(
                InvalidValueError,
                'processNoise names "z", which is not a variable of this model (x, y, yaw, vx, vy, vyaw)',
            );
        });

        it('rejects a negative, infinite or NaN process noise', () => {
            expect(() => new MotionModel2D({ processNoise: { vx: -1 } })).to.throw(
                InvalidValueError,
                'processNoise.vx must be a finite number >= 0, got -1',
            );
            expect(() => new MotionModel2D({ processNoise: { vx: Infinity } })).to.throw(InvalidValueError, 'got Infinity');
            expect(() => new MotionModel2D({ processNoise: { vx: NaN } })).to.throw(InvalidValueError, 'got NaN');
            expect(new MotionModel2D({ processNoise: { vx: 0 } }).processNoise[3]).to.equal(0);
        });

        it('takes the default Jacobian with a step relative to the value (x = 1e9: no cancellation)', () => {
            const J = new Double1D().jacobian([1e9], 1);
            expect(J.data[0]).to.equal(2);
            expect(new Double1D().jacobian([0.3], 1).data[0]).to.be.closeTo(2, 1e-9);
        });

        it('wraps the differences of an angular variable in the default Jacobian', () => {
            // yaw' = wrap(yaw + 0.05) at yaw = pi - 0.05: the output jumps from pi to -pi, the slope is 1
            const J = new TurnWrapped().jacobian([PI - 0.05], 1);
            expect(J.data[0]).to.be.closeTo(1, 1e-6);
        });
    });

    describe('MotionModel2D', () => {
        it('holds ax and ay with acceleration', () => {
            const m = new MotionModel2D({ acceleration: true });
            expect(m.variables).to.deep.equal(['x', 'y', 'yaw', 'vx', 'vy', 'vyaw', 'ax', 'ay']);
            expect(m.acceleration).to.equal(true);
            expect(new MotionModel2D().acceleration).to.equal(false);
        });
    });

    describe('MotionModel3D', () => {
        const s = [1, 2, 3, 0.3, -0.4, 0.8, 1.5, -0.7, 0.4, 0.2, -0.3, 0.5, 0.6, -0.2, 0.9];
        const dt = 0.3;

        it('holds the acceleration only when asked', () => {
            const base = ['x', 'y', 'z', 'roll', 'pitch', 'yaw', 'vx', 'vy', 'vz', 'vroll', 'vpitch', 'vyaw'];
            expect(new MotionModel3D().variables).to.deep.equal(base);
            expect(new MotionModel3D().acceleration).to.equal(false);
            const a = new MotionModel3D({ acceleration: true });
            expect(a.variables).to.deep.equal([...base, 'ax', 'ay', 'az']);
            expect(a.acceleration).to.equal(true);
        });

        it('rotationZYX is Rz(yaw) Ry(pitch) Rx(roll)', () => {
            const R = rotationZYX(0.3, -0.4, 0.8);
            const E = R3(0.3, -0.4, 0.8);
            for (let i = 0; i < 3; i++) expectClose(R[i], E[i], 1e-15);
        });

        function checkTransition(out: number[], acc: boolean): void {
            const [x, y, z, roll, pitch, yaw, vx, vy, vz, wr, wp, wy] = s;
            const a = acc ? s.slice(12) : [0, 0, 0];
            const b = [vx * dt + (a[0] * dt * dt) / 2, vy * dt + (a[1] * dt * dt) / 2, vz * dt + (a[2] * dt * dt) / 2];
            const Rb = mul(R3(roll, pitch, yaw), [[b[0]], [b[1]], [b[2]]]).map((r) => r[0]);
            expectClose(out.slice(0, 3), [x + Rb[0], y + Rb[1], z + Rb[2]], 1e-12);
            // the Euler rates map back to the body angular velocity: w = E(roll, pitch) (droll, dpitch, dyaw)
            const [dr, dp, dy] = [(out[3] - roll) / dt, (out[4] - pitch) / dt, (out[5] - yaw) / dt];
            const cr = Math.cos(roll),
                sr = Math.sin(roll),
                cp = Math.cos(pitch),
                sp = Math.sin(pitch);
            expectClose([dr - sp * dy, cr * dp + sr * cp * dy, -sr * dp + cr * cp * dy], [wr, wp, wy], 1e-12);
            expectClose(out.slice(6), [vx + a[0] * dt, vy + a[1] * dt, vz + a[2] * dt, wr, wp, wy, ...(acc ? a : [])], 1e-12);
        }

        it('moves the position by R (v dt + a dt^2 / 2) and the angles by their Euler rates', () => {
            const out = new MotionModel3D({ acceleration: true }).transition(s, dt);
            expect(out).to.have.length(15);
            checkTransition(out, true);
        });

        it('without acceleration reads 12 variables and returns 12', () => {
            const out = new MotionModel3D().transition(s.slice(0, 12), dt);
            expect(out).to.have.length(12);
            checkTransition(out, false);
        });

        it('keeps cos(pitch) at least 1e-9 from zero, with its sign', () => {
            const m = new MotionModel3D();
            const at = (pitch: number) => m.transition([0, 0, 0, 0, pitch, 0, 0, 0, 0, 0, 0, 1e-3], 1);
            // dyaw = cos(roll) / cos(pitch) * vyaw with |cos(pitch)| taken as 1e-9: 1e-3 / 1e-9 = 1e6
            expect(at(PI / 2 - 1e-12)[5]).to.be.closeTo(1e6, 1e-3);
            expect(at(PI / 2 + 1e-12)[5]).to.be.closeTo(-1e6, 1e-3);
            expect(at(PI / 2 - 1e-12)[3]).to.be.closeTo(1e6, 1e-3);
            // away from the singularity the rate is 1e-3 / cos(pitch)
            expect(at(1.5)[5]).to.be.closeTo(1e-3 / Math.cos(1.5), 1e-15);
        });

        it('has the Jacobian of the transition (central differences against closed forms)', () => {
            const x = s.slice(0, 12);
            const J = rows(Array.from(new MotionModel3D().jacobian(x, dt).data), 12);
            const [roll, pitch, yaw] = [x[3], x[4], x[5]];
            const R = R3(roll, pitch, yaw);
            const [wp, wy] = [x[10], x[11]];
            for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) expect(J[i][6 + j]).to.be.closeTo(R[i][j] * dt, 1e-9);
            const cr = Math.cos(roll),
                sr = Math.sin(roll),
                cp = Math.cos(pitch);
            // d yaw' / d vyaw = cos(roll) / cos(pitch) dt; d roll' / d pitch = (sr wp + cr wy) / cos^2(pitch) dt
            expect(J[5][11]).to.be.closeTo((cr / cp) * dt, 1e-9);
            expect(J[3][4]).to.be.closeTo(((sr * wp + cr * wy) / (cp * cp)) * dt, 1e-8);
            // d x' / d yaw = (dRz/dyaw Ry Rx v dt)_x
            const dRv = mul(mul(dRz(yaw), mul(Ry(pitch), Rx(roll))), [[x[6] * dt], [x[7] * dt], [x[8] * dt]]);
            expect(J[0][5]).to.be.closeTo(dRv[0][0], 1e-9);
            expect(J[1][5]).to.be.closeTo(dRv[1][0], 1e-9);
        });
    });

    describe('StateFilter helpers', () => {
        it('wrapState wraps the angles of a state and nothing else', () => {
            const x = [0, 0, 4, 0, 0, 4];
            wrapState(new MotionModel2D(), x);
            expect(x).to.deep.equal([0, 0, 4 - 2 * PI, 0, 0, 4]);
        });

        it('symmetric averages the off-diagonal pairs and returns n x n entries only', () => {
            const P = symmetric([1, 2, 0, 4, 5, 6, 8, 7, 9], 3);
            expect(P).to.deep.equal([1, 3, 4, 3, 5, 6.5, 4, 6.5, 9]);
            expect(Object.keys(P)).to.deep.equal(['0', '1', '2', '3', '4', '5', '6', '7', '8']);
        });

        it('predictMeasurement rotates three body velocities by roll, pitch, yaw and reads the rest', () => {
            const model = new MotionModel3D();
            const x = [0, 0, 0, 0.3, -0.4, 0.8, 1.5, -0.7, 0.4, 0, 0, 0];
            const m: FilterMeasurement = { w: 3, idx: [6, 7, 8, 5], z: [0, 0, 0, 0], R: [], threshold: Infinity };
            const Rv = mul(R3(0.3, -0.4, 0.8), [[1.5], [-0.7], [0.4]]).map((r) => r[0]);
            expectClose(predictMeasurement(model, x, m), [...Rv, 0.8], 1e-15);
        });

        it('predictMeasurement finds yaw at index 0', () => {
            const model = new YawFirst(['yaw', 'vx', 'vy']);
            const m: FilterMeasurement = { w: 2, idx: [1, 2], z: [0, 0], R: [], threshold: Infinity };
            const h = predictMeasurement(model, [0.5, 2, 1], m);
            expectClose(h, [2 * Math.cos(0.5) - Math.sin(0.5), 2 * Math.sin(0.5) + Math.cos(0.5)], 1e-15);
        });

        it('angularComponent: only the directly observed angles', () => {
            const model = new MotionModel2D();
            const m = (w: number, idx: number[]): FilterMeasurement => ({ w, idx, z: [], R: [], threshold: Infinity });
            expect(angularComponent(model, m(0, [2, 0]), 0)).to.equal(true);
            expect(angularComponent(model, m(0, [2, 0]), 1)).to.equal(false);
            expect(angularComponent(model, m(2, [3, 4, 2]), 1)).to.equal(false);
            expect(angularComponent(model, m(2, [3, 4, 2]), 2)).to.equal(true);
            // the first w components are world-frame velocities, never angles
            expect(angularComponent(model, m(1, [2, 2]), 0)).to.equal(false);
        });

        it('innovation wraps angle differences only', () => {
            const model = new MotionModel2D();
            const m: FilterMeasurement = { w: 0, idx: [2, 0], z: [PI - 0.1, 5], R: [], threshold: Infinity };
            expectClose(innovation(model, m, [-PI + 0.1, 0.5]), [-0.2, 4.5], 1e-14);
        });

        it('halfStep moves toward the command by (u - x)(1 - exp(-half / tau)), at most the limit', () => {
            const c: FilterCommand = { i: 0, u: 5, timeConstant: 0.5, processNoise: 0 };
            const x = [2];
            const decay = Math.exp(-0.5);
            expect(halfStep(x, c, 0.25)).to.be.closeTo(decay, 1e-15);
            expect(x[0]).to.be.closeTo(2 + 3 * (1 - decay), 1e-15);
            const y = [2];
            expect(halfStep(y, { ...c, accelerationLimit: 1 }, 0.25)).to.equal(1);
            expect(y[0]).to.equal(2.25);
            // a step of exactly the limit is not limited: the derivative is still the decay
            const d = (5 - 2) * (1 - Math.exp(-0.25 / 0.5));
            const z = [2];
            expect(halfStep(z, { ...c, accelerationLimit: d / 0.25 }, 0.25)).to.equal(Math.exp(-0.25 / 0.5));
            expect(z[0]).to.equal(2 + d);
        });

        it('angleStep sets the rate to the wrapped turn toward the command over dt', () => {
            const c: FilterCommand = { i: 0, rate: 1, u: -3, timeConstant: 1, processNoise: 0 };
            const decay = Math.exp(-0.5);
            const turn = (-6 + 2 * PI) * (1 - decay); // from 3 to -3 the short way, through pi
            const x = [3, 0];
            expect(angleStep(x, c, 0.5)).to.be.closeTo(-(1 - decay) / 0.5, 1e-15);
            expect(x[0]).to.equal(3);
            expect(x[1]).to.be.closeTo(turn / 0.5, 1e-14);
            const y = [3, 0];
            expect(angleStep(y, { ...c, accelerationLimit: 0.1 }, 0.5)).to.equal(0);
            expect(y[1]).to.be.closeTo(0.1, 1e-15);
            const d = wrapAngle(-3 - 3) * (1 - decay);
            const z = [3, 0];
            expect(angleStep(z, { ...c, accelerationLimit: d / 0.5 }, 0.5)).to.equal(-(1 - decay) / 0.5);
        });

        it('commandsBefore: angles set their rates, velocities take a first half step; commandsAfter: the velocities only', () => {
            const vel: FilterCommand = { i: 1, u: 3, timeConstant: 1, processNoise: 0 };
            const ang: FilterCommand = { i: 0, rate: 2, u: 1, timeConstant: 1, processNoise: 0 };
            const x = [0, 1, 0];
            commandsBefore(x, 0.4, [vel, ang]);
            expectClose(x, [0, 1 + 2 * (1 - Math.exp(-0.2)), (1 - Math.exp(-0.4)) / 0.4], 1e-15);
            const y = [0, 1, 0];
            commandsAfter(y, 0.4, [vel, ang]);
            expectClose(y, [0, 1 + 2 * (1 - Math.exp(-0.2)), 0], 1e-15);
        });
    });

    /** The Kalman correction by hand: x + K y, P - K S K'. */
    function kalman(x: number[], P: number[][], H: number[][], R: number[][], y: number[]): { x: number[]; P: number[][] } {
        const S = add(mul(mul(H, P), tr(H)), R);
        const K = mul(mul(P, tr(H)), inv(S));
        const dx = mul(
            K,
            y.map((v) => [v]),
        ).map((r) => r[0]);
        return {
            x: x.map((v, i) => v + dx[i]),
            P: add(
                P,
                mul(mul(K, S), tr(K)).map((r) => r.map((v) => -v)),
            ),
        };
    }

    /** H of a world-velocity observation (w components) followed by direct ones, from the rotation's derivatives. */
    function velocityH(model: MotionModel, x: number[], w: number, idx: number[]): number[][] {
        const n = model.size;
        const ang = (['roll', 'pitch', 'yaw'] as const).map((v) => model.indexOf(v));
        const a = ang.map((i) => (i >= 0 ? x[i] : 0));
        const v = [0, 1, 2].map((i) => (i < w ? x[idx[i]] : 0));
        const R = R3(a[0], a[1], a[2]);
        const d = [
            mul(Rz(a[2]), mul(Ry(a[1]), dRx(a[0]))),
            mul(Rz(a[2]), mul(dRy(a[1]), Rx(a[0]))),
            mul(dRz(a[2]), mul(Ry(a[1]), Rx(a[0]))),
        ];
        return idx.map((col, i) => {
            const row = new Array<number>(n).fill(0);
            if (i >= w) {
                row[col] = 1;
                return row;
            }
            for (let j = 0; j < w; j++) row[idx[j]] += R[i][j];
            for (let q = 0; q < 3; q++) if (ang[q] >= 0) row[ang[q]] += d[q][i].reduce((s, r, j) => s + r * v[j], 0);
            return row;
        });
    }

    describe('ExtendedKalmanFilter', () => {
        it('accepts an innovation of exactly the threshold and takes the Kalman step', () => {
            const ekf = new ExtendedKalmanFilter(new Identity1D('x'));
            // S = 3 + 1 = 4, y = 2: Mahalanobis distance sqrt(2 * 2 / 4) = 1
            const s = { x: [0], P: [3] };
            expect(ekf.correct(s, { w: 0, idx: [0], z: [2], R: [1], threshold: 1 })).to.equal('accepted');
            expect(s.x).to.deep.equal([1.5]);
            expect(s.P).to.deep.equal([0.75]);
            const t = { x: [0], P: [3] };
            expect(ekf.correct(t, { w: 0, idx: [0], z: [2], R: [1], threshold: 0.999 })).to.equal('rejected');
            expect(t).to.deep.equal({ x: [0], P: [3] });
        });

        it('returns not-positive-definite when the innovation covariance has no Cholesky factor', () => {
            const ekf = new ExtendedKalmanFilter(new Identity1D('x'));
            const s = { x: [0], P: [3] };
            expect(ekf.correct(s, { w: 0, idx: [0], z: [2], R: [-4], threshold: Infinity })).to.equal('not-positive-definite');
            expect(s).to.deep.equal({ x: [0], P: [3] });
        });

        it('predicts P = F P F^T + Q dt and wraps the yaw (no commands)', () => {
            const model = new MotionModel2D();
            const ekf = new ExtendedKalmanFilter(model);
            const s = { x: [0, 0, 3, 1, 0, 2], P: diag([1, 1, 1, 1, 1, 1]).flat() };
            ekf.predict(s, 0.5);
            expect(Object.keys(s.x)).to.have.length(6);
            expectClose(s.x, [0.5 * Math.cos(3), 0.5 * Math.sin(3), 4 - 2 * PI, 1, 0, 2], 1e-15);
        });

        // velocity command, first-order toward u = 2 with tau = 1 over dt = 0.5: each half step scales vx by g
        const g = Math.exp(-0.25);
        const cmdNoise = 0.3;
        for (const order of ['x-first', 'vx-first'] as const) {
            it(`composes a velocity command's half steps with the transition (${order})`, () => {
                const model = new ConstantVelocity1D(order);
                const ix = model.indexOf('x');
                const iv = model.indexOf('vx');
                const ekf = new ExtendedKalmanFilter(model);
                const P0 = [
                    [0, 0],
                    [0, 0],
                ];
                P0[ix][ix] = 0.3;
                P0[iv][iv] = 0.4;
                P0[ix][iv] = P0[iv][ix] = 0.1;
                const x0 = [0, 0];
                x0[iv] = 1;
                const s = { x: x0.slice(), P: P0.flat() };
                ekf.predict(s, 0.5, [{ i: iv, u: 2, timeConstant: 1, processNoise: cmdNoise }]);
                const v1 = 2 - g; // 1 + (2 - 1)(1 - g)
                const xe = [0, 0];
                xe[ix] = 0.5 * v1;
                xe[iv] = 2 - g * g;
                expectClose(s.x, xe, 1e-15);
                const J = [
                    [0, 0],
                    [0, 0],
                ];
                J[ix][ix] = 1;
                J[ix][iv] = g * 0.5;
                J[iv][iv] = g * g;
                const Q = [
                    [0, 0],
                    [0, 0],
                ];
                Q[ix][ix] = 0.2 * 0.5;
                Q[iv][iv] = (0.1 + cmdNoise) * 0.5;
                // the models here take the default (central difference) Jacobian, right to ~1e-10
                expectClose(s.P, add(mul(mul(J, P0), tr(J)), Q).flat(), 1e-9);
            });
        }

        function checkVelocityCorrection(
            model: MotionModel,
            x: number[],
            P: number[][],
            w: number,
            idx: number[],
            z: number[],
            R: number[],
        ) {
            const ekf = new ExtendedKalmanFilter(model);
            const k = idx.length;
            const m: FilterMeasurement = { w, idx, z, R, threshold: Infinity };
            const H = velocityH(model, x, w, idx);
            const hx = predictMeasurement(model, x, m);
            const y = z.map((v, i) => v - hx[i]);
            const e = kalman(x, P, H, rows(R, k), y);
            const s = { x: x.slice(), P: P.flat() };
            expect(ekf.correct(s, m)).to.equal('accepted');
            expectClose(s.x, e.x, 1e-9);
            expectClose(s.P, e.P.flat(), 1e-9);
        }

        it('corrects with world-frame velocities in 2D through H = [dR/dyaw v, R]', () => {
            const P = diag([0.5, 0.5, 0.4, 0.3, 0.2, 0.1]);
            P[2][3] = P[3][2] = 0.05;
            checkVelocityCorrection(new MotionModel2D(), [0, 0, 0.6, 1.2, -0.5, 0], P, 2, [3, 4], [0.9, 0.4], [0.04, 0, 0, 0.04]);
        });

        it('corrects with world-frame velocities when yaw is the first variable', () => {
            checkVelocityCorrection(
                new YawFirst(['yaw', 'vx', 'vy']),
                [0.6, 1.2, -0.5],
                diag([0.4, 0.3, 0.2]),
                2,
                [1, 2],
                [0.9, 0.4],
                [0.04, 0, 0, 0.04],
            );
        });

        it('corrects with world-frame velocities in a model with pitch and yaw but no roll', () => {
            // the missing roll has a non-zero derivative here (d/droll of the y component is sin(yaw) sin(pitch) vy)
            const model = new YawFirst(['pitch', 'yaw', 'vx', 'vy']);
            checkVelocityCorrection(model, [0.4, 0.7, 1.2, -0.8], diag([0.3, 0.4, 0.3, 0.2]), 2, [2, 3], [0.9, 0.4], [0.04, 0, 0, 0.04]);
        });

        it('corrects with three world-frame velocities and the yaw in 3D', () => {
            const x = [0, 0, 0, 0.3, -0.4, 0.8, 1.5, -0.7, 0.4, 0, 0, 0];
            const P = diag([1, 1, 1, 0.3, 0.25, 0.2, 0.5, 0.4, 0.3, 1, 1, 1]);
            P[3][6] = P[6][3] = 0.05;
            P[5][7] = P[7][5] = -0.04;
            const R = diag([0.02, 0.03, 0.04, 0.01]).flat();
            checkVelocityCorrection(new MotionModel3D(), x, P, 3, [6, 7, 8, 5], [0.2, 1.4, -0.9, 1.1], R);
        });
    });

    describe('UnscentedKalmanFilter', () => {
        it('predicts the mean and variance of x^2 in closed form (alpha 1, beta 2, kappa 0.5)', () => {
            // n = 1: mean m^2 + P, variance 4 m^2 P + (alpha^2 kappa + beta) P^2, plus Q dt
            const model = new Square1D();
            const ukf = new UnscentedKalmanFilter(model, { alpha: 1, beta: 2, kappa: 0.5 });
            const s = { x: [0.7], P: [0.3] };
            ukf.predict(s, 0.5);
            expect(s.x[0]).to.be.closeTo(0.49 + 0.3, 1e-14);
            expect(s.P[0]).to.be.closeTo(4 * 0.49 * 0.3 + 2.5 * 0.09 + 0.2 * 0.5, 1e-14);
            expect(model.lengths).to.deep.equal([1, 1, 1]);
        });

        it('with the default parameters (alpha 0.001, beta 2, kappa 0) the variance of x^2 is 4 m^2 P + 2 P^2 + Q dt', () => {
            const s = { x: [0.7], P: [0.3] };
            new UnscentedKalmanFilter(new Square1D()).predict(s, 0.5);
            expect(s.x[0]).to.be.closeTo(0.79, 1e-9);
            expect(s.P[0]).to.be.closeTo(4 * 0.49 * 0.3 + 2 * 0.09 + 0.1, 1e-6);
        });

        it('falls back to the extended filter where P has no Cholesky factor', () => {
            const model = new ConstantVelocity1D('x-first');
            const P0 = [
                [1, 2],
                [2, 1],
            ];
            const s = { x: [0, 1], P: P0.flat() };
            new UnscentedKalmanFilter(model).predict(s, 0.5);
            const F = [
                [1, 0.5],
                [0, 1],
            ];
            expectClose(s.x, [0.5, 1], 1e-15);
            expectClose(s.P, add(mul(mul(F, P0), tr(F)), diag([0.1, 0.05])).flat(), 1e-9);
            // the correction too: S = 1 + 1, K = P H' / S = (0.5, 1)
            const t = { x: [0, 1], P: P0.flat() };
            expect(new UnscentedKalmanFilter(model).correct(t, { w: 0, idx: [0], z: [2], R: [1], threshold: Infinity })).to.equal(
                'accepted',
            );
            const e = kalman([0, 1], P0, [[1, 0]], [[1]], [2]);
            expectClose(t.x, e.x, 1e-15);
            expectClose(t.x, [1, 3], 1e-15);
        });

        it('predicts exactly through a velocity command on a linear model', () => {
            const model = new ConstantVelocity1D('x-first');
            const g = Math.exp(-0.25);
            const P0 = [
                [0.3, 0.1],
                [0.1, 0.4],
            ];
            const s = { x: [0, 1], P: P0.flat() };
            new UnscentedKalmanFilter(model, { alpha: 1 }).predict(s, 0.5, [{ i: 1, u: 2, timeConstant: 1, processNoise: 0.3 }]);
            expectClose(s.x, [0.5 * (2 - g), 2 - g * g], 1e-14);
            const J = [
                [1, 0.5 * g],
                [0, g * g],
            ];
            expectClose(s.P, add(mul(mul(J, P0), tr(J)), diag([0.1, 0.4 * 0.5])).flat(), 1e-14);
        });

        // a yaw with variance 12 (alpha 1, n = 1: sigma points yaw +- sqrt(12), beyond pi): the
        // deviations are wrapped, +-(sqrt(12) - 2 pi)
        const sg = Math.sqrt(12);
        const wrapped2 = (2 * PI - sg) ** 2;

        it('wraps the deviations of an angle in the prediction', () => {
            const s = { x: [0.4], P: [12] };
            new UnscentedKalmanFilter(new Identity1D('yaw', { processNoise: { yaw: 0.1 } }), { alpha: 1 }).predict(s, 0.5);
            expect(s.x[0]).to.be.closeTo(0.4, 1e-14);
            // wc0 * 0 + 2 * (1/2) * wrapped^2
            expect(s.P[0]).to.be.closeTo(wrapped2 + 0.05, 1e-13);
        });

        it('wraps the deviations of a measured angle and of the state in the correction', () => {
            const s = { x: [0.4], P: [12] };
            const ukf = new UnscentedKalmanFilter(new Identity1D('yaw'), { alpha: 1 });
            expect(ukf.correct(s, { w: 0, idx: [0], z: [0.9], R: [0.5], threshold: Infinity })).to.equal('accepted');
            const S = wrapped2 + 0.5;
            const K = wrapped2 / S;
            expect(s.x[0]).to.be.closeTo(0.4 + K * 0.5, 1e-13);
            expect(s.P[0]).to.be.closeTo(12 - K * K * S, 1e-12);
        });

        it('corrects a nonlinear observation with the sigma points (cos(yaw) vx), not the linearisation', () => {
            // alpha 1, beta 2, kappa 0, n = 2: spread 2, weights wm0 = 0, wc0 = 2, wi = 1/4; P = diag(1/2, 1/2)
            // puts the sigma points at yaw +-1 and vx 1 +- 1. With c = (1 - cos 1) / 2: zhat = 1 - c,
            // S = 3 c^2 + 1/2 + R, cross covariance (0, 1/2).
            const model = new YawFirst(['yaw', 'vx']);
            const ukf = new UnscentedKalmanFilter(model, { alpha: 1 });
            const s = { x: [0, 1], P: [0.5, 0, 0, 0.5] };
            expect(ukf.correct(s, { w: 1, idx: [1], z: [1.3], R: [0.1], threshold: Infinity })).to.equal('accepted');
            const c = (1 - Math.cos(1)) / 2;
            const S = 3 * c * c + 0.5 + 0.1;
            const y = 1.3 - (1 - c);
            expectClose(s.x, [0, 1 + (0.5 * y) / S], 1e-14);
            expectClose(s.P, [0.5, 0, 0, 0.5 - 0.25 / S], 1e-14);
        });

        it('returns not-positive-definite when S has no Cholesky factor', () => {
            const s = { x: [0], P: [1] };
            const ukf = new UnscentedKalmanFilter(new Identity1D('x'));
            expect(ukf.correct(s, { w: 0, idx: [0], z: [1], R: [-100], threshold: Infinity })).to.equal('not-positive-definite');
            expect(s).to.deep.equal({ x: [0], P: [1] });
        });
    });
});

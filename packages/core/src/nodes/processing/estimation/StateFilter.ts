import { MotionModel } from './MotionModel';
import { rotationZYX } from './MotionModel3D';
import { StateVariable, wrapAngle } from './StateVariable';

/**
 * One measurement as a filter uses it: the state indices it observes, its values and their
 * covariance (k x k, row-major), and its Mahalanobis threshold.
 * @internal
 */
export interface FilterMeasurement {
    /**
     * How many of the first components are world-frame velocities (from a differential position
     * input): their prediction is R(roll, pitch, yaw) (vx, vy[, vz]) of the body-frame velocities
     * `idx[0..w)`, a nonlinear observation. The others observe the state variable `idx[i]` directly.
     */
    w: number;
    idx: number[];
    z: number[];
    R: number[];
    threshold: number;
}

/** A state and its covariance (n x n, row-major), changed in place by a filter. @internal */
export interface FilterState {
    x: number[];
    P: number[];
}

/**
 * A control input in force during a prediction (robot_localization's `use_control`): the state
 * variables `idx` move toward the commanded `u` with a first-order time constant (s) and an
 * optional acceleration limit (unit/s per s); `processNoise` (per idx, unit^2/s) is added.
 * @internal
 */
export interface FilterControl {
    idx: number[];
    u: number[];
    timeConstant: number;
    accelerationLimit?: number;
    processNoise: number[];
}

/** What a correction did. @internal */
export type FilterOutcome = 'accepted' | 'rejected' | 'not-positive-definite';

/**
 * The predict / correct steps of a Kalman filter over a {@link MotionModel}: the extended
 * (linearised) and the unscented (sigma-point) forms implement it.
 * @internal
 */
export interface StateFilter {
    /** Predict the state `dt` seconds ahead (with the control in force, if any). */
    predict(s: FilterState, dt: number, control?: FilterControl): void;
    /** Correct the state with a measurement, unless it is beyond its threshold. */
    correct(s: FilterState, m: FilterMeasurement): FilterOutcome;
}

/** Wrap the angular components of a state to (-pi, pi]. @internal */
export function wrapState(model: MotionModel, x: number[]): void {
    const angular = model.angular;
    for (let i = 0; i < x.length; i++) if (angular[i]) x[i] = wrapAngle(x[i]);
}

/** The symmetric part of an n x n matrix, (A + A') / 2, as a plain array. @internal */
export function symmetric(data: ArrayLike<number>, n: number): number[] {
    const P = Array.from(data);
    for (let i = 0; i < n; i++)
        for (let j = i + 1; j < n; j++) {
            const v = (P[i * n + j] + P[j * n + i]) / 2;
            P[i * n + j] = v;
            P[j * n + i] = v;
        }
    return P;
}

const ANGLES: StateVariable[] = ['roll', 'pitch', 'yaw'];

/**
 * The predicted measurement h(x): world-frame velocities (the first `w` components) are the
 * body-frame velocities rotated by the state's roll, pitch and yaw; the others are the state
 * variables themselves.
 * @internal
 */
export function predictMeasurement(model: MotionModel, x: readonly number[], m: FilterMeasurement): number[] {
    const k = m.idx.length;
    const h = new Array<number>(k);
    const w = m.w;
    if (w > 0) {
        const a = ANGLES.map((v) => {
            const i = model.indexOf(v);
            return i >= 0 ? x[i] : 0;
        });
        const v = [0, 0, 0];
        for (let i = 0; i < w; i++) v[i] = x[m.idx[i]];
        const R = rotationZYX(a[0], a[1], a[2]);
        for (let i = 0; i < w; i++) h[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
    }
    for (let i = w; i < k; i++) h[i] = x[m.idx[i]];
    return h;
}

/** Whether component i of a measurement is an angle (its differences wrap). @internal */
export function angularComponent(model: MotionModel, m: FilterMeasurement, i: number): boolean {
    return i >= m.w && model.angular[m.idx[i]];
}

/** The innovation z - h, with angular components wrapped. @internal */
export function innovation(model: MotionModel, m: FilterMeasurement, h: readonly number[]): number[] {
    return m.z.map((z, i) => (angularComponent(model, m, i) ? wrapAngle(z - h[i]) : z - h[i]));
}

/**
 * Apply the control law to a predicted state in place: each commanded variable moves toward its
 * command, `u + (v - u) exp(-dt / tau)`, by at most `accelerationLimit * dt`. Adds the control's
 * process noise to `q` when given. Returns, per commanded variable, the derivative of the new
 * value with respect to the old (exp(-dt / tau), or 1 where the limit applied).
 * @internal
 */
export function applyControl(x: number[], dt: number, c: FilterControl, q?: number[]): number[] {
    const decay = Math.exp(-dt / c.timeConstant);
    const limit = c.accelerationLimit !== undefined ? c.accelerationLimit * dt : Infinity;
    return c.idx.map((i, j) => {
        const d = (c.u[j] - x[i]) * (1 - decay);
        const limited = Math.abs(d) > limit;
        x[i] += limited ? Math.sign(d) * limit : d;
        if (q) q[i] += c.processNoise[j] * dt;
        return limited ? 1 : decay;
    });
}

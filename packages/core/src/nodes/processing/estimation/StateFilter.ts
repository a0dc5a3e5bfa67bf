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
 * One commanded state variable during a prediction (robot_localization's `use_control`, see
 * EstimatorControl): variable `i` moves toward the command `u` with a first-order time constant
 * (s), by at most `accelerationLimit` per second; `processNoise` (unit^2/s) is added to its
 * variance. A commanded angle (`rate` is the index of its rate) sets that rate for the step.
 * @internal
 */
export interface FilterCommand {
    i: number;
    u: number;
    timeConstant: number;
    accelerationLimit?: number;
    processNoise: number;
    rate?: number;
}

/** What a correction did. @internal */
export type FilterOutcome = 'accepted' | 'rejected' | 'not-positive-definite';

/**
 * The predict / correct steps of a Kalman filter over a {@link MotionModel}: the extended
 * (linearised) and the unscented (sigma-point) forms implement it.
 * @internal
 */
export interface StateFilter {
    /** Predict the state `dt` seconds ahead under the commands in force (none by default). */
    predict(s: FilterState, dt: number, commands?: FilterCommand[]): void;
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
 * One half of a commanded velocity's law over `half` seconds, in place: x[i] moves toward u by
 * `(u - x[i]) (1 - exp(-half / tau))`, at most `accelerationLimit * half`. Returns the
 * derivative of the new value with respect to the old (the decay, or 1 where the limit applied).
 * @internal
 */
export function halfStep(x: number[], c: FilterCommand, half: number): number {
    const decay = Math.exp(-half / c.timeConstant);
    const limit = c.accelerationLimit !== undefined ? c.accelerationLimit * half : Infinity;
    const d = (c.u - x[c.i]) * (1 - decay);
    const limited = Math.abs(d) > limit;
    x[c.i] += limited ? Math.sign(d) * limit : d;
    return limited ? 1 : decay;
}

/**
 * A commanded angle's step over dt seconds, in place: the angle is to move by
 * `d = wrap(u - a) (1 - exp(-dt / tau))` (at most `accelerationLimit * dt`, the largest turn
 * rate), so its rate is set to d / dt for the step. Returns d(rate)/d(angle): -(1 - decay) / dt,
 * or 0 where the limit applied.
 * @internal
 */
export function angleStep(x: number[], c: FilterCommand, dt: number): number {
    const decay = Math.exp(-dt / c.timeConstant);
    const limit = c.accelerationLimit !== undefined ? c.accelerationLimit * dt : Infinity;
    const d = wrapAngle(c.u - x[c.i]) * (1 - decay);
    const limited = Math.abs(d) > limit;
    x[c.rate!] = (limited ? Math.sign(d) * limit : d) / dt;
    return limited ? 0 : -(1 - decay) / dt;
}

/**
 * The commands' part before the motion model's transition, in place (angles set their rates,
 * velocities take their first half step), and after it (the velocities' second half step). Used
 * by the unscented filter on each sigma point; the extended filter composes their Jacobians.
 * @internal
 */
export function commandsBefore(x: number[], dt: number, commands: readonly FilterCommand[]): void {
    for (const c of commands) {
        if (c.rate !== undefined) angleStep(x, c, dt);
        else halfStep(x, c, dt / 2);
    }
}

/** @internal see {@link commandsBefore} */
export function commandsAfter(x: number[], dt: number, commands: readonly FilterCommand[]): void {
    for (const c of commands) if (c.rate === undefined) halfStep(x, c, dt / 2);
}

import { DenseMatrix } from '../../../math/linalg/DenseMatrix';
import { InvalidValueError } from '../../../utils/errors';
import { ANGLE_VARIABLES, StateVariable } from './StateVariable';

/** Options every motion model takes. */
export interface MotionModelOptions {
    /**
     * Process noise per state variable, as a variance added per second of prediction
     * (unit^2/s: m^2/s for positions, rad^2/s for angles, (m/s)^2/s for velocities, ...): the
     * prediction over dt adds `processNoise[v] * dt` to the variance of v, as robot_localization's
     * `process_noise_covariance` does. Variables left out take the model's defaults
     * (robot_localization's diagonal).
     */
    processNoise?: Partial<Record<StateVariable, number>>;
}

/** robot_localization's default process noise diagonal (params/ekf.yaml), per second. */
export const DEFAULT_PROCESS_NOISE: Readonly<Record<StateVariable, number>> = {
    x: 0.05,
    y: 0.05,
    z: 0.06,
    roll: 0.03,
    pitch: 0.03,
    yaw: 0.06,
    vx: 0.025,
    vy: 0.025,
    vz: 0.04,
    vroll: 0.01,
    vpitch: 0.01,
    vyaw: 0.02,
    ax: 0.01,
    ay: 0.01,
    az: 0.015,
};

/**
 * A motion model of a {@link StateEstimationNode}: the state variables it holds, the state
 * transition over a time step (possibly nonlinear) and its Jacobian, and the process noise.
 * Velocities and accelerations are in the body frame (robot_localization's convention), so a
 * velocity measurement in the object's frame is a linear observation of the state.
 *
 * Subclasses implement {@link transition}; {@link jacobian} defaults to central differences,
 * override it with the analytic one where it is known.
 *
 * @example
 * ```ts
 * class ConstantPosition1D extends MotionModel {
 *   constructor() { super(['x']); }
 *   public transition(x: number[]): number[] { return x.slice(); }
 * }
 * ```
 */
export abstract class MotionModel {
    /** The variables of the state vector, in order. */
    public readonly variables: readonly StateVariable[];
    /** Process noise per variable, unit^2 per second (same order as {@link variables}). */
    public readonly processNoise: readonly number[];
    /** Whether each variable is an angle (same order as {@link variables}). */
    public readonly angular: readonly boolean[];
    private readonly index: Map<StateVariable, number>;

    constructor(variables: readonly StateVariable[], options: MotionModelOptions = {}) {
        this.variables = variables;
        this.index = new Map(variables.map((v, i) => [v, i]));
        for (const key of Object.keys(options.processNoise ?? {})) {
            if (!this.index.has(key as StateVariable))
                throw new InvalidValueError(`processNoise names "${key}", which is not a variable of this model (${variables.join(', ')})`);
        }
        this.processNoise = variables.map((v) => {
            const q = options.processNoise?.[v] ?? DEFAULT_PROCESS_NOISE[v];
            if (!(q >= 0) || !Number.isFinite(q)) throw new InvalidValueError(`processNoise.${v} must be a finite number >= 0, got ${q}`);
            return q;
        });
        this.angular = variables.map((v) => ANGLE_VARIABLES.includes(v));
    }

    /** Number of state variables. */
    public get size(): number {
        return this.variables.length;
    }

    /** The position of a variable in the state vector, or -1 if the model does not hold it. */
    public indexOf(variable: StateVariable): number {
        return this.index.get(variable) ?? -1;
    }

    /** Whether the model holds a variable. */
    public has(variable: StateVariable): boolean {
        return this.index.has(variable);
    }

    /** The state after `dt` seconds (angles need not be wrapped). */
    public abstract transition(x: readonly number[], dt: number): number[];

    /** The Jacobian of {@link transition} with respect to the state at `x` (central differences by default). */
    public jacobian(x: readonly number[], dt: number): DenseMatrix {
        const n = this.size;
        const J = new DenseMatrix(n, n);
        for (let j = 0; j < n; j++) {
            const h = 1e-6 * Math.max(1, Math.abs(x[j]));
            const xp = x.slice();
            const xm = x.slice();
            xp[j] += h;
            xm[j] -= h;
            const fp = this.transition(xp, dt);
            const fm = this.transition(xm, dt);
            for (let i = 0; i < n; i++) {
                let d = fp[i] - fm[i];
                if (this.angular[i]) d = Math.atan2(Math.sin(d), Math.cos(d));
                J.data[i * n + j] = d / (2 * h);
            }
        }
        return J;
    }
}

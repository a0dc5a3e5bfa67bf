import { DenseMatrix } from '../../../math/linalg/DenseMatrix';
import { MotionModel, MotionModelOptions } from './MotionModel';

/** Options of a {@link MotionModel2D}. */
export interface MotionModel2DOptions extends MotionModelOptions {
    /** Also hold the body-frame linear acceleration (ax, ay) as state (constant acceleration). Default false (constant velocity). */
    acceleration?: boolean;
    /**
     * Rotate each step's displacement by the yaw at the step's midpoint, `yaw + vyaw dt / 2`,
     * instead of the yaw at its start: for a turning object (constant turn rate) the direction of
     * the step is then exact and only its length is off by O(dt³) (the chord of the arc), where
     * the start yaw is off by half the turn of the step. Default false (robot_localization's
     * first-order step).
     */
    midpoint?: boolean;
}

/**
 * Planar motion (robot_localization's `two_d_mode`): state x, y (m), yaw (rad), body-frame
 * vx, vy (m/s), yaw rate vyaw (rad/s), and optionally body-frame ax, ay (m/s^2). Over dt the
 * position moves by the body velocity rotated by the yaw, `p += R(yaw) (v dt + a dt^2 / 2)`,
 * `yaw += vyaw dt`, `v += a dt`, with `midpoint: true` the yaw of the step's midpoint in R. The
 * Jacobian is analytic.
 *
 * @example
 * ```ts
 * const model = new MotionModel2D({ processNoise: { vx: 0.5, vy: 0.5 } });
 * model.transition([0, 0, Math.PI / 2, 1, 0, 0], 2); // [~0, 2, pi/2, 1, 0, 0]
 * ```
 */
export class MotionModel2D extends MotionModel {
    /** Whether ax, ay are part of the state. */
    public readonly acceleration: boolean;
    /** Whether a step is rotated by its midpoint yaw. */
    public readonly midpoint: boolean;

    constructor(options: MotionModel2DOptions = {}) {
        super(options.acceleration ? ['x', 'y', 'yaw', 'vx', 'vy', 'vyaw', 'ax', 'ay'] : ['x', 'y', 'yaw', 'vx', 'vy', 'vyaw'], options);
        this.acceleration = options.acceleration ?? false;
        this.midpoint = options.midpoint ?? false;
    }

    public transition(s: readonly number[], dt: number): number[] {
        const [x, y, yaw, vx, vy, vyaw] = s;
        const { ax, ay, c, sn, dx, dy } = this.step(s, dt);
        const out = [x + c * dx - sn * dy, y + sn * dx + c * dy, yaw + vyaw * dt, vx + ax * dt, vy + ay * dt, vyaw];
        if (this.acceleration) out.push(ax, ay);
        return out;
    }

    public jacobian(s: readonly number[], dt: number): DenseMatrix {
        const n = this.size;
        const J = DenseMatrix.identity(n);
        const { c, sn, h, dx, dy } = this.step(s, dt);
        const d = J.data;
        // rows: 0 x, 1 y, 2 yaw, 3 vx, 4 vy, 5 vyaw, 6 ax, 7 ay
        d[0 * n + 2] = -sn * dx - c * dy;
        d[1 * n + 2] = c * dx - sn * dy;
        d[0 * n + 3] = c * dt;
        d[0 * n + 4] = -sn * dt;
        d[1 * n + 3] = sn * dt;
        d[1 * n + 4] = c * dt;
        d[2 * n + 5] = dt;
        if (this.midpoint) {
            // R depends on yaw + vyaw dt / 2
            d[0 * n + 5] = d[0 * n + 2] * dt * 0.5;
            d[1 * n + 5] = d[1 * n + 2] * dt * 0.5;
        }
        if (this.acceleration) {
            d[0 * n + 6] = c * h;
            d[0 * n + 7] = -sn * h;
            d[1 * n + 6] = sn * h;
            d[1 * n + 7] = c * h;
            d[3 * n + 6] = dt;
            d[4 * n + 7] = dt;
        }
        return J;
    }

    /** The body-frame displacement over dt (dx, dy) with the yaw's cosine and sine, shared by the transition and its Jacobian. */
    private step(s: readonly number[], dt: number): { ax: number; ay: number; c: number; sn: number; h: number; dx: number; dy: number } {
        const ax = this.acceleration ? s[6] : 0;
        const ay = this.acceleration ? s[7] : 0;
        const h = 0.5 * dt * dt;
        const yaw = this.midpoint ? s[2] + s[5] * dt * 0.5 : s[2];
        return { ax, ay, c: Math.cos(yaw), sn: Math.sin(yaw), h, dx: s[3] * dt + ax * h, dy: s[4] * dt + ay * h };
    }
}

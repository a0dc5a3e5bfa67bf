import { MotionModel, MotionModelOptions } from './MotionModel';

/** Options of a {@link MotionModel3D}. */
export interface MotionModel3DOptions extends MotionModelOptions {
    /** Also hold the body-frame linear acceleration (ax, ay, az) as state. Default false (constant velocity). */
    acceleration?: boolean;
}

/**
 * Omnidirectional 3D motion, robot_localization's model: position x, y, z (m), orientation roll,
 * pitch, yaw (rad, ZYX: yaw about +Z, then pitch, then roll), body-frame linear velocity
 * vx, vy, vz (m/s), body-frame angular velocity vroll, vpitch, vyaw (rad/s), and optionally
 * body-frame linear acceleration ax, ay, az (m/s^2). Over dt the position moves by
 * `R(roll, pitch, yaw) (v dt + a dt^2 / 2)` and the Euler angles by their rates from the body
 * angular velocity. The Jacobian is taken by central differences.
 *
 * @example
 * ```ts
 * const model = new MotionModel3D({ acceleration: true, processNoise: { az: 0.1 } });
 * ```
 */
export class MotionModel3D extends MotionModel {
    /** Whether ax, ay, az are part of the state. */
    public readonly acceleration: boolean;

    constructor(options: MotionModel3DOptions = {}) {
        const base = ['x', 'y', 'z', 'roll', 'pitch', 'yaw', 'vx', 'vy', 'vz', 'vroll', 'vpitch', 'vyaw'] as const;
        super(options.acceleration ? [...base, 'ax', 'ay', 'az'] : [...base], options);
        this.acceleration = options.acceleration ?? false;
    }

    public transition(s: readonly number[], dt: number): number[] {
        const [x, y, z, roll, pitch, yaw, vx, vy, vz, wr, wp, wy] = s;
        const ax = this.acceleration ? s[12] : 0;
        const ay = this.acceleration ? s[13] : 0;
        const az = this.acceleration ? s[14] : 0;
        const cr = Math.cos(roll),
            sr = Math.sin(roll);
        const cp = Math.cos(pitch),
            sp = Math.sin(pitch);
        const cy = Math.cos(yaw),
            sy = Math.sin(yaw);
        const h = 0.5 * dt * dt;
        const bx = vx * dt + ax * h;
        const by = vy * dt + ay * h;
        const bz = vz * dt + az * h;
        const R = rotationFromTrig(cr, sr, cp, sp, cy, sy);
        const px = R[0][0] * bx + R[0][1] * by + R[0][2] * bz;
        const py = R[1][0] * bx + R[1][1] * by + R[1][2] * bz;
        const pz = R[2][0] * bx + R[2][1] * by + R[2][2] * bz;
        // Euler rates from body rates (singular at pitch = +-90 degrees; cos(pitch) kept away from 0)
        const cpSafe = Math.abs(cp) < 1e-9 ? (cp < 0 ? -1e-9 : 1e-9) : cp;
        const tp = sp / cpSafe;
        const droll = wr + sr * tp * wp + cr * tp * wy;
        const dpitch = cr * wp - sr * wy;
        const dyaw = (sr / cpSafe) * wp + (cr / cpSafe) * wy;
        const out = [
            x + px,
            y + py,
            z + pz,
            roll + droll * dt,
            pitch + dpitch * dt,
            yaw + dyaw * dt,
            vx + ax * dt,
            vy + ay * dt,
            vz + az * dt,
            wr,
            wp,
            wy,
        ];
        if (this.acceleration) out.push(ax, ay, az);
        return out;
    }
}

/** The rotation matrix Rz(yaw) Ry(pitch) Rx(roll) (the ZYX convention of {@link MotionModel3D}), rows. */
export function rotationZYX(roll: number, pitch: number, yaw: number): number[][] {
    return rotationFromTrig(Math.cos(roll), Math.sin(roll), Math.cos(pitch), Math.sin(pitch), Math.cos(yaw), Math.sin(yaw));
}

/** {@link rotationZYX} from the cosines and sines of roll, pitch and yaw. */
function rotationFromTrig(cr: number, sr: number, cp: number, sp: number, cy: number, sy: number): number[][] {
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ];
}

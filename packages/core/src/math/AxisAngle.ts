import * as THREE from 'three';
import { Vector3 } from './Vector3';
import { Quaternion } from './Quaternion';
import { AngleUnit } from '../units';

/**
 * A rotation as an axis (this vector, normalised) and an angle in radians, or, without an angle,
 * as a rotation vector: its direction is the axis and its length the angle.
 *
 * @example
 * ```ts
 * new AxisAngle(0, 0, 1, 90, AngleUnit.DEGREE).toQuaternion(); // yaw of 90 degrees
 * new AxisAngle(0, 0, Math.PI / 2).toQuaternion();             // the same, as a rotation vector
 * new AxisAngle().toQuaternion();                              // no rotation (axis x, angle 0)
 * ```
 */
export class AxisAngle extends Vector3 {
    /** Angle in radians; `undefined` when the vector is a rotation vector. */
    public angle?: number;

    /**
     * @param x, y, z the axis (any length), or the rotation vector when no angle is given
     * @param angle the angle in `unit`; omitted: the vector is a rotation vector (its length is
     *  the angle). Without x: no rotation, as axis (1, 0, 0) and angle 0
     * @param unit the angle's unit (default radians)
     */
    constructor(x?: number, y = 0, z = 0, angle?: number, unit: AngleUnit = AngleUnit.RADIAN) {
        super(x ?? 1, y, z);
        if (x === undefined) this.angle = 0;
        else if (angle !== undefined) this.angle = unit.convert(angle, AngleUnit.RADIAN);
    }

    /** The axis-angle of a quaternion: a unit axis and an angle in [0, 2 pi] (axis (1, 0, 0) and angle 0 for no rotation). */
    public static fromQuaternion(q: THREE.Quaternion): AxisAngle {
        const n = q.clone().normalize();
        const angle = 2 * Math.acos(Math.min(1, Math.max(-1, n.w)));
        const s = Math.sqrt(Math.max(0, 1 - n.w * n.w));
        if (s < 1e-12) return new AxisAngle(1, 0, 0, 0);
        return new AxisAngle(n.x / s, n.y / s, n.z / s, angle);
    }

    /** This rotation as a quaternion. */
    public toQuaternion(): Quaternion {
        return Quaternion.fromAxisAngle(this);
    }

    public clone(): this {
        return new (this.constructor as any)(this.x, this.y, this.z, this.angle);
    }

    public copy(v: THREE.Vector3 | AxisAngle): this {
        super.copy(v);
        if (v instanceof AxisAngle) this.angle = v.angle; // a plain vector has no angle to copy
        return this;
    }
}

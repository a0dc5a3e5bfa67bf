import * as THREE from 'three';
import { Euler } from './Euler';
import { Matrix4 } from './Matrix4';
import { AxisAngle } from './AxisAngle';
import { InvalidValueError } from '../utils/errors';

/** Three numbers given as a vector, an `{ x, y, z }` object or an array `[x, y, z]`. */
export type XYZ = { x: number; y: number; z: number } | ArrayLike<number>;

function xyz(v: XYZ, what: string): [number, number, number] {
    const a: any = v;
    const out: [number, number, number] = a && typeof a.x === 'number' ? [a.x, a.y ?? 0, a.z ?? 0] : [a?.[0], a?.[1] ?? 0, a?.[2] ?? 0];
    if (!out.every((n) => Number.isFinite(n))) throw new InvalidValueError(`${what} needs three finite numbers, got ${JSON.stringify(v)}`);
    return out;
}

/**
 * A unit quaternion: the three.js `Quaternion`, used for orientations and space rotations.
 *
 * @example
 * ```ts
 * const q = Quaternion.fromEuler(new Euler(0, 0, 90, 'XYZ', AngleUnit.DEGREE));
 * new Vector3(1, 0, 0).applyQuaternion(q); // (0, 1, 0)
 * ```
 */
export class Quaternion extends THREE.Quaternion {
    /**
     * A quaternion from Euler angles: an Euler, or the angles about X, Y and Z in radians as a
     * vector, `{ x, y, z }` or `[x, y, z]`, applied in `order` (default the Euler's own, else 'XYZ').
     *
     * @throws {InvalidValueError} When an angle is not a finite number (an Euler's too)
     *
     * @example
     * ```ts
     * Quaternion.fromEuler([Math.PI / 4, Math.PI / 2, 0]); // same as fromEuler(new Euler(PI/4, PI/2, 0))
     * ```
     */
    public static fromEuler(euler: THREE.Euler | XYZ, order?: THREE.EulerOrder): Quaternion {
        const [x, y, z] = xyz(euler, 'Quaternion.fromEuler'); // an Euler is read (and checked) as { x, y, z, order }
        return new this().setFromEuler(new THREE.Euler(x, y, z, order ?? (euler as any).order ?? 'XYZ'));
    }

    /**
     * A quaternion from a rotation axis and an angle in radians. Without an angle, `axis` is a
     * rotation vector (its direction the axis, its length the angle); an {@link AxisAngle} brings
     * its own angle.
     *
     * @example
     * ```ts
     * Quaternion.fromAxisAngle(new Vector3(0, 0, 1), Math.PI / 2); // yaw of 90 degrees
     * Quaternion.fromAxisAngle([0, 0, Math.PI / 2]);               // the same, as a rotation vector
     * ```
     */
    public static fromAxisAngle(axis: THREE.Vector3 | XYZ, angle?: number): Quaternion {
        if (angle === undefined && axis instanceof AxisAngle) angle = axis.angle;
        const v = new THREE.Vector3(...xyz(axis, 'Quaternion.fromAxisAngle'));
        if (angle === undefined) {
            angle = v.length();
            if (angle === 0) return new this();
        }
        return new this().setFromAxisAngle(v.normalize(), angle);
    }

    /** The rotation matrix of this quaternion. */
    public toRotationMatrix(): Matrix4 {
        return new Matrix4().makeRotationFromQuaternion(this);
    }

    /**
     * This rotation as a rotation vector (an {@link AxisAngle} without `angle`: its direction is
     * the axis, its length the angle in radians), the form `fromAxisAngle` reads back exactly. For
     * a unit axis and a separate angle use `AxisAngle.fromQuaternion(q)`.
     */
    public toAxisAngle(): AxisAngle {
        const a = AxisAngle.fromQuaternion(this);
        const angle = a.angle!;
        return new AxisAngle(a.x * angle, a.y * angle, a.z * angle);
    }

    /** A quaternion from a rotation matrix. */
    public static fromRotationMatrix(m: THREE.Matrix4): Quaternion {
        return new this().setFromRotationMatrix(m);
    }

    /** The Euler angles of this rotation, in radians. */
    public toEuler(order: THREE.EulerOrder = 'XYZ'): Euler {
        return new Euler().setFromQuaternion(this, order) as Euler;
    }
}

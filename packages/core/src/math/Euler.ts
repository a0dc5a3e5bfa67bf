import * as THREE from 'three';
import { AngleUnit } from '../units';
import { Vector3 } from './Vector3';
import { Matrix4 } from './Matrix4';

/** Rotation order of Euler angles, e.g. `'XYZ'` or `'ZXY'`. */
export type EulerOrder = THREE.EulerOrder;

/**
 * Euler angles with a unit: `new Euler(180, 180, 0, 'ZXY', AngleUnit.DEGREE)` (the paper's
 * video space). Values are kept in radians; `unit` only says how the constructor's numbers
 * are read. `x`, `y`, `z` are the rotations about those axes (roll, pitch, yaw).
 */
export class Euler extends THREE.Euler {
    constructor(x = 0, y = 0, z = 0, order: EulerOrder = 'XYZ', unit: AngleUnit = AngleUnit.RADIAN) {
        if (unit !== AngleUnit.RADIAN) {
            x = unit.convert(x, AngleUnit.RADIAN);
            y = unit.convert(y, AngleUnit.RADIAN);
            z = unit.convert(z, AngleUnit.RADIAN);
        }
        super(x, y, z, order);
    }

    /** Euler angles from a vector of (x, y, z) angles. */
    public static fromVector(v: THREE.Vector3, order: EulerOrder = 'XYZ', unit: AngleUnit = AngleUnit.RADIAN): Euler {
        return new this(v.x, v.y, v.z, order, unit);
    }

    /** Euler angles (in `order`, default 'XYZ') of the rotation part of a matrix. */
    public static fromRotationMatrix(m: THREE.Matrix4, order: EulerOrder = 'XYZ'): Euler {
        return new this(0, 0, 0, order).setFromRotationMatrix(m, order) as Euler;
    }

    /** The angles about X, Y and Z as a vector, in `unit` (default radians). */
    public toVector(unit: AngleUnit = AngleUnit.RADIAN): Vector3 {
        return new Vector3(...this.toArrayIn(unit));
    }

    /** The rotation matrix of these angles. */
    public toRotationMatrix(): Matrix4 {
        return new Matrix4().makeRotationFromEuler(this);
    }

    /** The three angles as numbers in `unit` (default radians). */
    public toArrayIn(unit: AngleUnit = AngleUnit.RADIAN): [number, number, number] {
        const c = (v: number) => AngleUnit.RADIAN.convert(v, unit);
        return [c(this.x), c(this.y), c(this.z)];
    }

    /** Roll (rotation about X), in radians. */
    public get roll(): number {
        return this.x;
    }

    /** Pitch (rotation about Y), in radians. */
    public get pitch(): number {
        return this.y;
    }

    /** Yaw (rotation about Z, counter-clockwise from +X), in radians. */
    public get yaw(): number {
        return this.z;
    }
}

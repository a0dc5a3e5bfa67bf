import * as THREE from 'three';
import { Quaternion } from '../../math/Quaternion';
import { Euler } from '../../math/Euler';
import { AngleUnit } from '../../units';
import { DataSerializer } from '../../serialization/DataSerializer';
import { InvalidValueError } from '../../utils/errors';

/** Yaw (about Z, counter-clockwise from +X), pitch (about Y) and roll (about X) with a unit. */
export interface YawPitchRoll {
    yaw?: number;
    pitch?: number;
    roll?: number;
    /** Unit of the three angles; default radians. */
    unit?: AngleUnit;
}

function isArrayLike(v: unknown): v is ArrayLike<number> {
    return Array.isArray(v) || ArrayBuffer.isView(v);
}

/** Euler angles about X, Y and Z applied in `order` (default 'XYZ'), with a unit. */
export interface EulerComponents {
    x?: number;
    y?: number;
    z?: number;
    order?: 'XYZ' | 'YXZ' | 'ZXY' | 'ZYX' | 'YZX' | 'XZY';
    /** Unit of the three angles; default radians. */
    unit?: AngleUnit;
}

/**
 * The orientation of an object, as a unit quaternion relative to the X axis of its space.
 * Convertible to and from Euler angles and axis-angle.
 *
 * @example
 * ```ts
 * const o = Orientation.fromEuler({ yaw: 90, unit: AngleUnit.DEGREE }); // facing +Y
 * new Vector3(1, 0, 0).applyQuaternion(o); // (0, 1, 0)
 * ```
 */
export class Orientation extends Quaternion {
    /**
     * An orientation from yaw/pitch/roll (order ZYX: yaw, then pitch, then roll), from Euler
     * components `{ x, y, z, order }` (upstream 1.x's form, rotations about X, Y and Z in `order`,
     * default 'XYZ') or from an Euler.
     *
     * @throws {InvalidValueError} When yaw/pitch/roll and x/y/z are mixed, or an angle is not a finite number
     */
    public static fromEuler(
        value: YawPitchRoll | EulerComponents | THREE.Euler | ArrayLike<number>,
        order?: THREE.EulerOrder,
    ): Orientation {
        if (value instanceof THREE.Euler || isArrayLike(value)) return Orientation.fromQuaternion(Quaternion.fromEuler(value, order));
        const unit = value.unit ?? AngleUnit.RADIAN;
        const c = (v: number | undefined) => {
            // Number.isFinite is false for anything but a finite number
            if (v !== undefined && !Number.isFinite(v))
                throw new InvalidValueError(`Orientation.fromEuler: angle ${String(v)} is not finite`);
            return v === undefined ? 0 : unit.convert(v, AngleUnit.RADIAN);
        };
        const e = value as EulerComponents;
        const v = value as YawPitchRoll;
        if (e.x !== undefined || e.y !== undefined || e.z !== undefined) {
            if (v.yaw !== undefined || v.pitch !== undefined || v.roll !== undefined) {
                throw new InvalidValueError('Orientation.fromEuler takes either { yaw, pitch, roll } or { x, y, z }, not both');
            }
            return new Orientation().setFromEuler(new Euler(c(e.x), c(e.y), c(e.z), e.order ?? order ?? 'XYZ'));
        }
        return new Orientation().setFromEuler(new Euler(c(v.roll), c(v.pitch), c(v.yaw), 'ZYX'));
    }

    /**
     * The orientation of an object heading along a compass bearing (clockwise from north) in an
     * east-north-up frame (x east, y north): a bearing of 0 is a yaw of 90 degrees, 90 (east) a yaw of 0.
     *
     * @example
     * ```ts
     * Orientation.fromBearing(180); // facing south: (1, 0, 0) rotates to (0, -1, 0)
     * ```
     */
    public static fromBearing(bearing: number, unit: AngleUnit = AngleUnit.DEGREE): Orientation {
        if (!Number.isFinite(bearing)) throw new InvalidValueError(`Orientation.fromBearing needs a finite bearing, got ${bearing}`);
        const yaw = Math.PI / 2 - unit.convert(bearing, AngleUnit.RADIAN);
        return Orientation.fromEuler({ yaw });
    }

    /** An orientation from a quaternion. */
    public static fromQuaternion(q: THREE.Quaternion): Orientation {
        return new Orientation(q.x, q.y, q.z, q.w);
    }

    /** The yaw, pitch and roll of this orientation in `unit` (default radians). */
    public toYawPitchRoll(unit: AngleUnit = AngleUnit.RADIAN): Required<YawPitchRoll> {
        const e = new Euler().setFromQuaternion(this, 'ZYX');
        const c = (v: number) => AngleUnit.RADIAN.convert(v, unit);
        return { yaw: c(e.z), pitch: c(e.y), roll: c(e.x), unit };
    }
}

DataSerializer.registerType(Orientation, {
    name: 'Orientation',
    members: {
        _x: { key: 'x', type: Number },
        _y: { key: 'y', type: Number },
        _z: { key: 'z', type: Number },
        _w: { key: 'w', type: Number },
    },
});

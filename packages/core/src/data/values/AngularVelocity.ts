import { SensorValue } from './SensorValue';
import { Unit } from '../../units/Unit';
import { AngularVelocityUnit } from '../../units';
import { DataSerializer } from '../../serialization/DataSerializer';

/**
 * Angular velocity about the object's own axes (x roll rate, y pitch rate, z yaw rate), stored in rad/s.
 *
 * @example
 * ```ts
 * const w = AngularVelocity.fromArray([0, 0, 90], AngularVelocityUnit.DEGREE_PER_SECOND); // pi/2 rad/s
 * ```
 */
export class AngularVelocity extends SensorValue {
    public static get storedUnit(): Unit {
        return AngularVelocityUnit.RADIAN_PER_SECOND;
    }

    /** An angular velocity from components in `unit` (default rad/s). */
    public static fromArray(array: ArrayLike<number>, unit: AngularVelocityUnit = AngularVelocityUnit.RADIAN_PER_SECOND): AngularVelocity {
        const v = new AngularVelocity(array[0] ?? 0, array[1] ?? 0, array[2] ?? 0);
        return unit === AngularVelocityUnit.RADIAN_PER_SECOND
            ? v
            : v.multiplyScalar(unit.convert(1, AngularVelocityUnit.RADIAN_PER_SECOND));
    }

    /** The components in `unit`. */
    public toArrayIn(unit: AngularVelocityUnit): [number, number, number] {
        const f = AngularVelocityUnit.RADIAN_PER_SECOND.convert(1, unit);
        return [this.x * f, this.y * f, this.z * f];
    }
}

DataSerializer.registerType(AngularVelocity, { name: 'AngularVelocity', members: { x: Number, y: Number, z: Number } });

import { SensorValue } from './SensorValue';
import { Unit } from '../../units/Unit';
import { LinearVelocityUnit } from '../../units';
import { DataSerializer } from '../../serialization/DataSerializer';

/**
 * Linear velocity in the object's own frame (x forward along its orientation), stored in m/s.
 *
 * @example
 * ```ts
 * const v = LinearVelocity.fromArray([50, 0, 0], LinearVelocityUnit.CENTIMETER_PER_SECOND); // 0.5 m/s
 * ```
 */
export class LinearVelocity extends SensorValue {
    public static get storedUnit(): Unit {
        return LinearVelocityUnit.METER_PER_SECOND;
    }

    /** A velocity from components in `unit` (default m/s). */
    public static fromArray(array: ArrayLike<number>, unit: LinearVelocityUnit = LinearVelocityUnit.METER_PER_SECOND): LinearVelocity {
        const v = new LinearVelocity(array[0] ?? 0, array[1] ?? 0, array[2] ?? 0);
        return unit === LinearVelocityUnit.METER_PER_SECOND ? v : v.multiplyScalar(unit.convert(1, LinearVelocityUnit.METER_PER_SECOND));
    }

    /** The components in `unit`. */
    public toArrayIn(unit: LinearVelocityUnit): [number, number, number] {
        const f = LinearVelocityUnit.METER_PER_SECOND.convert(1, unit);
        return [this.x * f, this.y * f, this.z * f];
    }
}

DataSerializer.registerType(LinearVelocity, { name: 'LinearVelocity', members: { x: Number, y: Number, z: Number } });

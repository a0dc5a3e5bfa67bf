import { SensorValue } from './SensorValue';
import { Unit } from '../../units/Unit';
import { AccelerationUnit } from '../../units';
import { DataSerializer } from '../../serialization/DataSerializer';

/**
 * Linear acceleration in the object's own frame, stored in m/s^2 (gravity removed unless the
 * sensor says otherwise).
 *
 * @example
 * ```ts
 * Acceleration.fromArray([0, 0, 1], AccelerationUnit.GRAVITATIONAL_FORCE); // (0, 0, 9.80665)
 * ```
 */
export class Acceleration extends SensorValue {
    public static get storedUnit(): Unit {
        return AccelerationUnit.METER_PER_SECOND_SQUARE;
    }

    /** An acceleration from components in `unit` (default m/s^2). */
    public static fromArray(array: ArrayLike<number>, unit: AccelerationUnit = AccelerationUnit.METER_PER_SECOND_SQUARE): Acceleration {
        const a = new Acceleration(array[0] ?? 0, array[1] ?? 0, array[2] ?? 0);
        return unit === AccelerationUnit.METER_PER_SECOND_SQUARE
            ? a
            : a.multiplyScalar(unit.convert(1, AccelerationUnit.METER_PER_SECOND_SQUARE));
    }
}

DataSerializer.registerType(Acceleration, { name: 'Acceleration', members: { x: Number, y: Number, z: Number } });

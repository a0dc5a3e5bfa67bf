import { SensorValue } from './SensorValue';
import { MagnetismUnit } from '../../units/MagnetismUnit';
import { Unit } from '../../units/Unit';
import { DataSerializer } from '../../serialization/DataSerializer';

/**
 * A magnetic field vector in the sensor's frame, stored in microtesla.
 *
 * @example
 * ```ts
 * const b = Magnetism.fromArray([0.2, 0, -0.4], MagnetismUnit.GAUSS); // (20, 0, -40) µT
 * ```
 */
export class Magnetism extends SensorValue {
    public static get storedUnit(): Unit {
        return MagnetismUnit.MICROTESLA;
    }

    /** A field from components in `unit` (default microtesla). */
    public static fromArray(array: ArrayLike<number>, unit: MagnetismUnit = MagnetismUnit.MICROTESLA): Magnetism {
        const b = new Magnetism(array[0] ?? 0, array[1] ?? 0, array[2] ?? 0);
        return unit === MagnetismUnit.MICROTESLA ? b : b.multiplyScalar(unit.convert(1, MagnetismUnit.MICROTESLA));
    }
}

DataSerializer.registerType(Magnetism, { name: 'Magnetism', members: { x: Number, y: Number, z: Number } });

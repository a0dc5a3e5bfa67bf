import { Vector3 } from '../../math/Vector3';
import { Unit } from '../../units/Unit';
import { UnitError } from '../../units/UnitError';

/**
 * A three-axis sensor reading: the base of {@link Acceleration}, {@link AngularVelocity},
 * {@link LinearVelocity} and {@link Magnetism}. Each subclass stores its components in one
 * unit ({@link SensorValue.storedUnit}, e.g. rad/s for angular velocity) so that every node reads
 * them the same way; convert when you create the value (`AngularVelocity.fromArray(v, unit)`).
 *
 * @example
 * ```ts
 * const a = Acceleration.fromVector(new Vector3(0, 0, 9.81)); // an Acceleration
 * a.unit; // AccelerationUnit.METER_PER_SECOND_SQUARE
 * ```
 */
export class SensorValue extends Vector3 {
    /** The unit the components of this class are stored in (unitless for a plain SensorValue). */
    public static get storedUnit(): Unit {
        return Unit.UNITLESS;
    }

    /** A value of this class with the components of `vector` (already in {@link storedUnit}). */
    public static fromVector<T extends SensorValue>(
        this: new (x?: number, y?: number, z?: number) => T,
        vector: { x: number; y: number; z: number },
    ): T {
        return new this(vector.x, vector.y, vector.z);
    }

    /** The unit of the components: always the class's {@link SensorValue.storedUnit}. */
    public get unit(): Unit {
        return (this.constructor as typeof SensorValue).storedUnit;
    }

    /**
     * Only the stored unit is accepted: setting another unit would reinterpret the components.
     *
     * @throws {UnitError} For any other unit, naming the conversion to use instead
     */
    public set unit(unit: Unit) {
        const stored = this.unit;
        if (unit === undefined || unit === stored || unit.name === stored.name) return;
        throw new UnitError(
            `${this.constructor.name} stores its components in ${stored.name}; ` +
                `convert a reading in ${unit.name} with ${this.constructor.name}.fromArray(components, unit)`,
        );
    }
}

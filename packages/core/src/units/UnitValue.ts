import { Unit } from './Unit';
import { UnitError } from './UnitError';

/**
 * A number with a unit.
 *
 * @example
 * ```typescript
 * const distance = new UnitValue(150, LengthUnit.CENTIMETER);
 * distance.to(LengthUnit.METER).value; // 1.5
 * `${distance}`; // "150 centimeter"
 * ```
 */
export class UnitValue<U extends Unit = Unit> {
    /** The number, in {@link unit} */
    value: number;
    /** The unit of {@link value} */
    unit: U;

    /**
     * @param value The number (default 0)
     * @param unit Its unit (default {@link Unit.UNITLESS})
     */
    constructor(value = 0, unit?: U) {
        this.value = value;
        this.unit = unit ?? (Unit.UNITLESS as U);
    }

    /**
     * Set the number, and optionally the unit (without converting).
     *
     * @param value The number
     * @param unit Its unit; unchanged when omitted
     * @returns This value
     */
    setValue(value: number, unit?: U): this {
        this.value = value;
        if (unit !== undefined) this.unit = unit;
        return this;
    }

    /**
     * This value converted to another unit of the same base name.
     *
     * @param unit Target unit, or its name or alias (looked up in this value's base name first)
     * @returns A new value in the target unit
     * @throws {UnitError} When the unit is unknown or has another base name
     */
    to(unit: U | string): UnitValue<U> {
        const target = typeof unit === 'string' ? (Unit.findByName(unit, this.unit.baseName) ?? Unit.findByName(unit)) : unit;
        if (target === undefined) throw new UnitError(`Cannot convert '${this.unit.name}' to unknown unit '${unit}'`);
        const ValueClass = this.constructor as new (value: number, unit: U) => UnitValue<U>;
        return new ValueClass(this.unit.convert(this.value, target), target as U);
    }

    /** @returns A copy of this value */
    clone(): this {
        const ValueClass = this.constructor as new (value: number, unit: U) => this;
        return new ValueClass(this.value, this.unit);
    }

    /** @returns The number, so that values work in arithmetic (`+value`) */
    valueOf(): number {
        return this.value;
    }

    /** @returns The number and the unit name, e.g. `"150 centimeter"` */
    toString(): string {
        return `${this.value} ${this.unit.name}`;
    }
}

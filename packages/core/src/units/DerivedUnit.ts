import { Unit } from './Unit';
import { UnitError } from './UnitError';
import type { DerivedUnitSwapOptions, UnitOptions } from './UnitOptions';

/**
 * One component of a {@link DerivedUnit}: a unit raised to a power (`second`, -1).
 */
export interface DerivedUnitComponent {
    /** The component unit */
    readonly unit: Unit;
    /** Its power (non-zero; negative for units "per ...") */
    readonly power: number;
}

/**
 * A unit made of other units with powers, such as the radian per second (rad¹·s⁻¹) or the metre
 * per second squared (m¹·s⁻²).
 *
 * Components are added with {@link addUnit} right after construction, at most one per base name.
 * Derived units of one base name convert by multiplying the conversions of their components,
 * raised to their powers (offsets of components, as in temperatures, are ignored: in a derived
 * unit they are differences). Variants are made with {@link swap}.
 *
 * The first use of a derived unit (a conversion, a swap, a use as component or definition target)
 * seals it: its components can no longer change. Creating a derived unit whose name is registered
 * returns the registered unit; the components then added must be the registered ones (repeating
 * them is harmless, anything else throws a {@link UnitError}).
 *
 * @example
 * ```typescript
 * const radSecond = new DerivedUnit('radian per second', {
 *     baseName: 'angularvelocity',
 *     aliases: ['rad/s', 'radians per second'],
 * })
 *     .addUnit(AngleUnit.RADIAN, 1)
 *     .addUnit(TimeUnit.SECOND, -1);
 * const degreeMinute = radSecond.swap([AngleUnit.DEGREE, TimeUnit.MINUTE], {
 *     baseName: 'angularvelocity',
 *     name: 'degree per minute',
 *     aliases: ['deg/min', 'degrees per minute'],
 * });
 * radSecond.convert(1, degreeMinute); // 3437.75
 * ```
 */
export class DerivedUnit extends Unit {
    /**
     * Create and register a derived unit (without components: add them with {@link addUnit}).
     *
     * @param name Unique name (`'radian per second'`)
     * @param options Base name, aliases, prefixes; definitions are optional (a derived unit may
     *  also be defined in another unit, like the g in metre per second squared)
     */
    constructor(name?: string, options?: UnitOptions) {
        super(name, options);
    }

    protected override get _incremental(): boolean {
        return true;
    }

    /**
     * The components of this unit, in the order they were added.
     */
    get units(): readonly DerivedUnitComponent[] {
        return [...(this._components ?? [])];
    }

    /**
     * Add a component unit with a power. Chainable; call it right after construction.
     *
     * @example
     * ```typescript
     * new DerivedUnit('meter per second squared', { baseName: 'acceleration' })
     *     .addUnit(LengthUnit.METER, 1)
     *     .addUnit(TimeUnit.SECOND, -2);
     * ```
     * @param unit Component unit
     * @param power Its non-zero power
     * @returns This unit
     * @throws {UnitError} When the unit already has a component of that base name, or is sealed
     *  (in use, or registered before) and the component is not one it already has
     */
    addUnit(unit: Unit, power: number): this {
        if (unit === undefined || unit === null) throw new UnitError(`Cannot add an undefined unit to '${this._name}'`);
        if (!Number.isFinite(power) || power === 0) {
            throw new UnitError(`Cannot add '${unit.name}' to '${this._name}' with power ${power}`);
        }
        if ((unit as Unit) === this) throw new UnitError(`Unit '${this._name}' cannot be a component of itself`);
        const components = this._components;
        if (components === undefined) throw new UnitError(`Unit '${this._name}' is not a derived unit`);
        const existing = components.find((c) => c.unit.baseName === unit.baseName);
        if (existing !== undefined && existing.unit.name === unit.name && existing.power === power && this._resolved) {
            // The registered unit created again: the same component is harmless
            return this;
        }
        if (this._resolved) {
            throw new UnitError(
                `Conflicting definition of unit '${this._name}': it is ${this._describe()} and in use, ` +
                    `cannot add '${unit.name}'^${power}`,
            );
        }
        if (existing !== undefined) {
            throw new UnitError(`Unit '${this._name}' already has a component of base name '${unit.baseName}' ('${existing.unit.name}')`);
        }
        components.push(Object.freeze({ unit, power }));
        return this;
    }

    /**
     * A variant of this unit with some components replaced by units of the same base name, e.g. the
     * degree per minute from the radian per second. The new unit has the same class and powers, the
     * given name and aliases, and is registered (or is the registered unit of that name).
     *
     * @example
     * ```typescript
     * const degreeSecond = AngularVelocityUnit.RADIAN_PER_SECOND.swap([AngleUnit.DEGREE], {
     *     baseName: 'angularvelocity',
     *     name: 'degree per second',
     *     aliases: ['deg/s', 'degrees per second'],
     * });
     * ```
     * @param units Replacement units; each replaces the component of its base name
     * @param options Name, base name (default: this unit's), aliases and prefixes of the new unit
     * @returns The new derived unit
     * @throws {UnitError} When a replacement has no component of its base name, or the name is
     *  registered with another definition
     */
    swap(units: Unit[], options: DerivedUnitSwapOptions): this {
        if (options === undefined || typeof options.name !== 'string' || options.name === '') {
            throw new UnitError(`Swapping units of '${this._name}' needs a name for the new unit`);
        }
        this._resolve();
        const components = [...(this._components ?? [])];
        for (const unit of units) {
            const index = components.findIndex((c) => c.unit.baseName === unit.baseName);
            if (index < 0) {
                throw new UnitError(`Cannot swap '${unit.name}' into '${this._name}': it has no component of base name '${unit.baseName}'`);
            }
            components[index] = { unit, power: components[index].power };
        }
        const UnitClass = this.constructor as new (name: string, options: UnitOptions) => this;
        const swapped = new UnitClass(options.name, {
            baseName: options.baseName ?? this._baseName,
            aliases: options.aliases,
            prefixes: options.prefixes,
        });
        for (const component of components) swapped.addUnit(component.unit, component.power);
        swapped._resolve();
        return swapped;
    }
}

import { UnitError } from './UnitError';
import { UnitPrefix, UnitPrefixType } from './UnitPrefix';
import type { ResolvedUnitDefinition } from './UnitDefinition';
import type { UnitOptions } from './UnitOptions';
import type { DerivedUnitComponent } from './DerivedUnit';
import { addAlias, familyId, findConversionTarget, findUnit, unitRegistry } from './unitRegistry';
import { acceptsPrefix } from './unitPrefixParser';
import {
    Conversion,
    describeConversion,
    dimsKey,
    incompatibleUnits,
    normalizeDefinition,
    sameConversion,
    solveConversion,
} from './unitConversion';

const PREFIX_TYPES: readonly UnitPrefixType[] = ['decimal', 'binary', 'none'];

/** `value` of `from` in `to` when one of them has a definition (without a prefix) in the other, else undefined. */
function directConversion(from: Unit, to: Unit, value: number): number | undefined {
    for (const d of from.definitions) if (d.unit === to && d.prefix === undefined) return (value + d.offset) * d.magnitude;
    for (const d of to.definitions) if (d.unit === from && d.prefix === undefined) return value / d.magnitude - d.offset;
    return undefined;
}

/**
 * A unit of measurement, such as the metre, the second or the degree.
 *
 * A unit has a name, a base name (the quantity it measures: `'length'`, `'time'`, ...), aliases,
 * the prefixes it accepts and definitions that say how it converts to other units of the same base
 * name. A unit without definitions is a base unit. Every named unit is registered in one
 * process-wide table, where {@link Unit.findByName} finds it by name or alias. Units are shared,
 * immutable values: compare them with `===` or {@link Unit.equals}.
 *
 * Creating a unit whose name (or an alias within its base name) is already registered is harmless
 * when the definition is the same, or when it gives no definitions (it then only names the unit):
 * `new` returns the registered unit (with any new aliases added; its prefixes are kept). A
 * conflicting definition (another base name, or definitions that give another magnitude or
 * offset) throws a {@link UnitError}. Conversions between units of different base
 * names throw a {@link UnitError} too.
 *
 * @example
 * ```typescript
 * const second = new TimeUnit('second', {
 *     baseName: 'time',
 *     aliases: ['s', 'sec', 'seconds'],
 *     prefixes: 'decimal',
 * });
 * const millisecond = second.specifier(UnitPrefix.MILLI); // "millisecond", alias "ms"
 * const minute = new TimeUnit('minute', {
 *     baseName: 'time',
 *     aliases: ['m', 'min', 'minutes'],
 *     definitions: [{ magnitude: 60, unit: 's' }],
 * });
 * minute.convert(2, second); // 120
 * second.convert(1500, 'ms'); // 1500000
 * ```
 */
export class Unit {
    protected _name: string;
    protected _baseName: string;
    protected _aliases: string[];
    protected _prefixType: UnitPrefixType;
    protected _definitions: ResolvedUnitDefinition[];
    /** Components of a derived unit; `undefined` for units that are not derived. */
    protected _components: DerivedUnitComponent[] | undefined;
    /** True once the conversion to the base has been computed; a derived unit is then sealed. */
    protected _resolved: boolean;
    private _resolving: boolean;
    private _num: number;
    private _den: number;
    private _pre: number;
    private _family: number;
    private _dims: ReadonlyMap<string, number>;

    /**
     * The unit of dimensionless values (base name `'unitless'`).
     */
    static readonly UNITLESS: Unit = new Unit('unitless', { baseName: 'unitless' });

    /**
     * Create and register a unit, or return the registered unit of that name if it has the same
     * definition.
     *
     * @param name Unique name (`'meter'`). A unit created without a name is anonymous and is not
     *  registered (deserialisers may need to construct a placeholder).
     * @param options Base name, aliases, prefixes and definitions
     * @throws {UnitError} When a unit of that name is registered with a conflicting definition, or
     *  a definition names an unknown unit
     */
    constructor(name?: string, options: UnitOptions = {}) {
        this._name = name ?? '';
        this._baseName = options.baseName ?? this._name;
        this._aliases = [];
        for (const alias of options.aliases ?? []) {
            if (alias !== '' && alias !== this._name && !this._aliases.includes(alias)) this._aliases.push(alias);
        }
        this._prefixType = options.prefixes ?? 'none';
        if (!PREFIX_TYPES.includes(this._prefixType)) {
            throw new UnitError(`Unit '${this._name}' has unknown prefixes '${this._prefixType}'`);
        }
        this._components = this._incremental ? [] : undefined;
        this._resolved = false;
        this._resolving = false;
        this._num = 1;
        this._den = 1;
        this._pre = 0;
        this._family = -1;
        this._dims = new Map();
        this._definitions = (options.definitions ?? []).map((definition) => normalizeDefinition(this._name, this._baseName, definition));
        if (this._name === '') return;
        const registered = Unit.registerUnit(this);
        if (registered !== this) return registered as this;
    }

    /**
     * Whether instances are built step by step after construction (derived units add their
     * components with `addUnit`). Such a unit is compared with a registered one of the same name
     * component by component, as they are added.
     */
    protected get _incremental(): boolean {
        return false;
    }

    /** Unique name of the unit (`'centimeter'`); this is what serialisation stores. */
    get name(): string {
        return this._name;
    }

    /** The quantity the unit measures (`'length'`); only units of one base name convert. */
    get baseName(): string {
        return this._baseName;
    }

    /** Other names and symbols of the unit (`['m', 'meters', ...]`). */
    get aliases(): readonly string[] {
        return this._aliases;
    }

    /** The prefix family the unit accepts: `'decimal'`, `'binary'` or `'none'`. */
    get prefixes(): UnitPrefixType {
        return this._prefixType;
    }

    /** The definitions of the unit, with their target units resolved. */
    get definitions(): readonly ResolvedUnitDefinition[] {
        return this._definitions;
    }

    /**
     * Convert a value in this unit to another unit of the same base name. The conversion goes
     * exactly through the definitions (chains of definitions, prefixes and, for derived units,
     * their components with powers). Each unit's factor and offset to its base are computed once
     * and cached, so a conversion is a multiply-add without allocation.
     *
     * @example
     * ```typescript
     * LengthUnit.CENTIMETER.convert(100, LengthUnit.METER); // 1
     * TemperatureUnit.CELSIUS.convert(0, 'fahrenheit'); // 32
     * ```
     * @param value Value in this unit
     * @param target Target unit, or its name or alias (looked up in this unit's base name first)
     * @returns The value in the target unit
     * @throws {UnitError} When the target is unknown, has another base name, or has no
     *  conversion defined to this unit
     */
    convert(value: number, target: Unit | string): number {
        const to = typeof target === 'string' ? findConversionTarget(this, target) : target;
        if (to === this) return value;
        if (!this._resolved) this._resolve();
        if (!to._resolved) to._resolve();
        if (this._family !== to._family) throw incompatibleUnits(this, to);
        const fromOffset = this._pre;
        const toOffset = to._pre;
        if (fromOffset === 0 && toOffset === 0) {
            return (value * (this._num * to._den)) / (this._den * to._num);
        }
        // Offset scales: a unit defined directly on the other converts through that definition
        // (fewer roundings than through the base: 99 °F is 37.22222222222222 °C, as 335/9 rounds)
        const direct = directConversion(this, to, value);
        if (direct !== undefined) return direct;
        return ((value + fromOffset) * (this._num * to._den)) / (this._den * to._num) - toOffset;
    }

    /**
     * The unit with a prefix, e.g. the millisecond from the second. The prefixed unit is named
     * prefix name + unit name (`'millisecond'`), gets prefixed aliases (prefix symbols before
     * aliases of up to three characters, the prefix name before longer ones: `'ms'`, `'msec'`,
     * `'milliseconds'`), is registered, and is returned again on the next call.
     *
     * @example
     * ```typescript
     * const millisecond = TimeUnit.SECOND.specifier(UnitPrefix.MILLI);
     * millisecond.name; // 'millisecond'
     * Unit.findByName('ms') === millisecond; // true
     * ```
     * @param prefix A prefix of the family this unit accepts
     * @returns The prefixed unit, of the same class as this unit
     * @throws {UnitError} When this unit does not accept the prefix
     */
    specifier(prefix: UnitPrefix): this {
        if (!acceptsPrefix(this, prefix)) {
            throw new UnitError(`Unit '${this._name}' does not accept the prefix '${prefix.name}' (its prefixes: '${this._prefixType}')`);
        }
        const name = `${prefix.name}${this._name}`;
        const existing = unitRegistry().units.get(name);
        if (existing !== undefined && existing._isPrefixed(this, prefix)) return existing as this;
        const aliases: string[] = [];
        for (const alias of this._aliases) {
            // Symbols ('s', 'sec', 'Pa') take prefix symbols, words ('seconds') the prefix name;
            // findByName resolves any other combination on demand.
            if (alias.length <= 3) for (const symbol of prefix.symbols) aliases.push(`${symbol}${alias}`);
            else aliases.push(`${prefix.name}${alias}`);
        }
        const UnitClass = this.constructor as new (name: string, options: UnitOptions) => this;
        return new UnitClass(name, {
            baseName: this._baseName,
            aliases,
            definitions: [{ magnitude: 1, unit: this, prefix }],
        });
    }

    /**
     * A copy of the unit. Registered units are shared immutable values, so their clone is the
     * unit itself; an anonymous unit is copied.
     *
     * @returns This unit if it is registered, else a new anonymous unit with the same definition
     */
    clone(): this {
        if (this._name !== '' && unitRegistry().units.get(this._name) === this) return this;
        const UnitClass = this.constructor as new () => this;
        const copy = new UnitClass();
        copy._name = this._name;
        copy._baseName = this._baseName;
        copy._aliases = [...this._aliases];
        copy._prefixType = this._prefixType;
        copy._definitions = [...this._definitions];
        copy._components = this._components === undefined ? undefined : [...this._components];
        return copy;
    }

    /**
     * Whether two units are the same unit (the same object, or the same name and base name).
     *
     * @param other Unit to compare with
     * @returns True when both are the same unit
     */
    equals(other: Unit | undefined): boolean {
        if (other === this) return true;
        return other !== undefined && this._name !== '' && other.name === this._name && other.baseName === this._baseName;
    }

    /** @returns The unit name (`'centimeter'`) */
    toString(): string {
        return this._name;
    }

    /**
     * The JSON form of a unit is its name only, as in the paper's serialised data objects:
     * `{ "name": "centimeter" }`. Definitions are not serialised; the unit must be registered in
     * the process that reads it.
     *
     * @returns `{ name }`
     */
    toJSON(): { name: string } {
        return { name: this._name };
    }

    /**
     * Find a registered unit by its name or an alias, optionally within one base name. Prefixed
     * names of units that accept prefixes are resolved (and registered) on first use:
     * `'millisecond'`, `'ms'`, `'centimeter'`, `'cm'`, `'hPa'`.
     *
     * Aliases resolve within a base name: `'m'` is both the metre's and the minute's alias, so
     * `findByName('m', 'length')` is the metre and `findByName('m', 'time')` the minute. Without a
     * base name, a unit name wins over an alias and among aliases the first registered unit wins;
     * the unit classes register the metre before the minute, so `findByName('m')` is the metre.
     * Names are case-sensitive (`'mm'` is the millimetre, `'Mm'` the megametre).
     *
     * @example
     * ```typescript
     * Unit.findByName('cm'); // LengthUnit.CENTIMETER
     * Unit.findByName('m', 'time'); // TimeUnit.MINUTE
     * ```
     * @param name Unit name, alias or prefixed name
     * @param baseName Only consider units of this base name
     * @returns The unit, or `undefined` when no such unit is registered
     */
    static findByName(name: string, baseName?: string): Unit | undefined {
        return findUnit(name, baseName);
    }

    /**
     * Convert a value between two units given as units or by name (the target is looked up in
     * the source's base name first, so `'m'` after `'cm'` is the metre).
     *
     * @example
     * ```typescript
     * Unit.convert(125, 'cm', 'm'); // 1.25
     * Unit.convert(90, AngleUnit.DEGREE, 'rad'); // pi / 2
     * ```
     * @throws {UnitError} When a unit is unknown or the two have different base names
     */
    static convert(value: number, from: Unit | string, to: Unit | string): number {
        const source = typeof from === 'string' ? Unit.findByName(from) : from;
        if (!(source instanceof Unit)) throw new UnitError(`Cannot convert from unknown unit '${String(from)}'`);
        return source.convert(value, to);
    }

    /**
     * Register a unit in the process-wide table. Constructors do this for every named unit; call it
     * to get the registered unit for a unit object.
     *
     * @param unit Unit to register
     * @returns The unit itself if its name was free, or the registered unit of that name if the
     *  definitions agree
     * @throws {UnitError} When the unit has no name, or its name is registered with a conflicting
     *  definition
     */
    static registerUnit(unit: Unit): Unit {
        if (unit._name === '') throw new UnitError('Cannot register a unit without a name');
        const reg = unitRegistry();
        // A name that is an alias of a unit of the same base name names that unit: aliases
        // resolve within a base name, so creating it again is a re-creation of that unit.
        const existing = reg.units.get(unit._name) ?? reg.aliases.get(unit._name)?.find((u) => u._baseName === unit._baseName);
        if (existing === undefined) {
            reg.units.set(unit._name, unit);
            for (const alias of unit._aliases) addAlias(reg, unit, alias);
            return unit;
        }
        if (existing === unit) return unit;
        if (existing._baseName !== unit._baseName) {
            throw new UnitError(
                `Conflicting definition of unit '${unit._name}': it is registered with base name ` +
                    `'${existing._baseName}', not '${unit._baseName}'`,
            );
        }
        const buildsLater = unit._components !== undefined && unit._components.length === 0 && unit._definitions.length === 0;
        if (buildsLater) {
            // A derived unit created again: its components arrive with addUnit, which compares
            // them with the registered unit's. Seal the registered unit so that it cannot change.
            if (existing._components === undefined) {
                throw new UnitError(`Conflicting definition of unit '${unit._name}': it is registered as a unit that is not derived`);
            }
            existing._resolve();
        } else if (unit._definitions.length > 0 || unit._components !== undefined) {
            // A re-creation without definitions (a declaration of the name) states no conversion,
            // so it cannot conflict: conversions are relative, and which unit of a family is its
            // reference is a representation choice. One with definitions must give the same numbers.
            existing._resolve();
            unit._resolve();
            if (!sameConversion(existing._conversion(), unit._conversion())) {
                throw new UnitError(
                    `Conflicting definition of unit '${unit._name}': it is registered as ` +
                        `${existing._describe()}, not ${unit._describe()}`,
                );
            }
        }
        for (const alias of unit._aliases) {
            if (alias !== existing._name && !existing._aliases.includes(alias)) {
                existing._aliases.push(alias);
                addAlias(reg, existing, alias);
            }
        }
        return existing;
    }

    /**
     * Compute and cache the conversion of this unit to the base of its family. After this, a
     * derived unit is sealed (its components cannot change).
     */
    protected _resolve(): void {
        if (this._resolved) return;
        if (this._resolving) throw new UnitError(`Unit '${this._name}' is defined in terms of itself`);
        this._resolving = true;
        try {
            const conversion = solveConversion(this._name, this._components, this._definitions);
            this._num = conversion.num;
            this._den = conversion.den;
            this._pre = conversion.pre;
            this._dims = conversion.dims;
            this._family = familyId(this._baseName, dimsKey(conversion.dims));
            this._resolved = true;
        } finally {
            this._resolving = false;
        }
    }

    /** A description of the definition for error messages, e.g. `60 × second`. */
    protected _describe(): string {
        this._resolve();
        return describeConversion(this._conversion(), this._name, this._baseName);
    }

    /**
     * The (resolved) conversion of this unit to the base of its family.
     * @internal
     */
    public _conversion(): Conversion {
        this._resolve();
        return { num: this._num, den: this._den, pre: this._pre, dims: this._dims };
    }

    /** Whether this unit is `unit` with `prefix` (its single definition says so). */
    private _isPrefixed(unit: Unit, prefix: UnitPrefix): boolean {
        const definition = this._definitions.length === 1 ? this._definitions[0] : undefined;
        return (
            definition !== undefined &&
            definition.unit === unit &&
            definition.magnitude === 1 &&
            definition.offset === 0 &&
            definition.prefix !== undefined &&
            definition.prefix.name === prefix.name
        );
    }
}

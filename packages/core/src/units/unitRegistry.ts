import type { Unit } from './Unit';
import { UnitError } from './UnitError';
import { findPrefixed } from './unitPrefixParser';

/**
 * The process-wide unit table. It lives on `globalThis` under a `Symbol.for` key so that two
 * loaded copies of this module (a CommonJS and an ESM build, or two installs) share one table:
 * the second copy's `LengthUnit.METER` is then the first copy's instance.
 * @internal
 */
export interface UnitRegistry {
    readonly version: 1;
    /** Units by name (names are unique in the process). */
    readonly units: Map<string, Unit>;
    /** Units by alias, in registration order; at most one unit per base name and alias. */
    readonly aliases: Map<string, Unit[]>;
    /** Conversion family (base name and dimensions) to a small integer id. */
    readonly families: Map<string, number>;
}

const REGISTRY_KEY = Symbol.for('@openhps/core/units');
let registryCache: UnitRegistry | undefined;

/** The process-wide unit table (created on first use). @internal */
export function unitRegistry(): UnitRegistry {
    if (registryCache === undefined) {
        const holder = globalThis as unknown as Record<symbol, UnitRegistry | undefined>;
        let reg = holder[REGISTRY_KEY];
        if (reg === undefined) {
            reg = { version: 1, units: new Map(), aliases: new Map(), families: new Map() };
            Object.defineProperty(globalThis, REGISTRY_KEY, { value: reg, enumerable: false });
        }
        registryCache = reg;
    }
    return registryCache;
}

/** Add `alias` of `unit` to the table; within one base name the first registered unit keeps an alias. @internal */
export function addAlias(reg: UnitRegistry, unit: Unit, alias: string): void {
    const list = reg.aliases.get(alias);
    if (list === undefined) {
        reg.aliases.set(alias, [unit]);
    } else if (!list.includes(unit) && !list.some((other) => other.baseName === unit.baseName)) {
        list.push(unit);
    }
}

/** The small integer id of a conversion family (a base name and the key of its dimensions). @internal */
export function familyId(baseName: string, key: string): number {
    const families = unitRegistry().families;
    const family = `${baseName}\u0000${key}`;
    let id = families.get(family);
    if (id === undefined) {
        id = families.size + 1;
        families.set(family, id);
    }
    return id;
}

/**
 * A registered unit by name, alias or prefixed name, optionally within one base name (the rules
 * of {@link Unit.findByName}).
 * @internal
 */
export function findUnit(name: string, baseName?: string): Unit | undefined {
    if (typeof name !== 'string' || name === '') return undefined;
    const reg = unitRegistry();
    const named = reg.units.get(name);
    if (named !== undefined && (baseName === undefined || named.baseName === baseName)) return named;
    const aliased = reg.aliases.get(name);
    if (aliased !== undefined) {
        for (const unit of aliased) {
            if (baseName === undefined || unit.baseName === baseName) return unit;
        }
    }
    return findPrefixed(reg, name, baseName);
}

/** The unit `name` that `from` converts to (looked up in `from`'s base name first). @internal */
export function findConversionTarget(from: Unit, name: string): Unit {
    const unit = findUnit(name, from.baseName) ?? findUnit(name);
    if (unit === undefined) throw new UnitError(`Cannot convert '${from.name}' to unknown unit '${name}'`);
    return unit;
}

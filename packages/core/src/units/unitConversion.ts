import { UnitError } from './UnitError';
import { UnitPrefix } from './UnitPrefix';
import type { Unit } from './Unit';
import type { DerivedUnitComponent } from './DerivedUnit';
import type { ResolvedUnitDefinition, UnitDefinition } from './UnitDefinition';
import { findUnit } from './unitRegistry';

/**
 * How a unit relates to the base of its conversion family: base = (value + pre) × num / den.
 * @internal
 */
export interface Conversion {
    num: number;
    den: number;
    pre: number;
    /** Base units and their powers, e.g. { radian: 1, second: -1 } */
    dims: ReadonlyMap<string, number>;
}

let anonymousCount = 0;

/** The key of a set of dimensions (`radian·second^-1`), the same for equal dimensions. @internal */
export function dimsKey(dims: ReadonlyMap<string, number>): string {
    return [...dims.entries()]
        .sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0))
        .map(([name, power]) => (power === 1 ? name : `${name}^${power}`))
        .join('·');
}

function sameFactor(a: number, b: number): boolean {
    return Math.abs(a - b) <= 1e-9 * Math.max(Math.abs(a), Math.abs(b));
}

function sameOffset(a: number, b: number): boolean {
    return Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(a), Math.abs(b));
}

/** Whether two conversions are the same (dimensions, and factor and offset within 1e-9). @internal */
export function sameConversion(a: Conversion, b: Conversion): boolean {
    return dimsKey(a.dims) === dimsKey(b.dims) && sameFactor(a.num * b.den, b.num * a.den) && sameOffset(a.pre, b.pre);
}

/** The conversion of a derived unit from its components (their offsets are ignored: they are differences). */
function fromComponents(components: readonly DerivedUnitComponent[]): Conversion {
    let num = 1;
    let den = 1;
    const dims = new Map<string, number>();
    for (const { unit, power } of components) {
        const c = unit._conversion();
        if (power > 0) {
            num *= c.num ** power;
            den *= c.den ** power;
        } else {
            num *= c.den ** -power;
            den *= c.num ** -power;
        }
        for (const [name, p] of c.dims) {
            const sum = (dims.get(name) ?? 0) + p * power;
            if (sum === 0) dims.delete(name);
            else dims.set(name, sum);
        }
    }
    return { num, den, pre: 0, dims };
}

/** The conversion that one definition gives. */
function fromDefinition(definition: ResolvedUnitDefinition): Conversion {
    const target = definition.unit._conversion();
    const [prefixNum, prefixDen] =
        definition.prefix === undefined ? [1, 1] : (definition.prefix._ratio ?? [definition.prefix.magnitude, 1]);
    const num = definition.magnitude * prefixNum;
    const den = prefixDen;
    return {
        num: num * target.num,
        den: den * target.den,
        pre: definition.offset + (target.pre * den) / num,
        dims: target.dims,
    };
}

/**
 * Solve the conversion of a unit to the base of its family from its components and definitions
 * (which must agree); a unit with neither is a base unit, the base of its own family.
 * @throws {UnitError} When two of them disagree
 * @internal
 */
export function solveConversion(
    name: string,
    components: readonly DerivedUnitComponent[] | undefined,
    definitions: readonly ResolvedUnitDefinition[],
): Conversion {
    const candidates: Array<[Conversion, string]> = [];
    if (components !== undefined && components.length > 0) candidates.push([fromComponents(components), 'its components']);
    for (const definition of definitions) {
        candidates.push([fromDefinition(definition), `its definition in '${definition.unit.name}'`]);
    }
    if (candidates.length === 0) {
        const key = name !== '' ? name : `\u0000anonymous${++anonymousCount}`;
        return { num: 1, den: 1, pre: 0, dims: new Map([[key, 1]]) };
    }
    const conversion = candidates[0][0];
    for (let i = 1; i < candidates.length; i++) {
        if (!sameConversion(conversion, candidates[i][0])) {
            throw new UnitError(`Inconsistent definitions of unit '${name}': ${candidates[0][1]} and ` + `${candidates[i][1]} disagree`);
        }
    }
    return conversion;
}

/** A description of a unit's conversion for error messages, e.g. `60 × second`. @internal */
export function describeConversion(c: Conversion, name: string, baseName: string): string {
    const key = dimsKey(c.dims);
    if (c.num === c.den && c.pre === 0 && c.dims.size === 1 && c.dims.get(name) === 1) return `a base unit of '${baseName}'`;
    const offset = c.pre === 0 ? '' : ` with offset ${c.pre}`;
    return `${c.num / c.den} × ${key}${offset}`;
}

/**
 * Check a unit's definition and resolve its target unit (by name in the unit's base name first)
 * and prefix.
 * @throws {UnitError} For a definition that is not an object, an invalid magnitude or offset, an unknown unit or prefix
 * @internal
 */
export function normalizeDefinition(name: string, baseName: string, definition: UnitDefinition): ResolvedUnitDefinition {
    if (definition === null || typeof definition !== 'object') {
        throw new UnitError(`Unit '${name}' has a definition that is not an object`);
    }
    const magnitude = definition.magnitude ?? 1;
    const offset = definition.offset ?? 0;
    if (!Number.isFinite(magnitude) || magnitude === 0 || !Number.isFinite(offset)) {
        throw new UnitError(`Unit '${name}' has an invalid definition (magnitude ${magnitude}, offset ${offset})`);
    }
    const unit: Unit | undefined | null =
        typeof definition.unit === 'string' ? (findUnit(definition.unit, baseName) ?? findUnit(definition.unit)) : definition.unit;
    if (unit === undefined || unit === null) {
        throw new UnitError(`Unknown unit '${String(definition.unit)}' in the definition of unit '${name}'`);
    }
    let prefix: UnitPrefix | undefined;
    if (definition.prefix !== undefined) {
        prefix = typeof definition.prefix === 'string' ? UnitPrefix.findByName(definition.prefix) : definition.prefix;
        if (prefix === undefined) {
            throw new UnitError(`Unknown prefix '${definition.prefix}' in the definition of unit '${name}'`);
        }
    }
    return Object.freeze(prefix === undefined ? { unit, magnitude, offset } : { unit, magnitude, offset, prefix });
}

/** The error of a conversion between units of different base names or dimensions. @internal */
export function incompatibleUnits(from: Unit, to: Unit): UnitError {
    if (from.baseName !== to.baseName) {
        return new UnitError(
            `Cannot convert '${from.name}' (${from.baseName}) to '${to.name}' (${to.baseName}): ` + `different base names`,
        );
    }
    return new UnitError(
        `Cannot convert '${from.name}' to '${to.name}': no definition relates them ` +
            `(${dimsKey(from._conversion().dims)} and ${dimsKey(to._conversion().dims)})`,
    );
}

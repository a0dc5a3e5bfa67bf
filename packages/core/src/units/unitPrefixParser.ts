import { UnitPrefix } from './UnitPrefix';
import type { Unit } from './Unit';
import type { UnitRegistry } from './unitRegistry';

interface PrefixSymbol {
    symbol: string;
    prefix: UnitPrefix;
}

let prefixSymbols: PrefixSymbol[] | undefined;

/** Every prefix name and symbol, longest first. */
function allPrefixSymbols(): PrefixSymbol[] {
    if (prefixSymbols === undefined) {
        const list: PrefixSymbol[] = [];
        for (const prefix of [...UnitPrefix.DECIMAL, ...UnitPrefix.BINARY]) {
            list.push({ symbol: prefix.name, prefix });
            for (const symbol of prefix.symbols) list.push({ symbol, prefix });
        }
        // Longest first, so that 'da' (deca) is tried before 'd' (deci) and 'Mi' before 'M'
        prefixSymbols = list.sort((a, b) => b.symbol.length - a.symbol.length);
    }
    return prefixSymbols;
}

/** Whether `unit` accepts `prefix` (it is of the unit's prefix family). @internal */
export function acceptsPrefix(unit: Unit, prefix: UnitPrefix): boolean {
    return UnitPrefix.ofType(unit.prefixes).some((p) => p.name === prefix.name);
}

/**
 * Read `name` as a prefix and a registered unit name or alias (`'ms'`, `'hPa'`, `'kilometers'`)
 * and return the prefixed unit (registered on first use), or undefined.
 * @internal
 */
export function findPrefixed(reg: UnitRegistry, name: string, baseName?: string): Unit | undefined {
    for (const { symbol, prefix } of allPrefixSymbols()) {
        if (name.length <= symbol.length || !name.startsWith(symbol)) continue;
        const rest = name.slice(symbol.length);
        const candidates: Unit[] = [];
        const named = reg.units.get(rest);
        if (named !== undefined) candidates.push(named);
        const aliased = reg.aliases.get(rest);
        if (aliased !== undefined) candidates.push(...aliased);
        for (const unit of candidates) {
            if ((baseName === undefined || unit.baseName === baseName) && acceptsPrefix(unit, prefix)) {
                try {
                    return unit.specifier(prefix);
                } catch (e) {
                    // The prefixed name is taken by an unrelated unit: not this reading of the name
                    if (!(e instanceof Error && e.name === 'UnitError')) throw e;
                }
            }
        }
    }
    return undefined;
}

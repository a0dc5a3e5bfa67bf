/**
 * Which family of prefixes a unit accepts: SI `'decimal'` prefixes (kilo, milli, ...),
 * IEC `'binary'` prefixes (kibi, mebi, ...) or `'none'`.
 */
export type UnitPrefixType = 'decimal' | 'binary' | 'none';

/**
 * A unit prefix such as milli (m, 10⁻³) or kibi (Ki, 2¹⁰).
 *
 * Prefixes are applied to a unit with {@link Unit.specifier}; a unit only accepts the
 * family it was created with (`prefixes: 'decimal' | 'binary'`).
 *
 * @example
 * ```typescript
 * const millisecond = TimeUnit.SECOND.specifier(UnitPrefix.MILLI); // "millisecond", alias "ms"
 * UnitPrefix.MILLI.magnitude; // 0.001
 * ```
 */
export class UnitPrefix {
    /** Full prefix name, written before a unit name: `'milli'` + `'second'`. */
    readonly name: string;
    /** Prefix symbol, written before a unit symbol: `'m'` + `'s'`. */
    readonly abbreviation: string;
    /** Scale factor of the prefix (`0.001` for milli). */
    readonly magnitude: number;
    /**
     * All symbols accepted when parsing a prefixed name; the first one is {@link abbreviation}
     * (micro also accepts `'u'` and the Greek `'μ'`).
     */
    readonly symbols: readonly string[];
    /**
     * Exact numerator and denominator of {@link magnitude} (e.g. 1 and 1000 for milli), so that
     * conversions divide by 1000 instead of multiplying by the inexact 0.001.
     *
     * @internal
     */
    readonly _ratio: readonly [number, number];

    /**
     * Create a prefix. The built-in prefixes are static members; units only accept those of
     * their family, so a custom prefix is only useful in definitions (`{ unit, prefix }`).
     *
     * @param name Full name (`'milli'`)
     * @param abbreviation Symbol (`'m'`)
     * @param magnitude Scale factor (`1e-3`)
     * @param alternatives Other symbols accepted when parsing names (`['u']` for micro)
     */
    constructor(name: string, abbreviation: string, magnitude: number, alternatives: string[] = []) {
        if (!(magnitude > 0) || !Number.isFinite(magnitude)) {
            throw new RangeError(`Prefix '${name}' needs a positive, finite magnitude`);
        }
        this.name = name;
        this.abbreviation = abbreviation;
        this.magnitude = magnitude;
        this.symbols = Object.freeze([abbreviation, ...alternatives]);
        if (magnitude >= 1) {
            this._ratio = [magnitude, 1];
        } else {
            // to 15 significant digits before rounding: 1 / 1e-18 is one float step below 1e18, and Math.round alone keeps that
            const inverse = Math.round(+(1 / magnitude).toPrecision(15));
            this._ratio = Math.abs(inverse * magnitude - 1) < 1e-12 ? [1, inverse] : [magnitude, 1];
        }
    }

    /** yotta (Y), 10²⁴ */
    static readonly YOTTA = new UnitPrefix('yotta', 'Y', 1e24);
    /** zetta (Z), 10²¹ */
    static readonly ZETTA = new UnitPrefix('zetta', 'Z', 1e21);
    /** exa (E), 10¹⁸ */
    static readonly EXA = new UnitPrefix('exa', 'E', 1e18);
    /** peta (P), 10¹⁵ */
    static readonly PETA = new UnitPrefix('peta', 'P', 1e15);
    /** tera (T), 10¹² */
    static readonly TERA = new UnitPrefix('tera', 'T', 1e12);
    /** giga (G), 10⁹ */
    static readonly GIGA = new UnitPrefix('giga', 'G', 1e9);
    /** mega (M), 10⁶ */
    static readonly MEGA = new UnitPrefix('mega', 'M', 1e6);
    /** kilo (k), 10³ */
    static readonly KILO = new UnitPrefix('kilo', 'k', 1e3);
    /** hecto (h), 10² */
    static readonly HECTO = new UnitPrefix('hecto', 'h', 1e2);
    /** deca (da), 10¹ */
    static readonly DECA = new UnitPrefix('deca', 'da', 1e1);
    /** deci (d), 10⁻¹ */
    static readonly DECI = new UnitPrefix('deci', 'd', 1e-1);
    /** centi (c), 10⁻² */
    static readonly CENTI = new UnitPrefix('centi', 'c', 1e-2);
    /** milli (m), 10⁻³ */
    static readonly MILLI = new UnitPrefix('milli', 'm', 1e-3);
    /** micro (µ, also parsed as 'u' and Greek 'μ'), 10⁻⁶ */
    static readonly MICRO = new UnitPrefix('micro', 'µ', 1e-6, ['μ', 'u']);
    /** nano (n), 10⁻⁹ */
    static readonly NANO = new UnitPrefix('nano', 'n', 1e-9);
    /** pico (p), 10⁻¹² */
    static readonly PICO = new UnitPrefix('pico', 'p', 1e-12);
    /** femto (f), 10⁻¹⁵ */
    static readonly FEMTO = new UnitPrefix('femto', 'f', 1e-15);
    /** atto (a), 10⁻¹⁸ */
    static readonly ATTO = new UnitPrefix('atto', 'a', 1e-18);
    /** zepto (z), 10⁻²¹ */
    static readonly ZEPTO = new UnitPrefix('zepto', 'z', 1e-21);
    /** yocto (y), 10⁻²⁴ */
    static readonly YOCTO = new UnitPrefix('yocto', 'y', 1e-24);

    /** kibi (Ki), 2¹⁰ */
    static readonly KIBI = new UnitPrefix('kibi', 'Ki', 2 ** 10);
    /** mebi (Mi), 2²⁰ */
    static readonly MEBI = new UnitPrefix('mebi', 'Mi', 2 ** 20);
    /** gibi (Gi), 2³⁰ */
    static readonly GIBI = new UnitPrefix('gibi', 'Gi', 2 ** 30);
    /** tebi (Ti), 2⁴⁰ */
    static readonly TEBI = new UnitPrefix('tebi', 'Ti', 2 ** 40);
    /** pebi (Pi), 2⁵⁰ */
    static readonly PEBI = new UnitPrefix('pebi', 'Pi', 2 ** 50);
    /** exbi (Ei), 2⁶⁰ */
    static readonly EXBI = new UnitPrefix('exbi', 'Ei', 2 ** 60);
    /** zebi (Zi), 2⁷⁰ */
    static readonly ZEBI = new UnitPrefix('zebi', 'Zi', 2 ** 70);
    /** yobi (Yi), 2⁸⁰ */
    static readonly YOBI = new UnitPrefix('yobi', 'Yi', 2 ** 80);

    /** The SI prefixes accepted by units created with `prefixes: 'decimal'`, largest first. */
    static readonly DECIMAL: readonly UnitPrefix[] = Object.freeze([
        UnitPrefix.YOTTA,
        UnitPrefix.ZETTA,
        UnitPrefix.EXA,
        UnitPrefix.PETA,
        UnitPrefix.TERA,
        UnitPrefix.GIGA,
        UnitPrefix.MEGA,
        UnitPrefix.KILO,
        UnitPrefix.HECTO,
        UnitPrefix.DECA,
        UnitPrefix.DECI,
        UnitPrefix.CENTI,
        UnitPrefix.MILLI,
        UnitPrefix.MICRO,
        UnitPrefix.NANO,
        UnitPrefix.PICO,
        UnitPrefix.FEMTO,
        UnitPrefix.ATTO,
        UnitPrefix.ZEPTO,
        UnitPrefix.YOCTO,
    ]);

    /** The IEC prefixes accepted by units created with `prefixes: 'binary'`, smallest first. */
    static readonly BINARY: readonly UnitPrefix[] = Object.freeze([
        UnitPrefix.KIBI,
        UnitPrefix.MEBI,
        UnitPrefix.GIBI,
        UnitPrefix.TEBI,
        UnitPrefix.PEBI,
        UnitPrefix.EXBI,
        UnitPrefix.ZEBI,
        UnitPrefix.YOBI,
    ]);

    /**
     * The prefixes of a family.
     *
     * @param type `'decimal'`, `'binary'` or `'none'`
     * @returns The prefixes of that family (empty for `'none'`)
     */
    static ofType(type: UnitPrefixType): readonly UnitPrefix[] {
        return type === 'decimal' ? UnitPrefix.DECIMAL : type === 'binary' ? UnitPrefix.BINARY : [];
    }

    /**
     * Find a built-in prefix by its name (`'milli'`) or one of its symbols (`'m'`).
     *
     * @param nameOrSymbol Prefix name or symbol (case-sensitive: `'m'` is milli, `'M'` mega)
     * @returns The prefix, or `undefined`
     */
    static findByName(nameOrSymbol: string): UnitPrefix | undefined {
        for (const prefix of [...UnitPrefix.DECIMAL, ...UnitPrefix.BINARY]) {
            if (prefix.name === nameOrSymbol || prefix.symbols.includes(nameOrSymbol)) {
                return prefix;
            }
        }
        return undefined;
    }

    /** @returns The prefix name */
    toString(): string {
        return this.name;
    }
}

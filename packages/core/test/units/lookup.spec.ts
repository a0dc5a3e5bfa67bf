import { expect } from 'chai';
import { LengthUnit, TimeUnit, Unit, UnitError, UnitPrefix } from '../../src/units';
import type { UnitOptions } from '../../src/units';
import { fresh, freshSymbol } from './fresh';

/** A fresh base unit of a fresh base name that accepts decimal prefixes, with a short and a long alias. */
function widget(): { unit: LengthUnit; base: string; symbol: string; plural: string } {
    const base = fresh('widgets');
    const symbol = freshSymbol();
    const plural = fresh('widget plural');
    const unit = new LengthUnit(fresh('widget'), { baseName: base, aliases: [symbol, plural], prefixes: 'decimal' });
    return { unit, base, symbol, plural };
}

describe('units: name lookup and prefixed units', () => {
    describe('findByName with prefixes', () => {
        it('creates a prefixed unit on first use from a prefix symbol and a unit symbol', () => {
            const { unit, base, symbol } = widget();
            const kilo = Unit.findByName(`k${symbol}`)!;
            expect(kilo.name).to.equal(`kilo${unit.name}`);
            expect(kilo).to.be.instanceOf(LengthUnit);
            expect(kilo.baseName).to.equal(base);
            expect(kilo.convert(1, unit)).to.equal(1000);
            expect(Unit.findByName(`kilo${unit.name}`)).to.equal(kilo);
            expect(Unit.findByName(`k${symbol}`, base)).to.equal(kilo);
        });

        it('reads a prefix name before a unit name or a long alias', () => {
            const { unit, plural } = widget();
            const mega = Unit.findByName(`mega${unit.name}`)!;
            expect(mega.convert(1, unit)).to.equal(1e6);
            expect(Unit.findByName(`mega${plural}`)).to.equal(mega);
            const hecto = Unit.findByName(`hecto${plural}`)!;
            expect(hecto.name).to.equal(`hecto${unit.name}`);
            expect(hecto.convert(3, unit)).to.equal(300);
        });

        it('reads the alternative symbols of micro', () => {
            const { unit, symbol } = widget();
            const micro = Unit.findByName(`u${symbol}`)!;
            expect(micro.name).to.equal(`micro${unit.name}`);
            expect(Unit.findByName(`μ${symbol}`)).to.equal(micro);
            expect(Unit.findByName(`µ${symbol}`)).to.equal(micro);
            expect(unit.convert(1, micro)).to.equal(1e6);
        });

        it('tries longer prefix symbols first: "da" before "d"', () => {
            // 'da' + symbol is the decawidget, not 'd' + ('a' + symbol), the decigadget
            const { unit, base, symbol } = widget();
            const gadget = new LengthUnit(fresh('gadget'), { baseName: base, aliases: [`a${symbol}`], prefixes: 'decimal' });
            const found = Unit.findByName(`da${symbol}`)!;
            expect(found.name).to.equal(`deca${unit.name}`);
            expect(found.convert(1, unit)).to.equal(10);
            expect(Unit.findByName(`d${symbol}`)!.name).to.equal(`deci${unit.name}`);
            expect(Unit.findByName(`ka${symbol}`)!.name).to.equal(`kilo${gadget.name}`);
        });

        it('finds nothing for a prefix alone, an unknown rest, another base name or a unit without prefixes', () => {
            const { base, symbol } = widget();
            expect(Unit.findByName('k')).to.equal(undefined);
            expect(Unit.findByName('kilo')).to.equal(undefined);
            expect(Unit.findByName(`k${symbol}x`)).to.equal(undefined);
            expect(Unit.findByName(`k${symbol}`, fresh('other base'))).to.equal(undefined);
            const plainSymbol = freshSymbol();
            new Unit(fresh('plain'), { baseName: base, aliases: [plainSymbol] });
            expect(Unit.findByName(`k${plainSymbol}`)).to.equal(undefined);
            expect(Unit.findByName(`Ki${symbol}`)).to.equal(undefined); // a decimal unit takes no binary prefix
            expect(Unit.findByName(5 as unknown as string)).to.equal(undefined);
        });

        it('skips a reading whose prefixed name is taken by an unrelated unit', () => {
            const { unit, symbol } = widget();
            new Unit(`kilo${unit.name}`, { baseName: fresh('unrelated') });
            expect(Unit.findByName(`k${symbol}`)).to.equal(undefined);
            expect(() => unit.specifier(UnitPrefix.KILO)).to.throw(UnitError, /Conflicting definition/);
        });

        it('passes on errors other than UnitErrors from creating the prefixed unit', () => {
            class FragileUnit extends Unit {
                constructor(name?: string, options?: UnitOptions) {
                    super(name, options);
                    if (options?.definitions !== undefined) throw new TypeError('test: cannot create a prefixed unit');
                }
            }
            const symbol = freshSymbol();
            new FragileUnit(fresh('fragile'), { baseName: fresh('fragile base'), aliases: [symbol], prefixes: 'decimal' });
            expect(() => Unit.findByName(`k${symbol}`)).to.throw(TypeError, 'test: cannot create a prefixed unit');
        });
    });

    describe('findByName without prefixes', () => {
        it('prefers a unit of the base name that has the name as alias over a unit of another base name', () => {
            const name = fresh('shared name');
            const named = new Unit(name, { baseName: fresh('named base') });
            const otherBase = fresh('aliased base');
            const aliased = new Unit(fresh('aliased'), { baseName: otherBase, aliases: [name] });
            expect(Unit.findByName(name)).to.equal(named);
            expect(Unit.findByName(name, otherBase)).to.equal(aliased);
            expect(Unit.findByName(name, named.baseName)).to.equal(named);
        });

        it('resolves a shared alias per base name, the first registered unit of a base name keeping it', () => {
            const alias = freshSymbol();
            const a = fresh('base a');
            const b = fresh('base b');
            const first = new Unit(fresh('first'), { baseName: a, aliases: [alias] });
            const other = new Unit(fresh('other'), { baseName: b, aliases: [alias] });
            // a later unit of base a does not get the alias: not even its prefixed readings
            const later = new Unit(fresh('later'), { baseName: a, aliases: [alias], prefixes: 'decimal' });
            expect(Unit.findByName(alias)).to.equal(first);
            expect(Unit.findByName(alias, a)).to.equal(first);
            expect(Unit.findByName(alias, b)).to.equal(other);
            expect(later.aliases).to.deep.equal([alias]);
            expect(Unit.findByName(`k${alias}`, a)).to.equal(undefined);
        });

        it('looks the unit name of a definition up in the base name of the unit first, then in all units', () => {
            // 'm' is the minute in 'time' and, in a base name without an 'm', the first registered 'm': the metre
            const inTime = new TimeUnit(fresh('two minutes'), { baseName: 'time', definitions: [{ magnitude: 2, unit: 'm' }] });
            expect(inTime.definitions[0].unit).to.equal(TimeUnit.MINUTE);
            expect(inTime.convert(1, 's')).to.equal(120);
            const elsewhere = new Unit(fresh('two meters'), { baseName: fresh('pace'), definitions: [{ magnitude: 2, unit: 'm' }] });
            expect(elsewhere.definitions[0].unit).to.equal(LengthUnit.METER);
        });
    });

    describe('specifier', () => {
        it('prefixes short aliases with every prefix symbol and long ones with the prefix name', () => {
            const base = fresh('ticks');
            const symbol = freshSymbol();
            const long = fresh('ticks plural');
            const unit = new TimeUnit(fresh('tick'), { baseName: base, aliases: [symbol, 'tck', 'tcks'], prefixes: 'decimal' });
            // keep the long alias apart: added by a re-creation
            new TimeUnit(unit.name, { baseName: base, aliases: [long] });
            const micro = unit.specifier(UnitPrefix.MICRO);
            expect(micro.name).to.equal(`micro${unit.name}`);
            expect(micro.aliases).to.deep.equal([
                `µ${symbol}`,
                `μ${symbol}`,
                `u${symbol}`,
                'µtck',
                'μtck',
                'utck',
                'microtcks',
                `micro${long}`,
            ]);
            expect(micro.prefixes).to.equal('none');
            expect(micro).to.be.instanceOf(TimeUnit);
            expect(micro.definitions).to.deep.equal([{ unit, magnitude: 1, offset: 0, prefix: UnitPrefix.MICRO }]);
            expect(Unit.findByName('utck', base)).to.equal(micro);
            expect(unit.specifier(UnitPrefix.MICRO)).to.equal(micro);
        });

        it('returns a registered unit that is the unit with the prefix, as it is', () => {
            const { unit } = widget();
            const milli = new LengthUnit(`milli${unit.name}`, {
                baseName: unit.baseName,
                definitions: [{ unit, prefix: UnitPrefix.MILLI }],
            });
            expect(unit.specifier(UnitPrefix.MILLI)).to.equal(milli);
            expect(milli.aliases).to.deep.equal([]);
        });

        it('returns a registered unit of the same conversion under the prefixed name, with the prefixed aliases', () => {
            // defined as 0.001 widget (no prefix), or twice: the same conversion, so the registered unit
            const { unit, symbol } = widget();
            const plain = new LengthUnit(`milli${unit.name}`, {
                baseName: unit.baseName,
                definitions: [{ magnitude: 0.001, unit }],
            });
            expect(unit.specifier(UnitPrefix.MILLI)).to.equal(plain);
            expect(plain.aliases).to.include(`m${symbol}`);
            const twice = new LengthUnit(`centi${unit.name}`, {
                baseName: unit.baseName,
                definitions: [
                    { unit, prefix: UnitPrefix.CENTI },
                    { magnitude: 0.01, unit },
                ],
            });
            expect(unit.specifier(UnitPrefix.CENTI)).to.equal(twice);
            expect(twice.aliases).to.include(`c${symbol}`);
        });

        it('refuses a prefixed name registered with another definition', () => {
            const cases: Array<(w: ReturnType<typeof widget>) => UnitOptions['definitions']> = [
                // another unit with the prefix
                (w) => [{ unit: new LengthUnit(fresh('other widget'), { baseName: w.base }), prefix: UnitPrefix.MILLI }],
                // another magnitude, an offset, another prefix
                (w) => [{ magnitude: 2, unit: w.unit, prefix: UnitPrefix.MILLI }],
                (w) => [{ offset: 5, unit: w.unit, prefix: UnitPrefix.MILLI }],
                (w) => [{ unit: w.unit, prefix: UnitPrefix.CENTI }],
            ];
            expect(cases).to.have.length(4);
            for (const definitions of cases) {
                const w = widget();
                new LengthUnit(`milli${w.unit.name}`, { baseName: w.base, definitions: definitions(w) });
                expect(() => w.unit.specifier(UnitPrefix.MILLI)).to.throw(
                    UnitError,
                    `Conflicting definition of unit 'milli${w.unit.name}'`,
                );
            }
        });
    });
});

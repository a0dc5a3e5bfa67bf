import { expect } from 'chai';
import { LengthUnit, UnitPrefix } from '../../src/units';

/**
 * A freshly loaded copy of the UnitPrefix module: the built-in prefixes are created when the module
 * loads, so checking them on a copy loaded inside the test also checks the code that builds them
 * (the module has no imports, so the copy is only this one file).
 */
function loadPrefixModule(): typeof UnitPrefix {
    const file = require.resolve('../../src/units/UnitPrefix');
    const cached = require.cache[file];
    delete require.cache[file];
    try {
        return (require(file) as { UnitPrefix: typeof UnitPrefix }).UnitPrefix;
    } finally {
        require.cache[file] = cached;
    }
}

// name, symbol, factor (SI Brochure, 9th ed., table 7; IEC 80000-13 for the binary ones)
const DECIMAL: Array<[string, string, number]> = [
    ['yotta', 'Y', 1e24],
    ['zetta', 'Z', 1e21],
    ['exa', 'E', 1e18],
    ['peta', 'P', 1e15],
    ['tera', 'T', 1e12],
    ['giga', 'G', 1e9],
    ['mega', 'M', 1e6],
    ['kilo', 'k', 1e3],
    ['hecto', 'h', 1e2],
    ['deca', 'da', 1e1],
    ['deci', 'd', 1e-1],
    ['centi', 'c', 1e-2],
    ['milli', 'm', 1e-3],
    ['micro', 'µ', 1e-6],
    ['nano', 'n', 1e-9],
    ['pico', 'p', 1e-12],
    ['femto', 'f', 1e-15],
    ['atto', 'a', 1e-18],
    ['zepto', 'z', 1e-21],
    ['yocto', 'y', 1e-24],
];
const BINARY: Array<[string, string, number]> = [
    ['kibi', 'Ki', 1024],
    ['mebi', 'Mi', 1024 ** 2],
    ['gibi', 'Gi', 1024 ** 3],
    ['tebi', 'Ti', 1024 ** 4],
    ['pebi', 'Pi', 1024 ** 5],
    ['exbi', 'Ei', 1024 ** 6],
    ['zebi', 'Zi', 1024 ** 7],
    ['yobi', 'Yi', 1024 ** 8],
];

describe('units: UnitPrefix', () => {
    it('has the 20 SI prefixes, largest first, with their names, symbols and factors', () => {
        const Prefix = loadPrefixModule();
        expect(Prefix).to.not.equal(UnitPrefix); // a real copy
        expect(Prefix.DECIMAL.map((p) => [p.name, p.abbreviation, p.magnitude])).to.deep.equal(DECIMAL);
        expect(Prefix.DECIMAL.map((p) => p.symbols)).to.deep.equal(
            DECIMAL.map(([name, symbol]) => (name === 'micro' ? ['µ', 'μ', 'u'] : [symbol])),
        );
        expect(Object.isFrozen(Prefix.DECIMAL)).to.equal(true);
        expect([Prefix.KILO, Prefix.MILLI, Prefix.MICRO, Prefix.YOCTO]).to.deep.equal([
            Prefix.DECIMAL[7],
            Prefix.DECIMAL[12],
            Prefix.DECIMAL[13],
            Prefix.DECIMAL[19],
        ]);
    });

    it('has the 8 IEC binary prefixes, smallest first', () => {
        const Prefix = loadPrefixModule();
        expect(Prefix.BINARY.map((p) => [p.name, p.abbreviation, p.magnitude, p.symbols])).to.deep.equal(
            BINARY.map(([name, symbol, factor]) => [name, symbol, factor, [symbol]]),
        );
        expect(Object.isFrozen(Prefix.BINARY)).to.equal(true);
        expect(Prefix.KIBI).to.equal(Prefix.BINARY[0]);
        expect(Prefix.YOBI).to.equal(Prefix.BINARY[7]);
    });

    it('keeps fractional factors as an exact ratio 1 / n', () => {
        expect(UnitPrefix.MILLI._ratio).to.deep.equal([1, 1000]);
        expect(UnitPrefix.DECI._ratio).to.deep.equal([1, 10]);
        expect(UnitPrefix.NANO._ratio).to.deep.equal([1, 1e9]);
        expect(UnitPrefix.KILO._ratio).to.deep.equal([1000, 1]);
        expect(UnitPrefix.KIBI._ratio).to.deep.equal([1024, 1]);
        // 1/3 is 0.333..., whose inverse rounds to 3; 0.3 has no integer inverse
        expect(new UnitPrefix('test third', 't3', 1 / 3)._ratio).to.deep.equal([1, 3]);
        expect(new UnitPrefix('test 0.3', 't03', 0.3)._ratio).to.deep.equal([0.3, 1]);
        expect(new UnitPrefix('test one', 't1', 1)._ratio).to.deep.equal([1, 1]);
        expect(new UnitPrefix('test 2.5', 't25', 2.5)._ratio).to.deep.equal([2.5, 1]);
    });

    it('takes a custom prefix with its name, symbol, factor and other symbols', () => {
        const prefix = new UnitPrefix('test myria', 'my', 1e4, ['test my']);
        expect([prefix.name, prefix.abbreviation, prefix.magnitude]).to.deep.equal(['test myria', 'my', 1e4]);
        expect(prefix.symbols).to.deep.equal(['my', 'test my']);
        expect(Object.isFrozen(prefix.symbols)).to.equal(true);
        expect(new UnitPrefix('test bare', 'tb', 2).symbols).to.deep.equal(['tb']);
        expect(String(prefix)).to.equal('test myria');
    });

    it('refuses factors that are not positive and finite', () => {
        for (const magnitude of [0, -1000, NaN, Infinity]) {
            expect(() => new UnitPrefix('test bad', 'tb', magnitude))
                .to.throw(RangeError)
                .with.property('message', "Prefix 'test bad' needs a positive, finite magnitude");
        }
    });

    it('lists the prefixes of a family', () => {
        expect(UnitPrefix.ofType('decimal')).to.equal(UnitPrefix.DECIMAL);
        expect(UnitPrefix.ofType('binary')).to.equal(UnitPrefix.BINARY);
        expect(UnitPrefix.ofType('none')).to.deep.equal([]);
    });

    it('finds built-in prefixes by name or symbol, case-sensitively', () => {
        expect(UnitPrefix.findByName('milli')).to.equal(UnitPrefix.MILLI);
        expect(UnitPrefix.findByName('m')).to.equal(UnitPrefix.MILLI);
        expect(UnitPrefix.findByName('M')).to.equal(UnitPrefix.MEGA);
        expect(UnitPrefix.findByName('da')).to.equal(UnitPrefix.DECA);
        expect(UnitPrefix.findByName('u')).to.equal(UnitPrefix.MICRO);
        expect(UnitPrefix.findByName('μ')).to.equal(UnitPrefix.MICRO);
        expect(UnitPrefix.findByName('µ')).to.equal(UnitPrefix.MICRO);
        expect(UnitPrefix.findByName('yobi')).to.equal(UnitPrefix.YOBI);
        expect(UnitPrefix.findByName('Ki')).to.equal(UnitPrefix.KIBI);
        expect(UnitPrefix.findByName('ki')).to.equal(undefined);
        expect(UnitPrefix.findByName('Milli')).to.equal(undefined);
        expect(UnitPrefix.findByName('')).to.equal(undefined);
    });
});

describe('UnitPrefix: exact denominators of the smallest prefixes', () => {
    it('one metre is exactly 1e18 am, 1e21 zm and 1e24 ym (the literals), and back', () => {
        // Math.round(1 / 1e-18) is 999999999999999900, one float step below 1e18
        expect(LengthUnit.METER.convert(1, 'am')).to.equal(1e18);
        expect(LengthUnit.METER.convert(1, 'zm')).to.equal(1e21);
        expect(LengthUnit.METER.convert(1, 'ym')).to.equal(1e24);
        expect(LengthUnit.METER.convert(3, 'fm')).to.equal(3e15);
        expect((LengthUnit.findByName('am') as LengthUnit).convert(1e18, LengthUnit.METER)).to.equal(1);
    });
});

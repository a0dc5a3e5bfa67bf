import { expect } from 'chai';
import { LengthUnit, Unit } from '../../src/units';
import { unitRegistry } from '../../src/units/unitRegistry';
import type * as parser from '../../src/units/unitPrefixParser';
import { fresh, freshSymbol } from './fresh';

/**
 * A freshly loaded copy of the prefix parser: it builds its table of prefix names and symbols on
 * first use and keeps it, so only a fresh copy runs that code inside the test.
 */
function loadParser(): typeof parser {
    const file = require.resolve('../../src/units/unitPrefixParser');
    const cached = require.cache[file];
    delete require.cache[file];
    try {
        return require(file) as typeof parser;
    } finally {
        require.cache[file] = cached;
    }
}

describe('units: the prefix parser', () => {
    it('builds its table of prefix names and symbols, longest first, on first use', () => {
        const { findPrefixed } = loadParser();
        const base = fresh('parsed widgets');
        const symbol = freshSymbol();
        const unit = new LengthUnit(fresh('parsed widget'), { baseName: base, aliases: [symbol], prefixes: 'decimal' });
        const gadget = new LengthUnit(fresh('parsed gadget'), { baseName: base, aliases: [`a${symbol}`], prefixes: 'decimal' });
        const reg = unitRegistry();
        // prefix symbol + symbol, prefix name + name, and 'da' before 'd'
        expect(findPrefixed(reg, `k${symbol}`)!.name).to.equal(`kilo${unit.name}`);
        expect(findPrefixed(reg, `mega${unit.name}`)!.convert(1, unit)).to.equal(1e6);
        expect(findPrefixed(reg, `da${symbol}`)!.name).to.equal(`deca${unit.name}`);
        expect(findPrefixed(reg, `ka${symbol}`)!.name).to.equal(`kilo${gadget.name}`);
        expect(findPrefixed(reg, `Ki${symbol}`)).to.equal(undefined);
    });

    it('tries "Mi" (mebi) before "M" (mega), although mega comes first in the prefix lists', () => {
        const { findPrefixed } = loadParser();
        const base = fresh('parsed bytes');
        const symbol = freshSymbol();
        const binary = new Unit(fresh('parsed byte'), { baseName: base, aliases: [symbol], prefixes: 'binary' });
        new Unit(fresh('parsed ibyte'), { baseName: base, aliases: [`i${symbol}`], prefixes: 'decimal' });
        const mebi = findPrefixed(unitRegistry(), `Mi${symbol}`)!;
        expect(mebi.name).to.equal(`mebi${binary.name}`);
        expect(mebi.convert(1, binary)).to.equal(1048576);
    });

    it('creates a prefixed unit on first use within a base name', () => {
        const base = fresh('based widgets');
        const symbol = freshSymbol();
        const unit = new LengthUnit(fresh('based widget'), { baseName: base, aliases: [symbol], prefixes: 'decimal' });
        const mega = Unit.findByName(`M${symbol}`, base)!;
        expect(mega.name).to.equal(`mega${unit.name}`);
        expect(mega.convert(1, unit)).to.equal(1e6);
    });
});

import { expect } from 'chai';
import { LengthUnit, UnitError, UnitPrefix } from '../../src/units';
import { fresh, freshSymbol } from './fresh';

describe('units: a registered unit of factor 1 under a prefixed name', () => {
    it('is not taken for the prefixed unit', () => {
        // 'milli' + name defined as 1 × the unit (no prefix) is another conversion than 0.001 × the unit
        const unit = new LengthUnit(fresh('unit widget'), {
            baseName: fresh('unit widgets'),
            aliases: [freshSymbol()],
            prefixes: 'decimal',
        });
        new LengthUnit(`milli${unit.name}`, { baseName: unit.baseName, definitions: [{ unit }] });
        expect(() => unit.specifier(UnitPrefix.MILLI)).to.throw(UnitError, `Conflicting definition of unit 'milli${unit.name}'`);
    });
});

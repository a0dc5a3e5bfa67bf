import { expect } from 'chai';
import { LengthUnit, Unit, UnitValue } from '../../src/units';

describe('units: UnitValue defaults', () => {
    it('is 0 unitless without arguments', () => {
        const value = new UnitValue();
        expect([value.value, value.unit]).to.deep.equal([0, Unit.UNITLESS]);
    });

    it('keeps its unit when setValue gets no unit', () => {
        const value = new UnitValue(1, LengthUnit.METER).setValue(5);
        expect([value.value, value.unit]).to.deep.equal([5, LengthUnit.METER]);
    });
});

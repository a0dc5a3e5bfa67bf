import { expect } from 'chai';
import { Unit, LengthUnit, AngleUnit, UnitError } from '../../src';

describe('Unit.convert(value, from, to)', () => {
    it('converts between units given by name or as units', () => {
        expect(Unit.convert(125, 'cm', 'm')).to.equal(1.25); // 'm' is the metre after 'cm', not the minute
        expect(Unit.convert(90, 'minute', 'h')).to.equal(1.5);
        expect(Unit.convert(180, AngleUnit.DEGREE, 'rad')).to.equal(Math.PI);
        expect(Unit.convert(1, LengthUnit.KILOMETER, LengthUnit.METER)).to.equal(1000);
    });

    it('unknown or incompatible units are UnitErrors', () => {
        expect(() => Unit.convert(1, 'furlongs per fortnight', 'm')).to.throw(UnitError, /furlongs per fortnight/);
        expect(() => Unit.convert(1, 'cm', 'no such unit')).to.throw(UnitError);
        expect(() => Unit.convert(1, 'cm', 'second')).to.throw(UnitError);
    });

    it('prefixType is the upstream name of prefixes', () => {
        expect(LengthUnit.METER.prefixType).to.equal(LengthUnit.METER.prefixes);
        expect(new Unit('test compat dollar', { baseName: 'test currency' }).prefixType).to.equal('none');
    });
});

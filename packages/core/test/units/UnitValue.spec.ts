import { expect } from 'chai';
import { LengthUnit, TemperatureUnit, TimeUnit, Unit, UnitError, UnitValue } from '../../src/units';

describe('units: UnitValue', () => {
    it('holds a number with a unit', () => {
        const value = new UnitValue(150, LengthUnit.CENTIMETER);
        expect(value.value).to.equal(150);
        expect(value.unit).to.equal(LengthUnit.CENTIMETER);
        expect(+value).to.equal(150);
        expect(`${value}`).to.equal('150 centimeter');
        expect(value.valueOf() * 2).to.equal(300);
        expect(value.toString()).to.equal('150 centimeter');
        expect(new UnitValue().unit).to.equal(Unit.UNITLESS);
    });

    it('converts to another unit into a new value', () => {
        const value = new UnitValue(150, LengthUnit.CENTIMETER);
        const metres = value.to(LengthUnit.METER);
        expect(metres.value).to.equal(1.5);
        expect(metres.unit).to.equal(LengthUnit.METER);
        expect(value.value).to.equal(150);
        expect(new UnitValue(2, TimeUnit.MINUTE).to('s').value).to.equal(120);
        expect(new UnitValue(20, TemperatureUnit.CELSIUS).to('fahrenheit').value).to.be.closeTo(68, 1e-9);
        expect(() => value.to('no such unit')).to.throw(UnitError, "Cannot convert 'centimeter' to unknown unit 'no such unit'");
        // a name is looked up in the base name of the value first: 'm' of a time is the minute
        expect(new UnitValue(3, TimeUnit.MINUTE).to('m').unit).to.equal(TimeUnit.MINUTE);
        expect(new UnitValue(1.5, LengthUnit.KILOMETER).to('m').value).to.equal(1500);
        expect(() => value.to('s')).to.throw(UnitError, /centimeter.*second/);
    });

    it('sets values and clones', () => {
        const value = new UnitValue(1, LengthUnit.METER);
        expect(value.setValue(5)).to.equal(value);
        expect(value.value).to.equal(5);
        value.setValue(7, LengthUnit.INCH);
        expect(value.unit).to.equal(LengthUnit.INCH);
        const copy = value.clone();
        expect(copy).to.not.equal(value);
        expect(copy).to.be.instanceOf(UnitValue);
        expect([copy.value, copy.unit]).to.deep.equal([7, LengthUnit.INCH]);
        copy.setValue(8);
        expect(value.value).to.equal(7);
    });
});

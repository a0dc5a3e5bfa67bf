import { expect } from 'chai';
import { DerivedUnit, LengthUnit, TimeUnit } from '../../src/units';
import { fresh } from './fresh';

describe('units: conversions without offsets go through the base', () => {
    it('multiplies by the ratio of the two factors, also for a unit defined directly on the other', () => {
        // 0.3 ft = 3.6 in; the factors are 30.48/100 and 2.54/100 m, and 0.3 × 3048 / 254 rounds to 3.6,
        // where 0.3 × 12 would be 3.5999999999999996
        expect(LengthUnit.FOOT.convert(0.3, LengthUnit.INCH)).to.equal(3.6);
        // 0.1 d = 2.4 h (0.1 × 24 would be 2.4000000000000004)
        expect(TimeUnit.DAY.convert(0.1, TimeUnit.HOUR)).to.equal(2.4);
    });

    it('adds the powers of a derived component: an area per length is a length', () => {
        // 1 m² / cm = 1 m² / 0.01 m = 100 m
        const squareMeter = new DerivedUnit(fresh('square meter'), { baseName: 'test area' }).addUnit(LengthUnit.METER, 2);
        const unit = new DerivedUnit(fresh('square meter per centimeter'), { baseName: 'length' })
            .addUnit(squareMeter, 1)
            .addUnit(LengthUnit.CENTIMETER, -1);
        expect(unit.convert(1, LengthUnit.METER)).to.equal(100);
        expect(LengthUnit.KILOMETER.convert(1, unit)).to.equal(10);
    });
});

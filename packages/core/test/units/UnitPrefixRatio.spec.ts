import { expect } from 'chai';
import { UnitPrefix } from '../../src/units';

describe('units: UnitPrefix ratio of factors of 1 and more', () => {
    it('keeps a factor of 1 or more as the numerator, however close to 1', () => {
        // 1 + 1e-13 is within 1e-12 of 1/round(1/m) = 1: only a fractional factor is turned into 1 / n
        expect(new UnitPrefix('test nearly one', 'tn1', 1 + 1e-13)._ratio).to.deep.equal([1 + 1e-13, 1]);
        expect(new UnitPrefix('test one and a half', 't15', 1.5)._ratio).to.deep.equal([1.5, 1]);
    });
});

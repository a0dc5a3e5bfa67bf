import { expect } from 'chai';
import { Conversion, sameConversion } from '../../src/units/unitConversion';

// Two definitions of a unit agree when their factors are within 1e-9 of the larger one and their
// offsets within 1e-9 (of 1 or the larger offset). The pairs below sit exactly on, or just inside,
// those bounds: doubles found by search, since 1e-9 * x is rarely a difference of two doubles.
const length = new Map([['meter', 1]]);
const conv = (num: number, pre = 0): Conversion => ({ num, den: 1, pre, dims: length });

describe('units: sameConversion (the tolerance of two definitions)', () => {
    it('takes factors that differ by exactly 1e-9 of the larger one as the same', () => {
        const [a, b] = [1.000000081740371, 1.000000082740371];
        expect(Math.abs(a - b)).to.equal(1e-9 * b);
        expect(sameConversion(conv(a), conv(b))).to.equal(true);
        expect(sameConversion(conv(b), conv(a))).to.equal(true);
        expect(sameConversion(conv(a), conv(b + 2 ** -52))).to.equal(false);
    });

    it('measures the tolerance relative to the larger factor, not the smaller', () => {
        const [a, b] = [1.6534222869152637, 1.653422288568686];
        // within 1e-9 of b, not within 1e-9 of a
        expect(Math.abs(a - b)).to.be.above(1e-9 * a).and.at.most(1e-9 * b);
        expect(sameConversion(conv(a), conv(b))).to.equal(true);
        expect(sameConversion(conv(b), conv(a))).to.equal(true);
    });

    it('takes offsets that differ by exactly 1e-9 (below 1) as the same, and by more as different', () => {
        expect(sameConversion(conv(1, 0), conv(1, 1e-9))).to.equal(true);
        expect(sameConversion(conv(1, 1e-9), conv(1, 0))).to.equal(true);
        expect(sameConversion(conv(1, 0), conv(1, 1.0000001e-9))).to.equal(false);
        // above 1 the bound grows with the larger offset: 273.15 and 273.15 + 2e-7 agree
        expect(sameConversion(conv(1, 273.15), conv(1, 273.15 + 2e-7))).to.equal(true);
        expect(sameConversion(conv(1, 273.15), conv(1, 273.15 + 3e-7))).to.equal(false);
    });

    it('never takes different dimensions as the same, whatever the numbers', () => {
        const time: Conversion = { num: 1, den: 1, pre: 0, dims: new Map([['second', 1]]) };
        expect(sameConversion(conv(1), time)).to.equal(false);
    });
});

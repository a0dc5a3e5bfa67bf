import { expect } from 'chai';
import { HAVERSINE, EUCLIDEAN, MANHATTAN, CHEBYSHEV, CANBERRA, GeographicalPosition, InvalidValueError } from '../../src';

describe("compat: upstream's distance functions", () => {
    it('EUCLIDEAN, MANHATTAN, CHEBYSHEV and CANBERRA of n-dimensional points', () => {
        expect(EUCLIDEAN([0, 0], [3, 4])).to.equal(5);
        expect(EUCLIDEAN([1, 2, 3], [1, 2, 3])).to.equal(0);
        expect(MANHATTAN([0, 0], [3, -4])).to.equal(7);
        expect(MANHATTAN([-1, 5, 2], [1, 1, 2])).to.equal(6);
        expect(CHEBYSHEV([0, 0], [3, -4])).to.equal(4);
        expect(CHEBYSHEV([-70, -60], [-75, -50])).to.equal(10);
        expect(CANBERRA([1, 0], [3, 0])).to.equal(0.5); // 2 / 4, and 0 for the coordinate that is 0 in both
        expect(CANBERRA([-1, 2], [1, 2])).to.equal(1);
        expect(EUCLIDEAN([], [])).to.equal(0);
    });

    it('HAVERSINE of [longitude, latitude] points is the great-circle distance GeographicalPosition gives', () => {
        const brussels = [4.3517, 50.8503];
        const antwerp = [4.4025, 51.2194];
        const d = HAVERSINE(brussels, antwerp);
        expect(d).to.be.closeTo(new GeographicalPosition(50.8503, 4.3517).distanceTo(new GeographicalPosition(51.2194, 4.4025)), 1e-6);
        expect(d).to.be.closeTo(41180, 200);
        // a quarter of a meridian: π/2 times the mean radius
        expect(HAVERSINE([0, 0], [0, 90])).to.be.closeTo((Math.PI / 2) * 6371008.8, 1e-6);
        // antipodes: half the circumference, not NaN
        expect(HAVERSINE([0, 0], [180, 0])).to.be.closeTo(Math.PI * 6371008.8, 1e-6);
    });

    it('points of different lengths, non-numbers and non-arrays are InvalidValueErrors naming the problem', () => {
        expect(() => EUCLIDEAN([1, 2], [1])).to.throw(InvalidValueError, 'EUCLIDEAN: the points have 2 and 1 coordinates');
        expect(() => MANHATTAN([1, NaN], [1, 2])).to.throw(InvalidValueError, 'MANHATTAN: coordinate 1 is not a finite number');
        expect(() => CHEBYSHEV('12' as any, [1, 2])).to.throw(InvalidValueError, 'CHEBYSHEV needs two arrays of numbers');
        expect(() => HAVERSINE([1, 2, 3], [1, 2, 3])).to.throw(
            InvalidValueError,
            'HAVERSINE needs [longitude, latitude] points, got 3 coordinates',
        );
        expect(() => CANBERRA([Infinity], [1])).to.throw(InvalidValueError, /coordinate 0/);
    });
});

import { expect } from 'chai';
import { jacobiEigenInPlace } from '../../src/math/jacobiEigen';

describe('jacobiEigenInPlace', () => {
    it('a diagonal matrix is left alone and its eigenvectors are the identity', () => {
        const a = Float64Array.from([3, 0, 0, 0, -1, 0, 0, 0, 2]);
        const v = jacobiEigenInPlace(a, 3);
        expect(Array.from(a)).to.deep.equal([3, 0, 0, 0, -1, 0, 0, 0, 2]);
        expect(Array.from(v)).to.deep.equal([1, 0, 0, 0, 1, 0, 0, 0, 1]);
    });

    it('[[2, 1], [1, 2]] in one rotation of 45 degrees: eigenvalues 1 and 3', () => {
        // theta = (a11 - a00) / (2 a01) = 0, t = 1, c = s = 1 / sqrt 2
        const a = Float64Array.from([2, 1, 1, 2]);
        const v = jacobiEigenInPlace(a, 2);
        expect(a[0]).to.be.closeTo(1, 1e-15);
        expect(a[3]).to.be.closeTo(3, 1e-15);
        expect(a[1]).to.be.closeTo(0, 1e-15);
        expect(a[2]).to.be.closeTo(0, 1e-15);
        // column 0 belongs to 1: (1, -1) / sqrt 2; column 1 to 3: (1, 1) / sqrt 2
        expect(v[0]).to.be.closeTo(Math.SQRT1_2, 1e-15);
        expect(v[2]).to.be.closeTo(-Math.SQRT1_2, 1e-15);
        expect(v[1]).to.be.closeTo(Math.SQRT1_2, 1e-15);
        expect(v[3]).to.be.closeTo(Math.SQRT1_2, 1e-15);
    });

    it('a 2x2 with unequal diagonal: the rotation angle solves tan(2 phi) = 2 a01 / (a00 - a11)', () => {
        // [[4, 2], [2, 1]]: eigenvalues 0 and 5, eigenvectors (1, -2) / sqrt 5 and (2, 1) / sqrt 5
        const a = Float64Array.from([4, 2, 2, 1]);
        const v = jacobiEigenInPlace(a, 2);
        const values = [a[0], a[3]];
        const big = values[0] > values[1] ? 0 : 1;
        expect(values[big]).to.be.closeTo(5, 1e-14);
        expect(values[1 - big]).to.be.closeTo(0, 1e-14);
        expect(Math.abs(v[big])).to.be.closeTo(2 / Math.sqrt(5), 1e-14);
        expect(Math.abs(v[2 + big])).to.be.closeTo(1 / Math.sqrt(5), 1e-14);
        expect(v[big] * v[2 + big]).to.be.above(0);
        expect(Math.abs(v[1 - big])).to.be.closeTo(1 / Math.sqrt(5), 1e-14);
        expect(Math.abs(v[3 - big])).to.be.closeTo(2 / Math.sqrt(5), 1e-14);
        expect(v[1 - big] * v[3 - big]).to.be.below(0);
    });

    it('a 4x4 made of two 2x2 blocks: every off-diagonal pair is rotated away', () => {
        // blocks [[2, 1], [1, 2]] (eigenvalues 1, 3) on (0, 3) and [[5, 2], [2, 5]] (3, 7) on (1, 2)
        const a = Float64Array.from([2, 0, 0, 1, 0, 5, 2, 0, 0, 2, 5, 0, 1, 0, 0, 2]);
        const original = Float64Array.from(a);
        const v = jacobiEigenInPlace(a, 4);
        const values = [a[0], a[5], a[10], a[15]];
        expect([...values].sort((x, y) => x - y).map((x) => +x.toFixed(12))).to.deep.equal([1, 3, 3, 7]);
        for (let i = 0; i < 4; i++) for (let j = 0; j < 4; j++) if (i !== j) expect(a[i * 4 + j], `a${i}${j}`).to.be.closeTo(0, 1e-14);
        // A v_j = lambda_j v_j and the columns are orthonormal
        for (let j = 0; j < 4; j++) {
            let norm = 0;
            for (let i = 0; i < 4; i++) {
                let s = 0;
                for (let k = 0; k < 4; k++) s += original[i * 4 + k] * v[k * 4 + j];
                expect(s, `(A v)${i}${j}`).to.be.closeTo(values[j] * v[i * 4 + j], 1e-13);
                norm += v[i * 4 + j] ** 2;
            }
            expect(norm).to.be.closeTo(1, 1e-14);
        }
        for (let j = 0; j < 4; j++)
            for (let l = j + 1; l < 4; l++) {
                let dot = 0;
                for (let i = 0; i < 4; i++) dot += v[i * 4 + j] * v[i * 4 + l];
                expect(dot).to.be.closeTo(0, 1e-14);
            }
    });

    it('a pair other than the first: the (1, 2) rotation uses the diagonal entries of rows 1 and 2', () => {
        // [[1, 0, 0], [0, 2, 1], [0, 1, 2]]: eigenvalues 1, 1 and 3
        const a = Float64Array.from([1, 0, 0, 0, 2, 1, 0, 1, 2]);
        const v = jacobiEigenInPlace(a, 3);
        expect([a[0], a[4], a[8]].map((x) => +x.toFixed(14))).to.deep.equal([1, 1, 3]);
        expect(a[5]).to.be.closeTo(0, 1e-15);
        expect(Math.abs(v[4])).to.be.closeTo(Math.SQRT1_2, 1e-15);
        expect(v[7]).to.be.closeTo(-v[4], 1e-15);
    });

    it('stops relative to the matrix: [[2, 1], [1, 2]] scaled by 1e-16 or 1e10 gives 1 and 3 scaled the same', () => {
        // an absolute stop (sum of squared off-diagonal entries < 1e-30) takes the 1e-16 matrix as
        // diagonal already (its off-diagonal square is 1e-32) and returns 2e-16 twice
        for (const scale of [1e-16, 1e-10, 1, 1e10]) {
            const a = Float64Array.from([2, 1, 1, 2].map((x) => x * scale));
            const v = jacobiEigenInPlace(a, 2);
            expect([a[0], a[3]].map((x) => +(x / scale).toFixed(12)).sort(), `scale ${scale}`).to.deep.equal([1, 3]);
            expect(Math.abs(a[1] / scale)).to.be.below(1e-15);
            expect(Math.abs(v[0])).to.be.closeTo(Math.SQRT1_2, 1e-15);
        }
    });
});

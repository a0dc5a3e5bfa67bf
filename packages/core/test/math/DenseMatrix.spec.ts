import { expect } from 'chai';
import { DenseMatrix } from '../../src';

/** Entries rounded to 12 decimals (and -0 to 0), for exact comparisons of computed matrices. */
const r12 = (rows: number[][]) => rows.map((row) => row.map((v) => Math.round(v * 1e12) / 1e12 || 0));

describe('DenseMatrix', () => {
    describe('construction and element access', () => {
        it('identity, zeros, fill, get and set', () => {
            expect(DenseMatrix.identity(3).toArray()).to.deep.equal([
                [1, 0, 0],
                [0, 1, 0],
                [0, 0, 1],
            ]);
            expect(DenseMatrix.zeros(2, 3).toArray()).to.deep.equal([
                [0, 0, 0],
                [0, 0, 0],
            ]);
            const m = DenseMatrix.zeros(2, 3);
            expect(m.fill(7)).to.equal(m);
            expect(Array.from(m.data)).to.deep.equal([7, 7, 7, 7, 7, 7]);
            expect(m.set(1, 2, -4)).to.equal(m);
            expect(m.get(1, 2)).to.equal(-4);
            expect(m.data[5]).to.equal(-4); // row-major: (1, 2) is entry 1 * 3 + 2
            expect(m.get(0, 2)).to.equal(7);
        });

        it('fromArray reads rows and names a row of the wrong length; an empty array is 0x0', () => {
            const m = DenseMatrix.fromArray([
                [1, 2, 3],
                [4, 5, 6],
            ]);
            expect([m.rows, m.cols]).to.deep.equal([2, 3]);
            expect(Array.from(m.data)).to.deep.equal([1, 2, 3, 4, 5, 6]);
            expect(() => DenseMatrix.fromArray([[1, 2], [3]])).to.throw(RangeError, 'Row 1 has 1 entries, expected 2');
            const empty = DenseMatrix.fromArray([]);
            expect([empty.rows, empty.cols, empty.data.length]).to.deep.equal([0, 0, 0]);
        });

        it('a negative column count is refused', () => {
            expect(() => new DenseMatrix(2, -1)).to.throw(RangeError, 'Invalid matrix size 2x-1');
        });

        it('clone copies the entries; the copy does not share them', () => {
            const m = DenseMatrix.fromArray([[1, 2]]);
            const c = m.clone();
            c.set(0, 0, 9);
            expect(m.get(0, 0)).to.equal(1);
            expect(c.toArray()).to.deep.equal([[9, 2]]);
        });

        it('transpose of a 2x3 matrix is 3x2', () => {
            const t = DenseMatrix.fromArray([
                [1, 2, 3],
                [4, 5, 6],
            ]).transpose();
            expect([t.rows, t.cols]).to.deep.equal([3, 2]);
            expect(t.toArray()).to.deep.equal([
                [1, 4],
                [2, 5],
                [3, 6],
            ]);
        });
    });

    describe('products, sums and norms', () => {
        const A = DenseMatrix.fromArray([
            [1, 0, 2],
            [-1, 3, 1],
        ]);

        it('multiply: a 2x3 by a 3x2 product, and a size mismatch', () => {
            const B = DenseMatrix.fromArray([
                [3, 1],
                [2, 1],
                [1, 0],
            ]);
            // row 0: (1*3 + 0*2 + 2*1, 1*1 + 0 + 0) = (5, 1); row 1: (-3 + 6 + 1, -1 + 3 + 0) = (4, 2)
            const P = A.multiply(B);
            expect([P.rows, P.cols]).to.deep.equal([2, 2]);
            expect(P.toArray()).to.deep.equal([
                [5, 1],
                [4, 2],
            ]);
            expect(() => A.multiply(A)).to.throw(RangeError, 'Cannot multiply 2x3 by 2x3');
        });

        it('multiply skips zero entries, so an infinite entry they would meet does not make NaN', () => {
            // row (0, 1) times column (Infinity, 2): the zero does not multiply the infinity
            const P = DenseMatrix.fromArray([[0, 1]]).multiply(DenseMatrix.fromArray([[Infinity], [2]]));
            expect(P.toArray()).to.deep.equal([[2]]);
        });

        it('multiplyVector and transposeMultiplyVector, with their length checks', () => {
            expect(A.multiplyVector([1, 2, 3])).to.deep.equal([7, 8]);
            expect(A.transposeMultiplyVector([1, 2])).to.deep.equal([-1, 6, 4]);
            // a zero entry of v is skipped: the infinite row it would meet does not make NaN
            const inf = DenseMatrix.fromArray([
                [Infinity, 1],
                [2, 3],
            ]);
            expect(inf.transposeMultiplyVector([0, 1])).to.deep.equal([2, 3]);
            expect(() => A.multiplyVector([1, 2])).to.throw(RangeError, 'Vector of length 2 does not match 3 columns');
            expect(() => A.transposeMultiplyVector([1, 2, 3])).to.throw(RangeError, 'Vector of length 3 does not match 2 rows');
        });

        it('gram is transpose(A) * A, symmetric, and skips zero entries', () => {
            // columns (1, -1), (0, 3), (2, 1): dot products 2, -3, 1 / 9, 3 / 5
            expect(A.gram().toArray()).to.deep.equal([
                [2, -3, 1],
                [-3, 9, 3],
                [1, 3, 5],
            ]);
            const inf = DenseMatrix.fromArray([[0, Infinity, 1]]);
            const g = inf.gram();
            expect(g.get(0, 0)).to.equal(0);
            expect(g.get(0, 1)).to.equal(0);
            expect(g.get(0, 2)).to.equal(0);
            expect(g.get(2, 0)).to.equal(0);
            expect(g.get(2, 2)).to.equal(1);
        });

        it('add, scale and the Frobenius norm', () => {
            const B = DenseMatrix.fromArray([
                [1, 1, 1],
                [2, 2, 2],
            ]);
            expect(A.add(B).toArray()).to.deep.equal([
                [2, 1, 3],
                [1, 5, 3],
            ]);
            expect(A.scale(-2).toArray()).to.deep.equal([
                [-2, -0, -4], // 0 * -2 is -0
                [2, -6, -2],
            ]);
            expect(A.toArray()[0]).to.deep.equal([1, 0, 2]); // add and scale return new matrices
            expect(() => A.add(DenseMatrix.zeros(2, 2))).to.throw(RangeError, 'Matrix sizes differ');
            expect(() => A.add(DenseMatrix.zeros(1, 3))).to.throw(RangeError, 'Matrix sizes differ');
            // 1 + 0 + 4 + 1 + 9 + 1 = 16
            expect(A.norm()).to.equal(4);
        });
    });

    describe('linear solves', () => {
        // det = -3; its inverse is adj(M) / det (the adjugate checked by M * adj(M) = det * I)
        const M = DenseMatrix.fromArray([
            [0, 2, 1],
            [1, 1, 1],
            [2, 1, 3],
        ]);

        it('solve needs row pivoting when the first pivot is zero, and finds the exact solution', () => {
            // M * (1, 2, 3) = (0 + 4 + 3, 1 + 2 + 3, 2 + 2 + 9)
            const x = M.solve([7, 6, 13])!;
            expect(x).to.have.length(3);
            expect(x[0]).to.be.closeTo(1, 1e-12);
            expect(x[1]).to.be.closeTo(2, 1e-12);
            expect(x[2]).to.be.closeTo(3, 1e-12);
            expect(Array.from(M.data)).to.deep.equal([0, 2, 1, 1, 1, 1, 2, 1, 3]); // the matrix is left as it was
        });

        it('solve picks the largest pivot: a tiny leading entry does not spoil the solution', () => {
            // [[1e-17, 1], [1, 1]] x = [1, 2]: x = (1 / (1 - 1e-17), ...) ~ (1, 1); without pivoting x0 comes out 0
            const x = DenseMatrix.fromArray([
                [1e-17, 1],
                [1, 1],
            ]).solve([1, 2])!;
            expect(x[0]).to.be.closeTo(1, 1e-12);
            expect(x[1]).to.be.closeTo(1, 1e-12);
        });

        it('solve pivots on the largest entry of the current column, not of another one', () => {
            // after the first column, the candidates for the second pivot are 0 (row 1), 0 (row 2)
            // and 1 (row 3); rows 1 and 2 have large entries elsewhere, which must not count
            const A = DenseMatrix.fromArray([
                [1, 0, 0, 0],
                [0, 0, 1, 5],
                [0, 0, 5, 1],
                [0, 1, 0, 0],
            ]);
            // A * (1, 2, 3, 4) = (1, 3 + 20, 15 + 4, 2)
            const x = A.solve([1, 23, 19, 2])!;
            expect(x.map((v) => +v.toFixed(12))).to.deep.equal([1, 2, 3, 4]);
        });

        it('solve with a rank-one update below the pivot: a lower-triangular system', () => {
            const x = DenseMatrix.fromArray([
                [2, 0, 0],
                [1, 1, 0],
                [4, 3, 1],
            ]).solve([2, 3, 11])!;
            // x0 = 1, x1 = 3 - 1 = 2, x2 = 11 - 4 - 6 = 1
            expect(x.map((v) => +v.toFixed(12))).to.deep.equal([1, 2, 1]);
        });

        it('singularity is judged relative to the matrix norm', () => {
            // a tiny but regular matrix solves: every entry is scaled alike
            const tiny = DenseMatrix.fromArray([
                [1e-20, 0],
                [0, 2e-20],
            ]).solve([1e-20, 1e-20])!;
            expect(tiny[0]).to.be.closeTo(1, 1e-12);
            expect(tiny[1]).to.be.closeTo(0.5, 1e-12);
            // a pivot of 1e-7 against a norm of 1e8 is below 1e-14 * norm (1e-6): singular
            expect(
                DenseMatrix.fromArray([
                    [1e8, 0],
                    [0, 1e-7],
                ]).solve([1, 1]),
            ).to.equal(undefined);
            // a pivot of exactly 1e-14 * norm (the norm of diag(1, 1e-14) rounds to 1) is not above the threshold
            expect(
                DenseMatrix.fromArray([
                    [1, 0],
                    [0, 1e-14],
                ]).solve([1, 1]),
            ).to.equal(undefined);
            expect(DenseMatrix.zeros(2, 2).solve([1, 1])).to.equal(undefined);
        });

        it('solve returns undefined for a solution that is not finite, and checks its input', () => {
            expect(DenseMatrix.identity(2).solve([1, Infinity])).to.equal(undefined);
            expect(() => DenseMatrix.zeros(2, 3).solve([1, 2])).to.throw(RangeError, 'solve() needs a square matrix; use leastSquares()');
            expect(() => M.solve([1, 2])).to.throw(RangeError, 'Right-hand side of length 2, expected 3');
        });

        it('inverse: the adjugate over the determinant; undefined when singular; square only', () => {
            const inv = M.inverse()!;
            expect(r12(inv.toArray())).to.deep.equal(
                r12([
                    [2 / -3, -5 / -3, 1 / -3],
                    [-1 / -3, -2 / -3, 1 / -3],
                    [-1 / -3, 4 / -3, -2 / -3],
                ]),
            );
            expect(
                DenseMatrix.fromArray([
                    [1, 2],
                    [2, 4],
                ]).inverse(),
            ).to.equal(undefined);
            expect(() => DenseMatrix.zeros(2, 3).inverse()).to.throw(RangeError, 'inverse() needs a square matrix');
        });
    });

    describe('Cholesky', () => {
        // the classic example: [[4, 12, -16], [12, 37, -43], [-16, -43, 98]] = L L^T with L below
        const S = DenseMatrix.fromArray([
            [4, 12, -16],
            [12, 37, -43],
            [-16, -43, 98],
        ]);

        it('factors a symmetric positive definite matrix exactly', () => {
            expect(S.cholesky()!.toArray()).to.deep.equal([
                [2, 0, 0],
                [6, 1, 0],
                [-8, 5, 3],
            ]);
            const L = DenseMatrix.fromArray([
                [4, 2],
                [2, 3],
            ]).cholesky()!;
            expect(L.get(0, 0)).to.equal(2);
            expect(L.get(1, 0)).to.equal(1);
            expect(L.get(0, 1)).to.equal(0);
            expect(L.get(1, 1)).to.be.closeTo(Math.SQRT2, 1e-15);
            // [[4, 2], [2, 3]] (1, 1) = (6, 5)
            const x = L.choleskySolve([6, 5]);
            expect(x[0]).to.be.closeTo(1, 1e-15);
            expect(x[1]).to.be.closeTo(1, 1e-15);
        });

        it('a 4x4 factor whose entries are all read from the right places', () => {
            // L = lower triangle of ones: L L^T has the entries min(i, j) + 1
            const A = DenseMatrix.fromArray([
                [1, 1, 1, 1],
                [1, 2, 2, 2],
                [1, 2, 3, 3],
                [1, 2, 3, 4],
            ]);
            expect(A.cholesky()!.toArray()).to.deep.equal([
                [1, 0, 0, 0],
                [1, 1, 0, 0],
                [1, 1, 1, 0],
                [1, 1, 1, 1],
            ]);
            // A * (1, 1, 1, 1) = (4, 7, 9, 10)
            expect(
                A.cholesky()!
                    .choleskySolve([4, 7, 9, 10])
                    .map((v) => +v.toFixed(12)),
            ).to.deep.equal([1, 1, 1, 1]);
        });

        it('reads only the lower triangle', () => {
            const upperIgnored = DenseMatrix.fromArray([
                [4, 99, 99],
                [12, 37, 99],
                [-16, -43, 98],
            ]);
            expect(upperIgnored.cholesky()!.toArray()).to.deep.equal([
                [2, 0, 0],
                [6, 1, 0],
                [-8, 5, 3],
            ]);
        });

        it('returns undefined when not positive definite: indefinite, semidefinite, infinite or NaN', () => {
            expect(
                DenseMatrix.fromArray([
                    [1, 2],
                    [2, 1],
                ]).cholesky(),
            ).to.equal(undefined);
            // [[1, 1], [1, 1]]: the second pivot is 1 - 1 = 0
            expect(
                DenseMatrix.fromArray([
                    [1, 1],
                    [1, 1],
                ]).cholesky(),
            ).to.equal(undefined);
            expect(DenseMatrix.fromArray([[Infinity]]).cholesky()).to.equal(undefined);
            expect(DenseMatrix.fromArray([[NaN]]).cholesky()).to.equal(undefined);
            expect(DenseMatrix.fromArray([[-1]]).cholesky()).to.equal(undefined);
            expect(() => DenseMatrix.zeros(2, 3).cholesky()).to.throw(RangeError, 'cholesky() needs a square matrix');
        });

        it('choleskySolve solves L L^T x = b by a forward and a backward substitution', () => {
            // S * (1, 2, 3) = (4 + 24 - 48, 12 + 74 - 129, -16 - 86 + 294)
            const x = S.cholesky()!.choleskySolve([-20, -43, 192]);
            expect(x.map((v) => +v.toFixed(12))).to.deep.equal([1, 2, 3]);
            expect(() => S.cholesky()!.choleskySolve([1, 2])).to.throw(RangeError, 'Right-hand side of length 2, expected 3');
        });
    });

    describe('least squares with column pivoting', () => {
        it('an overdetermined full-rank system whose largest column is not the first', () => {
            // columns (1,0,1,1), (2,1,0,1), (0,1,1,1); normal equations [[3,3,2],[3,6,2],[2,2,3]] x = (9, 9, 10)
            // give x = (1.4, 0, 2.4); the residual (0.4, 0.4, 0.8, -1.2) has norm sqrt(2.4)
            const B = DenseMatrix.fromArray([
                [1, 2, 0],
                [0, 1, 1],
                [1, 0, 1],
                [1, 1, 1],
            ]);
            const { x, rank, residualNorm } = B.leastSquares([1, 2, 3, 5]);
            expect(rank).to.equal(3);
            expect(x[0]).to.be.closeTo(1.4, 1e-12);
            expect(x[1]).to.be.closeTo(0, 1e-12);
            expect(x[2]).to.be.closeTo(2.4, 1e-12);
            expect(residualNorm).to.be.closeTo(Math.sqrt(2.4), 1e-12);
            expect(Array.from(B.data)).to.deep.equal([1, 2, 0, 0, 1, 1, 1, 0, 1, 1, 1, 1]); // not changed
        });

        it('a square system with a negative leading entry', () => {
            // [[-2, 1], [1, 3]] x = (0, 7): x = (1, 2)
            const { x, rank, residualNorm } = DenseMatrix.fromArray([
                [-2, 1],
                [1, 3],
            ]).leastSquares([0, 7]);
            expect(rank).to.equal(2);
            expect(x[0]).to.be.closeTo(1, 1e-12);
            expect(x[1]).to.be.closeTo(2, 1e-12);
            expect(residualNorm).to.be.closeTo(0, 1e-12);
        });

        it('a dependent column gets the unknown 0 (a basic solution); the residual is what no column reaches', () => {
            // columns e1, e2 and 2 e1 + 2 e2 (the largest, taken first); b = (1, 2, 3): the third
            // component is out of reach (residual 3). After the third column, e1 and e2 are left
            // with equal norms and the first of them (e2, swapped to position 1) is taken: so the
            // unknown of e1 is 0 and 2 x2 = 1, 2 x2 + x1 = 2
            const { x, rank, residualNorm } = DenseMatrix.fromArray([
                [1, 0, 2],
                [0, 1, 2],
                [0, 0, 0],
            ]).leastSquares([1, 2, 3]);
            expect(rank).to.equal(2);
            expect(residualNorm).to.be.closeTo(3, 1e-12);
            expect(x[0]).to.equal(0);
            expect(x[1]).to.be.closeTo(1, 1e-12);
            expect(x[2]).to.be.closeTo(0.5, 1e-12);
        });

        it('the rank tolerance is relative to the first pivot column', () => {
            // second column 1e-6 of the first: dependent at tolerance 1e-5, independent at the default
            const A = DenseMatrix.fromArray([
                [1, 0],
                [0, 1e-6],
            ]);
            const loose = A.leastSquares([1, 1], 1e-5);
            expect(loose.rank).to.equal(1);
            expect(loose.x).to.deep.equal([1, 0]);
            expect(loose.residualNorm).to.be.closeTo(1, 1e-12);
            const strict = A.leastSquares([1, 1]);
            expect(strict.rank).to.equal(2);
            expect(strict.x[0]).to.be.closeTo(1, 1e-12);
            expect(strict.x[1]).to.be.closeTo(1e6, 1e-3);
            // relative to a first column of norm 10: 1e-4 is exactly 1e-5 * 10, so dependent
            expect(
                DenseMatrix.fromArray([
                    [10, 0],
                    [0, 1e-4],
                ]).leastSquares([1, 1], 1e-5).rank,
            ).to.equal(1);
            // a column of exactly tolerance * first is dependent too
            expect(
                DenseMatrix.fromArray([
                    [1, 0],
                    [0, 0.5],
                ]).leastSquares([1, 1], 0.5).rank,
            ).to.equal(1);
        });
    });

    describe('least squares: pivot order and precision', () => {
        it('the next pivot is the column with the largest norm below the rows done, not the largest overall', () => {
            // columns c0 = (0, 1, 0), c1 = (2, 0, 0), c2 = (3, 0, 0): c2 first; then c1 has nothing
            // left below row 0 (it is 2/3 of c2) while c0 keeps norm 1, so c0 is next: rank 2,
            // c2 x2 + c0 x0 = (3, 1, 0) gives x = (1, 0, 1), residual 1 (the third row)
            const r = DenseMatrix.fromArray([
                [0, 2, 3],
                [1, 0, 0],
                [0, 0, 0],
            ]).leastSquares([3, 1, 1]);
            expect(r.rank).to.equal(2);
            expect(r.x[0]).to.be.closeTo(1, 1e-12);
            expect(r.x[1]).to.equal(0);
            expect(r.x[2]).to.be.closeTo(1, 1e-12);
            expect(r.residualNorm).to.be.closeTo(1, 1e-12);
        });

        it('even at a negative tolerance an exactly zero column is dependent', () => {
            // [[1, 0], [0, 0]]: the reflection of column 0 maps y = (1, 1) to (-1, 1); x0 = 1, residual 1
            const r = DenseMatrix.fromArray([
                [1, 0],
                [0, 0],
            ]).leastSquares([1, 1], -1);
            expect(r.rank).to.equal(1);
            expect(r.x).to.deep.equal([1, 0]);
            expect(r.residualNorm).to.be.closeTo(1, 1e-15);
        });

        it('a column close to minus a unit vector keeps full precision (the reflection avoids cancellation)', () => {
            // [[-1, 0], [1e-9, 1]] x = (-1, 1 + 1e-9) for x = (1, 1)
            const r = DenseMatrix.fromArray([
                [-1, 0],
                [1e-9, 1],
            ]).leastSquares([-1, 1 + 1e-9]);
            expect(r.x[0]).to.be.closeTo(1, 1e-14);
            expect(r.x[1]).to.be.closeTo(1, 1e-14);
            const s = DenseMatrix.fromArray([
                [1, 0],
                [1e-9, 1],
            ]).leastSquares([1, 1 + 1e-9]);
            expect(s.x[0]).to.be.closeTo(1, 1e-14);
            expect(s.x[1]).to.be.closeTo(1, 1e-14);
        });
    });

    describe('symmetric eigen decomposition and singular values', () => {
        it('eigenvectors are orthonormal columns, values ascending', () => {
            // [[2, 1], [1, 2]]: eigenvalues 1 and 3, eigenvectors (1, -1) / sqrt 2 and (1, 1) / sqrt 2
            const { values, vectors } = DenseMatrix.fromArray([
                [2, 1],
                [1, 2],
            ]).symmetricEigen();
            expect(values[0]).to.be.closeTo(1, 1e-12);
            expect(values[1]).to.be.closeTo(3, 1e-12);
            expect(Math.abs(vectors.get(0, 0))).to.be.closeTo(Math.SQRT1_2, 1e-12);
            expect(vectors.get(1, 0)).to.be.closeTo(-vectors.get(0, 0), 1e-12);
            expect(Math.abs(vectors.get(0, 1))).to.be.closeTo(Math.SQRT1_2, 1e-12);
            expect(vectors.get(1, 1)).to.be.closeTo(vectors.get(0, 1), 1e-12);
        });

        it('a 3x3 matrix: V^T V = I and S V = V diag(values)', () => {
            const S = DenseMatrix.fromArray([
                [4, 1, 2],
                [1, 3, 1],
                [2, 1, 5],
            ]);
            const { values, vectors } = S.symmetricEigen();
            expect(values).to.have.length(3);
            expect(values[0]).to.be.below(values[1]);
            expect(values[1]).to.be.below(values[2]);
            // the trace is the sum of the eigenvalues, the determinant their product: 4*(15 - 1) - 1*(5 - 2) + 2*(1 - 6) = 43
            expect(values[0] + values[1] + values[2]).to.be.closeTo(12, 1e-12);
            expect(values[0] * values[1] * values[2]).to.be.closeTo(43, 1e-10);
            expect(r12(vectors.transpose().multiply(vectors).toArray())).to.deep.equal([
                [1, 0, 0],
                [0, 1, 0],
                [0, 0, 1],
            ]);
            const SV = S.multiply(vectors);
            for (let j = 0; j < 3; j++)
                for (let i = 0; i < 3; i++) expect(SV.get(i, j)).to.be.closeTo(values[j] * vectors.get(i, j), 1e-12);
        });

        it('reads only the upper triangle; needs a square matrix', () => {
            const { values } = DenseMatrix.fromArray([
                [2, 1],
                [-50, 2],
            ]).symmetricEigen();
            expect(values[0]).to.be.closeTo(1, 1e-12);
            expect(values[1]).to.be.closeTo(3, 1e-12);
            expect(() => DenseMatrix.zeros(2, 3).symmetricEigen()).to.throw(RangeError, 'symmetricEigen() needs a square matrix');
        });

        it('singular values of a wide matrix come from the Gram matrix of its transpose', () => {
            // [[3, 0, 0], [0, 0, -2]]: singular values 3 and 2 (two of them: the smaller side)
            const s = DenseMatrix.fromArray([
                [3, 0, 0],
                [0, 0, -2],
            ]).singularValues();
            expect(s.map((v) => +v.toFixed(12))).to.deep.equal([3, 2]);
        });
    });
});

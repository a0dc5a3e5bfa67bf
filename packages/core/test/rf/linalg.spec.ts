import { expect } from 'chai';
import { DenseMatrix, LevenbergMarquardt } from '../../src';

describe('linalg: DenseMatrix and LevenbergMarquardt', () => {
    it('solves square systems and reports singular ones', () => {
        const A = DenseMatrix.fromArray([
            [2, 1],
            [1, 3],
        ]);
        const x = A.solve([3, 5])!;
        expect(x[0]).to.be.closeTo(0.8, 1e-15);
        expect(x[1]).to.be.closeTo(1.4, 1e-15);
        expect(
            DenseMatrix.fromArray([
                [1, 2],
                [2, 4],
            ]).solve([1, 2]),
        ).to.equal(undefined);
        const inv = A.inverse()!;
        const I = A.multiply(inv);
        expect(
            I.toArray()
                .flat()
                .map((v) => Math.round(v * 1e12) / 1e12 || 0),
        ).to.deep.equal([1, 0, 0, 1]);
    });

    it('least squares (QR with column pivoting) with the numerical rank', () => {
        const A = DenseMatrix.fromArray([
            [1, 0],
            [0, 1],
            [1, 1],
        ]);
        const { x, rank, residualNorm } = A.leastSquares([1, 2, 3.3]);
        // normal equations: [[2,1],[1,2]] x = [4.3, 5.3] -> x = [1.1, 2.1]
        expect(rank).to.equal(2);
        expect(x[0]).to.be.closeTo(1.1, 1e-12);
        expect(x[1]).to.be.closeTo(2.1, 1e-12);
        expect(residualNorm).to.be.closeTo(Math.sqrt(3 * 0.1 ** 2), 1e-12);
        const deficient = DenseMatrix.fromArray([
            [1, 2],
            [2, 4],
            [3, 6],
        ]).leastSquares([1, 2, 3]);
        expect(deficient.rank).to.equal(1);
        expect(deficient.residualNorm).to.be.closeTo(0, 1e-12);
        expect(deficient.x[0] + 2 * deficient.x[1]).to.be.closeTo(1, 1e-12);
    });

    it('eigen decomposition of a symmetric matrix and singular values', () => {
        const S = DenseMatrix.fromArray([
            [4, 1, 0],
            [1, 3, 0],
            [0, 0, 1],
        ]);
        const { values, vectors } = S.symmetricEigen();
        expect(values[0]).to.be.closeTo(1, 1e-12);
        expect(values[1]).to.be.closeTo((7 - Math.sqrt(5)) / 2, 1e-12);
        expect(values[2]).to.be.closeTo((7 + Math.sqrt(5)) / 2, 1e-12);
        // S v = lambda v for every column
        for (let j = 0; j < 3; j++) {
            const v = [0, 1, 2].map((i) => vectors.get(i, j));
            const Sv = S.multiplyVector(v);
            Sv.forEach((s, i) => expect(s).to.be.closeTo(values[j] * v[i], 1e-12));
        }
        expect(
            DenseMatrix.fromArray([
                [3, 0],
                [0, -2],
                [0, 0],
            ])
                .singularValues()
                .map((v) => +v.toFixed(12)),
        ).to.deep.equal([3, 2]);
    });

    it('Levenberg-Marquardt fits the Rosenbrock valley and an exponential; bounds hold', () => {
        const rosen = new LevenbergMarquardt({ maxIterations: 200 }).minimize(
            2,
            (x, r) => {
                r[0] = 10 * (x[1] - x[0] * x[0]);
                r[1] = 1 - x[0];
            },
            [-1.2, 1],
        );
        expect(rosen.converged).to.equal(true);
        expect(rosen.x[0]).to.be.closeTo(1, 1e-8);
        expect(rosen.x[1]).to.be.closeTo(1, 1e-8);
        const t = [0, 1, 2, 3, 4],
            y = t.map((ti) => 2 * Math.exp(0.3 * ti));
        const fit = new LevenbergMarquardt().minimize(
            5,
            (x, r) => t.forEach((ti, i) => (r[i] = x[0] * Math.exp(x[1] * ti) - y[i])),
            [1, 0.1],
        );
        expect(fit.x[0]).to.be.closeTo(2, 1e-9);
        expect(fit.x[1]).to.be.closeTo(0.3, 1e-9);
        const boxed = new LevenbergMarquardt({ lower: [-Infinity, -Infinity], upper: [0.5, Infinity] }).minimize(
            2,
            (x, r) => {
                r[0] = x[0] - 1;
                r[1] = x[1] - 2;
            },
            [0, 0],
        );
        expect(boxed.x[0]).to.equal(0.5);
        expect(boxed.x[1]).to.be.closeTo(2, 1e-9);
        // a NaN start terminates at once
        const nan = new LevenbergMarquardt().minimize(1, (x, r) => (r[0] = x[0]), [NaN]);
        expect(nan.iterations).to.equal(0);
    });

    describe('LevenbergMarquardt bounds and stopping, exactly', () => {
        const shifted = (a: number, b: number) => (x: readonly number[], out: number[]) => {
            out[0] = x[0] - a;
            out[1] = x[1] - b;
        };

        it('an optimum outside the box ends on its corner: one projected step, then a gradient held by both bounds', () => {
            const r = new LevenbergMarquardt({ lower: [0, 0], upper: [2, 5] }).minimize(2, shifted(3, -1), [1, 1]);
            expect(r.x).to.deep.equal([2, 0]);
            expect(r.cost).to.equal(1);
            expect(r.residuals).to.deep.equal([-1, 1]);
            expect(r.iterations).to.equal(2);
            expect(r.converged).to.equal(true);
        });

        it('a bound that holds one variable leaves the other free', () => {
            const r = new LevenbergMarquardt({ upper: [2, 10] }).minimize(2, shifted(3, 1), [0, 0]);
            expect(r.x[0]).to.equal(2);
            expect(r.x[1]).to.be.closeTo(1, 1e-9);
            expect(r.cost).to.be.closeTo(0.5, 1e-12);
            expect(r.converged).to.equal(true);
        });

        it('a start on a bound whose gradient points inside moves off it', () => {
            const r = new LevenbergMarquardt({ lower: [0] }).minimize(1, (x, out) => (out[0] = x[0] - 1), [0]);
            expect(r.x[0]).to.be.closeTo(1, 1e-9);
            expect(r.converged).to.equal(true);
        });

        it('at the solution it stops after one iteration with cost 0; maxIterations stops it unconverged', () => {
            const at = new LevenbergMarquardt().minimize(2, shifted(3, -1), [3, -1]);
            expect([at.iterations, at.cost, at.converged]).to.deep.equal([1, 0, true]);
            const rosenbrock = (x: readonly number[], out: number[]) => {
                out[0] = 10 * (x[1] - x[0] * x[0]);
                out[1] = 1 - x[0];
            };
            const two = new LevenbergMarquardt({ maxIterations: 2 }).minimize(2, rosenbrock, [-1.2, 1]);
            expect(two.iterations).to.equal(2);
            expect(two.converged).to.equal(false);
            expect(two.cost).to.be.below(12.1); // the start's cost: 0.5 * (4.4² + 2.2²)
            const full = new LevenbergMarquardt().minimize(2, rosenbrock, [-1.2, 1]);
            expect(full.x[0]).to.be.closeTo(1, 1e-9);
            expect(full.x[1]).to.be.closeTo(1, 1e-9);
            expect(full.converged).to.equal(true);
            expect(full.iterations).to.be.within(3, 100);
        });
    });

    describe('DenseMatrix construction and least squares, exactly', () => {
        it('sizes and data lengths are checked with RangeErrors that name them', () => {
            expect(() => new DenseMatrix(-1, 2)).to.throw(RangeError, 'Invalid matrix size -1x2');
            expect(() => new DenseMatrix(2, 1.5)).to.throw(RangeError, 'Invalid matrix size 2x1.5');
            expect(() => new DenseMatrix(NaN, 1)).to.throw(RangeError, 'Invalid matrix size NaNx1');
            expect(() => new DenseMatrix(2, 2, [1, 2, 3])).to.throw(RangeError, 'Expected 4 entries, got 3');
            expect(new DenseMatrix(0, 0).data.length).to.equal(0);
            expect(new DenseMatrix(2, 2, [1, 2, 3, 4]).toArray()).to.deep.equal([
                [1, 2],
                [3, 4],
            ]);
            expect(DenseMatrix.diagonal([1, 2, 3]).toArray()).to.deep.equal([
                [1, 0, 0],
                [0, 2, 0],
                [0, 0, 3],
            ]);
        });

        it('leastSquares: the overdetermined optimum with its residual, a zero matrix, a wrong length', () => {
            const full = DenseMatrix.fromArray([
                [1, 0],
                [0, 1],
                [1, 1],
            ]).leastSquares([1, 2, 4]);
            // normal equations: [[2, 1], [1, 2]] x = [5, 6]
            expect(full.rank).to.equal(2);
            expect(full.x[0]).to.be.closeTo(4 / 3, 1e-12);
            expect(full.x[1]).to.be.closeTo(7 / 3, 1e-12);
            expect(full.residualNorm).to.be.closeTo(Math.sqrt(1 / 3), 1e-12);
            expect(DenseMatrix.zeros(3, 2).leastSquares([1, 2, 3])).to.deep.equal({ x: [0, 0], rank: 0, residualNorm: Math.sqrt(14) });
            expect(() => DenseMatrix.zeros(3, 2).leastSquares([1, 2])).to.throw(RangeError, 'Right-hand side of length 2, expected 3');
        });
    });
});

import { expect } from 'chai';
import { DenseMatrix, LevenbergMarquardt } from '../../src';
import { ceiling, ceilingOptimumByScan } from './ceiling';

/** r(x) = x - a, whose Jacobian is the identity. */
const offset =
    (...a: number[]) =>
    (x: readonly number[], out: number[]) =>
        a.forEach((ai, i) => (out[i] = x[i] - ai));
const identity = (_x: readonly number[], J: DenseMatrix) => {
    J.fill(0);
    for (let i = 0; i < J.cols; i++) J.set(i, i, 1);
};

describe('LevenbergMarquardt, step by step', () => {
    it('one iteration of r = x - a is the damped Newton step x0 + (a - x0) / (1 + lambda)', () => {
        // J = I: H = I, A = H + lambda diag(H) = 1.001 I, delta = -(x0 - a) / 1.001
        const r = new LevenbergMarquardt({ maxIterations: 1 }).minimize(2, offset(3, -1), [0, 0], identity);
        expect(r.iterations).to.equal(1);
        expect(r.converged).to.equal(false);
        expect(r.x[0]).to.be.closeTo(3 / 1.001, 1e-15);
        expect(r.x[1]).to.be.closeTo(-1 / 1.001, 1e-15);
        // r = x - a = -a * 0.001 / 1.001
        const f = 0.001 / 1.001;
        expect(r.residuals[0]).to.be.closeTo(-3 * f, 1e-15);
        expect(r.residuals[1]).to.be.closeTo(f, 1e-15);
        expect(r.cost).to.be.closeTo(0.5 * 10 * f * f, 1e-18);
    });

    it('after a step the linear model predicted exactly (rho = 1) lambda shrinks threefold: the second step damps by 1 + 1e-3 / 3', () => {
        // r = x - a is linear, so the decrease is the predicted one: Nielsen's factor max(1/3, 1 - (2 - 1)^3) = 1/3
        const r = new LevenbergMarquardt({ maxIterations: 2 }).minimize(2, offset(3, -1), [0, 0], identity);
        // r2 = r1 * lambda2 / (1 + lambda2) with r1 = -a * 1e-3 / 1.001, lambda2 = 1e-3 / 3
        const lambda2 = 1e-3 / 3;
        const f = (0.001 / 1.001) * (lambda2 / (1 + lambda2));
        expect(r.iterations).to.equal(2);
        expect(r.residuals[0]).to.be.closeTo(-3 * f, 1e-15);
        expect(r.residuals[1]).to.be.closeTo(f, 1e-15);
    });

    it('after a step the model predicted poorly lambda changes by 1 - (2 rho - 1)^3 (Nielsen)', () => {
        // r = x² - 4 from 1, J = 2x: H = 4, g = -6, delta0 = 6 / (4 * 1.001); the model predicts a decrease of
        // 6 delta0 - 2 delta0², the cost falls from 4.5 to (x1² - 4)² / 2: rho about 0.44, lambda2 = lambda1 * 1.0016
        const square = (x: readonly number[], out: number[]) => (out[0] = x[0] * x[0] - 4);
        const slope = (x: readonly number[], J: DenseMatrix) => void J.set(0, 0, 2 * x[0]);
        const d0 = 6 / (4 * 1.001);
        const x1 = 1 + d0;
        const rho = (4.5 - 0.5 * (x1 * x1 - 4) ** 2) / (6 * d0 - 2 * d0 * d0);
        const lambda2 = 1e-3 * Math.max(1 / 3, 1 - (2 * rho - 1) ** 3);
        const x2 = x1 - (2 * x1 * (x1 * x1 - 4)) / (4 * x1 * x1 * (1 + lambda2));
        const r = new LevenbergMarquardt({ maxIterations: 2 }).minimize(1, square, [1], slope);
        expect(rho).to.be.within(0.44, 0.45);
        expect(r.x[0]).to.be.closeTo(x2, 1e-14);
    });

    it('a step that raises the cost is retried with lambda times 2, then 4, 8, ... (Nielsen)', () => {
        // r = x² - 4 from 0.1: H = 0.04, g = -0.798, delta = 19.95 / (1 + lambda). lambda 1e-3, 2e-3, 8e-3,
        // 6.4e-2 and 1.024 overshoot beyond x = 9.9 (cost above 4500, against 7.96); lambda = 1e-3 * 2^15 = 32.768
        // gives x = 0.1 + 19.95 / 33.768, cost 6.2: taken
        const square = (x: readonly number[], out: number[]) => (out[0] = x[0] * x[0] - 4);
        const slope = (x: readonly number[], J: DenseMatrix) => void J.set(0, 0, 2 * x[0]);
        const r = new LevenbergMarquardt({ maxIterations: 1 }).minimize(1, square, [0.1], slope);
        expect(r.x[0]).to.be.closeTo(0.1 + 0.798 / (0.04 * (1 + 32.768)), 1e-14);
    });

    it('the Jacobian given is the one used (a Jacobian of 2 I halves the step again)', () => {
        // J = 2 I: H = 4 I, g = 2 (x0 - a), delta = -2 (x0 - a) / (4 * 1.001)
        const twice = (_x: readonly number[], J: DenseMatrix) => {
            J.fill(0);
            for (let i = 0; i < J.cols; i++) J.set(i, i, 2);
        };
        const r = new LevenbergMarquardt({ maxIterations: 1 }).minimize(2, offset(3, -1), [0, 0], twice);
        expect(r.x[0]).to.be.closeTo(3 / 2.002, 1e-15);
        expect(r.x[1]).to.be.closeTo(-1 / 2.002, 1e-15);
    });

    it('initialDamping sets the first lambda', () => {
        const r = new LevenbergMarquardt({ maxIterations: 1, initialDamping: 1 }).minimize(1, offset(4), [0], identity);
        expect(r.x[0]).to.be.closeTo(2, 1e-15); // 4 / (1 + 1)
    });

    it('a variable on its upper bound with the gradient pushing out is held; the other takes the constrained step', () => {
        // r = (x0 + x1 - 3, x0 - 2 x1) from (1, 0) with x0 <= 1: r = (-2, 1), g = J^T r = (-1, -4).
        // x0 is held (g0 < 0 at its upper bound): H becomes diag(1, 5) and delta = (0, 4 / (5 * 1.001)).
        // (Without holding it, the full step (0.998..., 0.998...) would leave x1 near 1.)
        const coupled = (x: readonly number[], out: number[]) => {
            out[0] = x[0] + x[1] - 3;
            out[1] = x[0] - 2 * x[1];
        };
        const J = (_x: readonly number[], m: DenseMatrix) => {
            m.set(0, 0, 1).set(0, 1, 1).set(1, 0, 1).set(1, 1, -2);
        };
        const r = new LevenbergMarquardt({ maxIterations: 1, upper: [1, Infinity] }).minimize(2, coupled, [1, 0], J);
        expect(r.x[0]).to.equal(1);
        expect(r.x[1]).to.be.closeTo(0.8 / 1.001, 1e-15);
        // run on, it ends on the constrained optimum: d/dx1 [(x1 - 2)^2 + (1 - 2 x1)^2] = 0 at x1 = 0.8. It stops when
        // a step lowers the cost (0.9 there) by at most 1e-12 of it: that step's start was within sqrt(2e-12 * 0.9 / 5)
        // = 6e-7 of 0.8 (curvature 5), and the step, damped by at most 1 + 1e-3, leaves at most 1e-3 of that: 6e-10
        const full = new LevenbergMarquardt({ upper: [1, Infinity] }).minimize(2, coupled, [1, 0], J);
        expect(full.x[0]).to.equal(1);
        expect(full.x[1]).to.be.closeTo(0.8, 1e-9);
        expect(full.converged).to.equal(true);
    });

    it('residuals ten times smaller give the same constrained step: the damping follows the free curvature, not the held variable', () => {
        // the case above with r / 10: g = (-0.01, -0.04), x0 held; the free curvature is 0.05 and the damping
        // lambda * 0.05, so delta1 = 0.04 / (0.05 * 1.001) = 0.8 / 1.001 as before (the held row's 1 is not a curvature:
        // damping by lambda * 1 would give 0.04 / 0.051)
        const coupled = (x: readonly number[], out: number[]) => {
            out[0] = 0.1 * (x[0] + x[1] - 3);
            out[1] = 0.1 * (x[0] - 2 * x[1]);
        };
        const J = (_x: readonly number[], m: DenseMatrix) => {
            m.set(0, 0, 0.1).set(0, 1, 0.1).set(1, 0, 0.1).set(1, 1, -0.2);
        };
        const r = new LevenbergMarquardt({ maxIterations: 1, upper: [1, Infinity] }).minimize(2, coupled, [1, 0], J);
        expect(r.x[0]).to.equal(1);
        expect(r.x[1]).to.be.closeTo(0.8 / 1.001, 1e-14);
    });

    it('the same on a lower bound, with the gradient pushing below it', () => {
        // mirrored: x0 -> -x0, r = (-x0 + x1 - 3, -x0 - 2 x1) from (-1, 0) with x0 >= -1: g = (1, -4)
        const mirrored = (x: readonly number[], out: number[]) => {
            out[0] = -x[0] + x[1] - 3;
            out[1] = -x[0] - 2 * x[1];
        };
        const J = (_x: readonly number[], m: DenseMatrix) => {
            m.set(0, 0, -1).set(0, 1, 1).set(1, 0, -1).set(1, 1, -2);
        };
        const r = new LevenbergMarquardt({ maxIterations: 1, lower: [-1, -Infinity] }).minimize(2, mirrored, [-1, 0], J);
        expect(r.x[0]).to.equal(-1);
        expect(r.x[1]).to.be.closeTo(0.8 / 1.001, 1e-15);
    });

    it('a bound whose gradient points inside does not hold the variable', () => {
        // r = (x0 + x1 - 3, x0 - 2 x1) from (0, 0) with x0 >= 0: g = J^T (-3, 0) = (-3, -3) points up, away from the bound
        const coupled = (x: readonly number[], out: number[]) => {
            out[0] = x[0] + x[1] - 3;
            out[1] = x[0] - 2 * x[1];
        };
        const r = new LevenbergMarquardt({ lower: [0, 0], upper: [10, 10] }).minimize(2, coupled, [0, 0]);
        expect(r.x[0]).to.be.closeTo(2, 1e-9);
        expect(r.x[1]).to.be.closeTo(1, 1e-9);
    });

    it('a gradient below tolerance * max(1, cost) stops at once, without a step', () => {
        // r = (x - 4.25, x + 4.75) at x = 0: g = 2x + 0.5 = 0.5, cost = (4.25^2 + 4.75^2) / 2 = 20.3125;
        // 0.5 <= 0.1 * 20.3125
        const r = new LevenbergMarquardt({ tolerance: 0.1 }).minimize(
            2,
            (x, out) => {
                out[0] = x[0] - 4.25;
                out[1] = x[0] + 4.75;
            },
            [0],
        );
        expect(r.iterations).to.equal(1);
        expect(r.x).to.deep.equal([0]);
        expect(r.cost).to.equal(20.3125);
        expect(r.converged).to.equal(true);
    });

    it('the residual array has the problem size', () => {
        // r_i = x - i for i < out.length = 3: optimum x = 1, cost (1 + 0 + 1) / 2
        const r = new LevenbergMarquardt().minimize(
            3,
            (x, out) => {
                for (let i = 0; i < out.length; i++) out[i] = x[0] - i;
            },
            [5],
        );
        expect(r.x[0]).to.be.closeTo(1, 1e-9);
        expect(r.cost).to.be.closeTo(1, 1e-12);
        expect(r.residuals).to.have.length(3);
        expect(r.converged).to.equal(true);
    });

    it('the residuals returned are those at x, after rejected trials on the Rosenbrock valley', () => {
        const rosenbrock = (x: readonly number[], out: number[]) => {
            out[0] = 10 * (x[1] - x[0] * x[0]);
            out[1] = 1 - x[0];
        };
        for (const maxIterations of [3, 6, 10]) {
            const r = new LevenbergMarquardt({ maxIterations, initialDamping: 10 }).minimize(2, rosenbrock, [-1.2, 1]);
            const at = [0, 0];
            rosenbrock(r.x, at);
            expect(r.residuals, `after ${maxIterations}`).to.deep.equal(at);
            expect(r.cost).to.equal(0.5 * (at[0] ** 2 + at[1] ** 2));
        }
    });

    it('a start at the exact solution of a problem with a zero gradient elsewhere stops with cost 0', () => {
        const r = new LevenbergMarquardt().minimize(1, (x, out) => (out[0] = x[0] * x[0]), [0]);
        expect([r.iterations, r.cost, r.converged]).to.deep.equal([1, 0, true]);
    });

    it('the start is projected onto the box', () => {
        const r = new LevenbergMarquardt({ lower: [0], upper: [1], maxIterations: 0 }).minimize(1, offset(0.5), [-3]);
        expect(r.x).to.deep.equal([0]);
        const s = new LevenbergMarquardt({ lower: [0], upper: [1], maxIterations: 0 }).minimize(1, offset(0.5), [7]);
        expect(s.x).to.deep.equal([1]);
        expect(s.cost).to.equal(0.125);
        expect(s.iterations).to.equal(0);
        expect(s.converged).to.equal(false);
    });

    describe('bounds with a zero gradient, convergence tests, and the numerical Jacobian', () => {
        const coupledJ =
            (sign: number) =>
            (_x: readonly number[], m: DenseMatrix): void => {
                m.set(0, 0, sign).set(0, 1, 1).set(1, 0, sign).set(1, 1, -2);
            };

        it('a variable on its lower bound with a zero gradient is not held', () => {
            // r = (x0 + x1 - 3, x0 - 2 x1) from (0, -3) with x0 >= 0: r = (-6, 6), g = (0, -18), H = [[2, -1], [-1, 5]].
            // Not held, the full system damped by lambda * 5 (the largest diagonal), [[2.005, -1], [-1, 5.005]] delta = (0, 18),
            // gives delta = (18, 2.005 * 18) / (2.005 * 5.005 - 1)
            const r = new LevenbergMarquardt({ maxIterations: 1, lower: [0, -Infinity] }).minimize(
                2,
                (x, out) => {
                    out[0] = x[0] + x[1] - 3;
                    out[1] = x[0] - 2 * x[1];
                },
                [0, -3],
                coupledJ(1),
            );
            const det = 2.005 * 5.005 - 1;
            expect(r.x[0]).to.be.closeTo(18 / det, 1e-12);
            expect(r.x[1]).to.be.closeTo(-3 + (2.005 * 18) / det, 1e-12);
        });

        it('a variable on its upper bound with a zero gradient is not held', () => {
            // mirrored: r = (-x0 + x1 - 3, -x0 - 2 x1) from (0, -3) with x0 <= 0: g = (0, -18), H = [[2, 1], [1, 5]],
            // damped by lambda * 5: [[2.005, 1], [1, 5.005]] delta = (0, 18), delta = (-18, 2.005 * 18) / (2.005 * 5.005 - 1)
            const r = new LevenbergMarquardt({ maxIterations: 1, upper: [0, Infinity] }).minimize(
                2,
                (x, out) => {
                    out[0] = -x[0] + x[1] - 3;
                    out[1] = -x[0] - 2 * x[1];
                },
                [0, -3],
                coupledJ(-1),
            );
            const det = 2.005 * 5.005 - 1;
            expect(r.x[0]).to.be.closeTo(-18 / det, 1e-12);
            expect(r.x[1]).to.be.closeTo(-3 + (2.005 * 18) / det, 1e-12);
        });

        it('holding a middle variable leaves the coupling of the others intact', () => {
            // r = (x0 + x2 - 3, x1 - 5, x0 - 1) from 0 with x1 <= 0: g = J^T r = (-4, -5, -3), x1 held.
            // H = [[2, 0, 1], [0, 1, 0], [1, 0, 1]]; the free variables are damped by lambda * 2 (the held one's 1 is not
            // a curvature and does not count): [[2.002, 1], [1, 1.002]] (d0, d2) = (4, 3)
            const r = new LevenbergMarquardt({ maxIterations: 1, upper: [Infinity, 0, Infinity] }).minimize(
                3,
                (x, out) => {
                    out[0] = x[0] + x[2] - 3;
                    out[1] = x[1] - 5;
                    out[2] = x[0] - 1;
                },
                [0, 0, 0],
                (_x, J) => {
                    J.fill(0).set(0, 0, 1).set(0, 2, 1).set(1, 1, 1).set(2, 0, 1);
                },
            );
            const det = 2.002 * 1.002 - 1;
            expect(r.x[0]).to.be.closeTo((4 * 1.002 - 3) / det, 1e-12);
            expect(r.x[1]).to.equal(0);
            expect(r.x[2]).to.be.closeTo((2.002 * 3 - 4) / det, 1e-12);
        });

        it('a gradient exactly at tolerance * max(1, cost) stops', () => {
            // r = x + 4 at x = 0: g = 4, cost = 8, tolerance 0.5: 4 <= 0.5 * 8
            const r = new LevenbergMarquardt({ tolerance: 0.5 }).minimize(1, offset(-4), [0], identity);
            expect([r.iterations, r.x[0], r.converged]).to.deep.equal([1, 0, true]);
        });

        it('a parameter the residuals ignore is damped like the others: the first step is taken at once', () => {
            // r = x0 - 1: H = diag(1, 0), damped by lambda * 1: A = diag(1.001, 0.001), g = (-1, 0): delta = (1 / 1.001, 0)
            const r = new LevenbergMarquardt({ maxIterations: 1 }).minimize(
                1,
                (x, out) => (out[0] = x[0] - 1),
                [0, 5],
                (_x, J) => {
                    J.set(0, 0, 1).set(0, 1, 0);
                },
            );
            expect(r.x[0]).to.be.closeTo(1 / 1.001, 1e-15);
            expect(r.x[1]).to.equal(5);
        });

        it('a damped system singular to working precision is retried with more damping', () => {
            // r = x0 + x1 - 2: H = [[1, 1], [1, 1]] (rank 1). With lambda = 1e-15, A = H + 1e-15 I leaves a second pivot
            // of about 2e-15, below 1e-14 of |A| = 2: singular. Ten times more damping at a time makes it solvable; the step
            // -A⁻¹g, g = (-2, -2), is 2 / (2 + lambda) along (1, 1): x = (1, 1) to 1e-12
            const r = new LevenbergMarquardt({ maxIterations: 1, initialDamping: 1e-15 }).minimize(
                1,
                (x, out) => (out[0] = x[0] + x[1] - 2),
                [0, 0],
                (_x, J) => {
                    J.set(0, 0, 1).set(0, 1, 1);
                },
            );
            expect(r.x[0]).to.be.closeTo(1, 1e-12);
            expect(r.x[1]).to.be.closeTo(1, 1e-12);
        });

        it('a step below tolerance * (|x| + tolerance) converges at once', () => {
            // r = x - 9 from 6, tolerance 0.5: g = -3 is above 0.5 * cost (2.25); the step 3 / 1.001
            // is below 0.5 * (6 + 0.5) = 3.25 (and above 0.5 * (6 - 0.5)): converged after one iteration
            const r = new LevenbergMarquardt({ tolerance: 0.5 }).minimize(1, offset(9), [6], identity);
            expect(r.iterations).to.equal(1);
            expect(r.converged).to.equal(true);
            expect(r.x[0]).to.be.closeTo(6 + 3 / 1.001, 1e-12);
        });

        it('a decrease below tolerance * cost converges at once', () => {
            // r = (x - 1, x + 1) from 0.1, tolerance 0.1: g = 0.2 > 0.1 * 1.01; the step to
            // 0.1 * 0.001 / 1.001 lowers the cost from 1.01 to 1 + 1e-8 or so: a decrease of 0.01 <= 0.1 * cost
            const r = new LevenbergMarquardt({ tolerance: 0.1 }).minimize(
                2,
                (x, out) => {
                    out[0] = x[0] - 1;
                    out[1] = x[0] + 1;
                },
                [0.1],
                (_x, J) => {
                    J.set(0, 0, 1).set(1, 0, 1);
                },
            );
            expect(r.iterations).to.equal(1);
            expect(r.converged).to.equal(true);
            expect(r.x[0]).to.be.closeTo((0.1 * 0.001) / 1.001, 1e-15);
        });

        it('no damping lowers the cost (a Jacobian of the wrong sign, tolerance 0): it stops, and says it did not converge', () => {
            // r = x - 1 from 0 with J = -1: g = J r = 1, every step -g / (1 + lambda) goes away from 1 and raises the cost;
            // with tolerance 0 no step is small enough to count as converged, so all 30 dampings fail
            let evaluations = 0;
            const counted = (x: readonly number[], out: number[]) => {
                evaluations++;
                offset(1)(x, out);
            };
            const r = new LevenbergMarquardt({ tolerance: 0 }).minimize(1, counted, [0], (_x, J) => void J.set(0, 0, -1));
            expect(evaluations).to.equal(31); // the start, then the 30 dampings tried
            expect(r.x).to.deep.equal([0]);
            expect(r.cost).to.equal(0.5);
            expect(r.iterations).to.equal(1);
            expect(r.converged).to.equal(false);
        });

        it('an iteration that rejects every trial after an accepted step returns the residuals at x, not those of its last trial', () => {
            // r = x - 1 from 0: the first Jacobian (1) is right and the step to 1 / 1.001 is taken; the later ones (-1)
            // point uphill, so every trial of the second iteration raises the cost until its step is below the tolerance
            let calls = 0;
            const r = new LevenbergMarquardt().minimize(1, offset(1), [0], (_x, J) => void J.set(0, 0, calls++ === 0 ? 1 : -1));
            expect(r.x[0]).to.be.closeTo(1 / 1.001, 1e-15);
            expect(r.iterations).to.equal(2);
            expect(r.residuals).to.deep.equal([r.x[0] - 1]);
        });

        it('the forward-difference step grows with |x|', () => {
            // r = x^2 - 4e6 from 1000: h = 1e-7 * 1000, J = ((x + h)^2 - x^2) / h = 2000 + h;
            // one damped step: delta = -r / (J * 1.001) = 3e6 / (2000.0001 * 1.001)
            const r = new LevenbergMarquardt({ maxIterations: 1 }).minimize(1, (x, out) => (out[0] = x[0] * x[0] - 4e6), [1000]);
            expect(r.x[0]).to.be.closeTo(1000 + 3e6 / (2000.0001 * 1.001), 1e-6);
        });

        it('to convergence, the residuals returned are those at the x returned', () => {
            const rosenbrock = (x: readonly number[], out: number[]) => {
                out[0] = 10 * (x[1] - x[0] * x[0]);
                out[1] = 1 - x[0];
            };
            const inconsistent = (x: readonly number[], out: number[]) => {
                out[0] = x[0] * x[0] - 1;
                out[1] = x[0] - 3;
            };
            for (const [f, x0] of [
                [rosenbrock, [-1.2, 1]],
                [inconsistent, [5]],
            ] as const) {
                const r = new LevenbergMarquardt().minimize(2, f, x0);
                const at = [0, 0];
                f(r.x, at);
                expect(r.converged).to.equal(true);
                expect(r.residuals).to.deep.equal(at);
            }
        });
    });
});

describe('LevenbergMarquardt on a direction the residuals hardly see (anchors in one plane, solved in 3D)', () => {
    const optimum = ceilingOptimumByScan();

    it('the scan finds the optimum on the diagonal x = y in the anchors plane', () => {
        // the symmetry of the anchors about x = y, and every residual growing with |z|, put it there
        expect(optimum.p[0]).to.be.closeTo(optimum.p[1], 1e-6);
        expect(optimum.p[2]).to.be.below(1e-6);
        expect(optimum.p[0]).to.be.within(3.4, 3.45);
        expect(optimum.cost).to.be.within(48.52, 48.53);
    });

    for (const start of [
        [5, 5, 0],
        [3, 3, 0.1],
        [1, 1, 1],
        [8, 8, 2],
        [-3, 4, 0.3],
    ]) {
        it(`from (${start.join(', ')}) it reaches that optimum and says it converged`, () => {
            const r = new LevenbergMarquardt().minimize(3, ceiling, start);
            expect(r.cost - optimum.cost, `cost ${r.cost} at (${r.x.join(', ')}) after ${r.iterations} iterations`).to.be.below(
                1e-10 * optimum.cost,
            );
            for (let i = 0; i < 3; i++) expect(Math.abs(r.x[i]), `x[${i}]`).to.be.closeTo(optimum.p[i], 1e-5);
            expect(r.converged).to.equal(true);
        });
    }
});

describe('LevenbergMarquardt: the stopping tests at their boundaries', () => {
    /** r = 2x + c (a Jacobian of 2), NaN below `floor` (a trial there is rejected). */
    const line =
        (c: number, floor = -Infinity) =>
        (x: readonly number[], out: number[]) => {
            out[0] = x[0] >= floor ? 2 * x[0] + c : NaN;
        };
    const two = (_x: readonly number[], J: DenseMatrix) => {
        J.set(0, 0, 2);
    };

    it('a cost of 0 stops at once, also when it underflowed from residuals that are not 0', () => {
        // r = sqrt(|x|) from the smallest double 5e-324: r = 2.2e-162, whose square 5e-324 halves to 0 (ties to
        // even): cost 0, converged without a step. (The gradient J r = 0.5 would not stop it, and the curvature
        // J^2 = (1 / (2 r))^2 overflows to Infinity, so no damped step could be solved.)
        const r = new LevenbergMarquardt().minimize(
            1,
            (x, out) => {
                out[0] = Math.sqrt(Math.abs(x[0]));
            },
            [5e-324],
            (x, J) => {
                J.set(0, 0, 1 / (2 * Math.sqrt(Math.abs(x[0]))));
            },
        );
        expect([r.x[0], r.cost, r.iterations, r.converged]).to.eql([5e-324, 0, 1, true]);
    });

    it('the gradient test leaves out a variable held by its bound', () => {
        // r = (x0 + 1, x1 - 1) from (0, 0.9), x0 >= 0, tolerance 0.5: g = (1, -0.1); x0 is held (on its bound,
        // g0 > 0 pushes it below), so the largest entry is |g1| = 0.1 <= 0.5 * max(1, cost 0.505): no step at all
        const r = new LevenbergMarquardt({ tolerance: 0.5, lower: [0, -Infinity] }).minimize(2, offset(-1, 1), [0, 0.9], identity);
        expect([r.x[0], r.x[1], r.iterations, r.converged]).to.eql([0, 0.9, 1, true]);
    });

    it('a variable above its lower bound is free, whatever its gradient', () => {
        // r = x - 0.5 from 1, x >= 0: g = 0.5 points down, but x is not on its bound: one step to 1 - 0.5 / 1.001
        const r = new LevenbergMarquardt({ maxIterations: 1, lower: [0] }).minimize(1, offset(0.5), [1], identity);
        expect(r.x[0]).to.be.closeTo(1 - 0.5 / 1.001, 1e-15);
    });

    it('a step the bounds clip so that the model predicts no decrease, while the cost falls, doubles lambda', () => {
        // r = k(y) (x + y - 2, y / 2 - 8) with k = 1 below y = 1 and 1/2 from there, y <= 1, lambda 1/4, from (0, 0):
        // g = (-2, -6), H = [[1, 1], [1, 5/4]], A = H + (1/4)(5/4) I; the step (-736/269, 5.59) is clipped to y = 1,
        // s = (-736/269, 1): the model predicts -g.s - s'Hs/2 = -1.10 (a rise), the cost falls from 34 to 8.78.
        // Counted as rho = 0, lambda doubles to 1/2. Second step: y is held (g_y < 0 at its upper bound), and
        // x moves by -(x - 1)/4 / ((1/4)(1 + 1/2)): to (x + 2) / 3 = -66/269
        const k = (y: number) => (y >= 1 ? 0.5 : 1);
        const res = (x: readonly number[], out: number[]) => {
            out[0] = k(x[1]) * (x[0] + x[1] - 2);
            out[1] = k(x[1]) * (0.5 * x[1] - 8);
        };
        const jac = (x: readonly number[], J: DenseMatrix) => {
            J.set(0, 0, k(x[1])).set(0, 1, k(x[1])).set(1, 0, 0).set(1, 1, 0.5 * k(x[1]));
        };
        const lm = (maxIterations: number) => new LevenbergMarquardt({ upper: [Infinity, 1], initialDamping: 0.25, maxIterations });
        const one = lm(1).minimize(2, res, [0, 0], jac);
        expect(one.x[0]).to.be.closeTo(-736 / 269, 1e-12);
        expect(one.x[1]).to.equal(1);
        expect(one.cost).to.be.closeTo(0.5 * (0.25 * (-736 / 269 - 1) ** 2 + 3.75 ** 2), 1e-12);
        const two = lm(2).minimize(2, res, [0, 0], jac);
        expect(two.x[0]).to.be.closeTo(-66 / 269, 1e-12);
        expect(two.x[1]).to.equal(1);
    });

    it('a step exactly at tolerance * (|x| + tolerance) converges', () => {
        // r = 2x + 1 from 0, tolerance 0.5, lambda 1: g = 2 > 0.5; A = 4 + 1 * 4 = 8, the step -2 / 8 = -0.25
        // equals 0.5 * (0 + 0.5); the decrease 0.5 - 0.125 is above 0.5 * 0.125
        const r = new LevenbergMarquardt({ tolerance: 0.5, initialDamping: 1 }).minimize(1, line(1), [0], two);
        expect([r.x[0], r.cost, r.iterations, r.converged]).to.eql([-0.25, 0.125, 1, true]);
    });

    it('a decrease exactly at tolerance times the new cost converges', () => {
        // r = x + 2.5 from 0, tolerance 0.5625, lambda 4: g = 2.5 > 0.5625 * 3.125; A = 1 + 4 = 5, the step -0.5
        // (above 0.5625 * 0.5625) lowers the cost from 3.125 to 2: a decrease of 1.125 = 0.5625 * 2
        const r = new LevenbergMarquardt({ tolerance: 0.5625, initialDamping: 4 }).minimize(1, offset(-2.5), [0], identity);
        expect([r.x[0], r.cost, r.iterations, r.converged]).to.eql([-0.5, 2, 1, true]);
    });

    it('a rejected step exactly at tolerance * (|x| + tolerance) converges where it is', () => {
        // as above, r = 2x + 1 from 0, but NaN below -0.2: the trial -0.25 is rejected, and its length 0.25
        // is 0.5 * (0 + 0.5): converged at 0
        const r = new LevenbergMarquardt({ tolerance: 0.5, initialDamping: 1 }).minimize(1, line(1, -0.2), [0], two);
        expect([r.x[0], r.cost, r.iterations, r.converged]).to.eql([0, 0.5, 1, true]);
    });

    it('a longer rejected step is retried with more damping', () => {
        // r = 2x + 2 from 0, NaN below -0.4, tolerance 0.5, lambda 1: g = 4 > 0.5 * 2.
        // Iteration 1: A = 8, the trial -0.5 is rejected; 0.5 > 0.5 * (0 + 0.5), so lambda 2: A = 12,
        // the trial -4 / 12 = -1/3 lowers the cost to 8/9 (rho = 1, lambda / 3 = 2/3).
        // Iteration 2: g = 8/3; A = 4 + 8/3, the trial -1/3 - 0.4 is rejected; 0.4 <= 0.5 * (1/3 + 0.5): converged
        const r = new LevenbergMarquardt({ tolerance: 0.5, initialDamping: 1 }).minimize(1, line(2, -0.4), [0], two);
        expect(r.x[0]).to.be.closeTo(-1 / 3, 1e-15);
        expect(r.cost).to.be.closeTo(8 / 9, 1e-15);
        expect([r.iterations, r.converged]).to.eql([2, true]);
    });
});

import { DenseMatrix } from './DenseMatrix';

/** Residuals r(x) of a least-squares problem; write them into `out` (length {@link LevenbergMarquardtOptions}' problem size). */
export type ResidualFunction = (x: readonly number[], out: number[]) => void;
/** The Jacobian dr/dx at x; write it into `J` (residuals x parameters). */
export type JacobianFunction = (x: readonly number[], J: DenseMatrix) => void;

/** Options of {@link LevenbergMarquardt}. */
export interface LevenbergMarquardtOptions {
    /** Maximum number of iterations (Jacobian evaluations). Default 100. */
    maxIterations?: number;
    /**
     * Convergence tolerance (dimensionless, relative). Stops when the step is below
     * `tolerance * (|x| + tolerance)`, when the cost decreases by less than `tolerance` times
     * the cost, or when the largest entry of the gradient Jᵀr (of the variables not held by a
     * bound) is at most `tolerance * max(1, cost)`. The gradient, like the cost, grows with the
     * square of the residuals' scale (their units, or weights 1/σ), so relative to the cost the
     * test does not depend on that scale; below a cost of 1 it is absolute. Default 1e-12.
     */
    tolerance?: number;
    /** Initial damping factor lambda (dimensionless). Default 1e-3. */
    initialDamping?: number;
    /** Lower bounds per parameter (same units as x); the iterate is projected onto the box. Default none. */
    lower?: readonly number[];
    /** Upper bounds per parameter (same units as x). Default none. */
    upper?: readonly number[];
    /** Forward-difference step (relative) for the numerical Jacobian when none is given. Default 1e-7. */
    finiteDifferenceStep?: number;
}

/** The outcome of a {@link LevenbergMarquardt} minimisation. */
export interface LevenbergMarquardtResult {
    /** The parameters found. */
    x: number[];
    /** Half the sum of squared residuals at x. */
    cost: number;
    /** The residuals at x. */
    residuals: number[];
    /** Iterations done. */
    iterations: number;
    /**
     * Whether a convergence criterion was met (false: stopped at maxIterations, or no damping
     * found a step that lowers the cost without the step becoming small enough to converge).
     */
    converged: boolean;
}

/**
 * Bounded Levenberg-Marquardt minimisation of 0.5 * sum(r_i(x)^2). Each step solves
 * (JᵀJ + λ·m·I) δ = -Jᵀr, m the largest diagonal entry of JᵀJ (over the variables not held by a
 * bound). A step that lowers the cost is taken and λ changes by Nielsen's rule: times
 * max(1/3, 1 - (2ρ - 1)³), ρ the ratio of the decrease to the one the linear model predicts
 * (a third when the model was right, more damping when it was poor); a step that does not is
 * retried with λ times ν, ν = 2, 4, 8, ... (doubling after each failure), at most 30 times.
 * With bounds, every trial point is projected onto the box, so the result always lies inside it.
 * The work per iteration is bounded and so is the number of iterations: it always terminates.
 *
 * The damping is Levenberg's, isotropic, relative to the largest curvature (like levmar's initial
 * μ = τ·max (JᵀJ)ᵢᵢ), so the steps do not depend on the scale of the residuals; give the
 * parameters comparable units. It is not Marquardt's λ·diag(JᵀJ): that leaves a parameter the
 * residuals hardly depend on almost undamped (a height solved in 3D from references all at one
 * height, where ∂rᵢ/∂z ≈ 0 but the cost still curves in z), so its Gauss-Newton step stays huge
 * until λ is so large that no other parameter moves either, and the tiny step then passes for
 * convergence far from the optimum. Nielsen's rule, unlike a tenfold change each way, does not
 * make λ swing between too little and too much damping in a curved valley (which made about 6 %
 * of the accuracy benchmark's position solves stop at 100 iterations).
 *
 * Weighted least squares: divide each residual (and its Jacobian row) by its standard deviation.
 *
 * @example
 * ```ts
 * // fit y = a * exp(b * t)
 * const t = [0, 1, 2, 3], y = [2, 2.7, 3.7, 5];
 * const result = new LevenbergMarquardt({ maxIterations: 50 }).minimize(
 *   4,
 *   (x, r) => t.forEach((ti, i) => (r[i] = x[0] * Math.exp(x[1] * ti) - y[i])),
 *   [1, 0.1],
 * );
 * result.x; // ~[2.0, 0.31]
 * ```
 */
export class LevenbergMarquardt {
    protected readonly options: Required<Omit<LevenbergMarquardtOptions, 'lower' | 'upper'>> &
        Pick<LevenbergMarquardtOptions, 'lower' | 'upper'>;

    constructor(options: LevenbergMarquardtOptions = {}) {
        this.options = {
            maxIterations: options.maxIterations ?? 100,
            tolerance: options.tolerance ?? 1e-12,
            initialDamping: options.initialDamping ?? 1e-3,
            finiteDifferenceStep: options.finiteDifferenceStep ?? 1e-7,
            lower: options.lower,
            upper: options.upper,
        };
    }

    /**
     * Minimise the residuals starting from x0.
     * @param size number of residuals
     * @param residuals writes r(x)
     * @param x0 the initial guess (projected onto the bounds)
     * @param jacobian writes dr/dx; forward differences when omitted
     */
    public minimize(
        size: number,
        residuals: ResidualFunction,
        x0: readonly number[],
        jacobian?: JacobianFunction,
    ): LevenbergMarquardtResult {
        const { maxIterations, tolerance, initialDamping } = this.options;
        const n = x0.length;
        let x = this.project(Array.from(x0));
        let r = new Array<number>(size).fill(0);
        residuals(x, r);
        let cost = halfSquares(r);
        const J = new DenseMatrix(size, n);
        let lambda = initialDamping;
        let iterations = 0;
        let converged = false;
        if (!Number.isFinite(cost)) return { x, cost, residuals: r, iterations, converged };
        const trialR = new Array<number>(size).fill(0);
        while (iterations < maxIterations) {
            iterations++;
            if (cost === 0) {
                converged = true;
                break;
            }
            if (jacobian) jacobian(x, J);
            else this.numericalJacobian(residuals, x, r, J);
            const g = J.transposeMultiplyVector(r);
            // variables held at a bound by the gradient are fixed for this step (projected gradient)
            const { lower, upper } = this.options;
            const active = x.map(
                (v, i) => (lower !== undefined && v <= lower[i] && g[i] > 0) || (upper !== undefined && v >= upper[i] && g[i] < 0),
            );
            for (let i = 0; i < n; i++) if (active[i]) g[i] = 0;
            if (Math.max(0, ...g.map(Math.abs)) <= tolerance * Math.max(1, cost)) {
                converged = true;
                break;
            }
            const H = J.gram();
            for (let i = 0; i < n; i++) {
                if (!active[i]) continue;
                for (let j = 0; j < n; j++) {
                    H.set(i, j, 0);
                    H.set(j, i, 0);
                }
                H.set(i, i, 1);
            }
            // the damping is isotropic, lambda times the largest curvature of a free variable (see the class doc)
            let largest = 0;
            for (let i = 0; i < n; i++) if (!active[i]) largest = Math.max(largest, H.get(i, i));
            let improved = false;
            // Nielsen's growth: after each failure lambda grows by nu and nu doubles
            let nu = 2;
            // try increasing damping until the cost decreases (bounded number of tries)
            for (let attempt = 0; attempt < 30; attempt++) {
                const A = H.clone();
                for (let i = 0; i < n; i++) A.set(i, i, H.get(i, i) + lambda * largest);
                const delta = A.solve(g.map((v) => -v));
                if (!delta) {
                    lambda *= nu;
                    nu *= 2;
                    continue;
                }
                const trial = this.project(x.map((v, i) => v + delta[i]));
                residuals(trial, trialR);
                const trialCost = halfSquares(trialR);
                const step = Math.sqrt(trial.reduce((s, v, i) => s + (v - x[i]) ** 2, 0));
                const xNorm = Math.sqrt(x.reduce((s, v) => s + v * v, 0));
                if (Number.isFinite(trialCost) && trialCost < cost) {
                    const decrease = cost - trialCost;
                    // the decrease the linear model predicts for the step s taken: -g·s - ½ sᵀHs
                    const s = trial.map((v, i) => v - x[i]);
                    const Hs = H.multiplyVector(s);
                    const predicted = -s.reduce((t, si, i) => t + si * (g[i] + 0.5 * Hs[i]), 0);
                    // (a step the model did not expect to lower the cost, possible only when the bounds clipped it, counts as poorly predicted)
                    const rho = predicted > 0 ? decrease / predicted : 0;
                    // Nielsen's update: shrink by up to 3 when the model predicted well, grow when it did not
                    lambda = Math.max(lambda * Math.max(1 / 3, 1 - (2 * rho - 1) ** 3), 1e-15);
                    x = trial;
                    r = trialR.slice();
                    cost = trialCost;
                    improved = true;
                    if (step <= tolerance * (xNorm + tolerance) || decrease <= tolerance * cost) converged = true;
                    break;
                }
                if (step <= tolerance * (xNorm + tolerance)) {
                    // no progress possible at this precision: we are at the minimum
                    converged = true;
                    break;
                }
                lambda *= nu;
                nu *= 2;
            }
            // no damping lowered the cost and no step was small enough to count as converged: give up, unconverged
            if (converged || !improved) break;
        }
        return { x, cost, residuals: r, iterations, converged };
    }

    /** Project a point onto the bounds. */
    protected project(x: number[]): number[] {
        const { lower, upper } = this.options;
        for (let i = 0; i < x.length; i++) {
            if (lower && lower[i] !== undefined && x[i] < lower[i]) x[i] = lower[i];
            if (upper && upper[i] !== undefined && x[i] > upper[i]) x[i] = upper[i];
        }
        return x;
    }

    protected numericalJacobian(residuals: ResidualFunction, x: number[], r: number[], J: DenseMatrix): void {
        const h0 = this.options.finiteDifferenceStep;
        const tmp = new Array<number>(r.length).fill(0);
        for (let j = 0; j < x.length; j++) {
            const h = h0 * Math.max(1, Math.abs(x[j]));
            const xp = x.slice();
            xp[j] += h;
            residuals(xp, tmp);
            for (let i = 0; i < r.length; i++) J.set(i, j, (tmp[i] - r[i]) / h);
        }
    }
}

function halfSquares(r: readonly number[]): number {
    let s = 0;
    for (let i = 0; i < r.length; i++) s += r[i] * r[i];
    return 0.5 * s;
}

import { DenseMatrix } from '../../../math/linalg/DenseMatrix';
import { MotionModel } from './MotionModel';
import { ExtendedKalmanFilter, applyGain, gain, withinThreshold } from './ExtendedKalmanFilter';
import {
    FilterCommand,
    FilterMeasurement,
    FilterOutcome,
    FilterState,
    StateFilter,
    angularComponent,
    commandsAfter,
    commandsBefore,
    innovation,
    predictMeasurement,
    symmetric,
    wrapState,
} from './StateFilter';
import { wrapAngle } from './StateVariable';

/** The scaling of the unscented transform's sigma points (Van der Merwe's parameters). */
export interface UnscentedOptions {
    /** Spread of the sigma points around the mean (dimensionless, 0 < alpha <= 1). Default 0.001 (robot_localization). */
    alpha?: number;
    /** Prior knowledge of the distribution (dimensionless; 2 is optimal for a Gaussian). Default 2. */
    beta?: number;
    /** Secondary scaling (dimensionless; n + kappa must be > 0 for the n state variables). Default 0. */
    kappa?: number;
}

/**
 * The unscented Kalman filter's steps (robot_localization's `ukf_localization_node`): 2n + 1
 * sigma points, `x` and `x ± columns of sqrt((n + lambda) P)`, go through the motion model and
 * the observation themselves instead of their Jacobians, so the mean and covariance are right to
 * second order for any nonlinearity (the extended filter's are right to first order). Angles are
 * averaged by their wrapped differences to the central point. Where a covariance has no Cholesky
 * factor, that step is the extended filter's.
 * @internal
 */
export class UnscentedKalmanFilter implements StateFilter {
    /** Weights of the mean: the central point's and every other point's. */
    private readonly wm0: number;
    private readonly wc0: number;
    private readonly wi: number;
    /** n + lambda, the sigma points' spread factor. */
    private readonly spread: number;
    private readonly fallback: ExtendedKalmanFilter;

    constructor(
        private readonly model: MotionModel,
        options: UnscentedOptions = {},
    ) {
        const n = model.size;
        const alpha = options.alpha ?? 0.001;
        const beta = options.beta ?? 2;
        const kappa = options.kappa ?? 0;
        const lambda = alpha * alpha * (n + kappa) - n;
        this.spread = n + lambda;
        this.wm0 = lambda / this.spread;
        this.wc0 = this.wm0 + (1 - alpha * alpha + beta);
        this.wi = 1 / (2 * this.spread);
        this.fallback = new ExtendedKalmanFilter(model);
    }

    /** The 2n + 1 sigma points of (x, P), or undefined when P has no Cholesky factor. */
    private sigmaPoints(x: readonly number[], P: readonly number[]): number[][] | undefined {
        const n = this.model.size;
        const L = new DenseMatrix(
            n,
            n,
            P.map((v) => v * this.spread),
        ).cholesky();
        if (!L) return undefined;
        const points: number[][] = [x.slice()];
        for (let j = 0; j < n; j++) {
            const plus = x.slice();
            const minus = x.slice();
            for (let i = 0; i < n; i++) {
                plus[i] += L.data[i * n + j];
                minus[i] -= L.data[i * n + j];
            }
            points.push(plus, minus);
        }
        return points;
    }

    /**
     * The weighted mean of points (vectors), computed as the central point plus the weighted
     * differences to it (the weights sum to 1; this keeps the large central weight from
     * cancelling digits), angular components by their wrapped differences.
     */
    private mean(points: number[][], angular: (i: number) => boolean): number[] {
        const c = points[0];
        const out = c.slice();
        for (let p = 1; p < points.length; p++)
            for (let i = 0; i < c.length; i++) {
                const d = points[p][i] - c[i];
                out[i] += this.wi * (angular(i) ? wrapAngle(d) : d);
            }
        return out;
    }

    /** Deviations of points from a mean, angular components wrapped. */
    private deviations(points: number[][], mean: readonly number[], angular: (i: number) => boolean): number[][] {
        return points.map((p) => p.map((v, i) => (angular(i) ? wrapAngle(v - mean[i]) : v - mean[i])));
    }

    /** Sum over the points of Wc a_p b_p' (a: r-vectors, b: c-vectors), row-major r x c. */
    private outer(a: number[][], b: number[][]): number[] {
        const r = a[0].length;
        const c = b[0].length;
        const out = new Array<number>(r * c).fill(0);
        for (let p = 0; p < a.length; p++) {
            const w = p === 0 ? this.wc0 : this.wi;
            const ap = a[p];
            const bp = b[p];
            for (let i = 0; i < r; i++) {
                const wa = w * ap[i];
                for (let j = 0; j < c; j++) out[i * c + j] += wa * bp[j];
            }
        }
        return out;
    }

    public predict(s: FilterState, dt: number, commands: readonly FilterCommand[] = []): void {
        const model = this.model;
        const n = model.size;
        const points = this.sigmaPoints(s.x, s.P);
        if (!points) return this.fallback.predict(s, dt, commands);
        const q = model.processNoise.map((v) => v * dt);
        for (const c of commands) q[c.i] += c.processNoise * dt;
        const moved = points.map((p) => {
            commandsBefore(p, dt, commands);
            const y = model.transition(p, dt);
            commandsAfter(y, dt, commands);
            return y;
        });
        const angular = (i: number) => model.angular[i];
        const x = this.mean(moved, angular);
        wrapState(model, x);
        const d = this.deviations(moved, x, angular);
        const P = this.outer(d, d);
        for (let i = 0; i < n; i++) P[i * n + i] += q[i];
        s.x = x;
        s.P = symmetric(P, n);
    }

    public correct(s: FilterState, m: FilterMeasurement): FilterOutcome {
        const model = this.model;
        const n = model.size;
        const k = m.idx.length;
        const points = this.sigmaPoints(s.x, s.P);
        if (!points) return this.fallback.correct(s, m);
        const Z = points.map((p) => predictMeasurement(model, p, m));
        const angularZ = (i: number) => angularComponent(model, m, i);
        const zhat = this.mean(Z, angularZ);
        const dZ = this.deviations(Z, zhat, angularZ);
        const dX = this.deviations(points, s.x, (i) => model.angular[i]);
        const S = new DenseMatrix(k, k, this.outer(dZ, dZ)).add(new DenseMatrix(k, k, m.R));
        const Sym = new DenseMatrix(k, k, symmetric(S.data, k));
        const L = Sym.cholesky();
        if (!L) return 'not-positive-definite';
        const y = innovation(model, m, zhat);
        if (!withinThreshold(L, y, m.threshold)) return 'rejected';
        const C = new DenseMatrix(n, k, this.outer(dX, dZ));
        const K = gain(L, C, n, k);
        applyGain(model, s.x, K, y);
        // P = P - K S K'
        const KSK = K.multiply(Sym).multiply(K.transpose());
        const P = new DenseMatrix(n, n, s.P).add(KSK.scale(-1));
        s.P = symmetric(P.data, n);
        return 'accepted';
    }
}

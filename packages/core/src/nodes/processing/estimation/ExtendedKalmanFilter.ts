import { DenseMatrix } from '../../../math/linalg/DenseMatrix';
import { MotionModel } from './MotionModel';
import { rotationZYX } from './MotionModel3D';
import {
    FilterCommand,
    FilterMeasurement,
    FilterOutcome,
    FilterState,
    StateFilter,
    angleStep,
    halfStep,
    innovation,
    predictMeasurement,
    symmetric,
    wrapState,
} from './StateFilter';

/**
 * The extended Kalman filter's steps (robot_localization's `ekf_localization_node`): the
 * prediction linearises the motion model with its Jacobian, `P = F P F' + Q dt`; the
 * correction linearises the observation, gates the innovation by its Mahalanobis distance and
 * updates the covariance in Joseph form, `P = (I - K H) P (I - K H)' + K R K'`.
 * @internal
 */
export class ExtendedKalmanFilter implements StateFilter {
    constructor(private readonly model: MotionModel) {}

    /**
     * One step under the commands (see {@link FilterCommand}): the Jacobian is the product of the
     * commands' map before the transition (velocities' first half steps scale their columns; a
     * commanded angle's rate is replaced by its law, a function of the angle), the motion
     * model's, and the velocities' second half steps (which scale their rows).
     */
    public predict(s: FilterState, dt: number, commands: readonly FilterCommand[] = []): void {
        const model = this.model;
        const n = model.size;
        const q = model.processNoise.map((v) => v * dt);
        const preScale: [number, number][] = [];
        const preRows: [number, number, number][] = [];
        for (const c of commands) {
            q[c.i] += c.processNoise * dt;
            if (c.rate !== undefined) preRows.push([c.rate, c.i, angleStep(s.x, c, dt)]);
            else preScale.push([c.i, halfStep(s.x, c, dt / 2)]);
        }
        const F = model.jacobian(s.x, dt);
        const f = F.data;
        if (preScale.length > 0 || preRows.length > 0) {
            // F * pre: pre scales column k (a velocity), or replaces the rate r's column by
            // d(rate)/d(angle) in the angle's column
            const col = (k: number) => Array.from({ length: n }, (_, i) => f[i * n + k]);
            const rows = preRows.map(([r, a, g]) => ({ r, a, g, c: col(r) }));
            for (const [k, g] of preScale) for (let i = 0; i < n; i++) f[i * n + k] *= g;
            for (const { r, a, g, c } of rows) {
                for (let i = 0; i < n; i++) f[i * n + r] -= c[i];
                if (g !== 0) for (let i = 0; i < n; i++) f[i * n + a] += c[i] * g;
            }
        }
        s.x = model.transition(s.x, dt);
        // the second half steps scale rows of F
        for (const c of commands) {
            if (c.rate !== undefined) continue;
            const g = halfStep(s.x, c, dt / 2);
            for (let k = 0; k < n; k++) f[c.i * n + k] *= g;
        }
        wrapState(model, s.x);
        const P = new DenseMatrix(n, n, s.P);
        const out = F.multiply(P).multiply(F.transpose());
        for (let i = 0; i < n; i++) out.data[i * n + i] += q[i];
        s.P = symmetric(out.data, n);
    }

    /** The Jacobian H (k x n, row-major) of the observation at x. */
    private jacobian(x: readonly number[], m: FilterMeasurement): number[] {
        const model = this.model;
        const n = model.size;
        const k = m.idx.length;
        const H = new Array<number>(k * n).fill(0);
        const w = m.w;
        if (w > 0) {
            const angles = (['roll', 'pitch', 'yaw'] as const).map((v) => model.indexOf(v));
            const a = angles.map((i) => (i >= 0 ? x[i] : 0));
            const v = [0, 0, 0];
            for (let i = 0; i < w; i++) v[i] = x[m.idx[i]];
            const rotate = (r: number, p: number, y: number) => {
                const R = rotationZYX(r, p, y);
                return [0, 1, 2].map((i) => R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2]);
            };
            const R = rotationZYX(a[0], a[1], a[2]);
            for (let i = 0; i < w; i++) for (let j = 0; j < w; j++) H[i * n + m.idx[j]] += R[i][j];
            // d h / d angle, by central differences (exact to ~1e-10 for these smooth functions)
            for (let q = 0; q < 3; q++) {
                if (angles[q] < 0) continue;
                const e = 1e-6;
                const ap = a.slice();
                const am = a.slice();
                ap[q] += e;
                am[q] -= e;
                const hp = rotate(ap[0], ap[1], ap[2]);
                const hm = rotate(am[0], am[1], am[2]);
                for (let i = 0; i < w; i++) H[i * n + angles[q]] += (hp[i] - hm[i]) / (2 * e);
            }
        }
        for (let i = w; i < k; i++) H[i * n + m.idx[i]] = 1;
        return H;
    }

    public correct(s: FilterState, m: FilterMeasurement): FilterOutcome {
        const model = this.model;
        const n = model.size;
        const k = m.idx.length;
        const y = innovation(model, m, predictMeasurement(model, s.x, m));
        const H = new DenseMatrix(k, n, this.jacobian(s.x, m));
        const P = new DenseMatrix(n, n, s.P);
        const PHt = P.multiply(H.transpose()); // n x k
        const S = H.multiply(PHt).add(new DenseMatrix(k, k, m.R));
        const L = S.cholesky();
        if (!L) return 'not-positive-definite';
        if (!withinThreshold(L, y, m.threshold)) return 'rejected';
        const K = gain(L, PHt, n, k);
        applyGain(model, s.x, K, y);
        // Joseph form: P = (I - K H) P (I - K H)' + K R K'
        const A = DenseMatrix.identity(n).add(K.multiply(H).scale(-1));
        const APA = A.multiply(P).multiply(A.transpose());
        const KRK = K.multiply(new DenseMatrix(k, k, m.R)).multiply(K.transpose());
        s.P = symmetric(APA.add(KRK).data, n);
        return 'accepted';
    }
}

/**
 * The Kalman gain K = C S^-1 (n x k) from the Cholesky factor L of S and the cross covariance
 * C (n x k): row i solves S k_i = C_i.
 * @internal
 */
export function gain(L: DenseMatrix, C: DenseMatrix, n: number, k: number): DenseMatrix {
    const K = new DenseMatrix(n, k);
    const row = new Array<number>(k);
    for (let i = 0; i < n; i++) {
        for (let j = 0; j < k; j++) row[j] = C.data[i * k + j];
        const ki = L.choleskySolve(row);
        for (let j = 0; j < k; j++) K.data[i * k + j] = ki[j];
    }
    return K;
}

/**
 * Whether an innovation y lies within a Mahalanobis threshold of its covariance S, given S's
 * Cholesky factor L: sqrt(y' S^-1 y) <= threshold.
 * @internal
 */
export function withinThreshold(L: DenseMatrix, y: readonly number[], threshold: number): boolean {
    const Siy = L.choleskySolve(y);
    let d2 = 0;
    for (let i = 0; i < y.length; i++) d2 += y[i] * Siy[i];
    return !(Math.sqrt(d2) > threshold);
}

/** The corrected mean, in place: x += K y (K n x k), angles wrapped. @internal */
export function applyGain(model: MotionModel, x: number[], K: DenseMatrix, y: readonly number[]): void {
    const k = y.length;
    for (let i = 0; i < x.length; i++) {
        let dx = 0;
        for (let j = 0; j < k; j++) dx += K.data[i * k + j] * y[j];
        x[i] += dx;
    }
    wrapState(model, x);
}

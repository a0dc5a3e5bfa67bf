import { DenseMatrix } from '../../../math/linalg/DenseMatrix';
import { LevenbergMarquardt } from '../../../math/linalg/LevenbergMarquardt';

/** A range to a reference at a known point, in a local metric frame. */
export interface RangeMeasurement {
    /** Reference coordinates (metres). */
    x: number;
    y: number;
    z: number;
    /** Measured range (metres, >= 0). */
    range: number;
    /** Standard deviation of the range (metres, > 0): the residual's weight is 1 / sigma². */
    sigma: number;
}

/** A point in a local metric frame (metres). */
export interface LocalPoint {
    x: number;
    y: number;
    z: number;
}

/** The surface two-dimensional solutions lie on: its height and gradient at (x, y). */
export type SolutionSurface = (x: number, y: number) => { z: number; dzdx: number; dzdy: number };

/** Options of {@link Multilateration.nonlinear}. */
export interface NonlinearMultilaterationOptions {
    /** The surface of 2D solutions (default the plane z = 0). */
    surface?: SolutionSurface;
    /** Maximum Levenberg-Marquardt iterations. Default 100. */
    maxIterations?: number;
    /** Relative convergence tolerance. Default 1e-12. */
    tolerance?: number;
    /** Lower corner of the search box (metres, x y [z]). */
    lower?: number[];
    /** Upper corner of the search box (metres, x y [z]). */
    upper?: number[];
}

const FLAT: SolutionSurface = () => ({ z: 0, dzdx: 0, dzdy: 0 });

/**
 * The mathematics of multilateration, in a local metric frame, without any nodes: a direct
 * (closed-form) solution of the linearised range equations and a weighted nonlinear least
 * squares refinement (Levenberg-Marquardt). {@link MultilaterationNode} uses it.
 *
 * - **Linear**: subtracting the weighted mean of the equations |p - pᵢ|² = rᵢ² removes the
 *   quadratic term and leaves the linear system -2 (pᵢ - p̄)·p = (rᵢ² - |pᵢ|²) - mean, solved by
 *   least squares. With exactly dims + 1 references this is the classic closed form (three
 *   circles in 2D, four spheres in 3D) and is exact for exact ranges.
 * - **Nonlinear**: minimises Σ ((|p - pᵢ| - rᵢ) / σᵢ)² over p inside a box, starting from the
 *   linear solution. In 2D the point moves on a surface z(x, y) (a plane, or the ellipsoid for
 *   geographical references), so the 3D ranges stay exact.
 *
 * @example
 * ```ts
 * const refs = [
 *   { x: 0, y: 0, z: 0, range: Math.SQRT2, sigma: 1 },
 *   { x: 2, y: 0, z: 0, range: Math.SQRT2, sigma: 1 },
 *   { x: 0, y: 2, z: 0, range: Math.SQRT2, sigma: 1 },
 * ];
 * Multilateration.linear(refs, 2);                       // { x: 1, y: 1, z: 0 }
 * Multilateration.nonlinear(refs, 2, { x: 0.5, y: 0.5, z: 0 }).point; // { x: 1, y: 1, z: 0 }
 * ```
 */
export class Multilateration {
    /**
     * How well the references span the solution space: the ratio of the smallest to the largest
     * singular value of the centred reference coordinates (x, y for dims 2; x, y, z for 3).
     * 0 for colinear (2D) or coplanar (3D) references, 1 for an ideal spread.
     */
    public static geometryConditioning(refs: LocalPoint[], dims: 2 | 3): number {
        if (refs.length < dims) return 0;
        const n = refs.length;
        const c = [0, 0, 0];
        for (const r of refs) {
            c[0] += r.x / n;
            c[1] += r.y / n;
            c[2] += r.z / n;
        }
        const A = new DenseMatrix(n, dims);
        refs.forEach((r, i) => {
            A.set(i, 0, r.x - c[0]).set(i, 1, r.y - c[1]);
            if (dims === 3) A.set(i, 2, r.z - c[2]);
        });
        const s = A.singularValues();
        if (!(s[0] > 0)) return 0;
        return s[dims - 1] / s[0];
    }

    /**
     * The direct solution of the linearised range equations (weighted), or undefined when the
     * geometry is rank deficient. In 2D the ranges are first reduced to horizontal ranges to the
     * plane at `planeZ` (metres).
     */
    public static linear(refs: RangeMeasurement[], dims: 2 | 3, planeZ = 0): LocalPoint | undefined {
        const n = refs.length;
        if (n < dims + 1) return undefined;
        const rows: { p: number[]; c: number; w: number }[] = refs.map((r) => {
            const p = dims === 2 ? [r.x, r.y] : [r.x, r.y, r.z];
            const range2 = dims === 2 ? Math.max(0, r.range * r.range - (r.z - planeZ) ** 2) : r.range * r.range;
            // noise of rᵢ² is about 2 rᵢ σᵢ: weight each equation by its inverse
            const w = 1 / (2 * Math.max(r.range, r.sigma) * r.sigma + 1e-12);
            return { p, c: range2 - p.reduce((s, v) => s + v * v, 0), w };
        });
        const wsum = rows.reduce((s, r) => s + r.w, 0);
        const pm = new Array<number>(dims).fill(0);
        let cm = 0;
        for (const r of rows) {
            for (let k = 0; k < dims; k++) pm[k] += (r.w * r.p[k]) / wsum;
            cm += (r.w * r.c) / wsum;
        }
        const A = new DenseMatrix(n, dims);
        const b = new Array<number>(n);
        rows.forEach((r, i) => {
            for (let k = 0; k < dims; k++) A.set(i, k, -2 * (r.p[k] - pm[k]) * r.w);
            b[i] = (r.c - cm) * r.w;
        });
        const { x, rank } = A.leastSquares(b, 1e-9);
        if (rank < dims || !x.every(Number.isFinite)) return undefined;
        return { x: x[0], y: x[1], z: dims === 3 ? x[2] : planeZ };
    }

    /**
     * Weighted nonlinear least squares (bounded Levenberg-Marquardt) from `initial`.
     * @returns the point, the RMS of the range residuals (metres), iterations and convergence
     */
    public static nonlinear(
        refs: RangeMeasurement[],
        dims: 2 | 3,
        initial: LocalPoint,
        options: NonlinearMultilaterationOptions = {},
    ): { point: LocalPoint; rms: number; iterations: number; converged: boolean } {
        const surface = options.surface ?? FLAT;
        const n = refs.length;
        const toPoint = (p: readonly number[]): LocalPoint =>
            dims === 3 ? { x: p[0], y: p[1], z: p[2] } : { x: p[0], y: p[1], z: surface(p[0], p[1]).z };
        const residuals = (p: readonly number[], out: number[]) => {
            const q = toPoint(p);
            for (let i = 0; i < n; i++) {
                const r = refs[i];
                out[i] = (Math.hypot(q.x - r.x, q.y - r.y, q.z - r.z) - r.range) / r.sigma;
            }
        };
        const jacobian = (p: readonly number[], J: DenseMatrix) => {
            const s = dims === 2 ? surface(p[0], p[1]) : undefined;
            const q = dims === 3 ? { x: p[0], y: p[1], z: p[2] } : { x: p[0], y: p[1], z: s!.z };
            for (let i = 0; i < n; i++) {
                const r = refs[i];
                const dx = q.x - r.x,
                    dy = q.y - r.y,
                    dz = q.z - r.z;
                const d = Math.max(Math.hypot(dx, dy, dz), 1e-9);
                const f = 1 / (d * r.sigma);
                if (dims === 3) {
                    J.set(i, 0, dx * f)
                        .set(i, 1, dy * f)
                        .set(i, 2, dz * f);
                } else {
                    J.set(i, 0, (dx + dz * s!.dzdx) * f).set(i, 1, (dy + dz * s!.dzdy) * f);
                }
            }
        };
        const x0 = dims === 3 ? [initial.x, initial.y, initial.z] : [initial.x, initial.y];
        const lm = new LevenbergMarquardt({
            maxIterations: options.maxIterations ?? 100,
            tolerance: options.tolerance ?? 1e-12,
            lower: options.lower,
            upper: options.upper,
        });
        const result = lm.minimize(n, residuals, x0, jacobian);
        const point = toPoint(result.x);
        return { point, rms: Multilateration.rms(refs, point), iterations: result.iterations, converged: result.converged };
    }

    /**
     * Upstream OpenHPS's trilateration of three circles: the closed form ({@link linear}) of the
     * ranges all grown by `step` metres until its point (the circles' radical centre) lies within
     * the circles, at most 900 steps; undefined for colinear references.
     *
     * @example
     * ```ts
     * // ranges too short to meet: grown by 0.1 m until they do
     * Multilateration.grownClosedForm([a, b, c], 0.1);
     * ```
     */
    public static grownClosedForm(refs: RangeMeasurement[], step: number, planeZ = 0): LocalPoint | undefined {
        for (let k = 0; ; k++) {
            const grown = refs.map((r) => ({ ...r, range: r.range + k * step }));
            const p = Multilateration.linear(grown, 2, planeZ);
            if (!p) return undefined;
            // at the radical centre every circle has the same power |p - c|² - r²: within one, within all
            const c = grown[0];
            if ((p.x - c.x) ** 2 + (p.y - c.y) ** 2 - c.range * c.range <= 1e-10 || k === 899) return p;
        }
    }

    /** Root mean square of the (unweighted) range residuals |p - pᵢ| - rᵢ at a point, in metres. */
    public static rms(refs: RangeMeasurement[], p: LocalPoint): number {
        let s = 0;
        for (const r of refs) s += (Math.hypot(p.x - r.x, p.y - r.y, p.z - r.z) - r.range) ** 2;
        return Math.sqrt(s / refs.length);
    }

    /** The (signed) range residuals |p - pᵢ| - rᵢ divided by σᵢ. */
    public static normalizedResiduals(refs: RangeMeasurement[], p: LocalPoint): number[] {
        return refs.map((r) => (Math.hypot(p.x - r.x, p.y - r.y, p.z - r.z) - r.range) / r.sigma);
    }
}

import { DenseMatrix } from '../../../math/linalg/DenseMatrix';
import { LevenbergMarquardt } from '../../../math/linalg/LevenbergMarquardt';

/** An angle of arrival from a reference at a known point, in a local metric frame. */
export interface BearingMeasurement {
    /** Reference coordinates (metres). */
    x: number;
    y: number;
    /** Angle of arrival (radians), counter-clockwise from the object's heading. */
    angle: number;
    /** Standard deviation of the angle (radians, > 0). */
    sigma: number;
}

/** A 2D pose: position (metres) and heading (radians, counter-clockwise from +X). */
export interface Pose2D {
    x: number;
    y: number;
    heading: number;
}

const BIG = 1e8;

/** Wrap an angle to (-π, π]. */
function wrap(a: number): number {
    const w = a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
    return w <= -Math.PI ? w + 2 * Math.PI : w;
}

/** Wrap an angle to [-π/2, π/2]: the difference between two lines. */
function wrapLine(a: number): number {
    return a - Math.PI * Math.round(a / Math.PI);
}

function cot(a: number): number {
    const s = Math.sin(a);
    if (Math.abs(s) < 1e-12) return Math.cos(a) >= 0 ? BIG : -BIG;
    return Math.cos(a) / s;
}

/**
 * The mathematics of angle-of-arrival positioning in the plane, without nodes:
 * - {@link bearingIntersection}: the least-squares intersection of bearing lines when the
 *   heading is known (two or more references),
 * - {@link total}: the ToTal three-object triangulation algorithm (Pierlot and Van Droogenbroeck,
 *   IEEE Transactions on Robotics 30(3), 2014), which needs no heading and finds it as well,
 * - {@link refine}: Levenberg-Marquardt over (x, y[, heading]) on the wrapped angle residuals
 *   for any number of references.
 *
 * @example
 * ```ts
 * // object at (1, 1) heading 90°, beacons at (3, 1), (1, 4), (-2, 1)
 * const a = (bx: number, by: number) => Math.atan2(by - 1, bx - 1) - Math.PI / 2;
 * Triangulation.total([
 *   { x: 3, y: 1, angle: a(3, 1), sigma: 0.01 },
 *   { x: 1, y: 4, angle: a(1, 4), sigma: 0.01 },
 *   { x: -2, y: 1, angle: a(-2, 1), sigma: 0.01 },
 * ]); // { x: 1, y: 1, heading: π/2 }
 * ```
 */
export class Triangulation {
    /** Wrap an angle to (-π, π]. */
    public static wrap(angle: number): number {
        return wrap(angle);
    }

    /**
     * The point where the bearing lines from the references meet (least squares), for a known
     * heading: each reference lies at global bearing heading + angle from the object.
     * @returns the point, or undefined when the lines are (nearly) parallel
     */
    public static bearingIntersection(refs: BearingMeasurement[], heading: number): { x: number; y: number } | undefined {
        if (refs.length < 2) return undefined;
        const A = new DenseMatrix(refs.length, 2);
        const b = new Array<number>(refs.length);
        refs.forEach((r, i) => {
            const beta = heading + r.angle;
            const nx = -Math.sin(beta),
                ny = Math.cos(beta);
            A.set(i, 0, nx).set(i, 1, ny);
            b[i] = nx * r.x + ny * r.y;
        });
        const { x, rank } = A.leastSquares(b, 1e-6);
        if (rank < 2 || !x.every(Number.isFinite)) return undefined;
        return { x: x[0], y: x[1] };
    }

    /**
     * The ToTal algorithm for exactly three references: the object's position, then its heading
     * as the circular mean of (bearing to reference - angle of arrival).
     * @returns the pose, or undefined when the object lies on the circle through the three
     *          references (or they are colinear with it), where the position is undetermined
     */
    public static total(refs: BearingMeasurement[]): Pose2D | undefined {
        if (refs.length !== 3) return undefined;
        // two angle differences of 0 or π make the third one so too: the object on the line through
        // all three references, anywhere on a segment of it (the cotangents' stand-in BIG gave a point)
        const singular = [0, 1, 2].filter((k) => Math.abs(Math.sin(refs[(k + 1) % 3].angle - refs[k].angle)) < 1e-12).length;
        if (singular >= 2) return undefined;
        // the cotangents become infinite for some orders of the references (angle differences
        // of 0 or π): solve for the three cyclic orders and keep the most consistent result
        let best: Pose2D | undefined;
        let bestRms = Infinity; // over rays: the cyclic orders differ in which lines they fit
        for (let k = 0; k < 3; k++) {
            const pose = Triangulation.totalOrdered(refs[k], refs[(k + 1) % 3], refs[(k + 2) % 3]);
            if (!pose) continue;
            pose.heading = Triangulation.headingAt(refs, pose.x, pose.y);
            const rms = Triangulation.rms(refs, pose);
            if (rms < bestRms) {
                best = pose;
                bestRms = rms;
            }
        }
        if (!best) return undefined;
        // polish: near-infinite cotangents leave errors of ~1e-8; three equations in three
        // unknowns. On bearing lines, as ToTal itself, and held to a tiny box: with a reversed
        // bearing no pose fits the rays, and a descent on them walks off towards infinity or
        // onto a reference (issue 16).
        const scale = refs.reduce((s, r) => s + Math.hypot(r.x - best!.x, r.y - best!.y), 0) / 3;
        const polished = Triangulation.refine(refs, best, true, {
            maxIterations: 20,
            radius: 1e-6 * scale,
            headingRadius: 1e-6,
            lines: true,
        });
        polished.heading = Triangulation.headingAt(refs, polished.x, polished.y);
        return Triangulation.rms(refs, polished, true) < Triangulation.rms(refs, best, true) ? polished : best;
    }

    private static totalOrdered(r1: BearingMeasurement, r2: BearingMeasurement, r3: BearingMeasurement): Pose2D | undefined {
        const x1 = r1.x - r2.x,
            y1 = r1.y - r2.y;
        const x3 = r3.x - r2.x,
            y3 = r3.y - r2.y;
        const T12 = cot(r2.angle - r1.angle);
        const T23 = cot(r3.angle - r2.angle);
        const sum = T12 + T23;
        const T31 = Math.abs(sum) < 1e-12 ? BIG : (1 - T12 * T23) / sum;
        const x12 = x1 + T12 * y1,
            y12 = y1 - T12 * x1;
        const x23 = x3 - T23 * y3,
            y23 = y3 + T23 * x3;
        const x31 = x3 + x1 + T31 * (y3 - y1),
            y31 = y3 + y1 - T31 * (x3 - x1);
        const k31 = x1 * x3 + y1 * y3 + T31 * (x1 * y3 - x3 * y1);
        const D = (x12 - x23) * (y23 - y31) - (y12 - y23) * (x23 - x31);
        // D is a squared length: compare it with the size of the circle centres
        const scale = Math.max(Math.abs(x12), Math.abs(y12), Math.abs(x23), Math.abs(y23), Math.abs(x31), Math.abs(y31), 1e-300);
        if (!(Math.abs(D) > 1e-10 * scale * scale) || !Number.isFinite(D)) return undefined;
        const x = r2.x + (k31 * (y12 - y23)) / D;
        const y = r2.y + (k31 * (x23 - x12)) / D;
        if (!Number.isFinite(x) || !Number.isFinite(y)) return undefined;
        return { x, y, heading: 0 };
    }

    /** The heading (radians, in (-π, π]) that best explains the angles of arrival at (x, y): a circular mean. */
    public static headingAt(refs: BearingMeasurement[], x: number, y: number): number {
        let c = 0,
            s = 0;
        for (const r of refs) {
            const h = Math.atan2(r.y - y, r.x - x) - r.angle;
            const w = 1 / (r.sigma * r.sigma);
            c += w * Math.cos(h);
            s += w * Math.sin(h);
        }
        return wrap(Math.atan2(s, c));
    }

    /**
     * Weighted nonlinear least squares on the wrapped angle residuals, from `initial`. With
     * `estimateHeading` false the heading stays fixed and only (x, y) move.
     *
     * The options `radius` (metres) and `headingRadius` (radians) make it a trust region: the
     * pose never moves further than that from `initial` in x and y (heading). Without them it
     * is unbounded, and where no pose explains the bearings (a reversed one) it can descend a
     * long way: bound it around a direct solution. With `lines` the residuals compare bearing
     * lines (angles modulo π), as ToTal does, instead of rays.
     */
    public static refine(
        refs: BearingMeasurement[],
        initial: Pose2D,
        estimateHeading: boolean,
        options: { maxIterations?: number; tolerance?: number; radius?: number; headingRadius?: number; lines?: boolean } = {},
    ): Pose2D {
        const n = refs.length;
        const fold = options.lines ? wrapLine : wrap;
        const residuals = (p: readonly number[], out: number[]) => {
            const heading = estimateHeading ? p[2] : initial.heading;
            for (let i = 0; i < n; i++) {
                const r = refs[i];
                out[i] = fold(Math.atan2(r.y - p[1], r.x - p[0]) - heading - r.angle) / r.sigma;
            }
        };
        const jacobian = (p: readonly number[], J: DenseMatrix) => {
            for (let i = 0; i < n; i++) {
                const r = refs[i];
                const dx = r.x - p[0],
                    dy = r.y - p[1];
                const d2 = Math.max(dx * dx + dy * dy, 1e-18);
                J.set(i, 0, dy / d2 / r.sigma).set(i, 1, -dx / d2 / r.sigma);
                if (estimateHeading) J.set(i, 2, -1 / r.sigma);
            }
        };
        const x0 = estimateHeading ? [initial.x, initial.y, initial.heading] : [initial.x, initial.y];
        const r = options.radius ?? Infinity;
        const rh = options.headingRadius ?? Infinity;
        const spans = estimateHeading ? [r, r, rh] : [r, r];
        const result = new LevenbergMarquardt({
            maxIterations: options.maxIterations ?? 100,
            tolerance: options.tolerance ?? 1e-12,
            lower: spans.every((v) => v === Infinity) ? undefined : x0.map((v, i) => v - spans[i]),
            upper: spans.every((v) => v === Infinity) ? undefined : x0.map((v, i) => v + spans[i]),
        }).minimize(n, residuals, x0, jacobian);
        const [x, y] = result.x;
        return { x, y, heading: wrap(estimateHeading ? result.x[2] : initial.heading) };
    }

    /** The wrapped angle residuals (radians, in (-π, π]) of a pose: measured bearing minus the one the pose predicts. */
    public static residuals(refs: BearingMeasurement[], pose: Pose2D): number[] {
        return refs.map((r) => wrap(r.angle - (Math.atan2(r.y - pose.y, r.x - pose.x) - pose.heading)));
    }

    /**
     * The position's standard error at a pose (metres): sqrt(Cₓₓ + C_yy) of the covariance
     * (JᵀWJ)⁻¹ of (x, y[, heading]) that the angle accuracies σᵢ give through the geometry
     * (the Cramér-Rao bound). Infinity where the geometry does not fix the position (the
     * object on the circle through three references, parallel bearings).
     */
    public static positionError(refs: BearingMeasurement[], pose: Pose2D, estimateHeading: boolean): number {
        const k = estimateHeading ? 3 : 2;
        const F = new DenseMatrix(k, k);
        for (const r of refs) {
            const dx = r.x - pose.x,
                dy = r.y - pose.y;
            const d2 = dx * dx + dy * dy;
            if (!(d2 > 0)) return Infinity;
            const row = estimateHeading ? [dy / d2, -dx / d2, -1] : [dy / d2, -dx / d2];
            const w = 1 / (r.sigma * r.sigma);
            for (let i = 0; i < k; i++) for (let j = 0; j < k; j++) F.set(i, j, F.get(i, j) + w * row[i] * row[j]);
        }
        const C = F.inverse();
        const v = C ? C.get(0, 0) + C.get(1, 1) : NaN;
        return v > 0 && Number.isFinite(v) ? Math.sqrt(v) : Infinity;
    }

    /** RMS of the wrapped angle residuals (radians) of a pose; with `lines`, of bearing lines (angles modulo π). */
    public static rms(refs: BearingMeasurement[], pose: Pose2D, lines = false): number {
        const fold = lines ? wrapLine : wrap;
        let s = 0;
        for (const r of refs) s += fold(Math.atan2(r.y - pose.y, r.x - pose.x) - pose.heading - r.angle) ** 2;
        return Math.sqrt(s / refs.length);
    }
}

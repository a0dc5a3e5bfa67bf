/**
 * Upstream OpenHPS 1.x's distance functions of two points given as number arrays: the feature
 * distances of fingerprinting (`new FingerprintingNode({ distance: CHEBYSHEV })` takes any of
 * them) and the great-circle distance of two [longitude, latitude] points.
 *
 * Both points must have the same length (an InvalidValueError names both otherwise), and every
 * entry must be a finite number.
 *
 * @module compat/distance
 */
import { EARTH_MEAN_RADIUS } from '../data/position/GeographicalPosition';
import { InvalidValueError } from '../utils/errors';

/** A distance of two points of the same dimension. */
export type DistanceFn = (pointA: number[], pointB: number[]) => number;

/** The two points as arrays of finite numbers of one length, or an InvalidValueError naming what is wrong. */
function check(what: string, a: number[], b: number[], length?: number): void {
    if (!Array.isArray(a) || !Array.isArray(b)) throw new InvalidValueError(`${what} needs two arrays of numbers`);
    if (a.length !== b.length) throw new InvalidValueError(`${what}: the points have ${a.length} and ${b.length} coordinates`);
    if (length !== undefined && a.length !== length)
        throw new InvalidValueError(`${what} needs [longitude, latitude] points, got ${a.length} coordinates`);
    for (let i = 0; i < a.length; i++) {
        if (!Number.isFinite(a[i]) || !Number.isFinite(b[i]))
            throw new InvalidValueError(`${what}: coordinate ${i} is not a finite number`);
    }
}

const RAD = Math.PI / 180;

/**
 * Great-circle distance in metres of two [longitude, latitude] points in degrees, on the mean
 * Earth sphere (radius 6,371,008.8 m), as `GeographicalPosition.distanceTo` gives it.
 *
 * @example
 * ```ts
 * HAVERSINE([4.3517, 50.8503], [4.4025, 51.2194]); // Brussels to Antwerp: about 41 km
 * ```
 */
export function HAVERSINE(pointA: number[], pointB: number[]): number {
    check('HAVERSINE', pointA, pointB, 2);
    const dLat = (pointB[1] - pointA[1]) * RAD;
    const dLon = (pointB[0] - pointA[0]) * RAD;
    const h = Math.sin(dLat / 2) ** 2 + Math.cos(pointA[1] * RAD) * Math.cos(pointB[1] * RAD) * Math.sin(dLon / 2) ** 2;
    return 2 * EARTH_MEAN_RADIUS * Math.asin(Math.min(1, Math.sqrt(h)));
}

/**
 * Euclidean distance: the square root of the summed squared differences.
 *
 * @example
 * ```ts
 * EUCLIDEAN([0, 0], [3, 4]); // 5
 * ```
 */
export function EUCLIDEAN(pointA: number[], pointB: number[]): number {
    check('EUCLIDEAN', pointA, pointB);
    let s = 0;
    for (let i = 0; i < pointA.length; i++) s += (pointA[i] - pointB[i]) ** 2;
    return Math.sqrt(s);
}

/**
 * Manhattan (city block) distance: the summed absolute differences.
 *
 * @example
 * ```ts
 * MANHATTAN([0, 0], [3, -4]); // 7
 * ```
 */
export function MANHATTAN(pointA: number[], pointB: number[]): number {
    check('MANHATTAN', pointA, pointB);
    let s = 0;
    for (let i = 0; i < pointA.length; i++) s += Math.abs(pointA[i] - pointB[i]);
    return s;
}

/**
 * Chebyshev distance: the largest absolute difference.
 *
 * @example
 * ```ts
 * CHEBYSHEV([0, 0], [3, -4]); // 4
 * ```
 */
export function CHEBYSHEV(pointA: number[], pointB: number[]): number {
    check('CHEBYSHEV', pointA, pointB);
    let m = 0;
    for (let i = 0; i < pointA.length; i++) m = Math.max(m, Math.abs(pointA[i] - pointB[i]));
    return m;
}

/**
 * Canberra distance: the sum of |a - b| / (|a| + |b|); a coordinate that is 0 in both points adds
 * nothing (upstream's function gave NaN there).
 *
 * @example
 * ```ts
 * CANBERRA([1, 0], [3, 0]); // 0.5
 * ```
 */
export function CANBERRA(pointA: number[], pointB: number[]): number {
    check('CANBERRA', pointA, pointB);
    let s = 0;
    for (let i = 0; i < pointA.length; i++) {
        const d = Math.abs(pointA[i]) + Math.abs(pointB[i]);
        if (d > 0) s += Math.abs(pointA[i] - pointB[i]) / d;
    }
    return s;
}

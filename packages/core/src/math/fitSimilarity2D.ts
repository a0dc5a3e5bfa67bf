/** A 2D similarity transform: target = scale * R(rotation) * source + (tx, ty). */
export interface Similarity2D {
    /** Rotation in radians, counter-clockwise. */
    rotation: number;
    scale: number;
    tx: number;
    ty: number;
    /** Root mean square residual of the fit, in target units. */
    rms: number;
}

/**
 * Least-squares 2D similarity (rotation, uniform scale, translation) mapping `source` points
 * onto `target` points (Umeyama's closed form). Needs at least two distinct points.
 *
 * @example
 * ```ts
 * const t = fitSimilarity2D([{ x: 0, y: 0 }, { x: 1, y: 0 }], [{ x: 5, y: 5 }, { x: 5, y: 7 }]);
 * // t.rotation = pi/2, t.scale = 2, (t.tx, t.ty) = (5, 5)
 * ```
 */
export function fitSimilarity2D(source: { x: number; y: number }[], target: { x: number; y: number }[]): Similarity2D {
    const n = Math.min(source.length, target.length);
    if (n < 2) throw new RangeError(`fitSimilarity2D needs at least 2 point pairs (got ${n})`);
    let sx = 0,
        sy = 0,
        tx = 0,
        ty = 0;
    for (let i = 0; i < n; i++) {
        sx += source[i].x;
        sy += source[i].y;
        tx += target[i].x;
        ty += target[i].y;
    }
    sx /= n;
    sy /= n;
    tx /= n;
    ty /= n;
    let a = 0,
        b = 0,
        ss = 0;
    for (let i = 0; i < n; i++) {
        const x = source[i].x - sx,
            y = source[i].y - sy;
        const u = target[i].x - tx,
            v = target[i].y - ty;
        a += x * u + y * v;
        b += x * v - y * u;
        ss += x * x + y * y;
    }
    if (ss === 0) throw new RangeError('fitSimilarity2D needs at least 2 distinct source points');
    const rotation = Math.atan2(b, a);
    const scale = Math.hypot(a, b) / ss;
    const c = Math.cos(rotation) * scale,
        s = Math.sin(rotation) * scale;
    const ox = tx - (c * sx - s * sy);
    const oy = ty - (s * sx + c * sy);
    let err = 0;
    for (let i = 0; i < n; i++) {
        const px = c * source[i].x - s * source[i].y + ox;
        const py = s * source[i].x + c * source[i].y + oy;
        err += (px - target[i].x) ** 2 + (py - target[i].y) ** 2;
    }
    return { rotation, scale, tx: ox, ty: oy, rms: Math.sqrt(err / n) };
}

/**
 * A test problem for the solvers' specs, with its optimum found without them (no solver involved).
 *
 * Three unit spheres centred in the plane z = 0 (anchors at one ceiling height), solved in 3D:
 * the residuals hardly depend on z near z = 0 (∂rᵢ/∂z = z / dᵢ), so diag(JᵀJ) has an almost zero z
 * entry while the cost still curves in z (by Σ rᵢ / dᵢ, a term Gauss-Newton leaves out).
 */
export const CEILING = [
    [0, 0, 0],
    [10, 0, 0],
    [0, 10, 0],
];
export const ceiling = (p: readonly number[], out: number[]): void =>
    CEILING.forEach((a, i) => (out[i] = Math.hypot(p[0] - a[0], p[1] - a[1], p[2] - a[2]) - 1));
export const ceilingCost = (p: readonly number[]): number => {
    const r = [0, 0, 0];
    ceiling(p, r);
    return 0.5 * (r[0] ** 2 + r[1] ** 2 + r[2] ** 2);
};

/**
 * The minimum of the ceiling problem by brute force, independent of the solver: a grid of step
 * 0.5 m over x, y in [-2, 12] and z in [0, 5] (the cost is even in z), then grids of 21³ points
 * around the best point with a fifth of the step, down to a step below 1e-8 m.
 */
export function ceilingOptimumByScan(): { p: number[]; cost: number } {
    let best = [0, 0, 0];
    let bestCost = Infinity;
    const visit = (p: number[]) => {
        const c = ceilingCost(p);
        if (c < bestCost) [best, bestCost] = [p, c];
    };
    for (let i = 0; i <= 28; i++) for (let j = 0; j <= 28; j++) for (let k = 0; k <= 10; k++) visit([-2 + 0.5 * i, -2 + 0.5 * j, 0.5 * k]);
    for (let step = 0.1; step > 1e-9; step /= 5) {
        const c = best;
        for (let i = -10; i <= 10; i++)
            for (let j = -10; j <= 10; j++)
                for (let k = -10; k <= 10; k++) visit([c[0] + i * step, c[1] + j * step, Math.abs(c[2] + k * step)]);
    }
    return { p: best, cost: bestCost };
}

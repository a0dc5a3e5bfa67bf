import * as THREE from 'three';
import { Quaternion } from './Quaternion';

/**
 * The weighted average of unit quaternions (Markley et al., 2007): the eigenvector of the
 * largest eigenvalue of M = sum(w_i q_i q_i^T). Unlike a component-wise mean it respects that
 * q and -q are the same rotation and stays a unit quaternion. Weights need not be normalised.
 *
 * @example
 * ```ts
 * averageQuaternions([a, b], [1, 3]); // closer to b
 * ```
 */
export function averageQuaternions(quaternions: THREE.Quaternion[], weights?: number[]): Quaternion {
    if (quaternions.length === 0) return new Quaternion();
    if (quaternions.length === 1) return new Quaternion().copy(quaternions[0]).normalize();
    const m = [
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
        [0, 0, 0, 0],
    ];
    for (let k = 0; k < quaternions.length; k++) {
        const q = quaternions[k];
        const w = weights ? weights[k] : 1;
        const v = [q.x, q.y, q.z, q.w];
        const n = Math.hypot(v[0], v[1], v[2], v[3]) || 1;
        for (let i = 0; i < 4; i++) for (let j = 0; j < 4; j++) m[i][j] += (w * v[i] * v[j]) / (n * n);
    }
    const { vectors, values } = jacobiEigen(m);
    let best = 0;
    for (let i = 1; i < 4; i++) if (values[i] > values[best]) best = i;
    const e = [vectors[0][best], vectors[1][best], vectors[2][best], vectors[3][best]];
    // keep the sign of the (weighted) first quaternion for a stable result
    const ref = quaternions[0];
    if (e[0] * ref.x + e[1] * ref.y + e[2] * ref.z + e[3] * ref.w < 0) for (let i = 0; i < 4; i++) e[i] = -e[i];
    return new Quaternion(e[0], e[1], e[2], e[3]).normalize();
}

/** Eigen-decomposition of a small symmetric matrix by cyclic Jacobi rotations. */
export function jacobiEigen(input: number[][]): { values: number[]; vectors: number[][] } {
    const n = input.length;
    const a = input.map((r) => r.slice());
    const v = Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j): number => (i === j ? 1 : 0)));
    for (let sweep = 0; sweep < 100; sweep++) {
        let off = 0;
        for (let p = 0; p < n; p++) for (let q = p + 1; q < n; q++) off += a[p][q] * a[p][q];
        if (off < 1e-30) break;
        for (let p = 0; p < n; p++) {
            for (let q = p + 1; q < n; q++) {
                if (Math.abs(a[p][q]) < 1e-300) continue;
                const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
                const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
                const c = 1 / Math.sqrt(t * t + 1);
                const s = t * c;
                for (let k = 0; k < n; k++) {
                    const akp = a[k][p],
                        akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (let k = 0; k < n; k++) {
                    const apk = a[p][k],
                        aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for (let k = 0; k < n; k++) {
                    const vkp = v[k][p],
                        vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
        }
    }
    return { values: a.map((r, i) => r[i]), vectors: v };
}

import * as THREE from 'three';
import { Quaternion } from './Quaternion';
import { jacobiEigenInPlace } from './jacobiEigen';

/**
 * The weighted average of unit quaternions (Markley et al., 2007): the eigenvector of the
 * largest eigenvalue of M = sum(w_i q_i q_i^T). Unlike a component-wise mean it respects that
 * q and -q are the same rotation and stays a unit quaternion. Weights need not be normalised.
 * The result has the sign of the first quaternion (of the first one not orthogonal to the mean).
 * Without a positive weight (all 0) it is the identity.
 *
 * @example
 * ```ts
 * averageQuaternions([a, b], [1, 3]); // closer to b
 * ```
 */
export function averageQuaternions(quaternions: THREE.Quaternion[], weights?: number[]): Quaternion {
    if (quaternions.length === 0) return new Quaternion();
    if (quaternions.length === 1) return new Quaternion().copy(quaternions[0]).normalize();
    const m = new Float64Array(16);
    for (let k = 0; k < quaternions.length; k++) {
        const q = quaternions[k];
        const w = weights ? weights[k] : 1;
        const v = [q.x, q.y, q.z, q.w];
        const n = Math.hypot(v[0], v[1], v[2], v[3]) || 1;
        for (let i = 0; i < 4; i++) for (let j = 0; j < 4; j++) m[i * 4 + j] += (w * v[i] * v[j]) / (n * n);
    }
    const vectors = jacobiEigenInPlace(m, 4);
    let best = 0;
    for (let i = 1; i < 4; i++) if (m[i * 5] > m[best * 5]) best = i;
    // no weight (all 0): the identity, as for no quaternion. Otherwise e'Me = sum(w (q.e)^2 / |q|^2) > 0, so
    // some quaternion is not orthogonal to the mean
    if (!(m[best * 5] > 0)) return new Quaternion();
    const e = [vectors[best], vectors[4 + best], vectors[8 + best], vectors[12 + best]];
    // keep the sign of the first quaternion that is not orthogonal to the mean (one of weight 0 may be)
    for (const ref of quaternions) {
        const dot = e[0] * ref.x + e[1] * ref.y + e[2] * ref.z + e[3] * ref.w;
        if (dot < 0) for (let i = 0; i < 4; i++) e[i] = -e[i];
        if (dot !== 0) break;
    }
    return new Quaternion(e[0], e[1], e[2], e[3]).normalize();
}

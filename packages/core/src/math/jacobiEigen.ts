/**
 * Eigen decomposition of a symmetric `n`×`n` matrix by cyclic Jacobi rotations, in place: the one
 * Jacobi solver of core (used by `DenseMatrix.symmetricEigen` and `averageQuaternions`).
 *
 * @param a the matrix, row-major (`a[i * n + j]`), symmetric; on return its diagonal holds the
 *          eigenvalues (in no particular order)
 * @param n the size
 * @returns the eigenvectors, row-major: column `i` belongs to the eigenvalue `a[i * n + i]`
 * @internal
 */
export function jacobiEigenInPlace(a: Float64Array, n: number): Float64Array {
    const v = new Float64Array(n * n);
    for (let i = 0; i < n; i++) v[i * n + i] = 1;
    for (let sweep = 0; sweep < 100; sweep++) {
        // stop when the off-diagonal part is negligible next to the diagonal (relative, so that a
        // matrix of tiny entries is not taken as diagonal already)
        let off = 0;
        let diag = 0;
        for (let i = 0; i < n; i++) {
            diag += a[i * n + i] ** 2;
            for (let j = i + 1; j < n; j++) off += a[i * n + j] ** 2;
        }
        if (off <= 1e-30 * diag) break;
        for (let p = 0; p < n; p++) {
            for (let q = p + 1; q < n; q++) {
                const apq = a[p * n + q];
                if (Math.abs(apq) < 1e-300) continue;
                const theta = (a[q * n + q] - a[p * n + p]) / (2 * apq);
                const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
                const c = 1 / Math.sqrt(t * t + 1);
                const s = t * c;
                for (let k = 0; k < n; k++) {
                    const akp = a[k * n + p],
                        akq = a[k * n + q];
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for (let k = 0; k < n; k++) {
                    const apk = a[p * n + k],
                        aqk = a[q * n + k];
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
                for (let k = 0; k < n; k++) {
                    const vkp = v[k * n + p],
                        vkq = v[k * n + q];
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    return v;
}

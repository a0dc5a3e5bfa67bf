import { jacobiEigenInPlace } from '../jacobiEigen';

/**
 * A small dense matrix of doubles (row-major), with what positioning solvers need: products,
 * a linear solve (LU with partial pivoting), least squares (Householder QR with column
 * pivoting, which also reports the numerical rank), and the eigen decomposition of symmetric
 * matrices (cyclic Jacobi). Meant for systems of a few to a few hundred unknowns; it is not a
 * replacement for a BLAS.
 *
 * Methods that return a matrix return a new one unless they say otherwise (`set`, `fill`).
 *
 * @example
 * ```ts
 * const A = DenseMatrix.fromArray([[2, 1], [1, 3]]);
 * A.solve([3, 5]);                         // [0.8, 1.4]
 * DenseMatrix.fromArray([[1, 0], [0, 1], [1, 1]]).leastSquares([1, 2, 3.3]).x; // ~[1.1, 2.1]
 * A.symmetricEigen().values;               // ascending eigenvalues
 * ```
 */
export class DenseMatrix {
    /** Number of rows. */
    public readonly rows: number;
    /** Number of columns. */
    public readonly cols: number;
    /** The entries, row after row. */
    public readonly data: Float64Array;

    constructor(rows: number, cols: number, data?: ArrayLike<number>) {
        if (!Number.isInteger(rows) || !Number.isInteger(cols) || rows < 0 || cols < 0) {
            throw new RangeError(`Invalid matrix size ${rows}x${cols}`);
        }
        this.rows = rows;
        this.cols = cols;
        if (data !== undefined) {
            if (data.length !== rows * cols) throw new RangeError(`Expected ${rows * cols} entries, got ${data.length}`);
            this.data = Float64Array.from(data);
        } else {
            this.data = new Float64Array(rows * cols);
        }
    }

    /** A rows x cols matrix of zeros. */
    public static zeros(rows: number, cols: number): DenseMatrix {
        return new DenseMatrix(rows, cols);
    }

    /** The n x n identity. */
    public static identity(n: number): DenseMatrix {
        const m = new DenseMatrix(n, n);
        for (let i = 0; i < n; i++) m.data[i * n + i] = 1;
        return m;
    }

    /** A matrix from an array of rows (all of the same length). */
    public static fromArray(rows: number[][]): DenseMatrix {
        const r = rows.length;
        const c = r === 0 ? 0 : rows[0].length;
        const m = new DenseMatrix(r, c);
        for (let i = 0; i < r; i++) {
            if (rows[i].length !== c) throw new RangeError(`Row ${i} has ${rows[i].length} entries, expected ${c}`);
            for (let j = 0; j < c; j++) m.data[i * c + j] = rows[i][j];
        }
        return m;
    }

    /** A diagonal matrix. */
    public static diagonal(values: ArrayLike<number>): DenseMatrix {
        const n = values.length;
        const m = new DenseMatrix(n, n);
        for (let i = 0; i < n; i++) m.data[i * n + i] = values[i];
        return m;
    }

    /** Entry (i, j). */
    public get(i: number, j: number): number {
        return this.data[i * this.cols + j];
    }

    /** Set entry (i, j); returns this. */
    public set(i: number, j: number, value: number): this {
        this.data[i * this.cols + j] = value;
        return this;
    }

    /** Set every entry to `value`; returns this. */
    public fill(value: number): this {
        this.data.fill(value);
        return this;
    }

    /** The rows as arrays. */
    public toArray(): number[][] {
        const out: number[][] = [];
        for (let i = 0; i < this.rows; i++) out.push(Array.from(this.data.subarray(i * this.cols, (i + 1) * this.cols)));
        return out;
    }

    /** A copy. */
    public clone(): DenseMatrix {
        return new DenseMatrix(this.rows, this.cols, this.data);
    }

    /** The transpose. */
    public transpose(): DenseMatrix {
        const t = new DenseMatrix(this.cols, this.rows);
        for (let i = 0; i < this.rows; i++) for (let j = 0; j < this.cols; j++) t.data[j * this.rows + i] = this.data[i * this.cols + j];
        return t;
    }

    /** The product this * other. */
    public multiply(other: DenseMatrix): DenseMatrix {
        if (this.cols !== other.rows) throw new RangeError(`Cannot multiply ${this.rows}x${this.cols} by ${other.rows}x${other.cols}`);
        const out = new DenseMatrix(this.rows, other.cols);
        const a = this.data,
            b = other.data,
            c = out.data;
        const n = this.cols,
            m = other.cols;
        for (let i = 0; i < this.rows; i++) {
            for (let k = 0; k < n; k++) {
                const aik = a[i * n + k];
                if (aik === 0) continue;
                for (let j = 0; j < m; j++) c[i * m + j] += aik * b[k * m + j];
            }
        }
        return out;
    }

    /** The product this * v. */
    public multiplyVector(v: ArrayLike<number>): number[] {
        if (v.length !== this.cols) throw new RangeError(`Vector of length ${v.length} does not match ${this.cols} columns`);
        const out = new Array<number>(this.rows).fill(0);
        for (let i = 0; i < this.rows; i++) {
            let s = 0;
            for (let j = 0; j < this.cols; j++) s += this.data[i * this.cols + j] * v[j];
            out[i] = s;
        }
        return out;
    }

    /** The product transpose(this) * v, without forming the transpose. */
    public transposeMultiplyVector(v: ArrayLike<number>): number[] {
        if (v.length !== this.rows) throw new RangeError(`Vector of length ${v.length} does not match ${this.rows} rows`);
        const out = new Array<number>(this.cols).fill(0);
        for (let i = 0; i < this.rows; i++) {
            const vi = v[i];
            if (vi === 0) continue;
            for (let j = 0; j < this.cols; j++) out[j] += this.data[i * this.cols + j] * vi;
        }
        return out;
    }

    /** The Gram matrix transpose(this) * this (symmetric, cols x cols). */
    public gram(): DenseMatrix {
        const n = this.cols;
        const g = new DenseMatrix(n, n);
        for (let r = 0; r < this.rows; r++) {
            const off = r * n;
            for (let i = 0; i < n; i++) {
                const x = this.data[off + i];
                if (x === 0) continue;
                for (let j = i; j < n; j++) g.data[i * n + j] += x * this.data[off + j];
            }
        }
        for (let i = 0; i < n; i++) for (let j = 0; j < i; j++) g.data[i * n + j] = g.data[j * n + i];
        return g;
    }

    /** Entry-wise sum. */
    public add(other: DenseMatrix): DenseMatrix {
        if (this.rows !== other.rows || this.cols !== other.cols) throw new RangeError('Matrix sizes differ');
        const out = this.clone();
        for (let i = 0; i < out.data.length; i++) out.data[i] += other.data[i];
        return out;
    }

    /** Every entry multiplied by `s`. */
    public scale(s: number): DenseMatrix {
        const out = this.clone();
        for (let i = 0; i < out.data.length; i++) out.data[i] *= s;
        return out;
    }

    /** Frobenius norm. */
    public norm(): number {
        let s = 0;
        for (let i = 0; i < this.data.length; i++) s += this.data[i] * this.data[i];
        return Math.sqrt(s);
    }

    /**
     * Solve this * x = b for a square matrix (LU with partial pivoting).
     * @returns x, or undefined when the matrix is singular to working precision
     */
    public solve(b: ArrayLike<number>): number[] | undefined {
        const n = this.rows;
        if (n !== this.cols) throw new RangeError('solve() needs a square matrix; use leastSquares()');
        if (b.length !== n) throw new RangeError(`Right-hand side of length ${b.length}, expected ${n}`);
        const a = Float64Array.from(this.data);
        const x = Array.from(b);
        const scale = this.norm() || 1;
        for (let k = 0; k < n; k++) {
            let p = k;
            let max = Math.abs(a[k * n + k]);
            for (let i = k + 1; i < n; i++) {
                const v = Math.abs(a[i * n + k]);
                if (v > max) {
                    max = v;
                    p = i;
                }
            }
            if (!(max > 1e-14 * scale)) return undefined;
            if (p !== k) {
                for (let j = 0; j < n; j++) {
                    const t = a[k * n + j];
                    a[k * n + j] = a[p * n + j];
                    a[p * n + j] = t;
                }
                const t = x[k];
                x[k] = x[p];
                x[p] = t;
            }
            const pivot = a[k * n + k];
            for (let i = k + 1; i < n; i++) {
                const f = a[i * n + k] / pivot;
                if (f === 0) continue;
                for (let j = k; j < n; j++) a[i * n + j] -= f * a[k * n + j];
                x[i] -= f * x[k];
            }
        }
        for (let i = n - 1; i >= 0; i--) {
            let s = x[i];
            for (let j = i + 1; j < n; j++) s -= a[i * n + j] * x[j];
            x[i] = s / a[i * n + i];
        }
        for (const v of x) if (!Number.isFinite(v)) return undefined;
        return x;
    }

    /**
     * The Cholesky factor L (lower triangular, L * transpose(L) = this) of a symmetric positive
     * definite matrix. Only the lower triangle is read.
     * @returns L, or undefined when the matrix is not positive definite (a pivot <= 0 or not finite)
     *
     * @example
     * ```ts
     * DenseMatrix.fromArray([[4, 2], [2, 3]]).cholesky()!.toArray(); // [[2, 0], [1, 1.4142...]]
     * DenseMatrix.fromArray([[1, 2], [2, 1]]).cholesky();            // undefined (indefinite)
     * ```
     */
    public cholesky(): DenseMatrix | undefined {
        const n = this.rows;
        if (n !== this.cols) throw new RangeError('cholesky() needs a square matrix');
        const a = this.data;
        const L = new DenseMatrix(n, n);
        const l = L.data;
        for (let j = 0; j < n; j++) {
            let d = a[j * n + j];
            for (let k = 0; k < j; k++) d -= l[j * n + k] * l[j * n + k];
            if (!(d > 0) || !Number.isFinite(d)) return undefined;
            const ljj = Math.sqrt(d);
            l[j * n + j] = ljj;
            for (let i = j + 1; i < n; i++) {
                let s = a[i * n + j];
                for (let k = 0; k < j; k++) s -= l[i * n + k] * l[j * n + k];
                l[i * n + j] = s / ljj;
            }
        }
        return L;
    }

    /**
     * Solve (L * transpose(L)) x = b, with `this` the Cholesky factor L from {@link cholesky}.
     *
     * @example
     * ```ts
     * const L = DenseMatrix.fromArray([[4, 2], [2, 3]]).cholesky()!;
     * L.choleskySolve([6, 5]); // [1, 1]
     * ```
     */
    public choleskySolve(b: ArrayLike<number>): number[] {
        const n = this.rows;
        if (b.length !== n) throw new RangeError(`Right-hand side of length ${b.length}, expected ${n}`);
        const l = this.data;
        const y = Array.from(b);
        for (let i = 0; i < n; i++) {
            let s = y[i];
            for (let k = 0; k < i; k++) s -= l[i * n + k] * y[k];
            y[i] = s / l[i * n + i];
        }
        for (let i = n - 1; i >= 0; i--) {
            let s = y[i];
            for (let k = i + 1; k < n; k++) s -= l[k * n + i] * y[k];
            y[i] = s / l[i * n + i];
        }
        return y;
    }

    /** The inverse of a square matrix, or undefined when it is singular. */
    public inverse(): DenseMatrix | undefined {
        const n = this.rows;
        if (n !== this.cols) throw new RangeError('inverse() needs a square matrix');
        const out = new DenseMatrix(n, n);
        for (let j = 0; j < n; j++) {
            const e = new Array<number>(n).fill(0);
            e[j] = 1;
            const col = this.solve(e);
            if (!col) return undefined;
            for (let i = 0; i < n; i++) out.data[i * n + j] = col[i];
        }
        return out;
    }

    /**
     * The least-squares solution of this * x ~ b (Householder QR with column pivoting).
     * Columns whose remaining norm falls below `tolerance` times the largest are treated as
     * dependent: their unknowns are set to 0 (a basic solution) and the rank says so.
     * @param tolerance relative rank tolerance (default 1e-10)
     * @returns x, the numerical rank and the residual norm |this * x - b|
     */
    public leastSquares(b: ArrayLike<number>, tolerance = 1e-10): { x: number[]; rank: number; residualNorm: number } {
        const m = this.rows,
            n = this.cols;
        if (b.length !== m) throw new RangeError(`Right-hand side of length ${b.length}, expected ${m}`);
        const a = Float64Array.from(this.data);
        const y = Array.from(b);
        const perm = Array.from({ length: n }, (_, i) => i);
        const colNorm = new Array<number>(n).fill(0);
        for (let j = 0; j < n; j++) {
            let s = 0;
            for (let i = 0; i < m; i++) s += a[i * n + j] ** 2;
            colNorm[j] = s;
        }
        const steps = Math.min(m, n);
        let rank = 0;
        let first = 0;
        for (let k = 0; k < steps; k++) {
            // pivot: the remaining column with the largest norm
            let p = k;
            for (let j = k + 1; j < n; j++) if (colNorm[j] > colNorm[p]) p = j;
            if (p !== k) {
                for (let i = 0; i < m; i++) {
                    const t = a[i * n + k];
                    a[i * n + k] = a[i * n + p];
                    a[i * n + p] = t;
                }
                [colNorm[k], colNorm[p]] = [colNorm[p], colNorm[k]];
                [perm[k], perm[p]] = [perm[p], perm[k]];
            }
            let norm = 0;
            for (let i = k; i < m; i++) norm += a[i * n + k] ** 2;
            norm = Math.sqrt(norm);
            if (k === 0) first = norm;
            if (!(norm > tolerance * first) || norm === 0) break;
            rank++;
            const alpha = a[k * n + k] > 0 ? -norm : norm;
            const v = new Array<number>(m - k);
            for (let i = k; i < m; i++) v[i - k] = a[i * n + k];
            v[0] -= alpha;
            let vnorm = 0;
            for (const x of v) vnorm += x * x;
            if (vnorm > 0) {
                for (let j = k; j < n; j++) {
                    let s = 0;
                    for (let i = k; i < m; i++) s += v[i - k] * a[i * n + j];
                    const f = (2 * s) / vnorm;
                    for (let i = k; i < m; i++) a[i * n + j] -= f * v[i - k];
                }
                let s = 0;
                for (let i = k; i < m; i++) s += v[i - k] * y[i];
                const f = (2 * s) / vnorm;
                for (let i = k; i < m; i++) y[i] -= f * v[i - k];
            }
            // the norms of the remaining columns, below row k (exact: these systems are small)
            for (let j = k + 1; j < n; j++) {
                let s = 0;
                for (let i = k + 1; i < m; i++) s += a[i * n + j] ** 2;
                colNorm[j] = s;
            }
        }
        const z = new Array<number>(n).fill(0);
        for (let i = rank - 1; i >= 0; i--) {
            let s = y[i];
            for (let j = i + 1; j < rank; j++) s -= a[i * n + j] * z[j];
            z[i] = s / a[i * n + i];
        }
        const x = new Array<number>(n).fill(0);
        for (let j = 0; j < n; j++) x[perm[j]] = z[j];
        let res = 0;
        for (let i = rank; i < m; i++) res += y[i] * y[i];
        return { x, rank, residualNorm: Math.sqrt(res) };
    }

    /**
     * Eigenvalues (ascending) and eigenvectors (the columns of `vectors`) of a symmetric matrix,
     * by the cyclic Jacobi method. Only the upper triangle is read.
     */
    public symmetricEigen(): { values: number[]; vectors: DenseMatrix } {
        const n = this.rows;
        if (n !== this.cols) throw new RangeError('symmetricEigen() needs a square matrix');
        const a = new Float64Array(n * n);
        for (let i = 0; i < n; i++) for (let j = i; j < n; j++) a[i * n + j] = a[j * n + i] = this.data[i * n + j];
        const v = jacobiEigenInPlace(a, n);
        const order = Array.from({ length: n }, (_, i) => i).sort((i, j) => a[i * n + i] - a[j * n + j]);
        const vectors = new DenseMatrix(n, n);
        order.forEach((src, dst) => {
            for (let k = 0; k < n; k++) vectors.data[k * n + dst] = v[k * n + src];
        });
        return { values: order.map((i) => a[i * n + i]), vectors };
    }

    /** Singular values, descending (square roots of the eigenvalues of the Gram matrix). */
    public singularValues(): number[] {
        const g = this.rows >= this.cols ? this.gram() : this.transpose().gram();
        return g
            .symmetricEigen()
            .values.map((x) => Math.sqrt(Math.max(0, x)))
            .reverse();
    }
}

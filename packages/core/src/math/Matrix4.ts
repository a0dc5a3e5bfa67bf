import * as THREE from 'three';

/**
 * A 4x4 matrix: the three.js `Matrix4` (column-major `elements`; `set()` takes row-major values).
 * Reference spaces compose their translation, rotation, scale and perspective into one.
 */
export class Matrix4 extends THREE.Matrix4 {
    /** Create a matrix from row-major rows. */
    public static fromRows(rows: number[][]): Matrix4 {
        const m = new this();
        const r = rows;
        m.set(
            r[0][0],
            r[0][1],
            r[0][2],
            r[0][3],
            r[1][0],
            r[1][1],
            r[1][2],
            r[1][3],
            r[2][0],
            r[2][1],
            r[2][2],
            r[2][3],
            r[3][0],
            r[3][1],
            r[3][2],
            r[3][3],
        );
        return m;
    }

    /**
     * A matrix from row-major rows (`[[...], [...], [...], [...]]`), or from 16 numbers in
     * column-major order (three.js's `fromArray`).
     */
    public static fromArray(array: number[][] | ArrayLike<number>, offset = 0): Matrix4 {
        if (Array.isArray(array) && Array.isArray(array[0])) return this.fromRows(array as number[][]);
        return new this().fromArray(array as ArrayLike<number>, offset);
    }

    /** A copy of `m` with every element rounded to `decimals` decimals (default 0). */
    public static round(m: THREE.Matrix4, decimals = 0): Matrix4 {
        const f = 10 ** decimals;
        return new this().fromArray(m.elements.map((e) => Math.round(e * f) / f));
    }

    /** A rotation matrix from a quaternion. */
    public static rotationFromQuaternion(q: THREE.Quaternion): Matrix4 {
        return new this().makeRotationFromQuaternion(q);
    }

    /** Whether every element is finite. */
    public isFinite(): boolean {
        return this.elements.every((e) => Number.isFinite(e));
    }
}

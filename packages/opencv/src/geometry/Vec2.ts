import { PointLike, XY } from './XY';

/**
 * A 2D vector (the paper's `OpenCV.Vec2`, used for the blob centre computed from moments).
 * Backend-neutral, like {@link Point2}.
 */
export class Vec2 extends XY {
    /** Adds `v` to this vector and returns `this`. */
    add(v: PointLike): this {
        return this.set(this.x + v.x, this.y + v.y);
    }

    /** Subtracts `v` from this vector and returns `this`. */
    sub(v: PointLike): this {
        return this.set(this.x - v.x, this.y - v.y);
    }

    /** Multiplies both components by `s` and returns `this`. */
    multiplyScalar(s: number): this {
        return this.set(this.x * s, this.y * s);
    }

    /** Euclidean length. */
    length(): number {
        return Math.hypot(this.x, this.y);
    }
}

import { PointLike, XY } from './XY';

export type { PointLike } from './XY';

/**
 * A 2D point in pixels, backend-neutral (the paper's `OpenCV.Point2`). It can be created before any
 * OpenCV backend has loaded, e.g. while a graph is being built.
 */
export class Point2 extends XY {
    /** Copies the coordinates of `p` into this point and returns `this`. */
    copy(p: PointLike): this {
        return this.set(p.x, p.y);
    }

    /** Euclidean distance to `p`. */
    distanceTo(p: PointLike): number {
        return Math.hypot(this.x - p.x, this.y - p.y);
    }

    /** `true` when both coordinates are equal to those of `p`. */
    equals(p: PointLike): boolean {
        return this.x === p.x && this.y === p.y;
    }
}

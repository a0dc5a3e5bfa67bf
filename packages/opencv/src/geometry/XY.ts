/** Anything with an `x` and a `y`: a `Point2`, a `Vec2`, a native `cv.Point2`, `{ x, y }`. */
export interface PointLike {
    readonly x: number;
    readonly y: number;
}

/** The two coordinates that {@link Point2} and {@link Vec2} share, with `set` and `clone`. */
export abstract class XY implements PointLike {
    /**
     * @param x first coordinate (pixels: to the right)
     * @param y second coordinate (pixels: downwards)
     */
    constructor(
        public x = 0,
        public y = 0,
    ) {}

    /** Sets both coordinates and returns `this`. */
    set(x: number, y: number): this {
        this.x = x;
        this.y = y;
        return this;
    }

    /** A copy, of the same class. */
    clone(): this {
        return new (this.constructor as new (x: number, y: number) => this)(this.x, this.y);
    }
}

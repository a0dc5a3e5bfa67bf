import type { AbsolutePosition } from '../../../data/position/AbsolutePosition';
import type { RelativePositionProcessingOptions } from './RelativePositionProcessing';

/**
 * Options of a {@link MultilaterationNode}, documented like robot_localization's parameters:
 * every field with its unit and default.
 */
export interface MultilaterationOptions extends RelativePositionProcessingOptions {
    /**
     * The solver.
     * - `'nonlinear'` (default): weighted nonlinear least squares on the ranges (bounded
     *   Levenberg-Marquardt, weights 1/σ² with σ the range accuracy), initialised from the
     *   linear solution. The maximum-likelihood estimate for Gaussian range noise.
     * - `'linear'`: the direct solution of the linearised equations only: the closed form for
     *   exactly dims + 1 references (three circles in 2D, four spheres in 3D), weighted linear
     *   least squares for more. Faster, biased with noisy ranges.
     */
    method?: 'nonlinear' | 'linear';
    /**
     * Upstream OpenHPS's trilateration of exactly three references in 2D, in metres: when set,
     * such a frame is solved in closed form (the point where the three circles' radical lines
     * meet) with every range grown by this step until that point lies within the circles (at most
     * 900 steps), instead of by `method`. Other counts of references use
     * `method`. Ranges that are too short (RSSI in a small room) never meet, and growing them
     * all alike moves the point towards where they would; on the liwste2017 data set (250 scans,
     * three beacons) it gives a mean error of 90.1 cm against 87.4 cm for the nonlinear solver.
     * Unset by default; a value that is not a positive finite number is an InvalidValueError.
     */
    incrementStep?: number;
    /**
     * Dimensions of the solution: 2 (x, y on the references' plane) or 3 (x, y, z).
     * Default: 3 when any reference has an Absolute3DPosition, else 2 (Absolute2DPosition and
     * GeographicalPosition references; geographical solutions lie at the references' mean
     * altitude). References all at one height (ceiling beacons) cannot fix z: use 2.
     */
    dimensions?: 2 | 3;
    /**
     * Minimum number of usable references (count). Default 1. It takes dimensions + 1 references
     * (three in 2D, four in 3D) to fix a position; with fewer, down to this minimum, the node
     * falls back to what the ranges allow ({@link MultilaterationFallback}: one reference gives
     * its own position with its range as the accuracy; two circles give the crossing nearest to
     * the previous estimate, or the point between them) and says so in a larger accuracy and a
     * warning. Set it to dimensions + 1 to pass such frames on unchanged instead. With fewer
     * usable references than the minimum the frame passes on unchanged with a warning.
     */
    minReferences?: number;
    /** Use at most this many references, the nearest (smallest ranges) first (count). Default Infinity (all). */
    maxReferences?: number;
    /** Maximum Levenberg-Marquardt iterations (count). Default 100. */
    maxIterations?: number;
    /** Relative convergence tolerance of Levenberg-Marquardt (dimensionless). Default 1e-12. */
    tolerance?: number;
    /**
     * Ranges above this are ignored, in metres. Default Infinity. RSSI ranges grow unreliable
     * with distance; a limit keeps the far ones out.
     */
    maxRange?: number;
    /**
     * Outlier rejection threshold in standard deviations: after a solve, the reference with the
     * largest normalised residual |(|p - pᵢ| - rᵢ) / σᵢ| above this is dropped and the solve
     * repeated, while more than the minimum number of references remain. Default Infinity
     * (no rejection), as robot_localization's rejection thresholds.
     */
    outlierThreshold?: number;
    /**
     * Geometry rejection threshold (dimensionless): the ratio of the smallest to the largest
     * singular value of the centred reference coordinates. Below it the references are taken as
     * colinear (2D) or coplanar (3D), and the frame is handled as {@link degenerate} says (by default
     * the references' weighted centroid), with a warning. Default 0.01.
     */
    degeneracyThreshold?: number;
    /**
     * What a frame whose references do not fix a position gets (colinear or coplanar references,
     * see {@link degeneracyThreshold}, or no finite solution): `'centroid'` (default), the
     * weighted centroid of its references (weights 1/d², d the range, at least 0.1 m) with an
     * accuracy that covers what the ranges leave open (the weighted RMS distance from the
     * centroid to the circles or spheres of the ranges, combined with the ranges' mean
     * accuracy), so every frame with a range gets a position with an honest accuracy; or
     * `'unchanged'`: the frame passes on unchanged. Both with a warning.
     */
    degenerate?: 'centroid' | 'unchanged';
    /**
     * The search box, as its two opposite corners (any absolute positions of the references'
     * kind). The solution never leaves it. Default: the references' bounding box grown by the
     * largest range used.
     */
    bounds?: [AbsolutePosition, AbsolutePosition];
}

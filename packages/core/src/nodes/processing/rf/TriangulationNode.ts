import { AngleUnit, LengthUnit } from '../../../units';
import { DataFrame } from '../../../data/DataFrame';
import { DataObject } from '../../../data/object/DataObject';
import { AbsolutePosition } from '../../../data/position/AbsolutePosition';
import { RelativeAngle } from '../../../data/position/RelativeAngle';
import { Orientation } from '../../../data/values/Orientation';
import { RelativePositionProcessing, RelativePositionProcessingOptions } from './RelativePositionProcessing';
import { LocalCoordinateFrame } from './LocalCoordinateFrame';
import { BearingMeasurement, Pose2D, Triangulation } from './Triangulation';

/** Options of a {@link TriangulationNode}, each with its unit and default. */
export interface TriangulationOptions extends RelativePositionProcessingOptions {
    /**
     * Estimate the heading as well when there are three or more references. Default true.
     * With false (or with only two references) the object's current orientation is used as the
     * known heading; an object without an orientation then cannot be positioned.
     */
    estimateHeading?: boolean;
    /**
     * The solver. `'nonlinear'` (default): the direct solution (ToTal, or the bearing-line
     * intersection) refined by Levenberg-Marquardt on the angle residuals over all references,
     * weighted by 1/σ² of the angle accuracies. `'linear'`: the direct solution only (ToTal on
     * the first three references; least-squares intersection of the bearing lines with a known heading).
     */
    method?: 'nonlinear' | 'linear';
    /** Minimum number of usable references (count). Default and lower limit 2 (known heading) or 3 (heading estimated). */
    minReferences?: number;
    /** Maximum Levenberg-Marquardt iterations (count). Default 100. */
    maxIterations?: number;
    /** Relative convergence tolerance (dimensionless). Default 1e-12. */
    tolerance?: number;
    /**
     * Trust region of the refinement, in metres: Levenberg-Marquardt never moves the position
     * further than this from the direct solution (in x and in y). Default: half the distance
     * from the direct solution to the nearest reference, so the refinement never reaches a
     * reference (where the bearing to it is undefined and any residual of it vanishes).
     */
    trustRadius?: number;
    /**
     * A bearing whose residual at the solution exceeds this, in radians, is one that no
     * position near the direct solution explains (a reversed bearing, a reflection): noise does
     * not do that. While more than the minimum number of references remain, the worst such
     * bearing is ignored and the solve repeated. Default π/4 (45 degrees).
     */
    inconsistencyThreshold?: number;
    /**
     * What to do when a contradiction remains with the minimum number of references (three
     * bearings, one of them reversed), always with a warning:
     * - `'accuracy'` (default): set the direct solution with an accuracy that says the bearings
     *   contradict each other: the RMS residual (at least one radian) times the mean distance
     *   to the references, so at least that distance;
     * - `'unchanged'`: pass the frame on unchanged (a flagged failure).
     */
    onInconsistent?: 'accuracy' | 'unchanged';
}

/**
 * Triangulation from angles of arrival: positions an object (default the frame's source) from
 * its {@link RelativeAngle}s to reference objects with known positions. An angle of arrival is
 * measured counter-clockwise from the object's heading, in the XY plane (east-north for
 * geographical references).
 *
 * - Known heading (the object has an orientation, and `estimateHeading` is false or there are
 *   only two references): the bearing lines heading + angle through the references are
 *   intersected (least squares for more than two); two references suffice.
 * - Three or more references: the ToTal algorithm gives position and heading without prior
 *   knowledge; with more than three, Levenberg-Marquardt over (x, y, heading) refines it.
 *
 * Sets the position (the references' kind; cartesian results lie at the references' mean z)
 * and the orientation (the estimated yaw; pitch and roll of the previous orientation are kept).
 * Its accuracy is the RMS angle residual (at least the angle accuracy scale) times the mean
 * distance to the references, or, when larger, the position's standard error that the angle
 * accuracies give through the geometry ({@link Triangulation.positionError}, which grows without
 * bound near the circle through three references), scaled up when the residuals show more
 * noise than the accuracies claim.
 *
 * **Contradictory bearings** (one reversed by 180 degrees, a reflection) fit no position: the
 * refinement is a trust region around the direct solution (`trustRadius`), so it cannot walk
 * off towards infinity or onto a reference, and a bearing left with a residual above
 * `inconsistencyThreshold` is ignored while enough others remain. With only the minimum left,
 * the node warns and reports the direct solution with an accuracy of at least the distance to
 * the references (`onInconsistent: 'accuracy'`), or passes the frame on unchanged
 * (`'unchanged'`): never a confident wrong position.
 *
 * Bad input (NaN angles, unknown references, too few references, no heading where one is
 * needed, a degenerate geometry such as parallel bearings or the object on the circle through
 * three references): the frame is passed on unchanged, with one warning per cause.
 *
 * @example
 * ```ts
 * const robot = new DataObject('robot');
 * robot.addRelativePosition(new RelativeAngle('beacon-1', 45, AngleUnit.DEGREE));
 * robot.addRelativePosition(new RelativeAngle('beacon-2', 160, AngleUnit.DEGREE));
 * robot.addRelativePosition(new RelativeAngle('beacon-3', -90, AngleUnit.DEGREE));
 * await ModelBuilder.create().from().via(new TriangulationNode()).to().build()
 *   .then((model) => model.push(new DataFrame(robot)));
 * // robot.getPosition() and its orientation (yaw) are now set
 * ```
 */
export class TriangulationNode<In extends DataFrame = DataFrame> extends RelativePositionProcessing<RelativeAngle, In> {
    declare public options: TriangulationOptions;

    constructor(options: TriangulationOptions = {}) {
        super(options);
    }

    public async processObject(object: DataObject, frame: In): Promise<DataObject> {
        const o = this.options;
        const rels = this.relativePositionsOf(object, RelativeAngle, frame).filter((r) => {
            const ok = Number.isFinite(r.angleIn(AngleUnit.RADIAN));
            if (!ok) this.warnOnce('invalid-angle', `ignoring an invalid angle ${r.referenceValue} to "${r.referenceObjectUID}"`);
            return ok;
        });
        const references = await this.findReferences(
            frame,
            rels.map((r) => r.referenceObjectUID),
        );
        const usable: { rel: RelativeAngle; position: AbsolutePosition }[] = [];
        for (const rel of rels) {
            const position = references.get(rel.referenceObjectUID)?.getPosition();
            if (!position) {
                this.warnOnce('unknown-reference', `ignoring an angle to "${rel.referenceObjectUID}": no such object with a position`);
                continue;
            }
            usable.push({ rel, position });
        }
        const local = LocalCoordinateFrame.fromPositions(usable.map((u) => u.position));
        if (usable.length > 0 && !local) {
            this.warnOnce(
                'mixed-references',
                'geographical and cartesian reference positions cannot be combined: frame passed on unchanged',
            );
            return object;
        }
        const previous = object.getPosition();
        const knownHeading = previous?.orientation ? previous.orientation.toYawPitchRoll(AngleUnit.RADIAN).yaw : undefined;
        const estimate = usable.length >= 3 && o.estimateHeading !== false;
        const minimum = Math.max(estimate ? 3 : 2, o.minReferences ?? 0);
        if (!local || usable.length < minimum) {
            this.warnOnce(
                'too-few-references',
                `object "${object.uid}" has ${usable.length} usable angles of arrival, ${minimum} are needed: frame passed on unchanged`,
            );
            return object;
        }
        if (!estimate && knownHeading === undefined) {
            this.warnOnce(
                'no-heading',
                `object "${object.uid}" has no orientation, so ${usable.length} angles of arrival cannot position it: frame passed on unchanged`,
            );
            return object;
        }
        const measurements: BearingMeasurement[] = usable.map((u) => {
            const p = local.toLocal(u.position)!;
            const sigma = RelativePositionProcessing.accuracyOf(u.rel, AngleUnit.RADIAN);
            return {
                x: p.x,
                y: p.y,
                angle: u.rel.angleIn(AngleUnit.RADIAN),
                sigma: Number.isFinite(sigma) && sigma > 1e-12 ? sigma : 1e-12,
            };
        });

        const threshold = o.inconsistencyThreshold ?? Math.PI / 4;
        const relOf = (m: BearingMeasurement) => usable[measurements.indexOf(m)].rel;
        const degrees = (a: number) => ((a * 180) / Math.PI).toFixed(1);
        let active = measurements;
        let solved: { direct: Pose2D; pose: Pose2D } | undefined;
        let worst = { index: -1, residual: 0 };
        for (;;) {
            solved = this.solveBearings(active, estimate, knownHeading);
            if (!solved) return object; // warned
            const residuals = Triangulation.residuals(active, solved.pose).map(Math.abs);
            worst = residuals.reduce((w, r, i) => (r > w.residual ? { index: i, residual: r } : w), { index: -1, residual: 0 });
            if (!(worst.residual > threshold) || active.length <= minimum) break;
            this.warnOnce(
                'inconsistent-bearing',
                `object "${object.uid}": the angle of arrival from "${relOf(active[worst.index]).referenceObjectUID}" ` +
                    `is ${degrees(worst.residual)} degrees from what any position near the direct solution explains (reversed or reflected?): ignored`,
            );
            active = active.filter((_, i) => i !== worst.index);
        }
        let pose = solved.pose;
        const inconsistent = worst.residual > threshold;
        if (inconsistent) {
            const uid = relOf(active[worst.index]).referenceObjectUID;
            const unchanged = o.onInconsistent === 'unchanged';
            this.warnOnce(
                unchanged ? 'contradiction-unchanged' : 'contradiction',
                `object "${object.uid}": the angles of arrival contradict each other (the one from "${uid}" is ` +
                    `${degrees(worst.residual)} degrees from what any position explains) and no other references remain: ` +
                    (unchanged
                        ? 'frame passed on unchanged'
                        : 'the direct solution, with an accuracy of at least the distance to the references'),
            );
            if (unchanged) return object;
            pose = solved.direct;
        }
        if (!Number.isFinite(pose.x) || !Number.isFinite(pose.y) || !Number.isFinite(pose.heading)) {
            this.warnOnce('no-solution', 'the solver did not find a finite position: frame passed on unchanged');
            return object;
        }

        const meanDistance = active.reduce((s, m) => s + Math.hypot(m.x - pose.x, m.y - pose.y), 0) / active.length;
        const angleScale = Math.sqrt(active.length / active.reduce((s, m) => s + 1 / (m.sigma * m.sigma), 0));
        const rms = Triangulation.rms(active, pose);
        // the residuals' and the geometry's share: the bound from the angle accuracies, scaled up
        // when the residuals show more noise than the accuracies claim
        const geometric = Triangulation.positionError(active, pose, estimate) * Math.max(1, rms / angleScale);
        const accuracyMeters = Math.max((inconsistent ? Math.max(rms, 1) : Math.max(rms, angleScale)) * meanDistance, geometric);
        const z = local.surface(pose.x, pose.y).z;
        const position = local.fromLocal({ x: pose.x, y: pose.y, z }, 2);
        const ypr = previous?.orientation ? previous.orientation.toYawPitchRoll(AngleUnit.RADIAN) : { pitch: 0, roll: 0 };
        position.orientation = Orientation.fromEuler({ yaw: pose.heading, pitch: ypr.pitch, roll: ypr.roll, unit: AngleUnit.RADIAN });
        if (previous) position.velocity = previous.velocity.clone();
        position.timestamp = Math.max(...active.map((m) => relOf(m).timestamp));
        try {
            position.accuracy = LengthUnit.METER.convert(accuracyMeters, position.unit);
            object.setPosition(position);
        } catch {
            this.warnOnce(
                'no-solution',
                `the solution (${pose.x}, ${pose.y}) with an accuracy of ${accuracyMeters} m is not finite: frame passed on unchanged`,
            );
        }
        return object;
    }

    /**
     * The direct solution (ToTal on a well-conditioned triple, or the bearing-line intersection
     * for a known heading) and, with more references than that needs, its refinement within
     * the trust region. Undefined (with a warning) for a degenerate geometry.
     */
    protected solveBearings(
        measurements: BearingMeasurement[],
        estimate: boolean,
        knownHeading: number | undefined,
    ): { direct: Pose2D; pose: Pose2D } | undefined {
        const o = this.options;
        let direct: Pose2D | undefined;
        if (estimate) {
            direct = Triangulation.total(measurements.slice(0, 3));
            // another triple may be well conditioned
            for (let i = 0; i < measurements.length && !direct; i++) {
                for (let j = i + 1; j < measurements.length && !direct; j++) {
                    for (let k = j + 1; k < measurements.length && !direct; k++) {
                        if (i > 0 || j > 1 || k > 2) direct = Triangulation.total([measurements[i], measurements[j], measurements[k]]);
                    }
                }
            }
        } else {
            const p = Triangulation.bearingIntersection(measurements, knownHeading!);
            if (p) direct = { ...p, heading: knownHeading! };
        }
        if (!direct) {
            this.warnOnce(
                'degenerate-geometry',
                'the angles of arrival do not determine a position (parallel bearings, or the object on the circle through the references): frame passed on unchanged',
            );
            return undefined;
        }
        let pose = direct;
        if (o.method !== 'linear' && measurements.length > (estimate ? 3 : 2)) {
            const start = direct;
            const nearest = Math.min(...measurements.map((m) => Math.hypot(m.x - start.x, m.y - start.y)));
            const refined = Triangulation.refine(measurements, direct, estimate, {
                maxIterations: o.maxIterations,
                tolerance: o.tolerance,
                radius: o.trustRadius ?? 0.5 * nearest,
            });
            if (Number.isFinite(refined.x) && Number.isFinite(refined.y) && Number.isFinite(refined.heading)) pose = refined;
        }
        return { direct, pose };
    }
}

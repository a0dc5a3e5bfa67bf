import { LengthUnit } from '../../../units';
import { DataFrame } from '../../../data/DataFrame';
import { DataObject } from '../../../data/object/DataObject';
import { AbsolutePosition } from '../../../data/position/AbsolutePosition';
import { RelativeDistance } from '../../../data/position/RelativeDistance';
import { RelativePositionProcessing } from './RelativePositionProcessing';
import type { MultilaterationOptions } from './MultilaterationOptions';
import { LocalCoordinateFrame } from './LocalCoordinateFrame';
import { LocalPoint, Multilateration, RangeMeasurement } from './Multilateration';
import { FallbackRangeMeasurement, MultilaterationFallback } from './MultilaterationFallback';
import { Accuracy } from '../../../data/values/Accuracy';
import { InvalidValueError } from '../../../utils/errors';

/** A range with what the node keeps of it: the time it was measured and the reference's accuracy. */
type Measurement = FallbackRangeMeasurement & { timestamp: number };

/**
 * Multilateration (trilateration for three references): positions an object from its
 * {@link RelativeDistance}s to reference objects whose positions are known, in 2D, 3D or
 * geographically.
 *
 * For every processed object (default: the frame's source; option `objectFilter`) it reads the
 * relative distances, looks the references up (the frame's objects first, else the model's
 * DataObjectService, once per frame), solves, and sets the object's absolute position:
 * - 2D (Absolute2DPosition references) and 3D (Absolute3DPosition references): in the global
 *   frame; the result is in the first reference's length unit;
 * - geographical (GeographicalPosition references): in the east-north-up frame at the
 *   references' centroid, converted back to a GeographicalPosition.
 *
 * The solution's accuracy (1D, in the position's unit) is the RMS of the range residuals, never
 * less than the scale of the input range accuracies sqrt(n / Σ 1/σᵢ²). Its timestamp is that of
 * the newest range used; orientation and velocity of the previous position are kept.
 *
 * **Fewer references than dimensions + 1** (one or two in 2D, up to three in 3D) do not fix a
 * position. Unless `minReferences` forbids it, the node gives the documented fallback of
 * {@link MultilaterationFallback} and flags it in the accuracy, which then covers what the
 * ranges leave open: one reference gives its position with its range (plus the range accuracy)
 * as the accuracy; two circles that cross give the crossing nearest to the object's previous
 * position (without one, the midpoint of the two crossings, with their distance in the
 * accuracy); two that do not cross (or touch) give the point between them on the line through
 * their centres. A warning says the first time a node falls back.
 *
 * **Bad input** never produces a NaN position, never throws, and never blocks: ranges that are
 * NaN, infinite or negative and references that are unknown or have no position are ignored;
 * with fewer usable references than `minReferences`, or geographical and cartesian references
 * mixed, the frame is passed on unchanged. Colinear/coplanar references (rank-deficient
 * geometry) give the references' weighted centroid with an accuracy that covers the ranges
 * (option `degenerate`; `'unchanged'` passes such frames on unchanged); ranges so large that the
 * solve is not finite (their squares overflow, from about 1e154 m) pass the frame on unchanged.
 * Each cause is logged once per node as a warning through the model's logger.
 *
 * @example
 * ```ts
 * const model = await ModelBuilder.create()
 *   .from()
 *   .via(new MultilaterationNode({ maxRange: 15, outlierThreshold: 3 }))
 *   .to()
 *   .build();
 * const phone = new DataObject('phone');
 * phone.addRelativePosition(new RelativeDistance('beacon-a', 2.1));   // metres
 * phone.addRelativePosition(new RelativeDistance('beacon-b', 3.4));
 * phone.addRelativePosition(new RelativeDistance('beacon-c', 1.7));
 * const frame = new DataFrame(phone);
 * frame.addObject(beaconA).addObject(beaconB).addObject(beaconC); // or stored in the DataObjectService
 * await model.push(frame);
 * ```
 */
export class MultilaterationNode<In extends DataFrame = DataFrame> extends RelativePositionProcessing<RelativeDistance, In> {
    declare public options: MultilaterationOptions;

    constructor(options: MultilaterationOptions = {}) {
        super(options);
        const step = options.incrementStep;
        if (step !== undefined && !(typeof step === 'number' && Number.isFinite(step) && step > 0))
            throw new InvalidValueError(
                `MultilaterationNode option incrementStep must be a positive finite number of metres, got ${String(step)}`,
            );
    }

    public async processObject(object: DataObject, frame: In): Promise<DataObject> {
        const o = this.options;
        const rels = this.relativePositionsOf(object, RelativeDistance, frame);
        if (rels.length === 0) {
            this.warnOnce('no-ranges', `object "${object.uid}" has no relative distances: frame passed on unchanged`);
            return object;
        }
        const maxRange = o.maxRange ?? Infinity;
        const valid: { rel: RelativeDistance; range: number }[] = [];
        for (const rel of rels) {
            const range = rel.distanceIn(LengthUnit.METER);
            if (!Number.isFinite(range) || range < 0) {
                this.warnOnce(
                    'invalid-range',
                    `ignoring an invalid range ${rel.referenceValue} to "${rel.referenceObjectUID}" (NaN, infinite or negative)`,
                );
                continue;
            }
            if (range > maxRange) continue;
            valid.push({ rel, range });
        }
        const references = await this.findReferences(
            frame,
            valid.map((v) => v.rel.referenceObjectUID),
        );
        const usable: { rel: RelativeDistance; range: number; position: AbsolutePosition }[] = [];
        for (const v of valid) {
            const ref = references.get(v.rel.referenceObjectUID);
            const position = ref?.getPosition();
            if (!position) {
                this.warnOnce(
                    'unknown-reference',
                    `ignoring a range to "${v.rel.referenceObjectUID}": no such object with a position in the frame or the DataObjectService`,
                );
                continue;
            }
            usable.push({ ...v, position });
        }
        usable.sort((a, b) => a.range - b.range);
        if (o.maxReferences !== undefined && usable.length > o.maxReferences) usable.length = Math.max(0, o.maxReferences);

        const local = LocalCoordinateFrame.fromPositions(usable.map((u) => u.position));
        if (usable.length > 0 && !local) {
            this.warnOnce(
                'mixed-references',
                'geographical and cartesian reference positions cannot be combined: frame passed on unchanged',
            );
            return object;
        }
        const dims: 2 | 3 = o.dimensions ?? (local && !local.geographic && local.has3D ? 3 : 2);
        const required = Math.max(1, Math.min(o.minReferences ?? 1, dims + 1));
        if (!local || usable.length < required) {
            this.warnOnce(
                'too-few-references',
                `object "${object.uid}" has ${usable.length} usable references, ${required} are needed: frame passed on unchanged`,
            );
            return object;
        }
        const minimum = Math.max(dims + 1, o.minReferences ?? 0);
        let measurements: Measurement[] = usable.map((u) => {
            const p = local.toLocal(u.position)!;
            const sigma = RelativePositionProcessing.accuracyOf(u.rel, LengthUnit.METER);
            return {
                x: p.x,
                y: p.y,
                z: p.z,
                range: u.range,
                sigma: Number.isFinite(sigma) && sigma > 1e-9 ? sigma : 1e-9,
                timestamp: u.rel.timestamp,
            };
        });

        if (measurements.length < dims + 1) {
            // a lone reference's own accuracy adds to the fallback's (read from a copy: the getter stores a default)
            if (measurements.length === 1)
                measurements[0].positionAccuracy = MultilaterationNode.lengthInMeters(usable[0].position.clone().accuracy);
            return this.fallback(object, measurements, dims, local);
        }

        let solution: { point: LocalPoint; rms: number } | 'non-finite' | undefined;
        for (;;) {
            solution = this.solve(measurements, dims, local);
            if (solution === 'non-finite') return object; // warned in solve
            if (!solution) return o.degenerate === 'unchanged' ? object : this.centroid(object, measurements, dims, local); // warned in solve
            const threshold = o.outlierThreshold ?? Infinity;
            if (!(threshold < Infinity) || measurements.length <= minimum) break;
            const residuals = Multilateration.normalizedResiduals(measurements, solution.point).map(Math.abs);
            let worst = 0;
            for (let i = 1; i < residuals.length; i++) if (residuals[i] > residuals[worst]) worst = i;
            if (!(residuals[worst] > threshold)) break;
            measurements = measurements.filter((_, i) => i !== worst);
        }
        const { point, rms } = solution;
        const floor = Math.sqrt(measurements.length / measurements.reduce((s, m) => s + 1 / (m.sigma * m.sigma), 0));
        return this.setSolution(object, point, Math.max(rms, floor), measurements, dims, local);
    }

    /** Fewer references than dims + 1: the documented fallback, flagged in its accuracy and a warning. */
    protected fallback(object: DataObject, measurements: Measurement[], dims: 2 | 3, local: LocalCoordinateFrame): DataObject {
        const previous = object.getPosition();
        const prior = previous ? local.toLocal(previous) : undefined;
        const solution = MultilaterationFallback.solve(measurements, dims, prior, local.meanZ);
        if (!solution) return object;
        if (!Number.isFinite(solution.accuracy)) {
            this.warnNonFinite(
                `object "${object.uid}" has ${measurements.length} usable references: their fallback has no finite accuracy`,
                measurements,
            );
            return object;
        }
        const { lower, upper } = this.searchBox(measurements, dims, local);
        const point = solution.point;
        (['x', 'y', 'z'] as const).slice(0, dims).forEach((key, k) => (point[key] = Math.min(Math.max(point[key], lower[k]), upper[k])));
        if (dims === 2) point.z = local.surface(point.x, point.y).z;
        const what: Record<typeof solution.kind, string> = {
            single: "the reference's position",
            intersection: 'the crossing nearest to the previous position',
            ambiguous: 'the midpoint of the crossings (no previous position to choose one)',
            'closest-approach': 'the point between ranges that do not meet',
        };
        this.warnOnce(
            'few-references',
            `object "${object.uid}" has ${measurements.length} usable references, fewer than the ${dims + 1} that fix a ${dims}D position: ` +
                `${what[solution.kind]}, with an accuracy of ${solution.accuracy.toPrecision(3)} m`,
        );
        return this.setSolution(object, point, solution.accuracy, measurements, dims, local);
    }

    /**
     * References that do not fix a position: their weighted centroid (weights 1/d²), with the
     * weighted RMS distance from it to the positions each range allows (|c - a|² + d² per
     * reference: a circle or sphere of radius d around it) combined with the ranges' weighted
     * mean accuracy as the accuracy.
     */
    protected centroid(object: DataObject, measurements: Measurement[], dims: 2 | 3, local: LocalCoordinateFrame): DataObject {
        const w = measurements.map((m) => 1 / Math.max(m.range, 0.1) ** 2);
        const sw = w.reduce((a, b) => a + b, 0);
        const point = { x: 0, y: 0, z: 0 };
        let sigma = 0;
        measurements.forEach((m, i) => {
            point.x += (w[i] * m.x) / sw;
            point.y += (w[i] * m.y) / sw;
            point.z += (w[i] * m.z) / sw;
            sigma += (w[i] * m.sigma) / sw;
        });
        if (dims === 2) point.z = local.surface(point.x, point.y).z;
        const spread = Math.sqrt(
            measurements.reduce((t, m, i) => {
                const dz = dims === 3 ? m.z - point.z : 0;
                return t + w[i] * ((m.x - point.x) ** 2 + (m.y - point.y) ** 2 + dz ** 2 + m.range ** 2);
            }, 0) / sw,
        );
        const accuracy = Math.hypot(spread, sigma);
        if (!Number.isFinite(accuracy)) {
            this.warnNonFinite(`object "${object.uid}": the weighted centroid of its references has no finite accuracy`, measurements);
            return object;
        }
        this.warnOnce(
            'centroid',
            `object "${object.uid}": its references do not fix a position: the weighted centroid of the references, with an accuracy of ${accuracy.toPrecision(3)} m`,
        );
        return this.setSolution(object, point, accuracy, measurements, dims, local);
    }

    /** Warn (once) that `what` is not finite, naming the largest range of the measurements: the frame passes on unchanged. */
    protected warnNonFinite(what: string, measurements: RangeMeasurement[]): void {
        this.warnOnce(
            'non-finite-solve',
            `${what} (largest range ${MultilaterationNode.largestRange(measurements)} m): frame passed on unchanged`,
        );
    }

    /** The largest range of the measurements (metres), for warnings. */
    protected static largestRange(measurements: RangeMeasurement[]): string {
        return Math.max(...measurements.map((m) => m.range)).toExponential(2);
    }

    /** A (position) accuracy in metres, or undefined when it is not a length. */
    protected static lengthInMeters(accuracy: Accuracy): number | undefined {
        try {
            const value = accuracy.valueIn(LengthUnit.METER);
            return Number.isFinite(value) ? value : undefined;
        } catch {
            return undefined;
        }
    }

    /** Set the solved position (local metres) with its accuracy (metres) on the object, keeping the previous orientation and velocity. */
    protected setSolution(
        object: DataObject,
        point: LocalPoint,
        accuracy: number,
        measurements: Measurement[],
        dims: 2 | 3,
        local: LocalCoordinateFrame,
    ): DataObject {
        const position = local.fromLocal(point, dims);
        const previous = object.getPosition();
        if (previous) {
            position.orientation = previous.orientation?.clone();
            position.velocity = previous.velocity.clone();
        }
        position.timestamp = Math.max(...measurements.map((m) => m.timestamp));
        try {
            position.accuracy = LengthUnit.METER.convert(accuracy, position.unit);
            object.setPosition(position);
        } catch {
            const at = (['x', 'y', 'z'] as const).slice(0, dims).map((k) => point[k]);
            this.warnOnce(
                'no-solution',
                `the solution (${at.join(', ')}) with an accuracy of ${accuracy} m is not finite: frame passed on unchanged`,
            );
        }
        return object;
    }

    /**
     * One solve over a set of measurements; undefined (with a warning) for a degenerate geometry or
     * no finite nonlinear solution, 'non-finite' (with a warning) when the linear solve of
     * well-spread references is not finite (ranges so large that their squares overflow).
     */
    protected solve(
        measurements: RangeMeasurement[],
        dims: 2 | 3,
        local: LocalCoordinateFrame,
    ): { point: LocalPoint; rms: number } | 'non-finite' | undefined {
        const o = this.options;
        const conditioning = Multilateration.geometryConditioning(measurements, dims);
        const spread = conditioning >= (o.degeneracyThreshold ?? 0.01);
        const linear = spread ? Multilateration.linear(measurements, dims, local.meanZ) : undefined;
        if (!linear && spread) {
            this.warnNonFinite('the linear solve of the ranges is not finite', measurements);
            return 'non-finite';
        }
        if (!linear) {
            this.warnOnce(
                'degenerate-geometry',
                `the references are ${dims === 2 ? 'colinear' : 'coplanar'} (conditioning ${conditioning.toExponential(2)}): ${o.degenerate === 'unchanged' ? 'frame passed on unchanged' : 'their weighted centroid'}` +
                    (dims === 3 ? ' (references at one height need dimensions: 2)' : ''),
            );
            return undefined;
        }
        const { lower, upper } = this.searchBox(measurements, dims, local);
        const start = linear;
        for (let k = 0; k < dims; k++) {
            const key = (['x', 'y', 'z'] as const)[k];
            start[key] = Math.min(Math.max(start[key], lower[k]), upper[k]);
        }
        if (dims === 2) start.z = local.surface(start.x, start.y).z;
        if (o.incrementStep !== undefined && dims === 2 && measurements.length === 3) {
            const grown = Multilateration.grownClosedForm(measurements, o.incrementStep, local.meanZ);
            if (grown) {
                grown.z = local.surface(grown.x, grown.y).z;
                return { point: grown, rms: Multilateration.rms(measurements, grown) };
            }
        }
        if (o.method === 'linear') {
            return { point: start, rms: Multilateration.rms(measurements, start) };
        }
        const result = Multilateration.nonlinear(measurements, dims, start, {
            surface: (x, y) => local.surface(x, y),
            maxIterations: o.maxIterations ?? 100,
            tolerance: o.tolerance ?? 1e-12,
            lower,
            upper,
        });
        const p = result.point;
        if (!Number.isFinite(p.x) || !Number.isFinite(p.y) || !Number.isFinite(p.z)) {
            this.warnOnce(
                'no-solution',
                `the solver did not find a finite position: ${o.degenerate === 'unchanged' ? 'frame passed on unchanged' : 'the weighted centroid of the references'}`,
            );
            return undefined;
        }
        return result;
    }

    /** The search box in local metres. */
    protected searchBox(measurements: RangeMeasurement[], dims: 2 | 3, local: LocalCoordinateFrame): { lower: number[]; upper: number[] } {
        const bounds = this.options.bounds;
        if (bounds) {
            const a = local.toLocal(bounds[0]);
            const b = local.toLocal(bounds[1]);
            if (a && b) {
                const lo = [Math.min(a.x, b.x), Math.min(a.y, b.y), Math.min(a.z, b.z)];
                const hi = [Math.max(a.x, b.x), Math.max(a.y, b.y), Math.max(a.z, b.z)];
                return { lower: lo.slice(0, dims), upper: hi.slice(0, dims) };
            }
            this.warnOnce(
                'bounds',
                'the bounds are of another kind than the references (geographical vs cartesian): using the default box',
            );
        }
        const r = Math.max(...measurements.map((m) => m.range));
        const lower = [Infinity, Infinity, Infinity];
        const upper = [-Infinity, -Infinity, -Infinity];
        for (const m of measurements) {
            const v = [m.x, m.y, m.z];
            for (let k = 0; k < 3; k++) {
                lower[k] = Math.min(lower[k], v[k] - r);
                upper[k] = Math.max(upper[k], v[k] + r);
            }
        }
        return { lower: lower.slice(0, dims), upper: upper.slice(0, dims) };
    }
}

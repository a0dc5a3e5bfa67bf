import { LengthUnit } from '../../../units';
import { DataFrame } from '../../../data/DataFrame';
import { DataObject } from '../../../data/object/DataObject';
import { RelativeDistance } from '../../../data/position/RelativeDistance';
import { RelativeRSSI } from '../../../data/position/RelativeRSSI';
import { RelativePositionProcessing, RelativePositionProcessingOptions } from './RelativePositionProcessing';

/** Options of {@link RelativeRSSIProcessing}: the log-distance path-loss model, with units and defaults. */
export interface RelativeRSSIProcessingOptions extends RelativePositionProcessingOptions {
    /**
     * A: the RSSI received at 1 m from a reference, in dBm. Default -59 dBm (a typical BLE beacon
     * at 0 dBm transmit power). A reference object with a numeric `calibratedRSSI` property
     * overrides it for that reference.
     */
    calibratedRSSI?: number;
    /**
     * n: the environment (path-loss) factor, dimensionless. Default 2 (free space); 1.6 to 1.8
     * along corridors, 2.7 to 3.5 in cluttered rooms and through walls. A reference object with a
     * numeric `environmentFactor` property overrides it for that reference.
     */
    environmentFactor?: number;
    /**
     * σ: standard deviation of the RSSI (shadowing) in dB, which sets the accuracy of the
     * distances. Default 4 dB.
     */
    rssiStdDev?: number;
    /** Unit of the RelativeDistances produced. Default LengthUnit.METER. */
    distanceUnit?: LengthUnit;
    /**
     * Distances are clamped to [minDistance, maxDistance], in metres. Default [0, Infinity]:
     * clamping to 0.1 m avoids zero ranges from very strong readings.
     */
    minDistance?: number;
    /** See {@link minDistance}. Metres, default Infinity. */
    maxDistance?: number;
}

/** A fitted log-distance path-loss model: see {@link RelativeRSSIProcessing.fitPathLoss}. */
export interface PathLossModel {
    /** A, the RSSI at 1 m (dBm). */
    calibratedRSSI: number;
    /** n, the environment factor (dimensionless). */
    environmentFactor: number;
    /** Standard deviation of the fit's residuals (dB). */
    stdDev: number;
    /** Number of samples fitted. */
    count: number;
}

/** Options of {@link RelativeRSSIProcessing.fitPathLossPerReference}. */
export interface PathLossFitOptions {
    /**
     * The physical range of the environment factor n, [min, max], dimensionless. Default
     * [1.5, 5]: from waveguiding corridors (about 1.6) to obstructed buildings (4 to 5). A fit
     * outside it says the samples do not follow the log-distance model (for example a reference
     * that is heard through a wall near by and in line of sight far away).
     */
    exponentRange?: [number, number];
    /**
     * The minimum number of samples a reference needs for its own fit. Default 30: with
     * shadowing of 4 dB and distances over one decade, the standard error of n is then about
     * 0.13. References with fewer samples get the global fit.
     */
    minSamples?: number;
    /** Samples nearer than this (metres, default 0.1) are fitted at this distance. */
    minDistance?: number;
    /**
     * What a reference with enough samples gets when its own n lies outside `exponentRange`:
     * `'global'` (default) the global fit (A and n); `'clamp'` its constrained least-squares fit,
     * n at the nearest bound and its own A refitted ({@link RelativeRSSIProcessing.fitPathLossFixedExponent}),
     * which keeps a reference-specific A (transmit power, antenna) when that matters more.
     */
    outOfRange?: 'global' | 'clamp';
}

/** One reference's model from {@link RelativeRSSIProcessing.fitPathLossPerReference}. */
export interface ReferencePathLossModel extends PathLossModel {
    /** `'reference'`: the reference's own fit; `'clamped'`: its fit with n at a bound; `'global'`: the global fit replaced it. */
    source: 'reference' | 'clamped' | 'global';
    /** Why its own unconstrained fit is not used: too few samples (or one distance), or an exponent outside the range. */
    reason?: 'too-few-samples' | 'out-of-range';
    /** The reference's own unconstrained fit, when it had enough samples at two distances. */
    unconstrained?: PathLossModel;
}

/**
 * Ranging from received signal strength: turns every {@link RelativeRSSI} of an object (default
 * the frame's source) into a {@link RelativeDistance} to the same reference, with the
 * log-distance path-loss model
 *
 *     rssi = A - 10 n log10(d)   <=>   d = 10^((A - rssi) / (10 n))      (d in metres)
 *
 * where A is the calibrated RSSI at 1 m and n the environment factor (options, or per reference
 * from numeric `calibratedRSSI` / `environmentFactor` properties of the reference object, which
 * is looked up in the frame and else in the DataObjectService).
 *
 * Accuracy model: Gaussian shadowing of σ dB in the RSSI is a multiplicative error in distance;
 * to first order its standard deviation is σ_d = d · ln(10) · σ / (10 n), so the accuracy grows
 * linearly with the distance (at n = 2 and σ = 4 dB, 46% of the distance). A multilateration node
 * downstream therefore trusts near references more.
 *
 * NaN or infinite RSSI values are skipped (one warning). The distance keeps the RSSI's timestamp.
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .from()
 *   .via(new RelativeRSSIProcessing({ calibratedRSSI: -59, environmentFactor: 2.2 }))
 *   .via(new MultilaterationNode())
 *   .to();
 * RelativeRSSIProcessing.distance(-79, -59, 2); // 10 (m)
 * ```
 */
export class RelativeRSSIProcessing<In extends DataFrame = DataFrame> extends RelativePositionProcessing<RelativeRSSI, In> {
    declare public options: RelativeRSSIProcessingOptions;

    constructor(options: RelativeRSSIProcessingOptions = {}) {
        super(options);
    }

    /** d = 10^((A - rssi) / (10 n)) in metres. */
    public static distance(rssi: number, calibratedRSSI = -59, environmentFactor = 2): number {
        return Math.pow(10, (calibratedRSSI - rssi) / (10 * environmentFactor));
    }

    /** The inverse model: rssi = A - 10 n log10(d) in dBm, d in metres. */
    public static rssi(distance: number, calibratedRSSI = -59, environmentFactor = 2): number {
        return calibratedRSSI - 10 * environmentFactor * Math.log10(distance);
    }

    /** σ_d = d · ln(10) · σ / (10 n): the standard deviation (metres) of a distance d from an RSSI with σ dB noise. */
    public static distanceStdDev(distance: number, rssiStdDev = 4, environmentFactor = 2): number {
        return (distance * Math.LN10 * rssiStdDev) / (10 * environmentFactor);
    }

    /**
     * Fit A and n of the path-loss model to calibration samples (the offline stage): ordinary
     * least squares of rssi on -10 log10(d). Samples with a distance below `minDistance`
     * (metres, default 0.1) are fitted at that distance.
     * @throws RangeError with fewer than two distinct distances
     */
    public static fitPathLoss(samples: { rssi: number; distance: number }[], minDistance = 0.1): PathLossModel {
        let n = 0,
            sx = 0,
            sy = 0,
            sxx = 0,
            sxy = 0;
        const pts: [number, number][] = [];
        for (const s of samples) {
            if (!Number.isFinite(s.rssi) || !Number.isFinite(s.distance)) continue;
            const x = -10 * Math.log10(Math.max(s.distance, minDistance));
            pts.push([x, s.rssi]);
            n++;
            sx += x;
            sy += s.rssi;
            sxx += x * x;
            sxy += x * s.rssi;
        }
        const den = n * sxx - sx * sx;
        if (n < 2 || !(Math.abs(den) > 1e-12 * n * n)) throw new RangeError('fitPathLoss needs samples at two or more distinct distances');
        const slope = (n * sxy - sx * sy) / den;
        const intercept = (sy - slope * sx) / n;
        let ss = 0;
        for (const [x, y] of pts) ss += (y - (intercept + slope * x)) ** 2;
        return { calibratedRSSI: intercept, environmentFactor: slope, stdDev: Math.sqrt(ss / Math.max(1, n - 2)), count: n };
    }

    /**
     * Fit A with n fixed (least squares: A is the mean of rssi + 10 n log10(d)); the constrained
     * least-squares fit when the unconstrained n lies outside a range and n is its nearest bound.
     * @throws RangeError without a finite sample
     */
    public static fitPathLossFixedExponent(
        samples: { rssi: number; distance: number }[],
        environmentFactor: number,
        minDistance = 0.1,
    ): PathLossModel {
        const ys: number[] = [];
        for (const s of samples) {
            if (!Number.isFinite(s.rssi) || !Number.isFinite(s.distance)) continue;
            ys.push(s.rssi + 10 * environmentFactor * Math.log10(Math.max(s.distance, minDistance)));
        }
        if (ys.length === 0) throw new RangeError('fitPathLossFixedExponent needs at least one finite sample');
        const A = ys.reduce((a, b) => a + b, 0) / ys.length;
        const ss = ys.reduce((a, y) => a + (y - A) ** 2, 0);
        return { calibratedRSSI: A, environmentFactor, stdDev: Math.sqrt(ss / Math.max(1, ys.length - 1)), count: ys.length };
    }

    /**
     * A physical path-loss fit per reference (the offline stage of RSSI ranging):
     * - the global fit pools every reference's samples; if its n lies outside `exponentRange` it
     *   is clamped to the nearest bound and A refitted ({@link fitPathLossFixedExponent}: the
     *   constrained least-squares optimum), so it is always physical, never negative;
     * - a reference with at least `minSamples` samples gets its own fit when that fit's n lies in
     *   `exponentRange`; with fewer samples it gets the global fit (A and n); with a fit outside
     *   the range the global fit too (`outOfRange: 'global'`, the default: its samples did not
     *   follow the model), or its own fit with n clamped to the range (`outOfRange: 'clamp'`).
     *
     * @example
     * ```ts
     * const { global, references } = RelativeRSSIProcessing.fitPathLossPerReference(
     *     new Map([['b1', samplesOfB1], ['b2', samplesOfB2]]),
     *     { exponentRange: [1.5, 5], minSamples: 30 },
     * );
     * references.get('b1'); // { calibratedRSSI, environmentFactor, source: 'reference' | 'global', ... }
     * ```
     * @throws RangeError when the pooled samples lack two distinct distances, or for an invalid range or policy
     */
    public static fitPathLossPerReference(
        samples: Map<string, { rssi: number; distance: number }[]>,
        options: PathLossFitOptions = {},
    ): { global: PathLossModel & { clamped: boolean }; references: Map<string, ReferencePathLossModel> } {
        const [lo, hi] = options.exponentRange ?? [1.5, 5];
        if (!(lo > 0 && hi >= lo && Number.isFinite(hi)))
            throw new RangeError(`invalid exponentRange [${lo}, ${hi}]: needs 0 < min <= max`);
        if (options.outOfRange !== undefined && options.outOfRange !== 'global' && options.outOfRange !== 'clamp')
            throw new RangeError(`invalid outOfRange "${options.outOfRange}": 'global' or 'clamp'`);
        const minSamples = options.minSamples ?? 30;
        const minDistance = options.minDistance ?? 0.1;
        const pooled = Array.from(samples.values()).flat();
        const free = RelativeRSSIProcessing.fitPathLoss(pooled, minDistance);
        const inRange = (n: number) => n >= lo && n <= hi;
        const global = inRange(free.environmentFactor)
            ? { ...free, clamped: false }
            : {
                  ...RelativeRSSIProcessing.fitPathLossFixedExponent(
                      pooled,
                      Math.min(Math.max(free.environmentFactor, lo), hi),
                      minDistance,
                  ),
                  clamped: true,
              };
        const globalModel: PathLossModel = {
            calibratedRSSI: global.calibratedRSSI,
            environmentFactor: global.environmentFactor,
            stdDev: global.stdDev,
            count: global.count,
        };
        const references = new Map<string, ReferencePathLossModel>();
        for (const [uid, list] of samples) {
            const count = list.filter((s) => Number.isFinite(s.rssi) && Number.isFinite(s.distance)).length;
            let own: PathLossModel | undefined;
            if (count >= minSamples) {
                try {
                    own = RelativeRSSIProcessing.fitPathLoss(list, minDistance);
                } catch {
                    own = undefined; // one distance only: no slope to fit
                }
            }
            if (own && inRange(own.environmentFactor)) references.set(uid, { ...own, source: 'reference' });
            else if (own && options.outOfRange === 'clamp')
                references.set(uid, {
                    ...RelativeRSSIProcessing.fitPathLossFixedExponent(
                        list,
                        Math.min(Math.max(own.environmentFactor, lo), hi),
                        minDistance,
                    ),
                    source: 'clamped',
                    reason: 'out-of-range',
                    unconstrained: own,
                });
            else
                references.set(uid, {
                    ...globalModel,
                    source: 'global',
                    reason: own ? 'out-of-range' : 'too-few-samples',
                    ...(own ? { unconstrained: own } : {}),
                });
        }
        return { global, references };
    }

    public async processObject(object: DataObject, frame: In): Promise<DataObject> {
        const o = this.options;
        const rels = this.relativePositionsOf(object, RelativeRSSI, frame);
        if (rels.length === 0) return object;
        const references = await this.findReferences(
            frame,
            rels.map((r) => r.referenceObjectUID),
            false,
        );
        const unit = o.distanceUnit ?? LengthUnit.METER;
        const sigma = o.rssiStdDev ?? 4;
        for (const rel of rels) {
            const rssi = rel.referenceValue;
            if (!Number.isFinite(rssi)) {
                this.warnOnce('invalid-rssi', `ignoring an invalid RSSI ${rssi} from "${rel.referenceObjectUID}"`);
                continue;
            }
            const ref = references.get(rel.referenceObjectUID) as
                (DataObject & { calibratedRSSI?: unknown; environmentFactor?: unknown }) | undefined;
            const A =
                typeof ref?.calibratedRSSI === 'number' && Number.isFinite(ref.calibratedRSSI)
                    ? ref.calibratedRSSI
                    : (o.calibratedRSSI ?? -59);
            const n =
                typeof ref?.environmentFactor === 'number' && ref.environmentFactor > 0 && Number.isFinite(ref.environmentFactor)
                    ? ref.environmentFactor
                    : (o.environmentFactor ?? 2);
            let d = RelativeRSSIProcessing.distance(rssi, A, n);
            d = Math.min(Math.max(d, o.minDistance ?? 0), o.maxDistance ?? Infinity);
            if (!Number.isFinite(d)) continue;
            const distance = new RelativeDistance(rel.referenceObjectUID, LengthUnit.METER.convert(d, unit), unit);
            distance.timestamp = rel.timestamp;
            distance.accuracy = LengthUnit.METER.convert(Math.max(RelativeRSSIProcessing.distanceStdDev(d, sigma, n), 1e-6), unit);
            object.addRelativePosition(distance);
        }
        return object;
    }
}

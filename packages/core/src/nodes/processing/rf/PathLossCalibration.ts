import { InvalidValueError } from '../../../utils/errors';
import { fitLogDistance } from './pathLossFit';
import type { PathLossModel } from './RelativeRSSIProcessing';

/** Options of {@link PathLossCalibration.fitPerReference}. */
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
     * n at the nearest bound and its own A refitted ({@link PathLossCalibration.fitFixedExponent}),
     * which keeps a reference-specific A (transmit power, antenna) when that matters more.
     */
    outOfRange?: 'global' | 'clamp';
}

/** One reference's model from {@link PathLossCalibration.fitPerReference}. */
export interface ReferencePathLossModel extends PathLossModel {
    /** `'reference'`: the reference's own fit; `'clamped'`: its fit with n at a bound; `'global'`: the global fit replaced it. */
    source: 'reference' | 'clamped' | 'global';
    /** Why its own unconstrained fit is not used: too few samples (or one distance), or an exponent outside the range. */
    reason?: 'too-few-samples' | 'out-of-range';
    /** The reference's own unconstrained fit, when it had enough samples at two distances. */
    unconstrained?: PathLossModel;
}

/**
 * The offline calibration of RSSI ranging: physical log-distance path-loss models per reference
 * (A, the RSSI at 1 m, and n, the environment factor), to store on the reference objects as
 * `calibratedRSSI` / `environmentFactor` for {@link RelativeRSSIProcessing}. Shipped in the
 * upstream browser add-on (an offline step), not in the RF one.
 */
export class PathLossCalibration {
    /**
     * The unconstrained least-squares fit of A and n (the same fit as
     * `RelativeRSSIProcessing.fitPathLoss`, here so that this module needs no RF class): rssi on
     * -10 log10(d), samples nearer than `minDistance` (metres) fitted at that distance.
     * @throws InvalidValueError with fewer than two distinct distances
     */
    public static fit(samples: { rssi: number; distance: number }[], minDistance = 0.1): PathLossModel {
        return fitLogDistance(samples, minDistance, 'the path-loss fit');
    }

    /**
     * Fit A with n fixed (least squares: A is the mean of rssi + 10 n log10(d)); the constrained
     * least-squares fit when the unconstrained n lies outside a range and n is its nearest bound.
     * @throws InvalidValueError without a finite sample
     */
    public static fitFixedExponent(
        samples: { rssi: number; distance: number }[],
        environmentFactor: number,
        minDistance = 0.1,
    ): PathLossModel {
        const ys: number[] = [];
        for (const s of samples) {
            if (!Number.isFinite(s.rssi) || !Number.isFinite(s.distance)) continue;
            ys.push(s.rssi + 10 * environmentFactor * Math.log10(Math.max(s.distance, minDistance)));
        }
        if (ys.length === 0) throw new InvalidValueError('fitFixedExponent needs at least one finite sample');
        const A = ys.reduce((a, b) => a + b, 0) / ys.length;
        const ss = ys.reduce((a, y) => a + (y - A) ** 2, 0);
        return { calibratedRSSI: A, environmentFactor, stdDev: Math.sqrt(ss / Math.max(1, ys.length - 1)), count: ys.length };
    }

    /**
     * A physical path-loss fit per reference (the offline stage of RSSI ranging):
     * - the global fit pools every reference's samples; if its n lies outside `exponentRange` it
     *   is clamped to the nearest bound and A refitted ({@link fitFixedExponent}: the
     *   constrained least-squares optimum), so it is always physical, never negative;
     * - a reference with at least `minSamples` samples gets its own fit when that fit's n lies in
     *   `exponentRange`; with fewer samples it gets the global fit (A and n); with a fit outside
     *   the range the global fit too (`outOfRange: 'global'`, the default: its samples did not
     *   follow the model), or its own fit with n clamped to the range (`outOfRange: 'clamp'`).
     *
     * @example
     * ```ts
     * const { global, references } = PathLossCalibration.fitPerReference(
     *     new Map([['b1', samplesOfB1], ['b2', samplesOfB2]]),
     *     { exponentRange: [1.5, 5], minSamples: 30 },
     * );
     * references.get('b1'); // { calibratedRSSI, environmentFactor, source: 'reference' | 'global', ... }
     * ```
     * @throws InvalidValueError when the pooled samples lack two distinct distances, or for an invalid range or policy
     */
    public static fitPerReference(
        samples: Map<string, { rssi: number; distance: number }[]>,
        options: PathLossFitOptions = {},
    ): { global: PathLossModel & { clamped: boolean }; references: Map<string, ReferencePathLossModel> } {
        const [lo, hi] = options.exponentRange ?? [1.5, 5];
        if (!(lo > 0 && hi >= lo && Number.isFinite(hi)))
            throw new InvalidValueError(`invalid exponentRange [${lo}, ${hi}]: needs 0 < min <= max`);
        if (options.outOfRange !== undefined && options.outOfRange !== 'global' && options.outOfRange !== 'clamp')
            throw new InvalidValueError(`invalid outOfRange "${options.outOfRange}": 'global' or 'clamp'`);
        const minSamples = options.minSamples ?? 30;
        const minDistance = options.minDistance ?? 0.1;
        const pooled = Array.from(samples.values()).flat();
        const free = PathLossCalibration.fit(pooled, minDistance);
        const inRange = (n: number) => n >= lo && n <= hi;
        const global = inRange(free.environmentFactor)
            ? { ...free, clamped: false }
            : {
                  ...PathLossCalibration.fitFixedExponent(pooled, Math.min(Math.max(free.environmentFactor, lo), hi), minDistance),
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
                    own = PathLossCalibration.fit(list, minDistance);
                } catch {
                    own = undefined; // one distance only: no slope to fit
                }
            }
            if (own && inRange(own.environmentFactor)) references.set(uid, { ...own, source: 'reference' });
            else if (own && options.outOfRange === 'clamp')
                references.set(uid, {
                    ...PathLossCalibration.fitFixedExponent(list, Math.min(Math.max(own.environmentFactor, lo), hi), minDistance),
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
}

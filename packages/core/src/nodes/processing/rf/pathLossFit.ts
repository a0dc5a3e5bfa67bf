import { InvalidValueError } from '../../../utils/errors';
import type { PathLossModel } from './RelativeRSSIProcessing';

/**
 * The ordinary least-squares fit of the log-distance path-loss model: rssi on -10 log10(d), giving
 * A (the RSSI at 1 m, the intercept), n (the environment factor, the slope), the residuals'
 * standard deviation and the number of samples used. Samples nearer than `minDistance` (metres)
 * are fitted at that distance; samples with a non-finite RSSI or distance are skipped. One
 * implementation for `RelativeRSSIProcessing.fitPathLoss` (the RF add-on) and
 * `PathLossCalibration.fit` (the upstream add-on), which each bundle it.
 * @internal
 * @throws InvalidValueError with fewer than two distinct distances (`what` names the caller)
 */
export function fitLogDistance(samples: { rssi: number; distance: number }[], minDistance: number, what: string): PathLossModel {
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
    if (n < 2 || !(Math.abs(den) > 1e-12 * n * n)) throw new InvalidValueError(`${what} needs samples at two or more distinct distances`);
    const slope = (n * sxy - sx * sy) / den;
    const intercept = (sy - slope * sx) / n;
    let ss = 0;
    for (const [x, y] of pts) ss += (y - (intercept + slope * x)) ** 2;
    return { calibratedRSSI: intercept, environmentFactor: slope, stdDev: Math.sqrt(ss / Math.max(1, n - 2)), count: n };
}

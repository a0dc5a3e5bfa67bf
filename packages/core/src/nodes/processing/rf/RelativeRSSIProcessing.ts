import { fitLogDistance } from './pathLossFit';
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
     * @throws InvalidValueError with fewer than two distinct distances
     */
    public static fitPathLoss(samples: { rssi: number; distance: number }[], minDistance = 0.1): PathLossModel {
        return fitLogDistance(samples, minDistance, 'fitPathLoss');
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

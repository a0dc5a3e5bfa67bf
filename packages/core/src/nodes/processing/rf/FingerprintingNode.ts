import { LengthUnit } from '../../../units';
import { DataFrame } from '../../../data/DataFrame';
import { DataObject } from '../../../data/object/DataObject';
import { AbsolutePosition } from '../../../data/position/AbsolutePosition';
import { RelativePosition } from '../../../data/position/RelativePosition';
import { RelativeRSSI } from '../../../data/position/RelativeRSSI';
import { ServiceNotFoundError } from '../../../utils/errors';
import { RelativePositionProcessing, RelativePositionProcessingOptions } from './RelativePositionProcessing';
import { LocalCoordinateFrame } from './LocalCoordinateFrame';
import { Fingerprint } from './Fingerprint';
import { FeatureDistance, FingerprintService } from './FingerprintService';

/** Options of a {@link FingerprintingNode}, each with its unit and default. */
export interface FingerprintingOptions extends RelativePositionProcessingOptions {
    /**
     * `'offline'`: store a fingerprint for every processed object that has a position and
     * features (the calibration or training stage); frames pass on unchanged. `'online'`
     * (default): estimate the object's position from the stored fingerprints.
     */
    mode?: 'offline' | 'online';
    /**
     * The fingerprint database: a FingerprintService instance, or the uid or name of one added to
     * the model. Default: the model's first FingerprintService. None found: build fails with a
     * ServiceNotFoundError.
     */
    service?: FingerprintService | string;
    /**
     * The kind of relative position whose values are the features. Default RelativeRSSI (dBm).
     * Any relative position with a numeric value works (RelativeDistance for range fingerprints).
     */
    featureType?: abstract new (...args: any[]) => RelativePosition<number>;
    /** Extract the features yourself (reference uid -> value). Overrides `featureType`. */
    features?: (object: DataObject, frame: DataFrame) => Map<string, number>;

    // ---- offline stage ----
    /**
     * Aggregate samples taken at the same place into one fingerprint (per feature mean) instead
     * of one fingerprint per frame. Default true.
     */
    aggregate?: boolean;
    /**
     * The aggregation key of a sample: samples with the same key form one fingerprint. Default:
     * the position rounded to `aggregationPrecision` (so orientations at one point are merged);
     * include the orientation in a custom key to keep them apart.
     */
    aggregationKey?: (position: AbsolutePosition, object: DataObject, frame: DataFrame) => string;
    /** Grid of the default aggregation key, in metres. Default 0.001 (1 mm). */
    aggregationPrecision?: number;
    /** Metadata stored with a new fingerprint (plain JSON values). Default none. */
    metadata?: (object: DataObject, frame: DataFrame) => Record<string, unknown>;

    // ---- online stage ----
    /** k, the number of nearest fingerprints (count). Default 3. */
    k?: number;
    /**
     * Weight the k neighbours' positions by 1 / feature distance (default true). Without
     * weights the estimate is the mean of the k nearest positions. An exact match (distance 0)
     * wins alone (several exact matches: their mean).
     */
    weighted?: boolean;
    /** Feature distance: `'euclidean'` (default), `'manhattan'` or a function of two aligned vectors. */
    distance?: FeatureDistance;
    /** Value of a feature missing on one side (a beacon not heard), in the features' unit. Default -100 (dBm). */
    missingValue?: number;
    /**
     * Only fingerprints for which this returns true are candidates (a floor, a building, or
     * leaving a survey point out for cross-validation). Default: all.
     */
    fingerprintFilter?: (fingerprint: Fingerprint, object: DataObject, frame: DataFrame) => boolean;
}

/**
 * Fingerprinting (RSSI or any numeric feature), in two stages that share a
 * {@link FingerprintService}:
 * - **offline** (`mode: 'offline'`): every processed object (default the frame's source) that
 *   has a known position and features becomes a sample; samples at one place are aggregated
 *   into a {@link Fingerprint} by their per-feature mean (option) and stored in the service, so
 *   they persist through its driver. Frames pass on unchanged.
 * - **online** (`mode: 'online'`, the default): weighted k-nearest neighbours. The k fingerprints
 *   with a position nearest in feature space (missing features filled with `missingValue`) give the position:
 *   their mean weighted by 1 / feature distance, or, with `weighted: false`, the plain mean of
 *   the k nearest. The accuracy is the (weighted) RMS spread of the neighbours' positions around
 *   the estimate (left at its default when that is 0). The previous orientation and velocity are kept.
 *
 * Bad input: an empty fingerprint database, or one without a fingerprint that can be a neighbour
 * (with a position, passing `fingerprintFilter`), an object without features (online), or without
 * a position (offline): the frame passes on unchanged, with one warning per cause.
 *
 * @example
 * ```ts
 * const fingerprints = new FingerprintService();
 * // offline: frames whose source has a surveyed position and RelativeRSSIs
 * const training = await ModelBuilder.create().addService(fingerprints)
 *   .from().via(new FingerprintingNode({ mode: 'offline' })).to().build();
 * // online: frames whose source has RelativeRSSIs only
 * const positioning = await ModelBuilder.create().addService(fingerprints)
 *   .from().via(new FingerprintingNode({ k: 5, weighted: true, missingValue: -100 })).to().build();
 * ```
 */
export class FingerprintingNode<In extends DataFrame = DataFrame> extends RelativePositionProcessing<RelativePosition<number>, In> {
    declare public options: FingerprintingOptions;
    /** The fingerprint database (resolved when the model is built). */
    public service?: FingerprintService;
    private _offlineQueue: Promise<unknown> = Promise.resolve();

    constructor(options: FingerprintingOptions = {}) {
        super(options);
        this.on('build', () => {
            const s = this.options.service;
            if (s instanceof FingerprintService) this.service = s;
            else if (typeof s === 'string') this.service = this.model?.findService<FingerprintService>(s);
            else this.service = this.model?.findService(FingerprintService);
            if (!this.service || !(this.service instanceof FingerprintService)) {
                throw new ServiceNotFoundError(`FingerprintingNode "${this.name}" needs a FingerprintService (add one with addService)`);
            }
        });
    }

    /** The features of an object: reference uid -> value. */
    protected extractFeatures(object: DataObject, frame: DataFrame): Map<string, number> {
        if (this.options.features) return this.options.features(object, frame);
        const features = new Map<string, number>();
        for (const rel of this.relativePositionsOf(object, this.options.featureType ?? RelativeRSSI, frame)) {
            const v = rel.referenceValue;
            if (typeof v === 'number' && Number.isFinite(v)) features.set(rel.referenceObjectUID, v);
        }
        return features;
    }

    public async processObject(object: DataObject, frame: In): Promise<DataObject> {
        const service = this.service ?? (this.options.service instanceof FingerprintService ? this.options.service : undefined);
        if (!service) throw new ServiceNotFoundError(`FingerprintingNode "${this.name}" has no FingerprintService`);
        const features = this.extractFeatures(object, frame);
        if (features.size === 0) {
            this.warnOnce('no-features', `object "${object.uid}" has no features: frame passed on unchanged`);
            return object;
        }
        if (this.options.mode === 'offline') {
            const position = object.getPosition();
            if (!position) {
                this.warnOnce(
                    'no-position',
                    `object "${object.uid}" has no position, so it cannot be a fingerprint: frame passed on unchanged`,
                );
                return object;
            }
            // read-modify-write of an aggregate: one at a time
            const job = this._offlineQueue.then(() => this.store(service, position, features, object, frame));
            this._offlineQueue = job.catch(() => undefined);
            await job;
            return object;
        }
        return this.estimate(service, features, object, frame);
    }

    /** Offline stage: add a sample to its fingerprint (or a new one) and store it. */
    protected async store(
        service: FingerprintService,
        position: AbsolutePosition,
        features: Map<string, number>,
        object: DataObject,
        frame: DataFrame,
    ): Promise<void> {
        const o = this.options;
        let fingerprint: Fingerprint | undefined;
        let uid: string | undefined;
        if (o.aggregate !== false) {
            uid = o.aggregationKey ? o.aggregationKey(position, object, frame) : this.defaultKey(position);
            fingerprint = await service.findIndexed(uid);
        }
        if (!fingerprint) {
            fingerprint = new Fingerprint(position.clone(), uid);
            const meta = o.metadata?.(object, frame);
            if (meta) fingerprint.metadata = meta;
        }
        fingerprint.addSample(features);
        await service.insert(fingerprint.uid, fingerprint);
    }

    /** The default aggregation key: the position (metres; ECEF for geographical) on a grid. */
    protected defaultKey(position: AbsolutePosition): string {
        const grid = this.options.aggregationPrecision ?? 0.001;
        const v = position.toVector3(LengthUnit.METER);
        const r = (x: number) => Math.round(x / grid);
        return `${position.constructor.name}:${r(v.x)},${r(v.y)},${r(v.z)}@${grid}`;
    }

    /** Online stage: weighted kNN. */
    protected async estimate(
        service: FingerprintService,
        features: Map<string, number>,
        object: DataObject,
        frame: DataFrame,
    ): Promise<DataObject> {
        const o = this.options;
        const filter = o.fingerprintFilter;
        // a fingerprint without a position is no neighbour: left out before the k nearest are taken
        const neighbours = await service.findNearest(features, {
            k: o.k ?? 3,
            distance: o.distance,
            missingValue: o.missingValue ?? -100,
            filter: (fp) => fp.position !== undefined && (!filter || filter(fp, object, frame)),
        });
        if (neighbours.length === 0) {
            const size = await service.size();
            if (size === 0) this.warnOnce('empty-database', 'the fingerprint database is empty: frame passed on unchanged');
            else
                this.warnOnce(
                    'no-candidate',
                    `none of the ${size} fingerprints in the database can be a neighbour (one needs a position${filter ? ', to pass fingerprintFilter' : ''} and a feature distance that is a number): frame passed on unchanged`,
                );
            return object;
        }
        const positions = neighbours.map((n) => n.fingerprint.position!);
        const local = LocalCoordinateFrame.fromPositions(positions);
        if (!local) {
            this.warnOnce(
                'mixed-references',
                'the nearest fingerprints mix geographical and cartesian positions: frame passed on unchanged',
            );
            return object;
        }
        const exact = neighbours.filter((n) => n.distance <= 1e-12);
        const used = exact.length > 0 ? exact : neighbours;
        const weights = used.map((n) => (exact.length > 0 || o.weighted === false ? 1 : 1 / n.distance));
        const points = used.map((n) => local.toLocal(n.fingerprint.position!)!);
        const wsum = weights.reduce((a, b) => a + b, 0);
        const mean = { x: 0, y: 0, z: 0 };
        points.forEach((p, i) => {
            mean.x += (weights[i] * p.x) / wsum;
            mean.y += (weights[i] * p.y) / wsum;
            mean.z += (weights[i] * p.z) / wsum;
        });
        let spread = 0;
        points.forEach((p, i) => (spread += (weights[i] * ((p.x - mean.x) ** 2 + (p.y - mean.y) ** 2 + (p.z - mean.z) ** 2)) / wsum));
        spread = Math.sqrt(spread);
        const dims = positions.some((p) => p.dimensions === 3) ? 3 : 2;
        const position = local.fromLocal(mean, dims);
        const previous = object.getPosition();
        if (previous) {
            position.orientation = previous.orientation?.clone();
            position.velocity = previous.velocity.clone();
        }
        position.timestamp = frame.createdTimestamp;
        if (spread > 0 && Number.isFinite(spread)) position.accuracy = LengthUnit.METER.convert(spread, position.unit);
        try {
            object.setPosition(position);
        } catch {
            this.warnOnce('no-solution', 'the estimate is not a finite position: frame passed on unchanged');
        }
        return object;
    }
}

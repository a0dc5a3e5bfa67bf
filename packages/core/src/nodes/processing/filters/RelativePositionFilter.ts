import { KalmanFilterNode, KalmanFilterOptions } from './KalmanFilterNode';
import { DataFrame } from '../../../data/DataFrame';
import { DataObject } from '../../../data/object/DataObject';
import { RelativePosition } from '../../../data/position/RelativePosition';
import { NodeDataService } from '../../../services/NodeDataService';
import { NodeData } from '../../../services/NodeData';
import { InvalidValueError } from '../../../utils/errors';

/** Options of a {@link RelativePositionFilter}. */
export interface RelativePositionFilterOptions extends KalmanFilterOptions {
    /** Values below this are dropped (the relative position is removed). Default -Infinity. */
    minValue?: number;
    /** Values above this are dropped. Default Infinity. */
    maxValue?: number;
    /**
     * A reference not measured for longer than this (in the relative positions' timestamp unit,
     * the model's TimeService unit) starts a new filter instead of continuing the old one.
     * Default Infinity.
     */
    maxTimeDifference?: number;
}

interface State {
    x: number;
    cov: number;
    /** Timestamp of the last measurement. */
    t: number;
}

/**
 * Cleans relative positions of one kind (distances, RSSI ...) on every object: values outside
 * [minValue, maxValue] are removed, the others are smoothed by a one-dimensional Kalman filter per
 * (object, reference object), whose state restarts after `maxTimeDifference` without a measurement.
 * Filter states are kept in the model's NodeDataService.
 *
 * @example
 * ```ts
 * new RelativePositionFilter(RelativeRSSI, { R: 0.01, Q: 3, minValue: -100, maxValue: 0, maxTimeDifference: 5000 });
 * ```
 */
export class RelativePositionFilter<In extends DataFrame = DataFrame> extends KalmanFilterNode<In> {
    protected minValue: number;
    protected maxValue: number;
    protected maxTimeDifference: number;

    /**
     * @param type the kind of relative position to filter (a RelativePosition class with a numeric value)
     * @param options the Kalman model (R, Q, A, B, C, u), the valid range and the restart interval
     * @throws InvalidValueError when minValue > maxValue or maxTimeDifference is negative
     */
    constructor(
        protected type: new (...args: any[]) => RelativePosition<number>,
        options: RelativePositionFilterOptions = {},
    ) {
        super(
            () => [],
            () => undefined,
            options,
        );
        this.minValue = options.minValue ?? -Infinity;
        this.maxValue = options.maxValue ?? Infinity;
        this.maxTimeDifference = options.maxTimeDifference ?? Infinity;
        if (typeof type !== 'function')
            throw new InvalidValueError('RelativePositionFilter needs a RelativePosition class as its first argument');
        if (!(this.minValue <= this.maxValue)) throw new InvalidValueError(`minValue ${this.minValue} is above maxValue ${this.maxValue}`);
        if (!(this.maxTimeDifference >= 0)) throw new InvalidValueError(`maxTimeDifference must be >= 0, got ${this.maxTimeDifference}`);
    }

    /** Remove the out-of-range values, then filter the others. */
    public async processObject(object: DataObject): Promise<DataObject> {
        const relatives = object.getRelativePositions().filter((r) => r instanceof this.type) as RelativePosition<number>[];
        if (relatives.length === 0) return object;
        const service = this.model!.findDataService<NodeDataService>(NodeData)!;
        const states: Record<string, State> = (await service.findData(this.uid, object.uid)) ?? {};
        for (const r of relatives) {
            const value = r.referenceValue;
            if (typeof value !== 'number' || !Number.isFinite(value)) continue;
            if (value < this.minValue || value > this.maxValue) {
                object.removeRelativePositions(r.referenceObjectUID, this.type);
                continue;
            }
            const prev = states[r.referenceObjectUID];
            const fresh = prev === undefined || r.timestamp - prev.t > this.maxTimeDifference;
            const next = fresh ? this.initState(value) : this.step(prev, value);
            states[r.referenceObjectUID] = { ...next.state, t: r.timestamp };
            r.referenceValue = next.value;
        }
        await service.insertData(this.uid, object.uid, states);
        return object;
    }
}

import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../ObjectProcessingNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { AbsolutePosition } from '../../data/position/AbsolutePosition';
import { TimeUnit } from '../../units';

/** Options of a {@link VelocityProcessingNode}. */
export interface VelocityProcessingOptions extends ObjectProcessingNodeOptions {
    /**
     * How much the position's accuracy grows per unit of distance travelled (dimensionless: 0.1
     * adds 10 cm of uncertainty per metre). Makes a drifting estimate lose against a precise one
     * when merged. Default 0.1.
     */
    accuracyGrowth?: number;
    /** Longest time step applied at once, in seconds; longer gaps are clamped. Default Infinity. */
    maxTimeStep?: number;
}

/**
 * Dead reckoning: moves each object's position by its linear velocity (given in the object's own
 * frame, rotated by its orientation) and turns its orientation by its angular velocity, over the
 * time between the position's timestamp and the frame's `createdTimestamp` (dt), then sets the
 * position's timestamp to the frame's. Integration uses the midpoint orientation, so constant
 * turn rates give arcs, not polygons.
 *
 * @example
 * ```ts
 * // 1 m/s forward for 1 s with a yaw of 90 degrees moves +1 m along y
 * GraphBuilder.create().from(imuSource).via(new VelocityProcessingNode()).to();
 * ```
 */
export class VelocityProcessingNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    declare public options: VelocityProcessingOptions;

    constructor(options: VelocityProcessingOptions = {}) {
        super(options);
    }

    public processObject(object: DataObject, frame: In): DataObject {
        const position = object.position;
        if (!position) return object;
        const time = this.model!.timeService;
        const dt = time.unit.convert(frame.createdTimestamp - position.timestamp, TimeUnit.SECOND);
        if (!(dt > 0)) return object;
        const p = position.extrapolate(Math.min(dt, this.options.maxTimeStep ?? Infinity), this.options.accuracyGrowth ?? 0.1);
        p.timestamp = frame.createdTimestamp;
        object.position = p;
        return object;
    }

    /** Dead-reckon a position `dt` seconds ahead: {@link AbsolutePosition.extrapolate}. */
    public static extrapolate<P extends AbsolutePosition>(position: P, dt: number, accuracyGrowth = 0.1): P {
        return position.extrapolate(dt, accuracyGrowth);
    }
}

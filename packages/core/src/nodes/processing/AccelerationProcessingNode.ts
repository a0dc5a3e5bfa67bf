import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../ObjectProcessingNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { Accelerometer } from '../../data/object/sensors';
import { Acceleration } from '../../data/values/Acceleration';
import { TimeUnit } from '../../units';

/** Options of an {@link AccelerationProcessingNode}. */
export interface AccelerationProcessingOptions extends ObjectProcessingNodeOptions {
    /**
     * Where an object's acceleration comes from. Default: an Accelerometer in the frame whose
     * parent is the object (or the object itself when it is an Accelerometer).
     */
    accelerationOf?: (object: DataObject, frame: DataFrame) => Acceleration | undefined;
    /** Longest time step integrated at once, in seconds. Default 1. */
    maxTimeStep?: number;
}

/**
 * Integrates acceleration into velocity: v += a * dt for each object, with dt from the
 * position's timestamp to the frame's `createdTimestamp` (the timestamp itself is left for a
 * {@link VelocityProcessingNode} after it, which then moves the position). Both are in the
 * object's own frame.
 *
 * @example
 * ```ts
 * .via(new AccelerationProcessingNode()).via(new VelocityProcessingNode())
 * ```
 */
export class AccelerationProcessingNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    declare public options: AccelerationProcessingOptions;

    constructor(options: AccelerationProcessingOptions = {}) {
        super({ objectFilter: (o) => !(o instanceof Accelerometer) || o.parentUID === undefined, ...options });
    }

    public processObject(object: DataObject, frame: In): DataObject {
        const position = object.position;
        if (!position) return object;
        const a = this.options.accelerationOf ? this.options.accelerationOf(object, frame) : defaultAcceleration(object, frame);
        if (!a) return object;
        const dt = Math.min(
            this.model!.timeService.unit.convert(frame.createdTimestamp - position.timestamp, TimeUnit.SECOND),
            this.options.maxTimeStep ?? 1,
        );
        if (!(dt > 0)) return object;
        position.velocity.linear.addScaledVector(a, dt);
        return object;
    }
}

function defaultAcceleration(object: DataObject, frame: DataFrame): Acceleration | undefined {
    if (object instanceof Accelerometer) return object.value;
    const sensor = frame.getObjects(Accelerometer).find((s) => s.parentUID === object.uid);
    return sensor?.value;
}

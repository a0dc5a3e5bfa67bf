import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../ObjectProcessingNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { AbsolutePosition } from '../../data/position/AbsolutePosition';
import { Orientation } from '../../data/values/Orientation';
import { Accuracy1D } from '../../data/values/Accuracy1D';
import { Quaternion } from '../../math/Quaternion';
import { Vector3 } from '../../math/Vector3';
import { LengthUnit, TimeUnit } from '../../units';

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
        const p = VelocityProcessingNode.extrapolate(
            position,
            Math.min(dt, this.options.maxTimeStep ?? Infinity),
            this.options.accuracyGrowth ?? 0.1,
        );
        p.timestamp = frame.createdTimestamp;
        object.position = p;
        return object;
    }

    /**
     * Dead-reckon a position `dt` seconds ahead: move it by its linear velocity (body frame,
     * rotated by the midpoint orientation) and turn it by its angular velocity. The accuracy grows
     * by `accuracyGrowth` times the distance travelled. Returns a new position (the timestamp is
     * left to the caller).
     */
    public static extrapolate<P extends AbsolutePosition>(position: P, dt: number, accuracyGrowth = 0.1): P {
        const p = position.clone();
        if (!(dt > 0)) return p;
        const linear = p.velocity.linear;
        const angular = p.velocity.angular;
        const q = p.orientation ? new Quaternion().copy(p.orientation) : new Quaternion();
        const w = angular.length();
        const half = w > 0 ? q.clone().multiply(new Quaternion().setFromAxisAngle(angular.clone().divideScalar(w), (w * dt) / 2)) : q;
        const displacement = new Vector3().copy(linear).applyQuaternion(half).multiplyScalar(dt); // metres
        const distance = displacement.length();
        if (distance > 0) p.fromVector(p.toVector3(LengthUnit.METER).add(displacement), LengthUnit.METER);
        if (w > 0) {
            const next = q.clone().multiply(new Quaternion().setFromAxisAngle(angular.clone().divideScalar(w), w * dt));
            p.orientation = Orientation.fromQuaternion(next.normalize());
        }
        if (accuracyGrowth > 0 && distance > 0) {
            const acc = p.accuracy;
            p.accuracy = new Accuracy1D(
                acc.valueOf() + accuracyGrowth * LengthUnit.METER.convert(distance, acc.unit as LengthUnit),
                acc.unit,
            );
        }
        return p;
    }
}

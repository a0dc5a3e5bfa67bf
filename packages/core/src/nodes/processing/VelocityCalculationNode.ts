import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../ObjectProcessingNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { LinearVelocity } from '../../data/values/LinearVelocity';
import { AngularVelocity } from '../../data/values/AngularVelocity';
import { Quaternion } from '../../math/Quaternion';
import { Vector3 } from '../../math/Vector3';
import { AxisAngle } from '../../math/AxisAngle';
import { LengthUnit, TimeUnit } from '../../units';
import { NodeDataService } from '../../services/NodeDataService';
import { NodeData } from '../../services/NodeData';
import { ServiceNotFoundError } from '../../utils/errors';

/** Options of a {@link VelocityCalculationNode}. */
export interface VelocityCalculationOptions extends ObjectProcessingNodeOptions {
    /** Shortest time between two positions used, in seconds (shorter steps keep the last velocity). Default 1e-6. */
    minTimeStep?: number;
}

interface State {
    x: number;
    y: number;
    z: number;
    t: number;
    q?: [number, number, number, number];
}

/**
 * Computes each object's velocity from its successive positions: the linear velocity (m/s, in
 * the object's own frame, given its orientation) and the angular velocity (rad/s) from the change
 * of orientation. The previous position is kept per object in the NodeDataService. This is the
 * "velocity calculation" of the paper's demonstrator, which turns the Sphero's own position into
 * a displacement that can be applied to the fused position.
 *
 * @example
 * ```ts
 * GraphBuilder.create().from(spheroPosition).via(new VelocityCalculationNode()).to("internal");
 * ```
 */
export class VelocityCalculationNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    declare public options: VelocityCalculationOptions;

    constructor(options: VelocityCalculationOptions = {}) {
        super(options);
        this.on('build', () => {
            if (!this.model!.findDataService(NodeData)) throw new ServiceNotFoundError('VelocityCalculationNode needs a NodeDataService');
        });
    }

    public async processObject(object: DataObject): Promise<DataObject> {
        const p = object.position;
        if (!p) return object;
        const service = this.model!.findDataService<NodeDataService>(NodeData)!;
        const prev = await service.findData<State>(this.uid, object.uid);
        const v = p.toVector3(LengthUnit.METER);
        const q = p.orientation;
        const state: State = { x: v.x, y: v.y, z: v.z, t: p.timestamp, q: q ? [q.x, q.y, q.z, q.w] : undefined };
        if (prev) {
            const dt = this.model!.timeService.unit.convert(p.timestamp - prev.t, TimeUnit.SECOND);
            if (dt >= (this.options.minTimeStep ?? 1e-6)) {
                const world = new Vector3(v.x - prev.x, v.y - prev.y, v.z - prev.z).divideScalar(dt);
                const orientation = q ? new Quaternion(q.x, q.y, q.z, q.w) : new Quaternion();
                p.velocity.linear = new LinearVelocity().copy(world.applyQuaternion(orientation.clone().invert()));
                if (q && prev.q) {
                    const before = new Quaternion(prev.q[0], prev.q[1], prev.q[2], prev.q[3]);
                    const delta = AxisAngle.fromQuaternion(before.clone().invert().multiply(orientation));
                    let angle = delta.angle!;
                    if (angle > Math.PI) angle -= 2 * Math.PI;
                    p.velocity.angular = new AngularVelocity().copy(delta.normalize().multiplyScalar(angle / dt));
                }
            } else {
                return object;
            }
        }
        await service.insertData(this.uid, object.uid, state);
        return object;
    }
}

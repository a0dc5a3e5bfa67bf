import { Matrix4 } from '../../math/Matrix4';
import { Vector3 } from '../../math/Vector3';
import { Quaternion } from '../../math/Quaternion';
import { AbsolutePosition } from './AbsolutePosition';
import { Orientation } from '../values/Orientation';
import { Absolute3DPosition } from './Absolute3DPosition';
import { DataSerializer } from '../../serialization/DataSerializer';

/**
 * A pose: a position and an orientation as one rigid transformation matrix (the WebXR/ROS
 * notion). Build it from an absolute position and read both back.
 *
 * @example
 * ```ts
 * const pose = Pose.fromPosition(object.getPosition());
 * const { position, orientation } = pose.toPositionOrientation();
 * ```
 */
export class Pose extends Matrix4 {
    /** The pose of a position (its vector and orientation; identity orientation if it has none). */
    public static fromPosition(position: AbsolutePosition): Pose {
        const pose = new Pose();
        pose.compose(position.toVector3(), position.orientation ?? new Quaternion(), new Vector3(1, 1, 1));
        return pose;
    }

    /** The translation and orientation of this pose. */
    /** The translation of this pose as a 3D position (metres). */
    public get position(): Absolute3DPosition {
        const { position } = this.toPositionOrientation();
        return new Absolute3DPosition(position.x, position.y, position.z);
    }

    /** The rotation of this pose. */
    public get orientation(): Orientation {
        return this.toPositionOrientation().orientation;
    }

    public toPositionOrientation(): { position: Vector3; orientation: Orientation } {
        const position = new Vector3();
        const orientation = new Orientation();
        this.decompose(position, orientation, new Vector3());
        return { position, orientation };
    }
}

DataSerializer.registerType(Pose, { name: 'Pose', members: { elements: { kind: 'array', type: Number } } });

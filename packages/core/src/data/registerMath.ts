import { DataSerializer } from '../serialization/DataSerializer';
import { Vector2 } from '../math/Vector2';
import { Vector3 } from '../math/Vector3';
import { Vector4 } from '../math/Vector4';
import { Quaternion } from '../math/Quaternion';
import { Euler } from '../math/Euler';
import { Matrix3 } from '../math/Matrix3';
import { Matrix4 } from '../math/Matrix4';
import { AxisAngle } from '../math/AxisAngle';

// The math classes extend three.js and cannot carry decorators on inherited fields, so they are
// registered here. Quaternion and Euler keep their values in underscored fields behind accessors.
DataSerializer.registerType(Vector2, { name: 'Vector2', members: { x: Number, y: Number } });
DataSerializer.registerType(Vector3, { name: 'Vector3', members: { x: Number, y: Number, z: Number } });
DataSerializer.registerType(Vector4, { name: 'Vector4', members: { x: Number, y: Number, z: Number, w: Number } });
// without an angle in the document, an axis-angle is a rotation vector
DataSerializer.registerType(AxisAngle, { name: 'AxisAngle', members: { angle: Number }, initializer: () => new AxisAngle(0, 0, 0) });
DataSerializer.registerType(Quaternion, {
    name: 'Quaternion',
    members: {
        _x: { key: 'x', type: Number },
        _y: { key: 'y', type: Number },
        _z: { key: 'z', type: Number },
        _w: { key: 'w', type: Number },
    },
});
DataSerializer.registerType(Euler, {
    name: 'Euler',
    members: {
        _x: { key: 'x', type: Number },
        _y: { key: 'y', type: Number },
        _z: { key: 'z', type: Number },
        _order: { key: 'order', type: String },
    },
});
DataSerializer.registerType(Matrix3, { name: 'Matrix3', members: { elements: { kind: 'array', type: Number } } });
DataSerializer.registerType(Matrix4, { name: 'Matrix4', members: { elements: { kind: 'array', type: Number } } });

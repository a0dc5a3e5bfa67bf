import { expect } from 'chai';
import { Euler, Quaternion, Matrix4, AxisAngle, Vector3, AngleUnit, InvalidValueError } from '../../src';

const close = (a: ArrayLike<number>, b: ArrayLike<number>, eps = 1e-12) => {
    expect(a.length).to.equal(b.length);
    for (let i = 0; i < a.length; i++) expect(a[i], `element ${i}`).to.be.closeTo(b[i], eps);
};

describe('rotation helpers', () => {
    it('Euler.toRotationMatrix: 90 degrees about Z maps +X to +Y', () => {
        const m = new Euler(0, 0, 90, 'XYZ', AngleUnit.DEGREE).toRotationMatrix();
        expect(m).to.be.instanceOf(Matrix4);
        close(new Vector3(1, 0, 0).applyMatrix4(m).toArray(), [0, 1, 0]);
    });

    it('Euler.fromRotationMatrix inverts toRotationMatrix; toVector gives (x, y, z)', () => {
        const e = new Euler(0.3, -0.4, 1.2, 'XYZ');
        const back = Euler.fromRotationMatrix(e.toRotationMatrix(), 'XYZ');
        expect(back).to.be.instanceOf(Euler);
        close(back.toVector().toArray(), [0.3, -0.4, 1.2]);
        expect(e.toVector()).to.be.instanceOf(Vector3);
    });

    it('Quaternion.fromEuler accepts an Euler, a vector, {x,y,z} and [x,y,z] alike', () => {
        const ref = Quaternion.fromEuler(new Euler(Math.PI / 4, Math.PI / 2, 0));
        for (const q of [
            Quaternion.fromEuler(new Vector3(Math.PI / 4, Math.PI / 2, 0)),
            Quaternion.fromEuler({ x: Math.PI / 4, y: Math.PI / 2, z: 0 }),
            Quaternion.fromEuler([Math.PI / 4, Math.PI / 2, 0]),
        ]) {
            close(q.toArray(), ref.toArray());
        }
        expect(() => Quaternion.fromEuler([1, NaN, 0])).to.throw(InvalidValueError, /three finite numbers/);
    });

    it('Quaternion.fromAxisAngle: an axis and an angle, or a rotation vector', () => {
        const a = Quaternion.fromAxisAngle(new Vector3(0, 0, 1), Math.PI / 2);
        const b = Quaternion.fromAxisAngle([0, 0, Math.PI / 2]);
        const c = Quaternion.fromAxisAngle(new AxisAngle(0, 0, 2, Math.PI / 2));
        close(b.toArray(), a.toArray());
        close(c.toArray(), a.toArray());
        close(a.toArray(), [0, 0, Math.SQRT1_2, Math.SQRT1_2]);
        close(Quaternion.fromAxisAngle([0, 0, 0]).toArray(), [0, 0, 0, 1]);
    });

    it('Quaternion.toRotationMatrix and toAxisAngle', () => {
        const q = Quaternion.fromAxisAngle(new Vector3(0, 1, 0), 0.5);
        close(q.toRotationMatrix().elements, new Matrix4().makeRotationY(0.5).elements);
        const aa = q.toAxisAngle(); // a rotation vector: the axis scaled by the angle, no angle
        expect(aa).to.be.instanceOf(AxisAngle);
        close([aa.x, aa.y, aa.z], [0, 0.5, 0]);
        expect(aa.angle).to.equal(undefined);
        expect(aa.length()).to.be.closeTo(0.5, 1e-15); // the angle
        close(aa.toQuaternion().toArray(), q.toArray());
    });

    it('Matrix4.fromArray takes rows or three.js column-major numbers; round rounds', () => {
        const rows = Matrix4.fromArray([
            [1, 2, 3, 4],
            [5, 6, 7, 8],
            [9, 10, 11, 12],
            [13, 14, 15, 16],
        ]);
        expect(rows.elements.slice(0, 4)).to.eql([1, 5, 9, 13]);
        const flat = Matrix4.fromArray(rows.elements);
        expect(flat.equals(rows)).to.equal(true);
        expect(Matrix4.round(new Matrix4().makeRotationZ(Math.PI / 4), 3).elements.slice(0, 2)).to.eql([0.707, 0.707]);
    });
});

describe('Pose members', () => {
    it('position and orientation of a pose, and a serialisation round trip', async () => {
        const { Pose, Absolute3DPosition, Orientation, DataSerializer } = await import('../../src');
        const p = new Absolute3DPosition(10, 20, 5);
        p.orientation = Orientation.fromEuler({ yaw: 50, pitch: 20, roll: 10, unit: AngleUnit.DEGREE });
        const pose = Pose.fromPosition(p);
        expect(pose.position).to.be.instanceOf(Absolute3DPosition);
        close(pose.position.toVector3().toArray(), [10, 20, 5]);
        close(pose.orientation.toArray(), p.orientation.toArray());
        close(pose.orientation.toEuler('ZYX').toVector(AngleUnit.DEGREE).toArray(), [10, 20, 50], 1e-9);
        const json = DataSerializer.serialize(pose);
        expect(json.__type).to.equal('Pose');
        const back = DataSerializer.deserialize<InstanceType<typeof Pose>>(json);
        expect(back).to.be.instanceOf(Pose);
        close(back.elements, pose.elements);
    });
});

import { expect } from 'chai';
import * as THREE from 'three';
import { AngleUnit, AxisAngle, Euler, InvalidValueError, Matrix4, Quaternion, Vector2, Vector3, Vector4 } from '../../src';

const close = (a: ArrayLike<number>, b: ArrayLike<number>, eps = 1e-12) => {
    expect(a.length).to.equal(b.length);
    for (let i = 0; i < a.length; i++) expect(a[i], `element ${i}`).to.be.closeTo(b[i], eps);
};

// Rotations used below: a yaw of 90 degrees is q = (0, 0, sin 45, cos 45); Euler (pi/2, 0, pi/2)
// is two quarter turns whose quaternion depends on the order: XYZ composes Rx then Rz applied
// in the frame as qx * qz, ZYX as qz * qx (three.js's setFromEuler conventions).
const h = Math.SQRT1_2;
const qx = new THREE.Quaternion(h, 0, 0, h);
const qz = new THREE.Quaternion(0, 0, h, h);
const xyz = qx.clone().multiply(qz); // (0.5, -0.5, 0.5, 0.5)
const zyx = qz.clone().multiply(qx); // (0.5, 0.5, 0.5, 0.5)

describe('math conversions between rotations', () => {
    describe('Quaternion.fromEuler', () => {
        it('an Euler keeps its own order unless another one is asked for', () => {
            close(xyz.toArray(), [0.5, -0.5, 0.5, 0.5]);
            close(zyx.toArray(), [0.5, 0.5, 0.5, 0.5]);
            close(Quaternion.fromEuler(new Euler(Math.PI / 2, 0, Math.PI / 2, 'ZYX')).toArray(), zyx.toArray());
            close(Quaternion.fromEuler(new Euler(Math.PI / 2, 0, Math.PI / 2, 'XYZ'), 'ZYX').toArray(), zyx.toArray());
            close(Quaternion.fromEuler(new Euler(Math.PI / 2, 0, Math.PI / 2, 'ZYX'), 'XYZ').toArray(), xyz.toArray());
            close(Quaternion.fromEuler(new Euler(Math.PI / 2, 0, Math.PI / 2, 'ZYX'), 'ZYX').toArray(), zyx.toArray());
        });

        it('an Euler with an angle that is not finite is refused like a vector', () => {
            expect(() => Quaternion.fromEuler(new Euler(NaN, 0, 0))).to.throw(InvalidValueError, 'Quaternion.fromEuler needs three finite numbers');
            expect(() => Quaternion.fromEuler(new Euler(0, 0, Infinity, 'ZYX'), 'XYZ')).to.throw(
                InvalidValueError,
                'Quaternion.fromEuler needs three finite numbers',
            );
        });

        it("a vector or array is read in the order given, else an object's own order, else XYZ", () => {
            close(Quaternion.fromEuler([Math.PI / 2, 0, Math.PI / 2]).toArray(), xyz.toArray());
            close(Quaternion.fromEuler([Math.PI / 2, 0, Math.PI / 2], 'ZYX').toArray(), zyx.toArray());
            const withOrder = { x: Math.PI / 2, y: 0, z: Math.PI / 2, order: 'ZYX' };
            close(Quaternion.fromEuler(withOrder).toArray(), zyx.toArray());
            close(Quaternion.fromEuler(withOrder, 'XYZ').toArray(), xyz.toArray());
        });

        it('a missing y or z counts as 0; bad input is an InvalidValueError naming the method', () => {
            close(Quaternion.fromEuler({ x: Math.PI / 2 } as any).toArray(), qx.toArray());
            close(Quaternion.fromEuler([Math.PI / 2]).toArray(), qx.toArray());
            expect(() => Quaternion.fromEuler([NaN, 0, 0])).to.throw(
                InvalidValueError,
                'Quaternion.fromEuler needs three finite numbers, got [null,0,0]',
            );
            expect(() => Quaternion.fromEuler(undefined as any)).to.throw(
                InvalidValueError,
                'Quaternion.fromEuler needs three finite numbers',
            );
            expect(() => Quaternion.fromEuler(null as any)).to.throw(
                InvalidValueError,
                'Quaternion.fromEuler needs three finite numbers, got null',
            );
        });
    });

    describe('Quaternion.fromAxisAngle', () => {
        it("an explicit angle wins over an AxisAngle's own", () => {
            close(Quaternion.fromAxisAngle(new AxisAngle(0, 0, 1, 0.3), Math.PI / 2).toArray(), qz.toArray());
            close(Quaternion.fromAxisAngle(new AxisAngle(0, 0, 1, Math.PI / 2)).toArray(), qz.toArray());
        });

        it('a plain object is a rotation vector even when it carries an angle field', () => {
            // (0, 0, 1) as a rotation vector: 1 radian about z, q = (0, 0, sin 0.5, cos 0.5)
            const q = Quaternion.fromAxisAngle({ x: 0, y: 0, z: 1, angle: 2 } as any);
            close(q.toArray(), [0, 0, Math.sin(0.5), Math.cos(0.5)]);
        });

        it('bad input is an InvalidValueError naming the method', () => {
            expect(() => Quaternion.fromAxisAngle([0, Infinity, 0])).to.throw(
                InvalidValueError,
                'Quaternion.fromAxisAngle needs three finite numbers',
            );
        });
    });

    describe('Quaternion back to other forms', () => {
        it('toAxisAngle of an oblique rotation is the unit axis times the angle', () => {
            // axis (1, -2, 2) / 3, angle 0.9
            const axis = new Vector3(1, -2, 2).normalize();
            const aa = new Quaternion().setFromAxisAngle(axis, 0.9).toAxisAngle();
            close([aa.x, aa.y, aa.z], [0.3, -0.6, 0.6]);
        });

        it('fromRotationMatrix and toEuler (default XYZ)', () => {
            const q = Quaternion.fromRotationMatrix(new Matrix4().makeRotationZ(Math.PI / 2));
            expect(q).to.be.instanceOf(Quaternion);
            close(q.toArray(), qz.toArray());
            const e = Quaternion.fromEuler([0.2, -0.3, 0.4], 'XYZ').toEuler();
            expect(e).to.be.instanceOf(Euler);
            expect(e.order).to.equal('XYZ');
            close([e.x, e.y, e.z], [0.2, -0.3, 0.4]);
            expect(Quaternion.fromEuler([0.2, -0.3, 0.4], 'ZYX').toEuler('ZYX').order).to.equal('ZYX');
        });
    });

    describe('Euler', () => {
        it('fromVector reads angles in a unit, with order XYZ by default; roll, pitch and yaw are x, y, z', () => {
            const e = Euler.fromVector(new Vector3(90, 45, -30), undefined, AngleUnit.DEGREE);
            expect(e).to.be.instanceOf(Euler);
            expect(e.order).to.equal('XYZ');
            close([e.roll, e.pitch, e.yaw], [Math.PI / 2, Math.PI / 4, -Math.PI / 6]);
            expect(Euler.fromVector(new Vector3(1, 2, 3), 'ZXY').order).to.equal('ZXY');
            close(Euler.fromVector(new Vector3(1, 2, 3)).toArrayIn(), [1, 2, 3]);
            close(e.toArrayIn(AngleUnit.DEGREE), [90, 45, -30]);
        });

        it('fromRotationMatrix defaults to XYZ', () => {
            const e = Euler.fromRotationMatrix(new Euler(0.1, 0.2, 0.3).toRotationMatrix());
            expect(e.order).to.equal('XYZ');
            close([e.x, e.y, e.z], [0.1, 0.2, 0.3]);
        });
    });

    describe('Matrix4 and vectors', () => {
        it('rotationFromQuaternion, and isFinite checks every element', () => {
            const m = Matrix4.rotationFromQuaternion(qz);
            expect(m).to.be.instanceOf(Matrix4);
            close(new Vector3(1, 0, 0).applyMatrix4(m).toArray(), [0, 1, 0]);
            expect(m.isFinite()).to.equal(true);
            const bad = new Matrix4();
            bad.elements[7] = NaN;
            expect(bad.isFinite()).to.equal(false);
        });

        it('fromArray of Vector2, Vector3 and Vector4 keeps the class', () => {
            const v2 = Vector2.fromArray([1, 2]);
            expect(v2).to.be.instanceOf(Vector2);
            expect(v2.toArray()).to.deep.equal([1, 2]);
            const v3 = Vector3.fromArray([1, 2, 3]);
            expect(v3).to.be.instanceOf(Vector3);
            expect(v3.toArray()).to.deep.equal([1, 2, 3]);
            const v4 = Vector4.fromArray([1, 2, 3, 4]);
            expect(v4).to.be.instanceOf(Vector4);
            expect(v4.toArray()).to.deep.equal([1, 2, 3, 4]);
        });
    });

    it('an AxisAngle without an angle is a rotation vector (angle undefined)', () => {
        const v = new AxisAngle(0, 0, 2);
        expect(v.angle).to.equal(undefined);
        close(v.toQuaternion().toArray(), [0, 0, Math.sin(1), Math.cos(1)]);
    });
});

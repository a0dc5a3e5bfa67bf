import { expect } from 'chai';
import {
    ReferenceSpace, Absolute2DPosition, Absolute3DPosition, DataObject, AngleUnit, LengthUnit, Orientation, Euler, Matrix4,
    LinearVelocity, AngularVelocity, Vector3, Accuracy1D, InvalidValueError, GeographicalPosition, Accuracy2D, Accuracy3D,
} from '../../src';
import * as THREE from 'three';

const close = (v: Vector3, x: number, y: number, z: number, eps = 1e-9) => {
    expect(v.x).to.be.closeTo(x, eps);
    expect(v.y).to.be.closeTo(y, eps);
    expect(v.z).to.be.closeTo(z, eps);
};

describe('ReferenceSpace', () => {
    const global = new ReferenceSpace(undefined, 'global-test');

    it('translation: the paper\'s (5, 5, 5) in a space translated by (10, 10, 0) is stored as (-5, -5, 5)', () => {
        const space = new ReferenceSpace(global).translation(10, 10, 0).scale(1, 1, 0);
        const o = new DataObject();
        o.setPosition(new Absolute3DPosition(5, 5, 5), space);
        close(o.getPosition()!.toVector3(), -5, -5, 5);
        close(o.getPosition(space)!.toVector3(), 5, 5, 5);
        expect(o.getPosition(space)!.referenceSpaceUID).to.equal(space.uid);
    });

    it('rotation of 90 degrees about Z turns (1, 0) into (0, 1), with orientation and angular velocity', () => {
        const space = new ReferenceSpace(global).rotation(0, 0, 90, AngleUnit.DEGREE);
        const p = new Absolute2DPosition(1, 0);
        p.orientation = Orientation.fromEuler({ yaw: 0 });
        p.velocity.linear = new LinearVelocity(1, 0, 0);
        p.velocity.angular = new AngularVelocity(1, 0, 0);
        const t = space.transform(p);
        close(t.toVector3(), 0, 1, 0);
        expect(t.orientation!.toYawPitchRoll(AngleUnit.DEGREE).yaw).to.be.closeTo(90, 1e-9);
        // the body-frame linear velocity keeps its components; the angular velocity vector turns
        close(t.velocity.linear, 1, 0, 0);
        close(t.velocity.angular, 0, 1, 0);
        // and back
        const back = space.transform(t, { inverse: true });
        close(back.toVector3(), 1, 0, 0);
        expect(back.orientation!.toYawPitchRoll(AngleUnit.DEGREE).yaw).to.be.closeTo(0, 1e-9);
        expect(p.toVector3().x).to.equal(1); // the input is not changed
    });

    it('scale scales position, linear velocity and accuracy', () => {
        const space = new ReferenceSpace(global).scale(4, 4, 4);
        const p = new Absolute3DPosition(1, 2, 3);
        p.accuracy = 0.5;
        p.velocity.linear = new LinearVelocity(0.25, 0, 0);
        const t = space.transform(p);
        close(t.toVector3(), 4, 8, 12);
        expect(t.accuracy.valueOf()).to.be.closeTo(2, 1e-12);
        close(t.velocity.linear, 1, 0, 0);
        const back = space.transform(t, { inverse: true });
        close(back.toVector3(), 1, 2, 3);
        expect(back.accuracy.valueOf()).to.be.closeTo(0.5, 1e-12);
    });

    it('a perspective transform and its inverse round-trip to 1e-9', () => {
        const m = Matrix4.fromRows([
            [1.2, 0.1, 0, 3],
            [0.05, 0.9, 0, -2],
            [0, 0, 1, 0],
            [0.001, 0.002, 0, 1],
        ]);
        const space = new ReferenceSpace(global).perspective(m);
        for (const [x, y] of [[0, 0], [100, 50], [-30, 20], [640, 480]]) {
            const p = new Absolute2DPosition(x, y);
            const t = space.transform(p);
            const w = 0.001 * x + 0.002 * y + 1;
            close(t.toVector3(), (1.2 * x + 0.1 * y + 3) / w, (0.05 * x + 0.9 * y - 2) / w, 0, 1e-9);
            close(space.transform(t, { inverse: true }).toVector3(), x, y, 0, 1e-9);
        }
        expect(() => new ReferenceSpace().perspective(new Matrix4().makeScale(1, 0, 1))).to.throw(/invertible/);
    });

    it('a unit change cm -> m expresses positions in the space unit', () => {
        const space = new ReferenceSpace(global).unit(LengthUnit.METER);
        const p = new Absolute2DPosition(150, 250, LengthUnit.CENTIMETER);
        p.accuracy = 10;
        const t = space.transform(p);
        expect(t.unit).to.equal(LengthUnit.METER);
        close(t.toVector3(), 1.5, 2.5, 0, 1e-12);
        expect(t.accuracy).to.be.instanceOf(Accuracy1D);
        expect(t.accuracy.valueOf()).to.be.closeTo(0.1, 1e-12);
        expect(t.accuracy.unit).to.equal(LengthUnit.METER);
    });

    it('lengths are in the space\'s unit: one point given in m, cm and mm lands on one global point', () => {
        // a room in cm, turned 90 degrees, its origin 10 cm along x and y; the point (1, 2, 3) m in it
        const room = new ReferenceSpace(global).unit(LengthUnit.CENTIMETER).rotation(0, 0, 90, AngleUnit.DEGREE).translation(10, 10, 0);
        const given = [
            new Absolute3DPosition(1, 2, 3, LengthUnit.METER),
            new Absolute3DPosition(100, 200, 300, LengthUnit.CENTIMETER),
            new Absolute3DPosition(1000, 2000, 3000, LengthUnit.MILLIMETER),
        ];
        for (const p of given) {
            const o = new DataObject();
            o.setPosition(p, room);
            // (100, 200, 300) cm - (10, 10, 0) cm = (90, 190, 300) cm in the room, turned back by -90 degrees
            const stored = o.getPosition()!;
            expect(stored.unit).to.equal(LengthUnit.CENTIMETER);
            close(stored.toVector3(LengthUnit.METER), 1.9, -0.9, 3, 1e-12);
            const back = o.getPosition(room)!;
            expect(back.unit).to.equal(LengthUnit.CENTIMETER);
            close(back.toVector3(LengthUnit.METER), 1, 2, 3, 1e-12);
        }
        // the accuracy is converted with the position: 5 mm is 0.5 cm
        const p = new Absolute3DPosition(1000, 2000, 3000, LengthUnit.MILLIMETER);
        p.accuracy = 5;
        const t = room.transform(p);
        expect(t.accuracy.unit).to.equal(LengthUnit.CENTIMETER);
        expect(t.accuracy.valueOf()).to.be.closeTo(0.5, 1e-12);
        expect(() => new ReferenceSpace().unit(AngleUnit.DEGREE as any)).to.throw(InvalidValueError, /must be a LengthUnit, not degree/);
    });

    it('nested spaces with their own units: a building in m, a room in cm, a unit-less desk in the room', () => {
        const building = new ReferenceSpace(global).unit(LengthUnit.METER).translation(-100, 0, 0);
        const room = new ReferenceSpace(building).unit(LengthUnit.CENTIMETER).translation(-250, -50, 0);
        const desk = new ReferenceSpace(room).translation(-20, 0, 0); // takes the room's cm
        expect(desk.effectiveUnit).to.equal(LengthUnit.CENTIMETER);
        for (const p of [new Absolute3DPosition(0.1, 0.2, 0), new Absolute3DPosition(10, 20, 0, LengthUnit.CENTIMETER)]) {
            const o = new DataObject();
            o.setPosition(p, desk);
            // desk (10, 20) cm -> room (30, 20) cm -> building (2.8, 0.7) m -> global (102.8, 0.7) m
            const stored = o.getPosition()!;
            expect(stored.unit).to.equal(LengthUnit.METER);
            close(stored.toVector3(), 102.8, 0.7, 0, 1e-12);
            close(o.getPosition(desk)!.toVector3(LengthUnit.METER), 0.1, 0.2, 0, 1e-12);
        }
    });

    it('composes a 3-level parent chain (room in floor in building)', () => {
        const building = new ReferenceSpace(global).translation(100, 0, 0);
        const floor = new ReferenceSpace(building).translation(0, 0, -3); // the second floor is 3 m up
        const room = new ReferenceSpace(floor).rotation(0, 0, 90, AngleUnit.DEGREE).translation(0, 5, 0);
        const global3 = new Absolute3DPosition(-100, 1, 3);
        // global -> building (x+100) -> floor (z-3) -> room (rotate 90, then y+5)
        const inRoom = room.transform(global3);
        close(inRoom.toVector3(), -1, 5, 0);
        close(room.transform(inRoom, { inverse: true }).toVector3(), -100, 1, 3);
        const o = new DataObject();
        o.setPosition(new Absolute3DPosition(0, 0, 0), room);
        close(o.getPosition()!.toVector3(), -105, 0, 3); // the room's origin in global coordinates
        expect(room.parentUID).to.equal(floor.uid);
    });

    it('the paper\'s video space maps warped pixel (1040, 800) to (0, 0) and (0, 0) to (260, 200) cm', () => {
        const videoSpace = new ReferenceSpace(global)
            .translation(1040, 800)
            .rotation(new Euler(180, 180, 0, 'ZXY', AngleUnit.DEGREE))
            .scale(4, 4);
        const corner = new Absolute2DPosition(1040, 800, LengthUnit.CENTIMETER);
        close(videoSpace.transform(corner, { inverse: true }).toVector3(), 0, 0, 0, 1e-9);
        const origin = new Absolute2DPosition(0, 0, LengthUnit.CENTIMETER);
        close(videoSpace.transform(origin, { inverse: true }).toVector3(), 260, 200, 0, 1e-9);
    });

    it('is a serialisable DataObject', () => {
        expect(new ReferenceSpace()).to.be.instanceOf(DataObject);
    });
});

describe('positions', () => {
    it('reject NaN and infinite coordinates where a position is set', () => {
        const o = new DataObject();
        expect(() => o.setPosition(new Absolute2DPosition(NaN, 1))).to.throw(/non-finite coordinate \(NaN, 1, 0\)/);
        expect(() => (o.position = new Absolute3DPosition(0, Infinity, 0))).to.throw(/non-finite/);
        expect(o.position).to.equal(undefined);
        const p = new Absolute2DPosition(1, 1);
        expect(() => (p.accuracy = NaN)).to.throw(/Invalid accuracy/);
    });

    it('a number accuracy becomes a 1D accuracy in the position\'s unit; the default is 1', () => {
        const p = new Absolute2DPosition(1, 2, LengthUnit.CENTIMETER);
        expect(p.accuracy.valueOf()).to.equal(1);
        expect(p.accuracy.unit).to.equal(LengthUnit.CENTIMETER);
        p.accuracy = 5;
        expect(p.accuracy).to.be.instanceOf(Accuracy1D);
        expect(p.accuracy.valueIn(LengthUnit.METER)).to.be.closeTo(0.05, 1e-12);
    });

    it('convert units, measure distances and angles, clone deeply', () => {
        const a = new Absolute2DPosition(0, 0);
        const b = new Absolute2DPosition(300, 400, LengthUnit.CENTIMETER);
        expect(a.distanceTo(b)).to.be.closeTo(5, 1e-12);
        expect(a.angleTo(b)).to.be.closeTo(Math.atan2(4, 3), 1e-12);
        const c = b.clone();
        c.x = 1;
        expect(b.x).to.equal(300);
        expect(c.unit).to.equal(LengthUnit.CENTIMETER);
        close(b.toVector3(LengthUnit.METER), 3, 4, 0, 1e-12);
    });
});

describe('ReferenceSpace: arguments, chains and what a transform carries', () => {
    it('a parent given to the constructor is the parent, by uid too; clearing it clears the uid', () => {
        const root = new ReferenceSpace(undefined, 'root');
        const child = new ReferenceSpace(root, 'child');
        expect([child.parent, child.parentUID]).to.eql([root, 'root']);
        child.parent = undefined;
        expect([child.parent, child.parentUID]).to.eql([undefined, undefined]);
        expect(new ReferenceSpace().parentUID).to.equal(undefined);
    });

    it('scale, rotation and unit reject what they cannot use with an InvalidValueError naming it', () => {
        const s = new ReferenceSpace(undefined, 'args');
        expect(() => s.scale(1, NaN)).to.throw(InvalidValueError, 'Invalid scale (1, NaN, 1)');
        expect(() => s.scale(1, 1, Infinity)).to.throw(InvalidValueError, 'Invalid scale (1, 1, Infinity)');
        expect(() => s.rotation(1, NaN, 0)).to.throw(InvalidValueError, 'Invalid rotation 1,NaN,0');
        expect(() => s.rotation(null as any)).to.throw(InvalidValueError, 'Invalid rotation null');
        expect(() => s.rotation({ yaw: 90, speed: 1 } as any)).to.throw(InvalidValueError, 'Invalid rotation {"yaw":90,"speed":1}');
        expect(() => s.rotation({ yaw: 'north' } as any)).to.throw(InvalidValueError);
        expect(() => s.rotation({ yaw: 90, unit: 'degree' } as any)).to.throw(InvalidValueError);
        // angles that are not finite, in every form the rotation takes
        s.rotation(0, 0, 1);
        const before = s.rotationQuaternion.toArray();
        expect(() => s.rotation({ yaw: NaN })).to.throw(InvalidValueError, 'Invalid rotation {"yaw":null}');
        expect(() => s.rotation({ x: 0, y: Infinity, z: 0 })).to.throw(InvalidValueError);
        expect(() => s.rotation(new Euler(NaN, 0, 0))).to.throw(InvalidValueError, 'Invalid rotation {"isEuler":true,"_x":null,"_y":0,"_z":0');
        expect(() => s.rotation(new THREE.Quaternion(0, 0, NaN, 1))).to.throw(InvalidValueError, 'Invalid rotation [0,0,null,1]');
        expect(s.rotationQuaternion.toArray()).to.eql(before);
        s.rotation(0, 0, 0);
        expect(() => s.unit('meter' as any)).to.throw(InvalidValueError, "A reference space's unit must be a LengthUnit, not meter");
        expect(() => s.unit({ name: 'furlong' } as any)).to.throw(InvalidValueError, "A reference space's unit must be a LengthUnit, not furlong");
        // nothing was changed by the refused calls
        expect(s.scaleVector.toArray()).to.eql([1, 1, 1]);
        expect(s.lengthUnit).to.equal(undefined);
        s.unit(LengthUnit.CENTIMETER);
        expect(s.lengthUnit).to.equal(LengthUnit.CENTIMETER);
    });

    it('a quaternion rotation is normalised; yaw in degrees is a quarter turn', () => {
        const s = new ReferenceSpace().rotation(new THREE.Quaternion(0, 0, 2, 0) as any);
        const q = s.rotationQuaternion;
        expect([q.x, q.y, q.z, q.w]).to.eql([0, 0, 1, 0]);
        const yaw = new ReferenceSpace().rotation({ yaw: 90, unit: AngleUnit.DEGREE });
        close(yaw.transform(new Absolute3DPosition(1, 0, 0)).toVector3(), 0, 1, 0);
    });

    it('the transformation matrix is the chain of local matrices, and matches transform', () => {
        const root = new ReferenceSpace(undefined, 'tm-root').translation(1, 0, 0);
        const child = new ReferenceSpace(root, 'tm-child').rotation(0, 0, Math.PI / 2);
        // (1, 0, 0) -> translated (2, 0, 0) -> rotated (0, 2, 0)
        close(new Vector3(1, 0, 0).applyMatrix4(child.transformationMatrix), 0, 2, 0);
        close(child.transform(new Absolute3DPosition(1, 0, 0)).toVector3(), 0, 2, 0);
    });

    it('perspective(undefined) removes a perspective set before', () => {
        const s = new ReferenceSpace().translation(1, 2, 3);
        s.perspective(new Matrix4().makeScale(2, 2, 2));
        close(s.transform(new Absolute3DPosition(0, 0, 0)).toVector3(), 2, 4, 6);
        s.perspective(undefined);
        close(s.transform(new Absolute3DPosition(0, 0, 0)).toVector3(), 1, 2, 3);
    });

    it('a cyclic parent chain is an InvalidValueError, and effectiveUnit stops at it', () => {
        const a = new ReferenceSpace(undefined, 'cyc-a');
        const b = new ReferenceSpace(a, 'cyc-b');
        a.parent = b;
        expect(() => a.transform(new Absolute2DPosition(0, 0))).to.throw(InvalidValueError, 'Reference space cyc-a has a cyclic parent chain');
        expect(a.effectiveUnit).to.equal(undefined);
        expect(new ReferenceSpace(new ReferenceSpace()).effectiveUnit).to.equal(undefined);
    });

    it('a geographical position is global: transform returns a copy of it', () => {
        const s = new ReferenceSpace().translation(100, 100, 0);
        const geo = new GeographicalPosition(50.8, 4.39, 10);
        const out = s.transform(geo);
        expect(out).to.not.equal(geo);
        expect([out.latitude, out.longitude, out.altitude]).to.eql([50.8, 4.39, 10]);
    });

    it('the space scale scales the accuracy per axis; a position without accuracy stays without', () => {
        const s = new ReferenceSpace(undefined, 'acc').scale(2, 3, 0);
        const p = new Absolute2DPosition(1, 1);
        p.accuracy = new Accuracy2D(1, 1, LengthUnit.METER);
        const out = s.transform(p);
        expect([(out.accuracy as Accuracy2D).x, (out.accuracy as Accuracy2D).y]).to.eql([2, 3]);
        const back = s.transform(out, { inverse: true });
        expect([(back.accuracy as Accuracy2D).x, (back.accuracy as Accuracy2D).y]).to.eql([1, 1]);
        expect(s.transform(new Absolute2DPosition(1, 1)).hasAccuracy).to.equal(false);
    });

    it('the space scale scales a 3D accuracy on z too, and back', () => {
        // scale (2, 3, 4): the accuracy (1, 1, 1) m becomes (1 * 2, 1 * 3, 1 * 4); the inverse divides again
        const s = new ReferenceSpace(undefined, 'acc-3d').scale(2, 3, 4);
        const p = new Absolute3DPosition(1, 1, 1);
        p.accuracy = new Accuracy3D(1, 1, 1, LengthUnit.METER);
        const out = s.transform(p);
        const a = out.accuracy as Accuracy3D;
        expect([a.x, a.y, a.z]).to.eql([2, 3, 4]);
        const b = s.transform(out, { inverse: true }).accuracy as Accuracy3D;
        expect([b.x, b.y, b.z]).to.eql([1, 1, 1]);
    });

    it('the result names the space it is in: this one forward, the root (or none) back', () => {
        const root = new ReferenceSpace(undefined, 'uid-root');
        const child = new ReferenceSpace(root, 'uid-child').translation(1, 0, 0);
        const p = new Absolute2DPosition(0, 0);
        expect(child.transform(p).referenceSpaceUID).to.equal('uid-child');
        expect(child.transform(p, { inverse: true }).referenceSpaceUID).to.equal('uid-root');
        expect(root.transform(p, { inverse: true }).referenceSpaceUID).to.equal(undefined);
    });
});

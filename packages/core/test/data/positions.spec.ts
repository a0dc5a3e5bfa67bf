import { expect } from 'chai';
import {
    Absolute2DPosition,
    Absolute3DPosition,
    Accuracy1D,
    AccelerationUnit,
    Acceleration,
    AngularVelocity,
    AngularVelocityUnit,
    InvalidValueError,
    LengthUnit,
    LinearVelocity,
    Orientation,
    Relative2DPosition,
    Relative3DPosition,
    RelativeAngle,
    RelativeDistance,
    RelativeOrientation,
    RelativeRSSI,
    RelativeVelocity,
    Velocity,
    AngleUnit,
} from '../../src';

describe('positions: relative kinds, dead reckoning and Cartesian helpers', () => {
    it('each relative position keeps its reference uid, value and unit (the uid defaults to "")', () => {
        const beacon = { uid: 'beacon-1' };
        const p2 = new Relative2DPosition(beacon, 1, 2, LengthUnit.CENTIMETER);
        expect([p2.referenceObjectUID, p2.referenceValue.toArray(), p2.unit]).to.eql(['beacon-1', [1, 2, 0], LengthUnit.CENTIMETER]);
        const p3 = new Relative3DPosition('b', 1, 2, 3);
        expect([p3.referenceObjectUID, p3.referenceValue.toArray(), p3.unit]).to.eql(['b', [1, 2, 3], LengthUnit.METER]);
        const angle = new RelativeAngle('b', 90, AngleUnit.DEGREE);
        expect([angle.referenceValue, angle.unit]).to.eql([90, AngleUnit.DEGREE]);
        const distance = new RelativeDistance('b', 2.5);
        expect([distance.referenceValue, distance.unit]).to.eql([2.5, LengthUnit.METER]);
        const rssi = new RelativeRSSI('b', -60);
        rssi.rssi = -72;
        expect(rssi.referenceValue).to.equal(-72);
        const orientation = new RelativeOrientation('b', Orientation.fromBearing(90));
        expect(orientation.referenceValue).to.be.instanceOf(Orientation);
        const velocity = new RelativeVelocity('b', new Velocity(new LinearVelocity(1, 0, 0)));
        expect(velocity.referenceValue.linear.x).to.equal(1);
        for (const p of [
            new Relative2DPosition(),
            new Relative3DPosition(),
            new RelativeAngle(),
            new RelativeDistance(),
            new RelativeRSSI(),
            new RelativeOrientation(),
            new RelativeVelocity(),
        ]) {
            expect(p.referenceObjectUID, p.constructor.name).to.equal('');
        }
        expect(() => new RelativeDistance(null as any, 1)).to.throw(InvalidValueError, 'Not a reference object or uid: null');
    });

    it('a relative accuracy given as a number is a 1D accuracy in the value unit; an Accuracy is kept', () => {
        const d = new RelativeDistance('b', 200, LengthUnit.CENTIMETER);
        d.accuracy = 15;
        expect(d.accuracy).to.be.instanceOf(Accuracy1D);
        expect([d.accuracy.valueOf(), d.accuracy.unit]).to.eql([15, LengthUnit.CENTIMETER]);
        const given = new Accuracy1D(0.3, LengthUnit.METER);
        d.accuracy = given;
        expect(d.accuracy).to.equal(given);
        expect(new RelativeDistance('b', 1).hasTimestamp).to.equal(false); // made outside any model
    });

    it('extrapolate turns by half the rotation while moving, then by all of it', () => {
        // 1 m/s forward (body x) and π/2 rad/s yaw for 0.5 s: the midpoint heading is π/8, so the
        // displacement is 0.5·(cos π/8, sin π/8); the final heading is π/4; the accuracy grows by 0.1·0.5 m
        const p = new Absolute3DPosition(1, 2, 0);
        p.velocity = new Velocity(new LinearVelocity(1, 0, 0), new AngularVelocity(0, 0, Math.PI / 2));
        const ahead = p.extrapolate(0.5);
        expect(ahead.x).to.be.closeTo(1 + 0.5 * Math.cos(Math.PI / 8), 1e-12);
        expect(ahead.y).to.be.closeTo(2 + 0.5 * Math.sin(Math.PI / 8), 1e-12);
        expect(ahead.z).to.be.closeTo(0, 1e-12);
        const q = ahead.orientation!;
        expect([q.x, q.y, q.z, q.w].map((v) => Number(v.toFixed(12)))).to.eql([
            0,
            0,
            Number(Math.sin(Math.PI / 8).toFixed(12)),
            Number(Math.cos(Math.PI / 8).toFixed(12)),
        ]);
        expect(ahead.accuracy.valueOf()).to.be.closeTo(1.05, 1e-12);
        expect([p.x, p.y, p.orientation]).to.eql([1, 2, undefined]); // the original is unchanged
    });

    it('extrapolate without rotation keeps the orientation; zero or negative time changes nothing', () => {
        const p = new Absolute2DPosition(0, 0);
        p.velocity.linear = new LinearVelocity(2, 0, 0);
        const ahead = p.extrapolate(1.5, 0);
        expect([ahead.x, ahead.y, ahead.orientation]).to.eql([3, 0, undefined]);
        expect(ahead.accuracy.valueOf()).to.equal(1); // no growth asked
        const turning = new Absolute2DPosition(5, 5);
        turning.velocity.angular = new AngularVelocity(0, 0, 1);
        for (const dt of [0, -1]) {
            const same = turning.extrapolate(dt);
            expect([same.x, same.y, same.orientation], `dt ${dt}`).to.eql([5, 5, undefined]);
        }
    });

    it('angleTo is the direction between two positions, equals compares within epsilon (inclusive)', () => {
        const a = new Absolute2DPosition(1, 1);
        expect(a.angleTo(new Absolute2DPosition(2, 3))).to.equal(Math.atan2(2, 1));
        expect(a.angleTo(new Absolute2DPosition(0, 1))).to.equal(Math.PI);
        const b = new Absolute2DPosition(4, 5); // 5 m from a
        expect(a.equals(b, 5)).to.equal(true);
        expect(a.equals(b, 4.999)).to.equal(false);
        expect(a.equals(new Absolute2DPosition(100, 100, LengthUnit.CENTIMETER))).to.equal(true);
        expect(a.equals(new Absolute2DPosition(1, 1 + 1e-6))).to.equal(false);
    });

    it('a position accuracy must be a finite, non-negative number; angularVelocity takes only an AngularVelocity', () => {
        const p = new Absolute2DPosition(0, 0, LengthUnit.CENTIMETER);
        p.accuracy = 0;
        expect([p.accuracy.valueOf(), p.accuracy.unit]).to.eql([0, LengthUnit.CENTIMETER]);
        expect(() => (p.accuracy = -1)).to.throw(InvalidValueError, 'Invalid accuracy -1');
        expect(() => (p.accuracy = NaN)).to.throw(InvalidValueError, 'Invalid accuracy NaN');
        expect(() => ((p as any).angularVelocity = new LinearVelocity(0, 0, 1))).to.throw(InvalidValueError, 'Not an AngularVelocity');
        const w = new AngularVelocity(0, 0, 1);
        p.angularVelocity = w;
        expect(p.velocity.angular).to.equal(w);
    });

    it('Absolute3DPosition reads and writes vectors in another unit (a 2D vector has z = 0)', () => {
        const p = new Absolute3DPosition(0, 0, 0);
        p.fromVector({ x: 100, y: 250, z: -50 }, LengthUnit.CENTIMETER);
        expect([p.x, p.y, p.z]).to.eql([1, 2.5, -0.5]);
        p.fromVector({ x: 3, y: 4 });
        expect([p.x, p.y, p.z]).to.eql([3, 4, 0]);
        expect(p.toVector3(LengthUnit.CENTIMETER).toArray()).to.eql([300, 400, 0]);
        const same = p.toVector3(LengthUnit.METER);
        same.x = 99;
        expect(p.x).to.equal(3); // a copy, not the position itself
    });

    it('velocities and accelerations from arrays in other units, and back', () => {
        const w = AngularVelocity.fromArray([0, 90, 180], AngularVelocityUnit.DEGREE_PER_SECOND);
        expect(w.toArray().map((v) => Number(v.toFixed(12)))).to.eql([0, Number((Math.PI / 2).toFixed(12)), Number(Math.PI.toFixed(12))]);
        expect(w.toArrayIn(AngularVelocityUnit.DEGREE_PER_SECOND).map((v) => Number(v.toFixed(9)))).to.eql([0, 90, 180]);
        expect(AngularVelocity.fromArray([1]).toArray()).to.eql([1, 0, 0]);
        const g = Acceleration.fromArray([0, 0, 1], AccelerationUnit.GRAVITATIONAL_FORCE);
        expect(g.z).to.be.closeTo(9.80665, 1e-9);
        expect(Acceleration.fromArray([1, 2]).toArray()).to.eql([1, 2, 0]);
    });

    it('dimensions: 2 for an Absolute2DPosition, 3 for an Absolute3DPosition', () => {
        expect(new Absolute2DPosition(1, 2).dimensions).to.equal(2);
        expect(new Absolute3DPosition(1, 2, 3).dimensions).to.equal(3);
    });
});

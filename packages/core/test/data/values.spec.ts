import { expect } from 'chai';
import * as THREE from 'three';
import {
    AngleUnit,
    AngularVelocity,
    AngularVelocityUnit,
    DataObject,
    InvalidValueError,
    LinearVelocity,
    LinearVelocityUnit,
    Magnetism,
    MagnetismUnit,
    Orientation,
    SensorValue,
    Unit,
    UnitError,
} from '../../src';

const components = (q: { x: number; y: number; z: number; w: number }) => [q.x, q.y, q.z, q.w].map((v) => Number(v.toFixed(12)) + 0);
const threeQ = (x: number, y: number, z: number, order: THREE.EulerOrder) =>
    components(new THREE.Quaternion().setFromEuler(new THREE.Euler(x, y, z, order)));

describe('orientation and sensor values', () => {
    it('fromEuler refuses an angle that is not a finite number, in each form, with an InvalidValueError naming it', () => {
        expect(() => Orientation.fromEuler({ yaw: NaN })).to.throw(InvalidValueError, 'Orientation.fromEuler: angle NaN is not finite');
        expect(() => Orientation.fromEuler({ roll: 0, pitch: -Infinity })).to.throw(InvalidValueError, 'angle -Infinity is not finite');
        expect(() => Orientation.fromEuler({ x: 0, y: 0, z: Infinity })).to.throw(InvalidValueError, 'angle Infinity is not finite');
        expect(() => Orientation.fromEuler({ yaw: '90' as any })).to.throw(InvalidValueError, 'angle 90 is not finite');
        expect(() => Orientation.fromEuler(new THREE.Euler(0, NaN, 0))).to.throw(InvalidValueError);
        expect(() => Orientation.fromEuler([0, 0, NaN])).to.throw(InvalidValueError);
        // undefined angles are 0
        expect(Orientation.fromEuler({ yaw: undefined }).toArray()).to.eql([0, 0, 0, 1]);
    });

    it('fromEuler takes arrays and typed arrays as x, y, z in radians (order XYZ)', () => {
        const expected = threeQ(0.1, 0.2, 0.3, 'XYZ');
        expect(components(Orientation.fromEuler([0.1, 0.2, 0.3]))).to.eql(expected);
        expect(components(Orientation.fromEuler(new Float64Array([0.1, 0.2, 0.3])))).to.eql(expected);
    });

    it('fromEuler takes any one of x, y, z with a unit, and the order from the value, the argument or XYZ', () => {
        const h = Math.PI / 2;
        expect(components(Orientation.fromEuler({ x: 90, unit: AngleUnit.DEGREE } as any))).to.eql(threeQ(h, 0, 0, 'XYZ'));
        expect(components(Orientation.fromEuler({ y: 90, unit: AngleUnit.DEGREE } as any))).to.eql(threeQ(0, h, 0, 'XYZ'));
        expect(components(Orientation.fromEuler({ z: 90, unit: AngleUnit.DEGREE } as any))).to.eql(threeQ(0, 0, h, 'XYZ'));
        expect(components(Orientation.fromEuler({ x: h, y: h, z: 0 }, 'ZYX'))).to.eql(threeQ(h, h, 0, 'ZYX'));
        expect(components(Orientation.fromEuler({ x: h, y: h, z: 0, order: 'YXZ' }, 'ZYX'))).to.eql(threeQ(h, h, 0, 'YXZ'));
        expect(threeQ(h, h, 0, 'ZYX')).to.not.eql(threeQ(h, h, 0, 'XYZ')); // the orders do differ here
    });

    it('fromEuler refuses x/y/z mixed with any of yaw, pitch or roll', () => {
        for (const mixed of [
            { x: 1, yaw: 1 },
            { y: 1, pitch: 1 },
            { z: 1, roll: 1 },
        ]) {
            expect(() => Orientation.fromEuler(mixed as any), JSON.stringify(mixed)).to.throw(
                InvalidValueError,
                'Orientation.fromEuler takes either { yaw, pitch, roll } or { x, y, z }, not both',
            );
        }
        expect(() => Orientation.fromBearing(NaN)).to.throw(InvalidValueError, 'Orientation.fromBearing needs a finite bearing, got NaN');
    });

    it('a sensor value keeps its stored unit: the same unit (or one of its name) is accepted, another is a UnitError', () => {
        const w = new AngularVelocity(0, 0, 1);
        w.unit = AngularVelocityUnit.RADIAN_PER_SECOND;
        w.unit = undefined as any;
        w.unit = { name: 'radian per second' } as any; // e.g. a copy from another bundle
        expect(w.unit).to.equal(AngularVelocityUnit.RADIAN_PER_SECOND);
        expect(() => (w.unit = AngularVelocityUnit.DEGREE_PER_SECOND)).to.throw(
            UnitError,
            'AngularVelocity stores its components in radian per second; convert a reading in degree per second with AngularVelocity.fromArray(components, unit)',
        );
        expect(w.toArray()).to.eql([0, 0, 1]);
        expect(SensorValue.storedUnit).to.equal(Unit.UNITLESS);
        expect(new SensorValue(1, 2, 3).unit).to.equal(Unit.UNITLESS);
    });
    it('linear velocity, angular velocity and magnetism from arrays in other units, and back', () => {
        const v = LinearVelocity.fromArray([50, -20, 10], LinearVelocityUnit.CENTIMETER_PER_SECOND);
        expect(v.toArray().map((c) => Number(c.toFixed(12)))).to.eql([0.5, -0.2, 0.1]);
        expect(v.toArrayIn(LinearVelocityUnit.CENTIMETER_PER_SECOND).map((c) => Number(c.toFixed(9)))).to.eql([50, -20, 10]);
        expect(LinearVelocity.fromArray([1, 2]).toArray()).to.eql([1, 2, 0]);
        const w = new AngularVelocity(Math.PI, -Math.PI / 2, 0);
        expect(w.toArrayIn(AngularVelocityUnit.DEGREE_PER_SECOND).map((c) => Number(c.toFixed(9)))).to.eql([180, -90, 0]);
        const b = Magnetism.fromArray([1, 2], MagnetismUnit.TESLA);
        expect(b.toArray().map((c) => Number(c.toFixed(6)))).to.eql([1e6, 2e6, 0]); // stored in µT
        expect(Magnetism.fromArray([3, 4, 5]).toArray()).to.eql([3, 4, 5]);
    });

    it('setPosition without a position is an InvalidValueError', () => {
        expect(() => new DataObject('a').setPosition(undefined as any)).to.throw(InvalidValueError, 'setPosition() needs a position');
        expect(() => new DataObject('a').setPosition(null as any)).to.throw(InvalidValueError, 'setPosition() needs a position');
    });
});

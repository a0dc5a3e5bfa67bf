import { expect } from 'chai';
import {
    Absolute2DPosition,
    Absolute3DPosition,
    Acceleration,
    Accelerometer,
    AccuracyModifierNode,
    AccelerationProcessingNode,
    AngleUnit,
    DataFrame,
    DataObject,
    InvalidValueError,
    LengthUnit,
    LinearVelocity,
    Node,
    Orientation,
    VelocityCalculationNode,
    VelocityProcessingNode,
} from '../../src';
import { frameAt, run } from './helpers';

/** The frames that come out of `node` (see helpers' run). */
const outOf = async (node: Node<any, any>, frames: DataFrame[]): Promise<DataFrame[]> => (await run(node, frames)).out;

/** A frame made at `t` (ms) with one object at `position`, which is stamped `positionAt` (default t). */
function stampedAt(t: number, position?: Absolute2DPosition | Absolute3DPosition, positionAt = t): DataFrame {
    if (position) position.timestamp = positionAt;
    return frameAt(t, position);
}

describe('processing nodes in detail', () => {
    it('AccelerationProcessingNode: an accelerometer object itself, a frame sensor of the object, none, or the wrong parent', async () => {
        const moving = (uid: string) => {
            const o = new DataObject(uid);
            const p = new Absolute2DPosition(0, 0);
            p.timestamp = 0;
            o.setPosition(p);
            return o;
        };
        // the accelerometer is the object (no parent): its own position's velocity grows by a·dt
        const alone = new Accelerometer('imu', Acceleration.fromArray([4, 0, 0]), 100);
        const p = new Absolute2DPosition(0, 0);
        p.timestamp = 0;
        alone.setPosition(p);
        const f1 = new DataFrame(alone);
        f1.createdTimestamp = 250;
        // a robot with an accelerometer for another object: no acceleration for the robot
        const robot = moving('robot');
        const other = new Accelerometer('imu2', Acceleration.fromArray([2, 0, 0]), 100);
        other.parentUID = 'someone-else';
        const f2 = new DataFrame(robot).addObject(other);
        f2.createdTimestamp = 500;
        const out = await outOf(new AccelerationProcessingNode(), [f1, f2]);
        expect(out[0].source!.position!.velocity.linear.x).to.equal(1); // 4 m/s² · 0.25 s
        expect(out[1].getObjectByUID('robot')!.position!.velocity.linear.x).to.equal(0);
        // an accelerometer with a parent is a sensor of that parent, not an object to move
        expect(out[1].getObjectByUID('imu2')!.position).to.equal(undefined);
    });

    it('AccelerationProcessingNode: maxTimeStep caps dt, a position from the future or without one is left alone', async () => {
        const withSensor = (t: number, positionAt: number | undefined) => {
            const robot = new DataObject('robot');
            if (positionAt !== undefined) {
                const p = new Absolute2DPosition(0, 0);
                p.timestamp = positionAt;
                robot.setPosition(p);
            }
            const imu = new Accelerometer('imu', Acceleration.fromArray([2, 0, 0]), 100);
            imu.parentUID = 'robot';
            const f = new DataFrame(robot).addObject(imu);
            f.createdTimestamp = t;
            return f;
        };
        const capped = await outOf(new AccelerationProcessingNode({ maxTimeStep: 0.1 }), [withSensor(3000, 0)]);
        expect(capped[0].source!.position!.velocity.linear.x).to.be.closeTo(0.2, 1e-12); // 2 · min(3 s, 0.1 s)
        const defaultCap = await outOf(new AccelerationProcessingNode(), [withSensor(3000, 0)]);
        expect(defaultCap[0].source!.position!.velocity.linear.x).to.equal(2); // 2 · min(3 s, 1 s)
        const future = await outOf(new AccelerationProcessingNode(), [withSensor(1000, 1500)]);
        expect(future[0].source!.position!.velocity.linear.x).to.equal(0);
        const none = await outOf(new AccelerationProcessingNode(), [withSensor(1000, undefined)]);
        expect(none[0].source!.position).to.equal(undefined);
        const given = await outOf(new AccelerationProcessingNode({ accelerationOf: () => undefined }), [withSensor(1000, 0)]);
        expect(given[0].source!.position!.velocity.linear.x).to.equal(0);
    });

    it('AccelerationProcessingNode: an accelerometer with a parent is not moved, any other object with a parent is', async () => {
        const at0 = (o: DataObject) => {
            const p = new Absolute2DPosition(0, 0);
            p.timestamp = 0;
            return o.setPosition(p);
        };
        // a robot that is itself part of a fleet, with its accelerometer (which has a position of its own)
        const robot = at0(new DataObject('robot'));
        robot.parentUID = 'fleet';
        const imu = at0(new Accelerometer('imu', Acceleration.fromArray([2, 0, 0]), 100)) as Accelerometer;
        imu.parentUID = 'robot';
        const f = new DataFrame(robot).addObject(imu);
        f.createdTimestamp = 500;
        const out = await outOf(new AccelerationProcessingNode(), [f]);
        expect(out[0].getObjectByUID('robot')!.position!.velocity.linear.x).to.equal(1); // 2 m/s² · 0.5 s
        expect(out[0].getObjectByUID('imu')!.position!.velocity.linear.x).to.equal(0);
    });

    it("AccelerationProcessingNode: a frame made at the position's own time adds nothing, not even a non-finite acceleration", async () => {
        const robot = new DataObject('robot');
        const p = new Absolute2DPosition(0, 0);
        p.timestamp = 1000;
        robot.setPosition(p);
        const f = new DataFrame(robot);
        f.createdTimestamp = 1000;
        const out = await outOf(new AccelerationProcessingNode({ accelerationOf: () => Acceleration.fromArray([Infinity, 0, 0]) }), [f]);
        expect(out[0].source!.position!.velocity.linear.toArray()).to.eql([0, 0, 0]); // not Infinity · 0 = NaN
    });

    it('VelocityProcessingNode: no time passed or a position from the future is not moved; the step is capped; growth defaults to 0.1', async () => {
        const moving = () => {
            const p = new Absolute2DPosition(0, 0);
            p.velocity.linear = new LinearVelocity(1, 0, 0);
            return p;
        };
        const out = await outOf(new VelocityProcessingNode({ maxTimeStep: 0.5 }), [
            stampedAt(1000, moving(), 1000),
            stampedAt(2000, moving(), 2500),
            stampedAt(5000, moving(), 3000),
        ]);
        expect((out[0].source!.position as Absolute2DPosition).x).to.equal(0);
        expect((out[1].source!.position as Absolute2DPosition).x).to.equal(0);
        const capped = out[2].source!.position as Absolute2DPosition;
        expect(capped.x).to.equal(0.5); // 1 m/s for min(2 s, 0.5 s)
        expect(capped.timestamp).to.equal(5000);
        expect(capped.accuracy.valueOf()).to.be.closeTo(1.05, 1e-12); // 1 + 0.1 · 0.5 m
        expect(VelocityProcessingNode.extrapolate(moving(), 2, 0).x).to.equal(2);
    });

    it("VelocityProcessingNode: a position from the future or from the frame's own time is left as it is (the same object, its timestamp)", async () => {
        const moving = (positionAt: number) => {
            const p = new Absolute2DPosition(0, 0);
            p.velocity.linear = new LinearVelocity(1, 0, 0);
            p.timestamp = positionAt;
            return p;
        };
        const future = moving(2500);
        const now = moving(2000);
        const out = await outOf(new VelocityProcessingNode(), [frameAt(2000, future), frameAt(2000, now)]);
        expect(out[0].source!.position).to.equal(future);
        expect(out[0].source!.position!.timestamp).to.equal(2500);
        expect(out[1].source!.position).to.equal(now);
    });

    it('VelocityProcessingNode: the accuracy grows by accuracyGrowth per metre travelled', async () => {
        const p = new Absolute2DPosition(0, 0);
        p.velocity.linear = new LinearVelocity(2, 0, 0);
        p.accuracy = 1;
        const out = await outOf(new VelocityProcessingNode({ accuracyGrowth: 0.5 }), [stampedAt(1000, p, 0)]);
        expect((out[0].source!.position as Absolute2DPosition).x).to.equal(2);
        expect(out[0].source!.position!.accuracy.valueOf()).to.equal(2); // 1 + 0.5 · 2 m
    });

    it('VelocityCalculationNode: world displacement over dt; too small a step keeps the previous state; a turn past π is the short way', async () => {
        const at = (x: number, y: number, yawDeg?: number) => {
            const p = new Absolute2DPosition(x, y);
            if (yawDeg !== undefined) p.orientation = Orientation.fromEuler({ yaw: yawDeg, unit: AngleUnit.DEGREE });
            return p;
        };
        const out = await outOf(new VelocityCalculationNode({ minTimeStep: 0.1 }), [
            stampedAt(0, at(1, 2, 170)),
            stampedAt(50, at(9, 9, 170)), // 0.05 s < minTimeStep: ignored, the state stays at t = 0
            stampedAt(500, at(2, 4, -170)), // from (1, 2) at 0 s: (1, 2) m in 0.5 s, turned +20° (not -340°)
        ]);
        expect(out[1].source!.position!.velocity.linear.toArray()).to.eql([0, 0, 0]);
        const v = out[2].source!.position!.velocity;
        // world velocity (2, 4) m/s, in the body frame of an object facing -170°
        const yaw = (-170 * Math.PI) / 180;
        expect(v.linear.x).to.be.closeTo(2 * Math.cos(yaw) + 4 * Math.sin(yaw), 1e-9);
        expect(v.linear.y).to.be.closeTo(-2 * Math.sin(yaw) + 4 * Math.cos(yaw), 1e-9);
        expect(v.angular.z).to.be.closeTo((20 * Math.PI) / 180 / 0.5, 1e-9);
        // without orientations there is no angular velocity, and the body frame is the world frame
        const plain = await outOf(new VelocityCalculationNode(), [stampedAt(0, at(0, 0)), stampedAt(250, at(1, -1))]);
        expect(plain[1].source!.position!.velocity.linear.toArray()).to.eql([4, -4, 0]);
        expect(plain[1].source!.position!.velocity.angular.toArray()).to.eql([0, 0, 0]);
        const half = await outOf(new VelocityCalculationNode(), [stampedAt(0, at(0, 0, 10)), stampedAt(250, at(0, 0))]);
        expect(half[1].source!.position!.velocity.angular.toArray()).to.eql([0, 0, 0]); // one of the two has no orientation
    });

    it('VelocityCalculationNode: dt from timestamps that do not start at 0, the z axis, a step of exactly minTimeStep, a half turn', async () => {
        const at = (t: number, x: number, y: number, z: number, orientation?: Orientation) => {
            const p = new Absolute3DPosition(x, y, z);
            if (orientation) p.orientation = orientation;
            return stampedAt(t, p);
        };
        const out = await outOf(new VelocityCalculationNode({ minTimeStep: 0.5 }), [
            at(1000, 0, 0, 1, new Orientation(0, 0, 0, 1)),
            at(1500, 1, 0, 2, new Orientation(0, 0, 1, 0)), // 0.5 s later (= minTimeStep), turned by exactly π about z
        ]);
        const v = out[1].source!.position!.velocity;
        // world velocity (2, 0, 2) m/s; the body frame (facing -x after the half turn) sees (-2, 0, 2)
        expect(v.linear.x).to.be.closeTo(-2, 1e-12);
        expect(v.linear.y).to.be.closeTo(0, 1e-12);
        expect(v.linear.z).to.be.closeTo(2, 1e-12);
        // exactly π is not past π: +π about +z in 0.5 s
        expect(v.angular.toArray()).to.eql([0, 0, 2 * Math.PI]);
    });

    it('VelocityCalculationNode: an object without a position passes', async () => {
        const out = await outOf(new VelocityCalculationNode(), [frameAt(0), frameAt(100)]);
        expect(out.map((f) => f.source!.position)).to.eql([undefined, undefined]);
    });

    it('AccuracyModifierNode validates every option by name', () => {
        const bad: [object, string][] = [
            [{ sigma: 1 }, 'AccuracyModifierNode: unknown option "sigma"'],
            [{ factor: NaN }, 'AccuracyModifierNode: invalid factor NaN'],
            [{ offset: Infinity }, 'AccuracyModifierNode: invalid offset Infinity'],
            [{ unit: 'm' }, 'AccuracyModifierNode: invalid unit m'],
            [{ offsetUnit: 2 }, 'AccuracyModifierNode: invalid offsetUnit 2'],
            [{ min: 2, max: 1 }, 'AccuracyModifierNode: min > max'],
            [{ factor: 1, magnitude: 1 }, 'AccuracyModifierNode: factor or magnitude, not both'],
        ];
        for (const [options, message] of bad)
            expect(() => new AccuracyModifierNode(options as any), message).to.throw(InvalidValueError, message);
        expect(
            () => new AccuracyModifierNode({ min: 1, max: 1, unit: LengthUnit.METER, name: 'ok', offsetUnit: undefined }),
        ).to.not.throw();
    });

    it('AccuracyModifierNode: value, factor, offset in its own unit, then min (and max); objects without a position pass', async () => {
        const positioned = (accuracy: number) => {
            const p = new Absolute2DPosition(0, 0);
            p.accuracy = accuracy;
            return p;
        };
        const modified = async (options: object, accuracy = 2) =>
            (await outOf(new AccuracyModifierNode(options), [stampedAt(0, positioned(accuracy))]))[0].source!.position!.accuracy;
        expect((await modified({ factor: 3, offset: 1 })).valueOf()).to.equal(7); // 2 · 3 + 1
        expect((await modified({ factor: 3, offset: -10, min: 0.5 })).valueOf()).to.equal(0.5); // max(0.5, -4)
        expect((await modified({ value: 10, max: 4 })).valueOf()).to.equal(4);
        expect((await modified({ offset: 50, offsetUnit: LengthUnit.CENTIMETER })).valueOf()).to.equal(2.5);
        const inCm = await modified({ unit: LengthUnit.CENTIMETER, offset: 5 });
        expect([inCm.valueOf(), inCm.unit]).to.eql([205, LengthUnit.CENTIMETER]);
        expect((await modified({ offset: -5 })).valueOf()).to.equal(0); // never negative
        const none = await outOf(new AccuracyModifierNode({ value: 3 }), [stampedAt(0)]);
        expect(none[0].source!.position).to.equal(undefined);
    });
});

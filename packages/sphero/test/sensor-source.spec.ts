import { EventEmitter } from 'events';
import { expect } from 'chai';
import {
    Absolute2DPosition, Accelerometer, CallbackSinkNode, DataFrame, Gyroscope, LengthUnit, Model, ModelBuilder,
    ReferenceSpace, VirtualTimeService,
} from '@openhps/core';
import { SpheroDataObject, SpheroSensorEvent, SpheroSensorSample, SpheroSensorSource, SpheroSensorSourceOptions, SpheroStreamingOptions } from '../src';
import { settle } from './helpers';

/** A sensor stream that records the calls made to it; samples are emitted by the test. */
class FakeStream extends EventEmitter {
    closed = false;
    calls: string[] = [];
    /** Set: wake() waits for it (the test then rejects it). */
    wakeGate?: Promise<void>;
    async wake(): Promise<void> {
        this.calls.push('wake');
        await this.wakeGate;
    }
    async startSensorStreaming(options: SpheroStreamingOptions): Promise<void> {
        this.calls.push(`start ${JSON.stringify(options)}`);
    }
    async stopSensorStreaming(): Promise<void> {
        this.calls.push('stop');
    }
    /** Emits one sample and lets its frame reach the sink. */
    async sample(sample: SpheroSensorSample, timestamp = 0): Promise<void> {
        const event: SpheroSensorEvent = { timestamp, sample, masks: { mask: 0, extendedMask: 0 } };
        this.emit('sensor', event);
        await settle();
    }
}

/** What a frame held when the sink got it (the source object is reused from frame to frame). */
interface Seen {
    frame: DataFrame;
    position?: Absolute2DPosition;
    local?: Absolute2DPosition;
    accelerometer: Accelerometer[];
    gyroscope: Gyroscope[];
}

async function rig(options: Partial<SpheroSensorSourceOptions> = {}, space?: ReferenceSpace) {
    const time = new VirtualTimeService();
    const stream = new FakeStream();
    const source = new SpheroSensorSource({ driver: stream, ...options });
    const seen: Seen[] = [];
    const errors: unknown[] = [];
    const model: Model = await ModelBuilder.create()
        .addService(time)
        .from(source)
        .to(new CallbackSinkNode((f) => {
            const frame = f as DataFrame;
            const p = frame.source?.position as Absolute2DPosition | undefined;
            seen.push({
                frame,
                position: p?.clone(),
                local: space ? (frame.source?.getPosition(space) as Absolute2DPosition | undefined)?.clone() : undefined,
                accelerometer: frame.getObjects(Accelerometer),
                gyroscope: frame.getObjects(Gyroscope),
            });
        }))
        .build();
    model.on('error', (e: unknown) => errors.push(e));
    await settle();
    return { time, stream, source, seen, model, errors };
}

const xyz = (v: { x: number; y: number; z: number }) => [v.x, v.y, v.z];

describe('SpheroSensorSource (with a test double for the stream)', () => {
    it('by default wakes the toy, streams at 100 ms with the default groups and stops on destroy', async () => {
        const { stream, model } = await rig();
        expect(stream.calls).to.deep.equal(['wake', 'start {"intervalMs":100}']);
        expect(stream.listenerCount('sensor')).to.equal(1);
        await model.destroy();
        expect(stream.calls).to.deep.equal(['wake', 'start {"intervalMs":100}', 'stop']);
        // the listener is gone: later samples are not counted
        expect(stream.listenerCount('sensor')).to.equal(0);
    });

    it('passes intervalMs and sensors on', async () => {
        const { stream, model } = await rig({ intervalMs: 40, sensors: ['locator', 'gyroscope'] });
        expect(stream.calls).to.deep.equal(['wake', 'start {"intervalMs":40,"sensors":["locator","gyroscope"]}']);
        await model.destroy();
    });

    it('with autoStart false neither starts nor stops the stream, but still turns its samples into frames', async () => {
        const { stream, source, seen, model } = await rig({ autoStart: false });
        expect(stream.calls).to.deep.equal([]);
        await stream.sample({ locator: { x: 1, y: 2 } });
        expect(source.samples).to.equal(1);
        expect(seen).to.have.length(1);
        await model.destroy();
        expect(stream.calls).to.deep.equal([]);
        expect(stream.listenerCount('sensor')).to.equal(0);
    });

    it('does not ask a closed stream to stop', async () => {
        const { stream, model } = await rig();
        stream.closed = true;
        await model.destroy();
        expect(stream.calls).to.deep.equal(['wake', 'start {"intervalMs":100}']);
    });

    it('reports a failed start as a model error naming the node, and does not start the stream', async () => {
        const time = new VirtualTimeService();
        const stream = new FakeStream();
        let fail!: (e: Error) => void;
        stream.wakeGate = new Promise<void>((_resolve, reject) => (fail = reject));
        const errors: Error[] = [];
        const source = new SpheroSensorSource({ driver: stream, name: 'toy' });
        const model = await ModelBuilder.create().addService(time).from(source).to(new CallbackSinkNode(() => undefined)).build();
        model.on('error', (e: Error) => errors.push(e));
        fail(new Error('toy asleep'));
        await settle();
        expect(stream.calls).to.deep.equal(['wake']);
        expect(errors.map((e) => e.message)).to.deep.equal(['Node "toy" failed: toy asleep']);
        await model.destroy();
    });

    it('counts samples; a source outside a model ignores them', async () => {
        const { stream, source, model } = await rig();
        await stream.sample({});
        await stream.sample({});
        expect(source.samples).to.equal(2);
        await model.destroy();
        const lone = new SpheroSensorSource({ driver: new FakeStream() });
        (lone as unknown as { onSample(e: SpheroSensorEvent): void }).onSample({ timestamp: 0, sample: { locator: { x: 1, y: 1 } }, masks: { mask: 0, extendedMask: 0 } });
        expect(lone.samples).to.equal(0);
    });

    it('zeroes on the first locator sample, in centimetres, with accuracy 5 cm and the model time', async () => {
        const { stream, seen, time, model, source } = await rig();
        await time.advance(250);
        const now = time.now();
        await stream.sample({ locator: { x: 0.5, y: -0.25 } });
        await stream.sample({ locator: { x: 0.75, y: 0.5 } });
        const [a, b] = seen.map((s) => s.position!);
        expect([a.x, a.y]).to.deep.equal([0, 0]);
        expect(b.x).to.be.closeTo(25, 1e-9);
        expect(b.y).to.be.closeTo(75, 1e-9);
        expect(b.unit).to.equal(LengthUnit.CENTIMETER);
        expect(b.accuracy.valueOf()).to.equal(5);
        expect(b.accuracy.unit).to.equal(LengthUnit.CENTIMETER);
        expect(b.timestamp).to.equal(now);
        expect(seen[1].frame.createdTimestamp).to.equal(now);
        expect(now).to.be.greaterThan(0);
        // rezero: the next sample is the new origin
        source.rezero();
        await stream.sample({ locator: { x: 2, y: 3 } });
        await stream.sample({ locator: { x: 2.5, y: 2 } });
        expect([seen[2].position!.x, seen[2].position!.y]).to.deep.equal([0, 0]);
        expect(seen[3].position!.x).to.be.closeTo(50, 1e-9);
        expect(seen[3].position!.y).to.be.closeTo(-100, 1e-9);
        await model.destroy();
    });

    it('zero true (stated) zeroes like the default', async () => {
        const { stream, seen, model } = await rig({ zero: true });
        await stream.sample({ locator: { x: 0.5, y: -0.25 } });
        await stream.sample({ locator: { x: 0.75, y: 0.5 } });
        expect([seen[0].position!.x, seen[0].position!.y]).to.deep.equal([0, 0]);
        expect(seen[1].position!.x).to.be.closeTo(25, 1e-9);
        await model.destroy();
    });

    it('is push-only: a pull resolves to nothing', async () => {
        const source = new SpheroSensorSource({ driver: new FakeStream() });
        const pulled = source.onPull();
        expect(pulled).to.be.instanceOf(Promise);
        expect(await pulled).to.equal(undefined);
    });

    it('zero false keeps the raw locator; accuracy is an option', async () => {
        const { stream, seen, model } = await rig({ zero: false, accuracy: 12 });
        await stream.sample({ locator: { x: 0.5, y: -0.25 } });
        await stream.sample({ locator: { x: 0.75, y: 0.5 } });
        expect([seen[0].position!.x, seen[0].position!.y]).to.deep.equal([50, -25]);
        expect([seen[1].position!.x, seen[1].position!.y]).to.deep.equal([75, 50]);
        expect(seen[1].position!.accuracy.valueOf()).to.equal(12);
        await model.destroy();
    });

    it('sets no position from a missing or non-finite locator (and such a sample is not the origin)', async () => {
        const { stream, seen, model } = await rig();
        await stream.sample({ attitude: { pitch: 0, roll: 0, yaw: 30 } });
        await stream.sample({ locator: { x: NaN, y: 1 } });
        await stream.sample({ locator: { x: 1, y: NaN } });
        expect(seen.map((s) => s.position)).to.deep.equal([undefined, undefined, undefined]);
        await stream.sample({ locator: { x: 1, y: 2 } });
        expect([seen[3].position!.x, seen[3].position!.y]).to.deep.equal([0, 0]);
        await model.destroy();
    });

    it('orientation: yaw 90 + attitude yaw degrees; none without an attitude', async () => {
        const { stream, seen, model } = await rig();
        await stream.sample({ locator: { x: 0, y: 0 }, attitude: { pitch: 0, roll: 0, yaw: -60 } });
        await stream.sample({ locator: { x: 0, y: 0 } });
        expect(seen[0].position!.orientation!.toEuler().yaw).to.be.closeTo(Math.PI / 6, 1e-9);
        expect(seen[1].position!.orientation).to.equal(undefined);
        await model.destroy();
    });

    it('velocity: from the locator frame into the body frame, by the attitude (or heading 0 without one)', async () => {
        const { stream, seen, model } = await rig();
        // yaw 90 + 0 = 90 degrees: the body faces +y; a locator velocity along +y is forward
        await stream.sample({ locator: { x: 0, y: 0 }, attitude: { pitch: 0, roll: 0, yaw: 0 }, velocity: { x: 0.1, y: 0.3 } });
        // yaw 90 - 90 = 0: the body faces +x
        await stream.sample({ locator: { x: 0, y: 0 }, attitude: { pitch: 0, roll: 0, yaw: -90 }, velocity: { x: 0.1, y: 0.3 } });
        // without an attitude the body is taken to face the aim (+y)
        await stream.sample({ locator: { x: 0, y: 0 }, velocity: { x: 0.2, y: -0.4 } });
        // a non-finite velocity leaves it at rest
        await stream.sample({ locator: { x: 0, y: 0 }, velocity: { x: NaN, y: 0.4 } });
        const lin = seen.map((s) => s.position!.velocity.linear);
        expect(lin[0].x).to.be.closeTo(0.3, 1e-9);
        expect(lin[0].y).to.be.closeTo(-0.1, 1e-9);
        expect(lin[1].x).to.be.closeTo(0.1, 1e-9);
        expect(lin[1].y).to.be.closeTo(0.3, 1e-9);
        expect(lin[2].x).to.be.closeTo(-0.4, 1e-9);
        expect(lin[2].y).to.be.closeTo(-0.2, 1e-9);
        expect(lin[3] === undefined || (lin[3].x === 0 && lin[3].y === 0 && lin[3].z === 0)).to.equal(true);
        await model.destroy();
    });

    it('turn rate and IMU objects: degrees/s and g into rad/s and the OpenHPS body frame, named after the object', async () => {
        const { stream, seen, model } = await rig({ object: new SpheroDataObject('mini') });
        const gyroscope = { x: 90, y: -45, z: 180 };
        const accelerometer = { x: 0.5, y: -0.25, z: 1 };
        await stream.sample({ locator: { x: 0, y: 0 }, gyroscope, accelerometer });
        const d = Math.PI / 180;
        const angular = seen[0].position!.velocity.angular;
        expect(angular.x).to.be.closeTo(-45 * d, 1e-12);
        expect(angular.y).to.be.closeTo(-90 * d, 1e-12);
        expect(angular.z).to.be.closeTo(180 * d, 1e-12);
        const [acc] = seen[0].accelerometer;
        const [gyro] = seen[0].gyroscope;
        expect(acc.uid).to.equal('mini_accelerometer');
        expect(acc.parentUID).to.equal('mini');
        const g = acc.value!; // m/s^2
        expect(g.x).to.be.closeTo(-0.25 * 9.80665, 1e-9);
        expect(g.y).to.be.closeTo(-0.5 * 9.80665, 1e-9);
        expect(g.z).to.be.closeTo(9.80665, 1e-9);
        expect(gyro.uid).to.equal('mini_gyroscope');
        expect(gyro.parentUID).to.equal('mini');
        xyz(gyro.value!).forEach((v, i) => expect(v / d).to.be.closeTo([-45, -90, 180][i], 1e-9));
        // a non-finite gyroscope z gives no turn rate (the gyroscope object is still there)
        await stream.sample({ locator: { x: 0, y: 0 }, gyroscope: { x: 1, y: 2, z: NaN } });
        const a1 = seen[1].position!.velocity.angular;
        expect(a1 === undefined || (a1.x === 0 && a1.y === 0 && a1.z === 0)).to.equal(true);
        expect(seen[1].gyroscope).to.have.length(1);
        // no IMU groups: no IMU objects
        await stream.sample({ locator: { x: 0, y: 0 } });
        expect(seen[2].accelerometer).to.have.length(0);
        expect(seen[2].gyroscope).to.have.length(0);
        await model.destroy();
    });

    it('referenceSpace: positions are set in the toy space (stored globally)', async () => {
        const space = new ReferenceSpace(undefined, 'toy').translation(100, 0).unit(LengthUnit.CENTIMETER);
        const { stream, seen, model } = await rig({ referenceSpace: space, zero: false }, space);
        await stream.sample({ locator: { x: 0.5, y: 0.25 } });
        const global = seen[0].position!.toVector3(LengthUnit.CENTIMETER);
        const local = seen[0].local!.toVector3(LengthUnit.CENTIMETER);
        expect(local.x).to.be.closeTo(50, 1e-9);
        expect(local.y).to.be.closeTo(25, 1e-9);
        expect(global.x).to.not.be.closeTo(50, 1e-6);
        await model.destroy();
    });
});

import { EventEmitter } from 'events';
import { VirtualTimeService } from '@openhps/core';
import { expect } from 'chai';
import {
    DriveCommandId,
    InProcessTransport,
    IOCommandId,
    PowerCommandId,
    SeededRandom,
    SensorCommandId,
    SpheroCollisionEvent,
    SpheroCollisionMethod,
    SpheroDeviceId,
    SpheroDriveFlag,
    SpheroDriver,
    SpheroErrorCode,
    SpheroExtendedSensorMask,
    SpheroFlag,
    SpheroMiniSimulator,
    SpheroMiniSimulatorOptions,
    SpheroPacket,
    SpheroPacketCodec,
    SpheroPacketDecoder,
    SpheroSensorMask,
    SpheroTransport,
} from '../src';
import { collectingLogger, runFor, settle } from './helpers';

const RR = SpheroFlag.REQUESTS_RESPONSE;
const E = SpheroErrorCode;

/** The simulator on one end of a synchronous in-process pair; the test plays the host. */
function hostRig(options: SpheroMiniSimulatorOptions = {}) {
    const clock = (options.clock as VirtualTimeService | undefined) ?? new VirtualTimeService();
    const [host, toy] = InProcessTransport.pair({ delivery: 'sync' });
    const log = collectingLogger();
    const sim = new SpheroMiniSimulator({ clock, logger: log, ...options });
    sim.attach(toy);
    const decoder = new SpheroPacketDecoder();
    const received: SpheroPacket[] = [];
    host.on('data', (b) => received.push(...decoder.push(b)));
    let seq = 0;
    const send = async (deviceId: number, commandId: number, payload: ArrayLike<number> = [], flags: number = RR, ids: { sourceId?: number; targetId?: number } = {}) => {
        const p = new SpheroPacket({ flags, deviceId, commandId, sequence: seq++ % 255, payload, ...ids });
        const before = received.length;
        await host.write(SpheroPacketCodec.encode(p));
        await settle();
        return received.slice(before).find((r) => r.isResponse && r.sequence === p.sequence);
    };
    /** The error code of the response (undefined: no response). */
    const code = async (deviceId: number, commandId: number, payload: ArrayLike<number> = [], flags: number = RR) =>
        (await send(deviceId, commandId, payload, flags))?.errorCode;
    const notifications = () => received.filter((p) => p.isNotification);
    return { clock, host, toy, log, sim, send, code, received, notifications };
}

const u16 = (v: number) => [v >> 8, v & 0xff];
const u32 = (v: number) => [(v >>> 24) & 0xff, (v >>> 16) & 0xff, (v >>> 8) & 0xff, v & 0xff];
const drivePayload = (speed: number, heading: number, flags = 0) => [speed, ...u16(heading), flags];
const streamPayload = (interval: number, count: number, mask: number) => [...u16(interval), count, ...u32(mask)];

describe('SpheroMiniSimulator on the wire (the test plays the host)', () => {
    it('checks stepMs and starts asleep, stabilised, with LEDs off and nothing streaming', () => {
        for (const stepMs of [0, -5, NaN]) {
            expect(() => new SpheroMiniSimulator({ stepMs, logger: () => undefined })).to.throw(RangeError, `stepMs must be > 0, got ${stepMs}`);
        }
        const sim = new SpheroMiniSimulator({ clock: new VirtualTimeService(), logger: () => undefined });
        expect(sim.awake).to.equal(false);
        expect(sim.stabilized).to.equal(true);
        expect(sim.ledValues).to.deep.equal(new Array(16).fill(0));
        expect(sim.streaming).to.deep.equal({ intervalMs: 0, count: 0, masks: { mask: 0, extendedMask: 0 } });
        expect(sim.aim).to.equal(0);
        expect(sim.locatorFlags).to.equal(0);
        expect(new SpheroMiniSimulator({ startAwake: true, logger: () => undefined }).awake).to.equal(true);
    });

    it('asleep it refuses drive, sensor and IO commands with TARGET_UNAVAILABLE, but answers ping and power', async () => {
        const { code, sim } = hostRig();
        expect(await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(50, 0))).to.equal(E.TARGET_UNAVAILABLE);
        expect(await code(SpheroDeviceId.SENSOR, SensorCommandId.RESET_LOCATOR_X_AND_Y)).to.equal(E.TARGET_UNAVAILABLE);
        expect(await code(SpheroDeviceId.IO, IOCommandId.SET_ALL_LEDS_WITH_16_BIT_MASK, [0, 1, 9])).to.equal(E.TARGET_UNAVAILABLE);
        expect(await code(SpheroDeviceId.API_AND_SHELL, 0x00, [7])).to.equal(E.SUCCESS);
        expect(await code(SpheroDeviceId.POWER, PowerCommandId.GET_BATTERY_VOLTAGE)).to.equal(E.SUCCESS);
        expect(sim.ledValues[0]).to.equal(0);
        expect(await code(SpheroDeviceId.POWER, PowerCommandId.WAKE)).to.equal(E.SUCCESS);
        expect(sim.awake).to.equal(true);
        expect(await code(SpheroDeviceId.POWER, PowerCommandId.DEEP_SLEEP)).to.equal(E.SUCCESS);
        expect(sim.awake).to.equal(false);
        await code(SpheroDeviceId.POWER, PowerCommandId.WAKE);
        expect(await code(SpheroDeviceId.POWER, PowerCommandId.SLEEP)).to.equal(E.SUCCESS);
        expect(sim.awake).to.equal(false);
    });

    it('unknown commands: BAD_COMMAND_ID on a known device, BAD_DEVICE_ID otherwise, logged once', async () => {
        const { code, sim, log } = hostRig();
        expect(await code(SpheroDeviceId.POWER, 0x77)).to.equal(E.BAD_COMMAND_ID);
        expect(await code(0x42, 0x01)).to.equal(E.BAD_DEVICE_ID);
        expect(sim.stats.unknownCommands).to.equal(2);
        expect(log.messages).to.have.length(1);
        expect(log.messages[0]).to.match(/^\[SpheroMiniSimulator\] unknown command request 13\/77 .*: answering BAD_COMMAND_ID \(logged once; further unknown-command problems are only counted\)$/);
    });

    it('checks payload lengths and values', async () => {
        const { code, sim } = hostRig({ startAwake: true });
        expect(await code(SpheroDeviceId.POWER, PowerCommandId.WAKE, [1])).to.equal(E.BAD_DATA_LENGTH);
        expect(await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(50, 360))).to.equal(E.BAD_PARAMETER_VALUE);
        expect(await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(0, 359))).to.equal(E.SUCCESS);
        expect(sim.motion.targetHeading).to.equal(359);
        expect(await code(SpheroDeviceId.SENSOR, SensorCommandId.CONFIGURE_COLLISION_DETECTION, [4, 0, 0, 0, 0, 0])).to.equal(E.BAD_PARAMETER_VALUE);
        expect(await code(SpheroDeviceId.SENSOR, SensorCommandId.CONFIGURE_COLLISION_DETECTION, [SpheroCollisionMethod.HYBRID, 0, 0, 0, 0, 0])).to.equal(E.SUCCESS);
        expect(await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_LOCATOR_FLAGS, [5])).to.equal(E.SUCCESS);
        expect(sim.locatorFlags).to.equal(5);
    });

    it('stabilisation: off with 0, on with any other value', async () => {
        const { code, sim } = hostRig({ startAwake: true });
        await code(SpheroDeviceId.DRIVE, DriveCommandId.SET_STABILIZATION, [0]);
        expect(sim.stabilized).to.equal(false);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.SET_STABILIZATION, [2]);
        expect(sim.stabilized).to.equal(true);
    });

    it('LEDs: a 16-bit mask then one value per set bit, lowest LED first', async () => {
        const { code, sim } = hostRig({ startAwake: true });
        const leds = (payload: number[]) => code(SpheroDeviceId.IO, IOCommandId.SET_ALL_LEDS_WITH_16_BIT_MASK, payload);
        expect(await leds([0x80])).to.equal(E.BAD_DATA_LENGTH);
        expect(await leds([0x00, 0x00])).to.equal(E.SUCCESS); // no LED: nothing to set
        expect(await leds([0x00, 0x03, 9])).to.equal(E.BAD_DATA_LENGTH);
        expect(await leds([0x00, 0x03, 9, 8, 7])).to.equal(E.BAD_DATA_LENGTH);
        expect(sim.ledValues).to.deep.equal(new Array(16).fill(0));
        expect(await leds([0x80, 0x05, 11, 22, 33])).to.equal(E.SUCCESS);
        const expected = new Array(16).fill(0);
        expected[0] = 11;
        expected[2] = 22;
        expected[15] = 33;
        expect(sim.ledValues).to.deep.equal(expected);
        // a copy
        (sim.ledValues as number[])[0] = 99;
        expect(sim.ledValues[0]).to.equal(11);
    });

    it('responses: only when asked (or, with REQUESTS_ONLY_ERROR_RESPONSE, on errors), addressed back, counted', async () => {
        const { send, code, sim } = hostRig();
        expect(await code(SpheroDeviceId.POWER, PowerCommandId.WAKE, [], 0)).to.equal(undefined);
        expect(sim.awake).to.equal(true);
        expect(await code(0x42, 0x01, [], 0)).to.equal(undefined);
        const OE = SpheroFlag.REQUESTS_ONLY_ERROR_RESPONSE;
        expect(await code(SpheroDeviceId.POWER, PowerCommandId.SLEEP, [], OE)).to.equal(undefined);
        expect(await code(0x42, 0x01, [], OE)).to.equal(E.BAD_DEVICE_ID);
        const r = (await send(SpheroDeviceId.API_AND_SHELL, 0x00, [1, 2], RR, { sourceId: 0x01, targetId: 0x11 }))!;
        expect([r.targetId, r.sourceId, Array.from(r.payload)]).to.deep.equal([0x01, 0x11, [1, 2]]);
        const s = sim.stats;
        expect([s.requests, s.responses, s.errorResponses]).to.deep.equal([5, 2, 2]);
    });

    it('shouldRespond false drops the response but runs the command; a throwing one is an internal warning', async () => {
        const { code, sim, log } = hostRig();
        sim.shouldRespond = () => false;
        expect(await code(SpheroDeviceId.POWER, PowerCommandId.WAKE)).to.equal(undefined);
        expect(sim.awake).to.equal(true);
        expect(sim.stats.responses).to.equal(0);
        sim.shouldRespond = () => {
            throw new Error('flaky');
        };
        expect(await code(SpheroDeviceId.POWER, PowerCommandId.SLEEP)).to.equal(undefined);
        expect(log.messages).to.have.length(1);
        expect(log.messages[0]).to.match(/^\[SpheroMiniSimulator\] failed to handle request 13\/01 .*: flaky \(logged once; further internal problems are only counted\)$/);
    });

    it('a command that throws is answered COMMAND_FAILED with a warning', async () => {
        const { code, sim, log } = hostRig({ startAwake: true });
        sim.motion.setTarget = () => {
            throw new Error('motor stuck');
        };
        expect(await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(50, 0))).to.equal(E.COMMAND_FAILED);
        expect(sim.stats.errorResponses).to.equal(1);
        expect(log.messages[0]).to.match(/^\[SpheroMiniSimulator\] request 16\/07 .* failed: motor stuck \(logged once; further command-failed problems are only counted\)$/);
    });

    it('ignores responses and notifications from the host, and warns about bytes that are not packets', async () => {
        const { host, sim, log } = hostRig();
        await host.write(SpheroPacketCodec.encode(new SpheroPacket({ deviceId: 0x13, commandId: 0x0d, sequence: 3, errorCode: 0 })));
        await host.write(SpheroPacketCodec.encode(new SpheroPacket({ deviceId: 0x18, commandId: 0x02, sequence: 0xff })));
        expect(sim.stats.ignoredPackets).to.equal(2);
        expect(sim.stats.requests).to.equal(0);
        await host.write(Uint8Array.from([0x01, 0x02]));
        expect(log.messages.map((m) => m.replace(/: .*\(logged/, ': … (logged'))).to.deep.equal([
            '[SpheroMiniSimulator] ignoring a packet that is not a request: … (logged once; further ignored problems are only counted)',
            '[SpheroMiniSimulator] invalid bytes from the host (garbage): … (logged once; further garbage problems are only counted)',
        ]);
    });

    it('drive: speed/255 × top speed towards heading + aim; REVERSE travels the heading back first; drive timeout stops', async () => {
        const { code, sim, clock } = hostRig({ startAwake: true, motion: { topSpeed: 2 }, driveTimeoutMs: 300 });
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(0, 90));
        await clock.advance(1000);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.RESET_YAW);
        expect(sim.aim).to.equal(90);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(51, 10));
        expect(sim.motion.targetSpeed).to.be.closeTo(0.4, 1e-12);
        expect(sim.motion.targetHeading).to.equal(100);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(51, 10, SpheroDriveFlag.REVERSE));
        expect(sim.motion.targetSpeed).to.be.closeTo(-0.4, 1e-12);
        expect(sim.motion.targetHeading).to.equal(280);
        await clock.advance(299);
        sim.state();
        expect(sim.motion.targetSpeed).to.be.closeTo(-0.4, 1e-12);
        await clock.advance(1);
        expect(sim.motion.targetSpeed).to.equal(0);
        expect(sim.motion.targetHeading).to.equal(280);
    });

    it('a new drive command restarts the drive timeout', async () => {
        const { code, sim, clock } = hostRig({ startAwake: true, driveTimeoutMs: 300 });
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(51, 0));
        await clock.advance(200);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(51, 0));
        await clock.advance(150);
        expect(sim.motion.targetSpeed).to.be.closeTo(0.2, 1e-12);
        await clock.advance(150);
        expect(sim.motion.targetSpeed).to.equal(0);
        expect(clock.pendingTimers).to.equal(0);
    });

    it('no drive timeout at speed 0; sleep and detach leave no timers', async () => {
        const { code, sim, clock } = hostRig({ startAwake: true, driveTimeoutMs: 300 });
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(0, 10));
        expect(clock.pendingTimers).to.equal(0);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(51, 0));
        expect(clock.pendingTimers).to.equal(1);
        await code(SpheroDeviceId.POWER, PowerCommandId.SLEEP);
        expect(clock.pendingTimers).to.equal(0);
        await code(SpheroDeviceId.POWER, PowerCommandId.WAKE);
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(100, 0, SpheroSensorMask.SPEED));
        expect(clock.pendingTimers).to.equal(1);
        sim.detach();
        expect(clock.pendingTimers).to.equal(0);
        expect(sim.streaming.intervalMs).to.equal(0);
    });

    it('destroy cancels the drive timeout', async () => {
        const { code, sim, clock } = hostRig({ startAwake: true, driveTimeoutMs: 300 });
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(51, 0));
        sim.destroy();
        await clock.advance(1000);
        expect(sim.motion.targetSpeed).to.be.closeTo(0.2, 1e-12);
    });

    it('streaming: the interval, the count, stop; notifications come from the secondary processor', async () => {
        const { code, sim, clock, notifications, log } = hostRig({ startAwake: true });
        const locator = SpheroSensorMask.LOCATOR_X | SpheroSensorMask.LOCATOR_Y;
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(100, 3, locator));
        expect(sim.streaming).to.deep.equal({ intervalMs: 100, count: 3, masks: { mask: locator, extendedMask: 0 } });
        await clock.advance(99);
        expect(notifications()).to.have.length(0);
        await clock.advance(1);
        expect(notifications()).to.have.length(1);
        await clock.advance(1000);
        expect(notifications()).to.have.length(3);
        expect(notifications()[0].sourceId).to.equal(0x12);
        expect(notifications()[0].payload.length).to.equal(8);
        // until stopped
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(50, 0, locator));
        await clock.advance(500);
        expect(notifications()).to.have.length(13);
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(0, 0, locator));
        expect(clock.pendingTimers).to.equal(0);
        await clock.advance(500);
        expect(notifications()).to.have.length(13);
        expect(clock.pendingTimers).to.equal(0);
        // no fields: nothing streams, and nothing ticks
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(50, 0, 0));
        expect(clock.pendingTimers).to.equal(0);
        await clock.advance(500);
        expect(notifications()).to.have.length(13);
        expect(sim.stats.notificationsSent).to.equal(13);
        // sleeping stops it
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(50, 0, locator));
        await code(SpheroDeviceId.POWER, PowerCommandId.SLEEP);
        await clock.advance(500);
        expect(notifications()).to.have.length(13);
        expect(sim.streaming.intervalMs).to.equal(0);
        expect(log.messages).to.deep.equal([]);
    });

    it('a new interval replaces the running one', async () => {
        const { code, clock, notifications } = hostRig({ startAwake: true });
        const locator = SpheroSensorMask.LOCATOR_X | SpheroSensorMask.LOCATOR_Y;
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(100, 0, locator));
        await clock.advance(150);
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(40, 0, locator));
        await clock.advance(200);
        expect(notifications()).to.have.length(1 + 5);
        expect(clock.pendingTimers).to.equal(1);
    });

    it('an extended mask set after an interval with no main fields starts the stream; removing the last field pauses it', async () => {
        const { code, sim, clock, notifications } = hostRig({ startAwake: true });
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(100, 0, 0));
        await clock.advance(300);
        expect(notifications()).to.have.length(0);
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_EXTENDED_SENSOR_STREAMING_MASK, u32(SpheroExtendedSensorMask.GYROSCOPE));
        await clock.advance(300);
        expect(notifications()).to.have.length(3);
        expect(notifications()[0].payload.length).to.equal(12);
        // the same extended mask again does not restart the timer
        await clock.advance(50);
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_EXTENDED_SENSOR_STREAMING_MASK, u32(SpheroExtendedSensorMask.GYROSCOPE));
        await clock.advance(50);
        expect(notifications()).to.have.length(4);
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_EXTENDED_SENSOR_STREAMING_MASK, u32(0));
        await clock.advance(300);
        expect(notifications()).to.have.length(4);
        expect(sim.streaming.intervalMs).to.equal(100);
    });

    it('unknown mask bits are logged', async () => {
        const { code, log } = hostRig({ startAwake: true });
        await code(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, streamPayload(0, 0, 0x1));
        expect(log.messages).to.deep.equal([
            '[SpheroMiniSimulator] mask bits 0x1/0x0 are not streamed by a Sphero Mini (ignored) (logged once; further unknown-mask-bits problems are only counted)',
        ]);
    });

    it('writes without a link are dropped and counted; failed writes are warned about', async () => {
        const { sim, toy } = hostRig();
        sim.detach();
        expect(toy.listenerCount('data')).to.equal(0);
        expect(toy.listenerCount('close')).to.equal(0);
        sim.sendRaw([1, 2]);
        expect(sim.stats.droppedWrites).to.equal(1);
        // a closed transport is detached at once
        const [, closedToy] = InProcessTransport.pair();
        await closedToy.close();
        sim.attach(closedToy);
        sim.sendRaw([1]);
        expect(sim.stats.droppedWrites).to.equal(2);
        expect(closedToy.listenerCount('data')).to.equal(0);
        // a write that fails
        class Failing extends EventEmitter implements SpheroTransport {
            closed = false;
            async write(): Promise<void> {
                throw new Error('EPIPE');
            }
            async close(): Promise<void> {}
        }
        const log = collectingLogger();
        const sim2 = new SpheroMiniSimulator({ clock: new VirtualTimeService(), logger: log });
        sim2.attach(new Failing());
        sim2.sendRaw([1]);
        await settle();
        expect(sim2.stats.droppedWrites).to.equal(1);
        expect(log.messages).to.deep.equal([
            '[SpheroMiniSimulator] write to the host failed: EPIPE (logged once; further write-failed problems are only counted)',
        ]);
    });

    it('ground truth: one sample per step from the start, the current state appended, a copy; clear forgets it', async () => {
        const clock = new VirtualTimeService();
        const sim = new SpheroMiniSimulator({ clock, stepMs: 10, logger: () => undefined });
        await clock.advance(15);
        expect(sim.groundTruth().map((s) => s.timestamp - clock.now() + 15)).to.deep.equal([0, 10, 15]);
        await clock.advance(10);
        const t0 = clock.now() - 25;
        expect(sim.groundTruth().map((s) => s.timestamp - t0)).to.deep.equal([0, 10, 20, 25]);
        await clock.advance(5);
        const truth = sim.groundTruth();
        expect(truth.map((s) => s.timestamp - t0)).to.deep.equal([0, 10, 20, 30]);
        truth.push(truth[0]);
        expect(sim.groundTruth()).to.have.length(4);
        sim.clearGroundTruth();
        expect(sim.groundTruth().map((s) => s.timestamp - t0)).to.deep.equal([30]);
        // the grid is counted from the simulator's start
        await clock.advance(7);
        const late = new SpheroMiniSimulator({ clock, stepMs: 10, logger: () => undefined });
        const t1 = clock.now();
        await clock.advance(25);
        expect(late.groundTruth().map((s) => s.timestamp - t1)).to.deep.equal([0, 10, 20, 25]);
        const none = new SpheroMiniSimulator({ clock, recordTruth: false, logger: () => undefined });
        await clock.advance(100);
        expect(none.groundTruth()).to.have.length(1);
    });
});

describe('SpheroMiniSimulator sensor values', () => {
    const quiet = { imuNoise: { accelerometer: 0, gyroscope: 0, attitude: 0 }, drift: { scaleError: 0, headingBias: 0, noise: 0, velocityNoise: 0 } };

    it('without noise: attitude yaw is minus the heading in (-180, 180]... wrapped at -180; accelerations in g; turn rate', async () => {
        const { code, sim, clock } = hostRig({ startAwake: true, ...quiet });
        const yawAt = async (heading: number) => {
            await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(0, heading));
            await clock.advance(1000);
            return sim.sensorSample().attitude!.yaw;
        };
        expect(await yawAt(90)).to.equal(-90);
        expect(await yawAt(180)).to.equal(-180);
        expect(await yawAt(270)).to.equal(90);
        // turning from 270 to 0 at 360 degrees/s: the gyroscope reads the counter-clockwise rate
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(0, 0));
        await clock.advance(50);
        let s = sim.sensorSample();
        expect(s.gyroscope).to.deep.equal({ x: 0, y: 0, z: -360 });
        await clock.advance(1000);
        // accelerating forward at 2 m/s^2
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(255, 0));
        await clock.advance(100);
        s = sim.sensorSample();
        const g = 9.80665;
        expect(s.accelerometer!.x).to.equal(0);
        expect(s.accelerometer!.y).to.be.closeTo(2 / g, 1e-12);
        expect(s.accelerometer!.z).to.equal(1);
        expect(s.accelOne).to.be.closeTo(1000 * Math.hypot(2 / g, 1), 1e-9);
        expect(s.velocity!.x).to.be.closeTo(sim.odometry.vx, 1e-15);
        expect(s.velocity!.y).to.be.closeTo(sim.odometry.vy, 1e-15);
        expect(s.velocity!.y).to.be.greaterThan(0);
        expect(s.speed).to.be.closeTo(Math.hypot(sim.odometry.vx, sim.odometry.vy), 1e-15);
        expect(s.locator).to.deep.equal({ x: sim.odometry.x, y: sim.odometry.y });
    });

    it('after reset yaw the attitude counts from the new aim', async () => {
        const { code, sim, clock } = hostRig({ startAwake: true, ...quiet });
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(0, 270));
        await clock.advance(1000);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.RESET_YAW);
        expect(sim.aim).to.equal(270);
        expect(Math.abs(sim.sensorSample().attitude!.yaw)).to.equal(0);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(0, 90));
        await clock.advance(1000);
        expect(sim.sensorSample().attitude!.yaw).to.equal(-90);
        expect(sim.motion.heading).to.equal(0);
    });

    it('turning while moving: lateral acceleration in g on x', async () => {
        const { code, sim, clock } = hostRig({ startAwake: true, ...quiet });
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(255, 0));
        await clock.advance(1000);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(255, 180));
        await clock.advance(50);
        const s = sim.sensorSample();
        expect(s.accelerometer!.x).to.be.closeTo(sim.motion.lateralAcceleration / 9.80665, 1e-12);
        expect(sim.motion.lateralAcceleration).to.be.closeTo(1 * 2 * Math.PI, 1e-9);
    });

    it('coreTime counts from the simulator start, not from the clock origin', async () => {
        const clock = new VirtualTimeService();
        await clock.advance(5000);
        const sim = new SpheroMiniSimulator({ clock, logger: () => undefined });
        await clock.advance(250);
        expect(sim.sensorSample().coreTime).to.equal(250);
    });

    it('noise: one Gaussian draw per value from the seeded IMU stream, in a fixed order, added to the model value', async () => {
        const imuNoise = { accelerometer: 0.01, gyroscope: 0.3, attitude: 0.7 };
        const sim = new SpheroMiniSimulator({ clock: new VirtualTimeService(), seed: 11, imuNoise, drift: { velocityNoise: 0.02 }, logger: () => undefined });
        const ref = new SeededRandom(SeededRandom.hash(11) ^ 0x2);
        const z = Array.from({ length: 11 }, () => ref.gaussian());
        const s = sim.sensorSample();
        const near = (a: number, b: number) => expect(a).to.be.closeTo(b, 1e-12);
        near(s.attitude!.yaw, 0.7 * z[0]);
        near(s.attitude!.pitch, 0.7 * z[1]);
        near(s.attitude!.roll, 0.7 * z[2]);
        near(s.accelerometer!.x, 0.01 * z[3]);
        near(s.accelerometer!.y, 0.01 * z[4]);
        near(s.accelerometer!.z, 1 + 0.01 * z[5]);
        near(s.velocity!.x, 0.02 * z[6]);
        near(s.velocity!.y, 0.02 * z[7]);
        near(s.gyroscope!.x, 0.3 * z[8]);
        near(s.gyroscope!.y, 0.3 * z[9]);
        near(s.gyroscope!.z, 0.3 * z[10]);
        // the quaternion is yaw about z, then pitch about x, then roll about y (Hamilton products)
        const mul = (a: number[], b: number[]) => [
            a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
        ]; // [w, x, y, z]
        const axis = (deg: number, i: number) => {
            const q = [Math.cos((deg * Math.PI) / 360), 0, 0, 0];
            q[i] = Math.sin((deg * Math.PI) / 360);
            return q;
        };
        const { pitch, roll, yaw } = s.attitude!;
        const q = mul(mul(axis(yaw, 3), axis(pitch, 1)), axis(roll, 2));
        near(s.quaternion!.w, q[0]);
        near(s.quaternion!.x, q[1]);
        near(s.quaternion!.y, q[2]);
        near(s.quaternion!.z, q[3]);
        expect(Math.abs(pitch)).to.be.greaterThan(0.01);
        expect(Math.abs(roll)).to.be.greaterThan(0.01);
    });
});

describe('SpheroMiniSimulator arena and collisions', () => {
    const quiet = { imuNoise: { accelerometer: 0, gyroscope: 0, attitude: 0 }, drift: { scaleError: 0, headingBias: 0, noise: 0, velocityNoise: 0 } };
    const arena = { minX: -0.3, maxX: 0.3, minY: -0.2, maxY: 0.4 };

    async function arenaRig(method = SpheroCollisionMethod.ACCELEROMETER, deadTime = 10, topSpeed = 1) {
        const clock = new VirtualTimeService();
        await clock.advance(3000); // the simulator's times count from its start
        const [host, toy] = InProcessTransport.pair();
        const simStart = clock.now();
        const sim = new SpheroMiniSimulator({ clock, arena, ...quiet, motion: { topSpeed }, logger: () => undefined });
        sim.attach(toy);
        const driver = new SpheroDriver(host, { clock, logger: () => undefined, keepAliveMs: 0 });
        await driver.wake();
        await driver.configureCollisionDetection({ method, deadTime });
        const collisions: SpheroCollisionEvent[] = [];
        driver.on('collision', (c) => collisions.push(c));
        return { clock, sim, driver, collisions, simStart };
    }

    it('stops at each wall, on it exactly, with the locator at the wall, and reports the axis, the impact and its time', async () => {
        const { clock, sim, driver, collisions, simStart } = await arenaRig();
        await runFor(clock, driver.setHeading(90));
        await clock.advance(1000);
        const start = clock.now();
        await runFor(clock, driver.roll(255, 90, 1500), 10000, 10);
        let t = sim.state();
        expect([t.x, t.speed]).to.deep.equal([0.3, 0]);
        expect(t.y).to.be.closeTo(0, 1e-12);
        expect(sim.locator().x).to.be.closeTo(0.3, 1e-12);
        expect(collisions).to.have.length(1);
        const c = collisions[0].collision;
        expect([c.xAxis, c.yAxis]).to.deep.equal([true, false]);
        const decel = 1 / 0.05 / 9.80665; // from 1 m/s (top speed) to 0 in about 50 ms, in g
        expect(c.acceleration.x).to.be.closeTo(-decel, 1 / 4096);
        expect(c.acceleration.y).to.be.closeTo(0, 1 / 4096);
        expect(c.acceleration.z).to.equal(1);
        expect(c.power).to.deep.equal({ x: Math.round(decel * 100), y: 0, z: 0 });
        expect(c.speed).to.equal(255);
        // reported by the physics ticks within 20 ms of the step that hit the wall
        const hitAt = simStart + c.time;
        expect(collisions[0].timestamp - hitAt).to.be.within(0, 20);
        expect(c.time % 10).to.equal(0);
        // 0.25 m accelerating (0.5 s), then 0.05 m at 1 m/s: the step ending at 0.56 s after the roll started crosses x = 0.3
        expect(hitAt - start).to.be.within(550, 570);

        await runFor(clock, driver.setHeading(0));
        await clock.advance(1000);
        await runFor(clock, driver.roll(255, 0, 1500), 10000, 10);
        t = sim.state();
        expect(t.y).to.equal(0.4);
        expect(t.x).to.be.closeTo(0.3, 1e-12);
        expect(collisions).to.have.length(2);
        const d = collisions[1].collision;
        expect([d.xAxis, d.yAxis]).to.deep.equal([false, true]);
        expect(d.acceleration.x).to.be.closeTo(0, 1 / 4096);
        expect(d.acceleration.y).to.be.closeTo(-decel, 1 / 4096);
        expect(d.power).to.deep.equal({ x: 0, y: Math.round(decel * 100), z: 0 });

        await runFor(clock, driver.setHeading(270));
        await clock.advance(1000);
        await runFor(clock, driver.roll(255, 270, 1500), 10000, 10);
        expect(sim.state().x).to.equal(-0.3);
        expect(collisions[2].collision.xAxis).to.equal(true);
        await runFor(clock, driver.setHeading(180));
        await clock.advance(1000);
        await runFor(clock, driver.roll(255, 180, 1500), 10000, 10);
        t = sim.state();
        expect(t.y).to.equal(-0.2);
        expect(t.x).to.be.closeTo(-0.3, 1e-12);
        expect([collisions[3].collision.xAxis, collisions[3].collision.yAxis]).to.deep.equal([false, true]);
        expect(sim.locator().x).to.be.closeTo(-0.3, 1e-12);
        expect(sim.locator().y).to.be.closeTo(-0.2, 1e-12);
        // along a wall is not into it: along the bottom, up the right side, along the top
        const along = async (heading: number) => {
            await runFor(clock, driver.setHeading(heading));
            await clock.advance(1000);
            await runFor(clock, driver.roll(255, heading, 1500), 10000, 10);
            const last = collisions[collisions.length - 1].collision;
            return [sim.state().x, sim.state().y, last.xAxis, last.yAxis];
        };
        expect(await along(90)).to.deep.equal([0.3, -0.2, true, false]);
        expect(await along(0)).to.deep.equal([0.3, 0.4, false, true]);
        expect(await along(270)).to.deep.equal([-0.3, 0.4, true, false]);
        expect(collisions).to.have.length(7);
        await driver.close();
    });

    it('after reset yaw the collision acceleration is in the heading frame', async () => {
        const { clock, sim, driver, collisions } = await arenaRig();
        await runFor(clock, driver.setHeading(90));
        await clock.advance(1000);
        await driver.resetYaw();
        expect(sim.aim).to.equal(90);
        await runFor(clock, driver.setHeading(0));
        await clock.advance(1000);
        await runFor(clock, driver.roll(255, 0, 1500), 10000, 10); // world +x
        const c = collisions[0].collision;
        const decel = 1 / 0.05 / 9.80665;
        expect(c.acceleration.x).to.be.closeTo(0, 1 / 4096);
        expect(c.acceleration.y).to.be.closeTo(-decel, 1 / 4096);
        expect(c.xAxis).to.equal(true);
        await driver.close();
    });

    it('the collision speed is the impact speed over the top speed, on the 0-255 scale', async () => {
        const { clock, driver, collisions } = await arenaRig(SpheroCollisionMethod.ACCELEROMETER, 10, 2);
        await runFor(clock, driver.setHeading(90));
        await clock.advance(1000);
        await runFor(clock, driver.roll(102, 90, 1500), 10000, 10); // 0.8 m/s of 2
        expect(collisions[0].collision.speed).to.equal(102);
        expect(collisions[0].collision.power.x).to.equal(Math.round((0.8 / 0.05 / 9.80665) * 100));
        await driver.close();
    });

    it('physics ticks only while moving in an arena with collision detection', async () => {
        const ticking = async (options: SpheroMiniSimulatorOptions, method: number) => {
            const { code, clock } = hostRig({ startAwake: true, ...quiet, ...options });
            await code(SpheroDeviceId.SENSOR, SensorCommandId.CONFIGURE_COLLISION_DETECTION, [method, 0, 0, 0, 0, 1]);
            const atRest = clock.pendingTimers;
            await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(255, 0));
            await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(255, 0)); // one tick timer, not two
            const moving = clock.pendingTimers;
            await clock.advance(3000); // into the wall (or far away)
            return [atRest, moving, clock.pendingTimers];
        };
        expect(await ticking({ arena }, SpheroCollisionMethod.ACCELEROMETER)).to.deep.equal([0, 1, 0]);
        expect(await ticking({ arena }, SpheroCollisionMethod.NONE)).to.deep.equal([0, 0, 0]);
        expect(await ticking({}, SpheroCollisionMethod.ACCELEROMETER)).to.deep.equal([0, 0, 0]);
    });

    it('destroy stops the physics ticks; a collision while detached is not sent', async () => {
        const { code, clock, sim } = hostRig({ startAwake: true, ...quiet, arena });
        await code(SpheroDeviceId.SENSOR, SensorCommandId.CONFIGURE_COLLISION_DETECTION, [1, 0, 0, 0, 0, 1]);
        await code(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, drivePayload(255, 0));
        expect(clock.pendingTimers).to.equal(1);
        sim.destroy();
        expect(clock.pendingTimers).to.equal(0);
        await clock.advance(3000);
        expect(sim.state().y).to.equal(0.4);
        expect(sim.stats.notificationsSent).to.equal(0);
        expect(sim.stats.droppedWrites).to.equal(0);
    });

    it('logs at level warn', async () => {
        const levels: string[] = [];
        const [host, toy] = InProcessTransport.pair({ delivery: 'sync' });
        const sim = new SpheroMiniSimulator({ clock: new VirtualTimeService(), logger: (level: string) => void levels.push(level) });
        sim.attach(toy);
        await host.write(Uint8Array.of(1, 2));
        expect(levels).to.deep.equal(['warn']);
    });

    it('without collision detection the wall still stops the toy, silently', async () => {
        const { clock, sim, driver, collisions } = await arenaRig(SpheroCollisionMethod.NONE);
        await runFor(clock, driver.roll(255, 90, 1500), 10000, 10);
        expect(sim.state().x).to.equal(0.3);
        expect(collisions).to.have.length(0);
        await driver.close();
    });

    it('the dead time silences collisions that follow within it', async () => {
        const run = async (deadTime: number) => {
            const { clock, driver, collisions } = await arenaRig(SpheroCollisionMethod.ACCELEROMETER, deadTime);
            await runFor(clock, driver.roll(255, 90, 1000), 10000, 10);
            // push against the wall again, 100 ms later
            await runFor(clock, driver.roll(255, 90, 100), 10000, 10);
            await driver.close();
            return collisions.length;
        };
        expect(await run(1)).to.equal(2);
        expect(await run(255)).to.equal(1);
    });

    it('without an arena nothing stops it', async () => {
        const clock = new VirtualTimeService();
        const [host, toy] = InProcessTransport.pair();
        const sim = new SpheroMiniSimulator({ clock, ...quiet, logger: () => undefined });
        sim.attach(toy);
        const driver = new SpheroDriver(host, { clock, logger: () => undefined });
        await driver.wake();
        await driver.configureCollisionDetection({ method: 1 });
        await runFor(clock, driver.roll(255, 90, 1000));
        expect(sim.state().x).to.be.greaterThan(0.7);
        expect(sim.stats.notificationsSent).to.equal(0);
        await driver.close();
    });
});

import { EventEmitter } from 'events';
import { VirtualTimeService } from '@openhps/core';
import { expect } from 'chai';
import {
    DriveCommandId,
    InProcessTransport,
    SpheroCollisionEvent,
    SpheroCommands,
    SpheroDeviceId,
    SpheroDriveFlag,
    SpheroDriver,
    SpheroDriverOptions,
    SpheroExtendedSensorMask,
    SpheroNotificationEvent,
    SpheroPacket,
    SpheroPacketCodec,
    SpheroPacketDecoder,
    SpheroResponseError,
    SpheroSensorEvent,
    SpheroSensorLayout,
    SpheroSensorMask,
    SpheroTimeoutError,
    SpheroTransport,
    SpheroTransportClosedError,
    SpheroWarningEvent,
} from '../src';
import { collectingLogger, runFor, settle } from './helpers';

/**
 * A driver on one end of an in-process pair; the test plays the toy on the other end: it sees
 * every decoded request and answers (or not) by hand, or automatically with `auto`.
 */
function wireRig(options: SpheroDriverOptions = {}) {
    const clock = new VirtualTimeService();
    const [host, toy] = InProcessTransport.pair();
    const log = collectingLogger();
    const driver = new SpheroDriver(host, { clock, logger: log, ...options });
    const decoder = new SpheroPacketDecoder();
    const requests: SpheroPacket[] = [];
    const warnings: SpheroWarningEvent[] = [];
    driver.on('warning', (w) => warnings.push(w));
    const rig = {
        clock,
        host,
        toy,
        log,
        driver,
        requests,
        warnings,
        /** Error code to answer a request with (auto mode); undefined: answer 0. */
        errorFor: (_p: SpheroPacket): number | undefined => undefined,
        auto: true,
        reply(req: SpheroPacket, errorCode = 0, payload: ArrayLike<number> = []): Promise<void> {
            return toy.write(
                SpheroPacketCodec.encode(
                    new SpheroPacket({ deviceId: req.deviceId, commandId: req.commandId, sequence: req.sequence, errorCode, payload }),
                ),
            );
        },
        notify(deviceId: number, commandId: number, payload: ArrayLike<number> = [], sequence = 0xff): Promise<void> {
            return toy.write(SpheroPacketCodec.encode(new SpheroPacket({ deviceId, commandId, sequence, payload })));
        },
        /** The drive commands sent, as `speed/heading/flags`. */
        drives(): string[] {
            return requests
                .filter((p) => p.commandId === DriveCommandId.DRIVE_WITH_HEADING)
                .map((p) => `${p.payload[0]}/${(p.payload[1] << 8) | p.payload[2]}/${p.payload[3]}`);
        },
    };
    toy.on('data', (bytes) => {
        for (const p of decoder.push(bytes)) {
            requests.push(p);
            if (rig.auto && p.requestsResponse) void rig.reply(p, rig.errorFor(p) ?? 0, p.commandId === 0x00 && p.deviceId === 0x10 ? p.payload : []);
        }
    });
    return rig;
}

/** A transport whose writes fail (or not) as the test says, and that can emit after it closed. */
class FakeTransport extends EventEmitter implements SpheroTransport {
    closed = false;
    closes = 0;
    writeError?: Error;
    written: Uint8Array[] = [];
    async write(bytes: Uint8Array): Promise<void> {
        this.written.push(bytes);
        if (this.writeError) throw this.writeError;
    }
    async close(): Promise<void> {
        this.closes++;
        this.closed = true;
        this.emit('close');
    }
}

describe('SpheroDriver on the wire (the test plays the toy)', () => {
    it('starts with no streaming masks and no pending requests; stats count sent packets and responses', async () => {
        const { driver, requests } = wireRig();
        expect(driver.streamingMasks).to.deep.equal({ mask: 0, extendedMask: 0 });
        expect(driver.lastHeading).to.equal(0);
        await driver.wake();
        await driver.getBatteryVoltage().catch(() => undefined);
        expect(requests).to.have.length(2);
        expect(driver.stats.sentPackets).to.equal(2);
        expect(driver.stats.responses).to.equal(2);
        expect(driver.pendingRequests).to.equal(0);
        // the masks getter is a copy
        (driver.streamingMasks as { mask: number }).mask = 5;
        expect(driver.streamingMasks.mask).to.equal(0);
    });

    it('ping echoes its bytes; without data it sends none', async () => {
        const { driver, requests } = wireRig();
        expect(Array.from(await driver.ping())).to.deep.equal([]);
        expect(Array.from(requests[0].payload)).to.deep.equal([]);
        expect(Array.from(await driver.ping([1, 2, 0xd8]))).to.deep.equal([1, 2, 0xd8]);
    });

    it('a request without REQUESTS_RESPONSE resolves with the request once written and is not pending', async () => {
        const { driver, requests, clock } = wireRig();
        const sent = await driver.send(SpheroCommands.wake(), { flags: 0 });
        expect(sent.sequence).to.equal(0);
        expect(sent.requestsResponse).to.equal(false);
        expect(driver.pendingRequests).to.equal(0);
        await settle();
        expect(requests[0].requestsResponse).to.equal(false);
        await clock.advance(5000);
        expect(driver.stats.timeouts).to.equal(0);
        expect(driver.stats.sentPackets).to.equal(1);
    });

    it('times out with SpheroTimeoutError after timeoutMs, logs it once, and counts every timeout', async () => {
        const rig = wireRig({ timeoutMs: 300 });
        rig.auto = false;
        const first = rig.driver.wake().then(
            () => 'resolved',
            (e: Error) => e,
        );
        await settle();
        expect(rig.driver.pendingRequests).to.equal(1);
        await rig.clock.advance(299);
        expect(rig.driver.pendingRequests).to.equal(1);
        await rig.clock.advance(1);
        const e = (await first) as SpheroTimeoutError;
        expect(e).to.be.instanceOf(SpheroTimeoutError);
        expect(e.message).to.equal('no response to wake (device 0x13, command 0xd, seq 0) within 300 ms');
        expect(rig.driver.pendingRequests).to.equal(0);
        const second = rig.driver.send(SpheroCommands.sleep(), { timeoutMs: 50 }).catch((err: Error) => err);
        await rig.clock.advance(50);
        expect(((await second) as SpheroTimeoutError).timeoutMs).to.equal(50);
        expect(rig.driver.stats.timeouts).to.equal(2);
        expect(rig.warnings.map((w) => w.kind)).to.deep.equal(['timeout', 'timeout']);
        expect(rig.warnings[0].message).to.equal('no response to wake (seq 0) within 300 ms');
        expect(rig.log.messages).to.deep.equal([
            '[SpheroDriver] no response to wake (seq 0) within 300 ms (logged once; further timeout problems are only counted)',
        ]);
    });

    it('an error response rejects with SpheroResponseError and is counted', async () => {
        const rig = wireRig();
        rig.errorFor = () => 0x02;
        const e = (await rig.driver.wake().catch((err: Error) => err)) as SpheroResponseError;
        expect(e).to.be.instanceOf(SpheroResponseError);
        expect(e.codeName).to.equal('BAD_COMMAND_ID');
        expect(e.message).to.equal('wake (device 0x13, command 0xd) failed: BAD_COMMAND_ID (0x02)');
        expect(new SpheroTransportClosedError().message).to.equal('Sphero transport is closed');
        expect(rig.driver.stats.errorResponses).to.equal(1);
        expect(rig.driver.stats.responses).to.equal(1);
    });

    it('after close, requests and delays reject with SpheroTransportClosedError; close emits once', async () => {
        const rig = wireRig();
        const closes: unknown[] = [];
        rig.driver.on('close', (e) => closes.push(e));
        await rig.driver.close();
        await rig.driver.close();
        expect(closes).to.deep.equal([undefined]);
        expect(rig.driver.closed).to.equal(true);
        const e = (await rig.driver.wake().catch((err: Error) => err)) as Error;
        expect(e).to.be.instanceOf(SpheroTransportClosedError);
        expect(e.message).to.equal('cannot send wake');
        const d = (await rig.driver.delay(10).catch((err: Error) => err)) as Error;
        expect(d).to.be.instanceOf(SpheroTransportClosedError);
        expect(d.message).to.equal('delay interrupted');
        expect(rig.driver.stats.sentPackets).to.equal(0);
    });

    it('a link that fails rejects pending requests and delays with its cause, and warns once about them', async () => {
        const rig = wireRig();
        rig.auto = false;
        const pending = rig.driver.wake().catch((e: Error) => e);
        const waiting = rig.driver.delay(1000).catch((e: Error) => e);
        await settle();
        rig.host.fail(new Error('radio gone'));
        expect(((await pending) as Error).message).to.equal('wake (seq 0) interrupted: transport closed: radio gone');
        const d = (await waiting) as Error;
        expect(d).to.be.instanceOf(SpheroTransportClosedError);
        expect(d.message).to.equal('delay interrupted: transport closed: radio gone');
        expect(rig.driver.stats.rejectedOnClose).to.equal(1);
        expect(rig.warnings.map((w) => [w.kind, w.message])).to.deep.equal([
            ['closed-with-pending', 'transport closed with 1 pending request(s)'],
        ]);
    });

    it('closing with nothing pending does not warn', async () => {
        const rig = wireRig();
        await rig.driver.wake();
        await rig.driver.close();
        expect(rig.warnings).to.deep.equal([]);
    });

    it('a failed write rejects with SpheroTransportClosedError (with the cause) and leaves nothing pending', async () => {
        const clock = new VirtualTimeService();
        const transport = new FakeTransport();
        transport.writeError = new Error('EIO');
        const driver = new SpheroDriver(transport, { clock, logger: () => undefined });
        const e = (await driver.wake().catch((err: Error) => err)) as SpheroTransportClosedError;
        expect(e).to.be.instanceOf(SpheroTransportClosedError);
        expect(e.message).to.equal('writing wake failed: EIO');
        expect(e.cause!.message).to.equal('EIO');
        expect(driver.pendingRequests).to.equal(0);
        await clock.advance(5000);
        expect(driver.stats.timeouts).to.equal(0);
        // without a response requested too
        const f = (await driver.send(SpheroCommands.sleep(), { flags: 0 }).catch((err: Error) => err)) as Error;
        expect(f.message).to.equal('writing sleep failed: EIO');
        // a write that fails with SpheroTransportClosedError is passed on as it is
        const closedError = new SpheroTransportClosedError('link down');
        transport.writeError = closedError;
        expect(await driver.wake().catch((err: Error) => err)).to.equal(closedError);
    });

    it('after close it ignores bytes and closes of the transport and does not close it twice', async () => {
        const clock = new VirtualTimeService();
        const transport = new FakeTransport();
        const driver = new SpheroDriver(transport, { clock, logger: () => undefined });
        const closes: unknown[] = [];
        driver.on('close', (e) => closes.push(e));
        await driver.close();
        expect(transport.closes).to.equal(1);
        await driver.close();
        expect(transport.closes).to.equal(1);
        transport.emit('data', SpheroPacketCodec.encode(new SpheroPacket({ deviceId: 0x42, commandId: 1, sequence: 0xff })));
        transport.emit('close', new Error('late'));
        expect(driver.stats.notifications).to.equal(0);
        expect(closes).to.deep.equal([undefined]);
        expect(transport.listenerCount('data')).to.equal(0);
        expect(transport.listenerCount('close')).to.equal(0);
    });

    it('a transport closed before the driver makes a closed driver', async () => {
        const transport = new FakeTransport();
        transport.closed = true;
        const driver = new SpheroDriver(transport, { clock: new VirtualTimeService(), logger: () => undefined });
        expect(driver.closed).to.equal(true);
        expect(((await driver.wake().catch((e: Error) => e)) as Error).message).to.equal('cannot send wake');
        expect(transport.written).to.deep.equal([]);
    });

    it('drive: speed 0-255 (rounded), heading wrapped; out of range throws before sending', async () => {
        const rig = wireRig();
        await rig.driver.drive(99.6, -90);
        expect(rig.drives()).to.deep.equal(['100/270/0']);
        expect(rig.driver.lastHeading).to.equal(270);
        await rig.driver.drive(0, 359.7);
        await rig.driver.drive(255, 720, SpheroDriveFlag.TURBO);
        expect(rig.drives()).to.deep.equal(['100/270/0', '0/0/0', `255/0/${SpheroDriveFlag.TURBO}`]);
        for (const bad of [256, -1, NaN]) {
            const e = (await rig.driver.drive(bad, 0).catch((err: Error) => err)) as Error;
            expect(e).to.be.instanceOf(RangeError);
            expect(e.message).to.equal(`speed must be 0-255, got ${bad}`);
        }
        expect(rig.drives()).to.have.length(3);
    });

    it('stop keeps the last heading; setHeading turns in place; resetYaw makes the heading 0', async () => {
        const rig = wireRig();
        await rig.driver.drive(100, 45);
        await rig.driver.stop();
        await rig.driver.setHeading(200);
        await rig.driver.stop(10);
        await rig.driver.resetYaw();
        expect(rig.driver.lastHeading).to.equal(0);
        await rig.driver.stop();
        expect(rig.drives()).to.deep.equal(['100/45/0', '0/45/0', '0/200/0', '0/10/0', '0/0/0']);
    });

    it('roll: drive, keep-alive re-sends every keepAliveMs while rolling, then stop facing the heading', async () => {
        const rig = wireRig();
        await runFor(rig.clock, rig.driver.roll(120, 30, 2500), 10000, 50);
        expect(rig.drives()).to.deep.equal(['120/30/0', '120/30/0', '120/30/0', '0/30/0']);
    });

    it('roll: extra flags are kept; a negative speed is REVERSE towards heading + 180; speed 0 is not reversed', async () => {
        const rig = wireRig();
        await runFor(rig.clock, rig.driver.roll(-100, 30, 200, { flags: SpheroDriveFlag.TURBO }));
        await runFor(rig.clock, rig.driver.roll(0, 30, 200));
        await runFor(rig.clock, rig.driver.roll(300, 10, 200));
        const R = SpheroDriveFlag.REVERSE | SpheroDriveFlag.TURBO;
        expect(rig.drives()).to.deep.equal([`100/210/${R}`, `0/210/${R}`, '0/30/0', '0/30/0', '255/10/0', '0/10/0']);
    });

    it('roll: no keep-alive when keepAliveMs is 0 or not shorter than the roll', async () => {
        for (const keepAliveMs of [0, 500, 800]) {
            const rig = wireRig();
            await runFor(rig.clock, rig.driver.roll(50, 0, 500, { keepAliveMs }));
            expect(rig.drives(), `keepAliveMs ${keepAliveMs}`).to.deep.equal(['50/0/0', '0/0/0']);
        }
        // the driver's own keepAliveMs is the default
        const rig = wireRig({ keepAliveMs: 200 });
        await runFor(rig.clock, rig.driver.roll(50, 0, 500), 10000, 10);
        expect(rig.drives()).to.deep.equal(['50/0/0', '50/0/0', '50/0/0', '0/0/0']);
    });

    it('roll: a failed keep-alive is a warning, and the roll goes on', async () => {
        const rig = wireRig({ keepAliveMs: 100 });
        let n = 0;
        rig.errorFor = (p) => (p.commandId === DriveCommandId.DRIVE_WITH_HEADING && n++ === 1 ? 0x05 : undefined);
        await runFor(rig.clock, rig.driver.roll(50, 0, 150), 10000, 10);
        expect(rig.drives()).to.deep.equal(['50/0/0', '50/0/0', '0/0/0']);
        expect(rig.warnings.map((w) => w.kind)).to.deep.equal(['keep-alive']);
        expect(rig.warnings[0].message).to.match(/^keep-alive drive command failed: driveWithHeading \(device 0x16, command 0x7\) failed: /);
    });

    it('startSensorStreaming checks intervalMs (an integer 1-65535) before sending', async () => {
        const rig = wireRig();
        for (const bad of [0, 1.5, 65536, -3]) {
            const e = (await rig.driver.startSensorStreaming({ intervalMs: bad }).catch((err: Error) => err)) as Error;
            expect(e).to.be.instanceOf(RangeError);
            expect(e.message).to.equal(`intervalMs must be an integer 1-65535, got ${bad}`);
        }
        expect(rig.requests).to.deep.equal([]);
        await rig.driver.startSensorStreaming({ intervalMs: 1, sensors: ['locator'] });
        await rig.driver.startSensorStreaming({ intervalMs: 65535, sensors: ['locator'] });
        expect(rig.requests).to.have.length(6);
        expect(rig.warnings).to.deep.equal([]);
    });

    it('a refused mask leaves the previous masks in force', async () => {
        const rig = wireRig();
        await rig.driver.startSensorStreaming({ intervalMs: 100, sensors: ['locator', 'gyroscope'] });
        const before = rig.driver.streamingMasks;
        expect(before.mask).to.equal(SpheroSensorMask.LOCATOR_X | SpheroSensorMask.LOCATOR_Y);
        expect(before.extendedMask).to.not.equal(0);
        rig.errorFor = () => 0x07;
        await rig.driver.setSensorStreamingMask(100, SpheroSensorMask.SPEED).catch(() => undefined);
        await rig.driver.setExtendedSensorStreamingMask(0).catch(() => undefined);
        expect(rig.driver.streamingMasks).to.deep.equal(before);
    });

    it('unknown mask bits are a warning naming them', async () => {
        const rig = wireRig();
        await rig.driver.setExtendedSensorStreamingMask(SpheroExtendedSensorMask.GYROSCOPE_X | 0x1);
        await rig.driver.setSensorStreamingMask(100, 0x1 | SpheroSensorMask.SPEED);
        expect(rig.warnings.map((w) => [w.kind, w.message])).to.deep.equal([
            ['unknown-mask-bits', 'streaming mask bits 0x0/0x1 are not streamed by the Sphero Mini and are ignored (its gyroscope is in the extended mask)'],
            ['unknown-mask-bits', 'streaming mask bits 0x1/0x0 are not streamed by the Sphero Mini and are ignored (its gyroscope is in the extended mask)'],
        ]);
        expect(rig.log.messages).to.have.length(1);
    });

    it('notifications: sensor samples decoded with the masks in force, collisions, and unknown ones counted', async () => {
        const rig = wireRig();
        const masks = { mask: SpheroSensorMask.LOCATOR_X | SpheroSensorMask.LOCATOR_Y, extendedMask: 0 };
        await rig.driver.setSensorStreamingMask(100, masks.mask);
        const notes: SpheroNotificationEvent[] = [];
        const samples: SpheroSensorEvent[] = [];
        const collisions: SpheroCollisionEvent[] = [];
        rig.driver.on('notification', (n) => notes.push(n));
        rig.driver.on('sensor', (s) => samples.push(s));
        rig.driver.on('collision', (c) => collisions.push(c));
        await rig.clock.advance(40);
        await rig.notify(SpheroDeviceId.SENSOR, 0x02, SpheroSensorLayout.encode({ locator: { x: 0.5, y: -1.25 } }, masks));
        const collision = new Uint8Array(18);
        collision[6] = 2; // y axis
        collision[13] = 7; // speed
        await rig.notify(SpheroDeviceId.SENSOR, 0x12, collision);
        await rig.notify(SpheroDeviceId.SENSOR, 0x42, [1]); // unknown sensor notification
        await rig.notify(0x42, 0x12, collision); // a collision id on another device
        await rig.notify(0x42, 0x02, [1]); // a streaming id on another device
        await settle();
        expect(notes.map((n) => `${n.packet.deviceId}/${n.packet.commandId}@${n.timestamp}`)).to.deep.equal([
            '24/2@40', '24/18@40', '24/66@40', '66/18@40', '66/2@40',
        ]);
        expect(samples).to.have.length(1);
        expect(samples[0].timestamp).to.equal(40);
        expect(samples[0].sample.locator).to.deep.equal({ x: 0.5, y: -1.25 });
        expect(samples[0].masks).to.deep.equal(masks);
        expect(collisions).to.have.length(1);
        expect(collisions[0].collision.yAxis).to.equal(true);
        expect(collisions[0].collision.xAxis).to.equal(false);
        expect(collisions[0].collision.speed).to.equal(7);
        const s = rig.driver.stats;
        expect([s.notifications, s.sensorSamples, s.unknownNotifications, s.malformedNotifications]).to.deep.equal([5, 1, 3, 0]);
        expect(rig.warnings.map((w) => w.kind)).to.deep.equal(['unknown-notification', 'unknown-notification', 'unknown-notification']);
        expect(rig.warnings[0].message).to.match(/^unhandled notification: /);
    });

    it('malformed sensor and collision notifications are dropped with a warning', async () => {
        const rig = wireRig();
        await rig.notify(SpheroDeviceId.SENSOR, 0x02, [1, 2, 3]);
        await rig.notify(SpheroDeviceId.SENSOR, 0x12, [1, 2, 3]);
        await settle();
        expect(rig.driver.stats.malformedNotifications).to.equal(2);
        expect(rig.driver.stats.sensorSamples).to.equal(0);
        expect(rig.warnings.map((w) => w.kind)).to.deep.equal(['malformed-notification', 'malformed-notification']);
        expect(rig.warnings[0].message).to.match(/^sensor notification dropped: /);
        expect(rig.warnings[1].message).to.equal('collision notification dropped: collision payload has 3 bytes, expected 18');
    });

    it('unmatched responses and packets that are neither responses nor notifications are counted and warned about', async () => {
        const rig = wireRig();
        await rig.toy.write(SpheroPacketCodec.encode(new SpheroPacket({ deviceId: 0x13, commandId: 0x0d, sequence: 9, errorCode: 0 })));
        await rig.notify(0x13, 0x0d, [], 4); // a request-like packet from the toy
        await settle();
        expect(rig.driver.stats.unmatchedResponses).to.equal(1);
        expect(rig.driver.stats.unexpectedPackets).to.equal(1);
        expect(rig.driver.stats.notifications).to.equal(0);
        expect(rig.warnings.map((w) => w.kind)).to.deep.equal(['unmatched-response', 'unexpected-packet']);
        expect(rig.warnings[0].message).to.match(/^response matches no pending request: response /);
        expect(rig.warnings[1].message).to.match(/^packet from the toy is neither a response nor a notification: /);
        expect(rig.log.messages).to.have.length(2);
    });

    it('sequence numbers skip those still pending for the same command, and run out at 255 pending', async () => {
        const rig = wireRig({ timeoutMs: 1e9 });
        rig.auto = false;
        const first = rig.driver.wake().catch((e: Error) => e); // seq 0, left pending
        await settle();
        // 254 pings, answered: seq 1-254
        for (let i = 1; i <= 254; i++) {
            const ping = rig.driver.ping();
            await settle();
            await rig.reply(rig.requests[rig.requests.length - 1]);
            await ping;
        }
        expect(rig.requests[254].sequence).to.equal(254);
        // the counter wraps to 0, which wake still holds: the next wake gets 1
        const second = rig.driver.wake().catch((e: Error) => e);
        await settle();
        expect(rig.requests[255].sequence).to.equal(1);
        expect(rig.driver.pendingRequests).to.equal(2);
        await rig.reply(rig.requests[0]);
        await rig.reply(rig.requests[255]);
        expect(await first).to.equal(undefined);
        expect(await second).to.equal(undefined);
        // 255 wakes pending: the 256th cannot get a sequence number
        const all = Array.from({ length: 255 }, () => rig.driver.wake().catch((e: Error) => e));
        await settle();
        expect(rig.driver.pendingRequests).to.equal(255);
        const e = (await rig.driver.wake().catch((err: Error) => err)) as Error;
        expect(e).to.be.instanceOf(RangeError);
        expect(e.message).to.equal('255 wake requests are already pending');
        await rig.driver.close();
        await Promise.all(all);
    });

    it('a throwing listener is counted and warned about; a throwing warning listener is only counted', async () => {
        const rig = wireRig();
        rig.driver.on('notification', () => {
            throw new Error('bad listener');
        });
        await rig.notify(0x42, 0x42, [1]);
        await settle();
        expect(rig.driver.stats.listenerErrors).to.equal(1);
        expect(rig.warnings.map((w) => [w.kind, w.message])).to.deep.equal([
            ['listener-error', "a 'notification' listener threw: bad listener"],
            ['unknown-notification', 'unhandled notification: notification 42/42 seq 255 [1 bytes]'],
        ]);
        rig.driver.on('warning', () => {
            throw new Error('bad warning listener');
        });
        await rig.notify(0x42, 0x43, [1]);
        await settle();
        // the notification listener (1), the warnings for it (1) and for the unknown notification (1)
        expect(rig.driver.stats.listenerErrors).to.equal(4);
        expect(rig.driver.stats.unknownNotifications).to.equal(2);
    });

    it('target ids only when asked for; a source id when given', async () => {
        const plain = wireRig();
        await plain.driver.wake();
        await plain.driver.drive(0, 0);
        expect(plain.requests.map((p) => [p.targetId, p.sourceId])).to.deep.equal([[undefined, undefined], [undefined, undefined]]);
        const ids = wireRig({ useTargetIds: true, sourceId: 0x01 });
        await ids.driver.wake();
        await ids.driver.drive(0, 0);
        expect(ids.requests.map((p) => [p.targetId, p.sourceId])).to.deep.equal([[0x11, 0x01], [0x12, 0x01]]);
    });

    it('setLocatorFlags sends the flags, NONE by default', async () => {
        const rig = wireRig();
        await rig.driver.setLocatorFlags();
        await rig.driver.setLocatorFlags(1);
        expect(rig.requests.map((p) => [p.deviceId, p.commandId, Array.from(p.payload)])).to.deep.equal([
            [0x18, 0x17, [0]],
            [0x18, 0x17, [1]],
        ]);
    });

    it('roll: a duration that is a multiple of keepAliveMs re-sends only inside the roll', async () => {
        const rig = wireRig({ keepAliveMs: 500 });
        await runFor(rig.clock, rig.driver.roll(50, 0, 1000), 10000, 10);
        expect(rig.drives()).to.deep.equal(['50/0/0', '50/0/0', '0/0/0']);
    });

    it('logs at level warn', async () => {
        const levels: string[] = [];
        const [host, toy] = InProcessTransport.pair();
        const driver = new SpheroDriver(host, { clock: new VirtualTimeService(), logger: (level: string) => void levels.push(level) });
        await toy.write(SpheroPacketCodec.encode(new SpheroPacket({ deviceId: 0x42, commandId: 1, sequence: 0xff })));
        await settle();
        expect(levels).to.deep.equal(['warn']);
        expect(driver.stats.unknownNotifications).to.equal(1);
    });

    it('a throwing logger does not break the driver', async () => {
        const clock = new VirtualTimeService();
        const [host, toy] = InProcessTransport.pair();
        const driver = new SpheroDriver(host, {
            clock,
            logger: () => {
                throw new Error('logger down');
            },
        });
        await toy.write(SpheroPacketCodec.encode(new SpheroPacket({ deviceId: 0x42, commandId: 1, sequence: 0xff })));
        await settle();
        expect(driver.stats.unknownNotifications).to.equal(1);
    });
});

import { VirtualTimeService } from '@openhps/core';
import { expect } from 'chai';
import {
    InProcessTransport,
    SpheroCommands,
    SpheroDeviceId,
    SpheroDriver,
    SpheroPacket,
    SpheroPacketCodec,
    SpheroSensorEvent,
    SpheroTimeoutError,
    SpheroTransportClosedError,
} from '../src';
import { collectingLogger, inProcessRig, rigs, runFor, settle } from './helpers';

/** Fails the test if any promise rejection goes unhandled while `fn` runs. */
async function noUnhandledRejections(fn: () => Promise<void>): Promise<void> {
    const seen: unknown[] = [];
    const listener = (reason: unknown): void => {
        seen.push(reason);
    };
    process.on('unhandledRejection', listener);
    try {
        await fn();
        await settle();
        await new Promise((r) => setTimeout(r, 5));
    } finally {
        process.off('unhandledRejection', listener);
    }
    expect(seen, String(seen[0])).to.deep.equal([]);
}

describe('bad input', () => {
    it('bytes that are not packets and wrong checksums are counted, logged once, and do not disturb the stream', () =>
        noUnhandledRejections(async () => {
            const { driver, sim, clock, driverLog } = await inProcessRig();
            await driver.wake();
            const samples: SpheroSensorEvent[] = [];
            driver.on('sensor', (e) => samples.push(e));
            await driver.startSensorStreaming({ intervalMs: 100 });
            for (let i = 0; i < 5; i++) {
                sim.sendRaw([0x00, 0x42, 0xd8, 0xff, 0x13]); // garbage
                const bad = SpheroPacketCodec.encode(
                    new SpheroPacket({ deviceId: 0x18, commandId: 0x02, sequence: 0xff, payload: [1, 2, 3, 4] }),
                );
                bad[bad.length - 2] ^= 0x5a; // wrong checksum
                sim.sendRaw(bad);
                await clock.advance(100);
            }
            expect(samples.length).to.equal(5);
            expect(driver.stats.garbageBytes).to.equal(25);
            expect(driver.stats.badChecksums).to.equal(5);
            expect(driverLog.messages.filter((m) => m.includes('(garbage)')).length).to.equal(1);
            expect(driverLog.messages.filter((m) => m.includes('(checksum)')).length).to.equal(1);
            // garbage sent to the toy does not break it either
            const [garbage] = [Uint8Array.from([0xd8, 0x01, 0xab, 0x8d, 0x8d, 0x00])];
            await (driver as unknown as { transport: InProcessTransport }).transport.write(garbage);
            expect(await driver.getBatteryVoltage()).to.be.greaterThan(3);
            expect(sim.stats.garbageBytes + sim.stats.malformedPackets).to.be.greaterThan(0);
            await driver.close();
        }));

    it('unknown notifications, unmatched responses and sensor payloads of the wrong length are counted and logged once', () =>
        noUnhandledRejections(async () => {
            const { driver, sim, clock, driverLog } = await inProcessRig();
            await driver.wake();
            const note = (did: number, cid: number, payload: number[]): number[] =>
                Array.from(
                    SpheroPacketCodec.encode(new SpheroPacket({ deviceId: did, commandId: cid, sequence: 0xff, sourceId: 0x12, payload })),
                );
            sim.sendRaw(note(0x42, 0x42, [1]));
            sim.sendRaw(note(0x42, 0x43, [1]));
            sim.sendRaw(note(SpheroDeviceId.SENSOR, 0x02, [1, 2, 3])); // masks are 0: 0 bytes expected
            sim.sendRaw(note(SpheroDeviceId.SENSOR, 0x12, [1, 2, 3])); // collision of the wrong length
            sim.sendRaw(
                Array.from(SpheroPacketCodec.encode(new SpheroPacket({ deviceId: 0x13, commandId: 0x03, sequence: 99, errorCode: 0 }))),
            );
            sim.sendRaw(
                Array.from(SpheroPacketCodec.encode(new SpheroPacket({ deviceId: 0x13, commandId: 0x03, sequence: 98, errorCode: 0 }))),
            );
            await clock.advance(10);
            expect(driver.stats.unknownNotifications).to.equal(2);
            expect(driver.stats.malformedNotifications).to.equal(2);
            expect(driver.stats.unmatchedResponses).to.equal(2);
            for (const kind of ['unknown-notification', 'malformed-notification', 'unmatched-response']) {
                expect(driverLog.messages.filter((m) => m.includes(`further ${kind} problems`)).length, kind).to.equal(1);
            }
            await driver.close();
        }));

    it('a response that never comes rejects with SpheroTimeoutError; a late response is counted as unmatched', () =>
        noUnhandledRejections(async () => {
            const { driver, sim, clock, driverLog } = await inProcessRig({ driver: { timeoutMs: 500 } });
            await driver.wake();
            const held: SpheroPacket[] = [];
            sim.shouldRespond = (p) => {
                if (p.deviceId === 0x13 && p.commandId === 0x03) {
                    held.push(p);
                    return false;
                }
                return true;
            };
            const p = driver.getBatteryVoltage();
            const result = p.catch((e: unknown) => e);
            await clock.advance(499);
            expect(driver.pendingRequests).to.equal(1);
            await clock.advance(1);
            const err = await result;
            expect(err).to.be.instanceOf(SpheroTimeoutError);
            expect((err as SpheroTimeoutError).timeoutMs).to.equal(500);
            expect((err as SpheroTimeoutError).command).to.equal('getBatteryVoltage');
            expect(driver.stats.timeouts).to.equal(1);
            expect(driver.pendingRequests).to.equal(0);
            // the toy answers late
            sim.sendRaw(
                SpheroPacketCodec.encode(
                    new SpheroPacket({ deviceId: 0x13, commandId: 0x03, sequence: held[0].sequence, errorCode: 0, payload: [1, 144] }),
                ),
            );
            await clock.advance(1);
            expect(driver.stats.unmatchedResponses).to.equal(1);
            // a second timeout is counted but not logged again
            await runFor(
                clock,
                driver.getBatteryVoltage().catch(() => undefined),
            );
            await runFor(
                clock,
                driver.getBatteryVoltage().catch(() => undefined),
            );
            expect(driver.stats.timeouts).to.be.at.least(2);
            expect(driverLog.messages.filter((m) => m.includes('further timeout problems')).length).to.equal(1);
            // other commands still work
            sim.shouldRespond = () => true;
            expect(await driver.getBatteryVoltage()).to.be.closeTo(4.1, 1e-9);
            await driver.close();
        }));

    for (const [name, makeRig] of rigs) {
        it(`a transport that closes mid-stream (${name}) rejects pending requests and a roll with SpheroTransportClosedError`, () =>
            noUnhandledRejections(async () => {
                const rig = await makeRig();
                const { driver, sim, clock } = rig;
                await driver.wake();
                const samples: SpheroSensorEvent[] = [];
                driver.on('sensor', (e) => samples.push(e));
                let closed: Error | undefined | 'not yet' = 'not yet';
                driver.on('close', (e) => (closed = e));
                await driver.startSensorStreaming({ intervalMs: 100 });
                const roll = driver.roll(200, 0, 5000).catch((e: unknown) => e);
                sim.shouldRespond = (p) => p.deviceId !== 0x13; // leave a battery request pending
                const battery = driver.getBatteryVoltage().catch((e: unknown) => e);
                await clock.advance(1000);
                expect(samples.length).to.equal(10);
                expect(driver.pendingRequests).to.equal(1);
                // the link breaks
                if (rig.link) rig.link.disconnect(new Error('cable pulled'));
                else rig.toy!.fail(new Error('radio lost'));
                await clock.advance(100);
                expect(driver.closed).to.equal(true);
                expect(closed).to.be.instanceOf(Error);
                const e1 = await battery;
                expect(e1).to.be.instanceOf(SpheroTransportClosedError);
                expect((e1 as Error).message).to.match(/getBatteryVoltage .*interrupted/);
                expect(await roll).to.be.instanceOf(SpheroTransportClosedError);
                expect(driver.stats.rejectedOnClose).to.equal(1);
                // later calls fail fast with the same typed error
                expect(await driver.wake().catch((e: unknown) => e)).to.be.instanceOf(SpheroTransportClosedError);
                // the simulator stops streaming; no timers are left behind by the driver
                const sent = sim.stats.notificationsSent;
                await clock.advance(2000);
                expect(sim.stats.notificationsSent).to.equal(sent);
                expect(samples.length).to.equal(10);
                expect(clock.pendingTimers).to.equal(0);
                await driver.close(); // harmless
            }));
    }

    it('a listener that throws does not break the driver', () =>
        noUnhandledRejections(async () => {
            const { driver, clock, driverLog } = await inProcessRig();
            await driver.wake();
            let n = 0;
            driver.on('sensor', () => {
                n++;
                throw new Error('boom');
            });
            await driver.startSensorStreaming({ intervalMs: 100 });
            await clock.advance(500);
            expect(n).to.equal(5);
            expect(driver.stats.listenerErrors).to.equal(5);
            expect(driverLog.messages.filter((m) => m.includes('boom')).length).to.equal(1);
            await driver.close();
        }));

    it('commands after close and a closed transport at construction fail with SpheroTransportClosedError', () =>
        noUnhandledRejections(async () => {
            const [host] = InProcessTransport.pair();
            await host.close();
            const driver = new SpheroDriver(host, { clock: new VirtualTimeService(), logger: collectingLogger() });
            expect(driver.closed).to.equal(true);
            const e = await driver.send(SpheroCommands.wake()).catch((x: unknown) => x);
            expect(e).to.be.instanceOf(SpheroTransportClosedError);
            expect(await host.write(Uint8Array.of(1)).catch((x: unknown) => x)).to.be.instanceOf(SpheroTransportClosedError);
        }));
});

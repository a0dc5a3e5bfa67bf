import { VirtualTimeService } from '@openhps/core';
import { expect } from 'chai';
import {
    SpheroCommands,
    SpheroErrorCode,
    SpheroPacketCodec,
    SpheroResponseError,
    SpheroSensorEvent,
    SpheroSensorMask,
    SpheroExtendedSensorMask,
    SpheroMiniLed,
} from '../src';
import { rigs, runFor } from './helpers';

for (const [name, makeRig] of rigs) {
    describe(`SpheroDriver against SpheroMiniSimulator over the ${name}`, () => {
        it('wakes, reads the battery voltage and pings', async () => {
            const { driver, sim } = await makeRig({ sim: { batteryVoltage: 4.12 } });
            expect(sim.awake).to.equal(false);
            await driver.wake();
            expect(sim.awake).to.equal(true);
            expect(await driver.getBatteryVoltage()).to.be.closeTo(4.12, 1e-9);
            expect(Array.from(await driver.ping([1, 0x8d, 3]))).to.deep.equal([1, 0x8d, 3]);
            await driver.close();
        });

        it('drives: a roll moves the toy and stops it', async () => {
            const { driver, sim, clock } = await makeRig();
            await driver.wake();
            await driver.setHeading(90); // turn in place first (360 deg/s)
            await clock.advance(500);
            expect(sim.state().heading).to.be.closeTo(90, 1e-6);
            await runFor(clock, driver.roll(255, 90, 1000));
            await clock.advance(1000);
            const s = sim.state();
            expect(s.speed).to.equal(0);
            expect(s.x).to.be.closeTo(1, 0.01); // heading 90 = to the right = +x
            expect(s.y).to.be.closeTo(0, 0.01);
            expect(s.heading).to.be.closeTo(90, 1e-6);
            expect(driver.lastHeading).to.equal(90);
            await driver.close();
        });

        it('streams 2 s of sensors at 10 Hz in virtual time: 20 samples with increasing timestamps', async () => {
            const { driver, clock } = await makeRig();
            await driver.wake();
            const samples: SpheroSensorEvent[] = [];
            driver.on('sensor', (e) => samples.push(e));
            const masks = await driver.startSensorStreaming({ intervalMs: 100 });
            expect(masks).to.deep.equal({
                mask: SpheroSensorMask.ATTITUDE | SpheroSensorMask.ACCELEROMETER | SpheroSensorMask.LOCATOR | SpheroSensorMask.VELOCITY,
                extendedMask: SpheroExtendedSensorMask.GYROSCOPE,
            });
            const t0 = clock.now();
            await driver.drive(128, 0);
            await clock.advance(2000);
            expect(samples.length).to.equal(20);
            samples.forEach((s, i) => {
                expect(s.timestamp).to.equal(t0 + 100 * (i + 1));
                expect(Object.keys(s.sample).sort()).to.deep.equal(['accelerometer', 'attitude', 'gyroscope', 'locator', 'velocity']);
                expect(s.sample.accelerometer?.z).to.be.closeTo(1, 0.05);
            });
            for (let i = 1; i < samples.length; i++) expect(samples[i].timestamp).to.be.greaterThan(samples[i - 1].timestamp);
            // rolling along heading 0 = +y of the locator
            const last = samples[samples.length - 1].sample;
            expect(last.locator?.y).to.be.greaterThan(0.5);
            expect(last.velocity?.y).to.be.closeTo(128 / 255, 0.05);
            await driver.stopSensorStreaming();
            await clock.advance(1000);
            expect(samples.length).to.equal(20);
            await driver.close();
        });

        it('sets LEDs, stabilisation, resets yaw and the locator', async () => {
            const { driver, sim, clock } = await makeRig();
            await driver.wake();
            await driver.setMainLed(10, 20, 30);
            await driver.setBackLed(255);
            const leds = sim.ledValues;
            expect([
                leds[SpheroMiniLed.BODY_RED],
                leds[SpheroMiniLed.BODY_GREEN],
                leds[SpheroMiniLed.BODY_BLUE],
                leds[SpheroMiniLed.USER_BODY_RED],
                leds[SpheroMiniLed.USER_BODY_GREEN],
                leds[SpheroMiniLed.USER_BODY_BLUE],
                leds[SpheroMiniLed.AIMING],
            ]).to.deep.equal([10, 20, 30, 10, 20, 30, 255]);
            await driver.setStabilization(false);
            expect(sim.stabilized).to.equal(false);
            await driver.setHeading(90);
            await clock.advance(1000);
            await driver.resetYaw();
            expect(sim.aim).to.be.closeTo(90, 1e-9);
            await runFor(clock, driver.roll(255, 0, 500)); // heading 0 is now world +x
            await clock.advance(1000);
            expect(sim.state().x).to.be.closeTo(0.5, 0.01);
            expect(sim.locator().y).to.be.greaterThan(0.4);
            await driver.resetLocator();
            expect(sim.locator()).to.deep.equal({ x: 0, y: 0 });
            await driver.close();
        });

        it('answers an unknown command with BAD_COMMAND_ID and an unknown device with BAD_DEVICE_ID', async () => {
            const { driver, sim } = await makeRig();
            await driver.wake();
            const unknownCommand = SpheroCommands.wake();
            const cmd = new (unknownCommand.constructor as typeof import('../src').SpheroCommand)('mystery', 0x13, 0x7f, [], 0x11);
            const err = await driver.send(cmd).then(
                () => undefined,
                (e: unknown) => e,
            );
            expect(err).to.be.instanceOf(SpheroResponseError);
            expect((err as SpheroResponseError).errorCode).to.equal(SpheroErrorCode.BAD_COMMAND_ID);
            expect((err as SpheroResponseError).codeName).to.equal('BAD_COMMAND_ID');
            const err2 = await driver
                .send(new (cmd.constructor as typeof import('../src').SpheroCommand)('nowhere', 0x42, 0x01, [], 0x12))
                .catch((e: unknown) => e);
            expect((err2 as SpheroResponseError).errorCode).to.equal(SpheroErrorCode.BAD_DEVICE_ID);
            expect(sim.stats.unknownCommands).to.equal(2);
            expect(driver.stats.errorResponses).to.equal(2);
            await driver.close();
        });

        it('refuses to drive while asleep (TARGET_UNAVAILABLE) and stops on sleep', async () => {
            const { driver, sim, clock } = await makeRig();
            const err = await driver.drive(100, 0).catch((e: unknown) => e);
            expect((err as SpheroResponseError).errorCode).to.equal(SpheroErrorCode.TARGET_UNAVAILABLE);
            await driver.wake();
            await driver.drive(255, 0);
            await clock.advance(1000);
            await driver.sleep();
            await clock.advance(1000);
            expect(sim.awake).to.equal(false);
            expect(sim.state().speed).to.equal(0);
            await driver.close();
        });

        it('answers bad parameters and lengths with their error codes', async () => {
            const { driver } = await makeRig({ sim: { startAwake: true } });
            // heading 360 cannot be built by SpheroCommands; forge the bytes
            const forged = SpheroCommands.driveWithHeading(10, 359);
            const payload = Uint8Array.from(forged.payload);
            payload[1] = 0x01;
            payload[2] = 0x68; // 360
            const C = forged.constructor as typeof import('../src').SpheroCommand;
            const e1 = await driver
                .send(new C('badHeading', forged.deviceId, forged.commandId, payload, forged.targetId))
                .catch((e: unknown) => e);
            expect((e1 as SpheroResponseError).errorCode).to.equal(SpheroErrorCode.BAD_PARAMETER_VALUE);
            const e2 = await driver
                .send(new C('short', forged.deviceId, forged.commandId, [1, 2], forged.targetId))
                .catch((e: unknown) => e);
            expect((e2 as SpheroResponseError).errorCode).to.equal(SpheroErrorCode.BAD_DATA_LENGTH);
            await driver.close();
        });
    });
}

describe('SpheroDriver wire bytes', () => {
    it('sends the worked-example bytes for drive (seq 0) with useTargetIds', async () => {
        const { InProcessTransport, SpheroDriver } = await import('../src');
        const clock = new VirtualTimeService();
        const [host, toy] = InProcessTransport.pair({ delivery: 'sync' });
        const seen: number[] = [];
        toy.on('data', (b) => seen.push(...b));
        const driver = new SpheroDriver(host, { clock, timeoutMs: 10, logger: () => undefined, useTargetIds: true });
        const p = driver.drive(100, 90).catch((e: Error) => e.name);
        await clock.advance(20);
        expect(await p).to.equal('SpheroTimeoutError');
        expect(Array.from(seen, (b) => b.toString(16).padStart(2, '0')).join(' ')).to.equal('8d 1a 12 16 07 00 64 00 5a 00 f8 d8');
        expect(SpheroPacketCodec.decode(seen).sequence).to.equal(0);
        await driver.close();
    });
});

import { VirtualTimeService } from '@openhps/core';
import { expect } from 'chai';
import {
    InProcessTransport,
    SpheroCollisionEvent,
    SpheroDriver,
    SpheroMiniSimulator,
    SpheroOdometry,
    SpheroSensorEvent,
    SpheroHeading,
} from '../src';
import { collectingLogger, inProcessRig, rigs, runFor } from './helpers';

describe('SpheroMiniSimulator', () => {
    it('after a 1 m straight roll, the locator reads 1 m within the configured drift and the truth is 1 m', async () => {
        const drift = { scaleError: 0.03, headingBias: 2, noise: 0.005 };
        const { driver, sim, clock } = await inProcessRig({ sim: { seed: 7, drift } });
        await driver.wake();
        await driver.resetLocator();
        // speed 255 = 1 m/s for 1 s; the acceleration and deceleration ramps cancel out
        await runFor(clock, driver.roll(255, 0, 1000));
        await clock.advance(1000);
        const truth = sim.state();
        expect(truth.speed).to.equal(0);
        expect(Math.hypot(truth.x, truth.y)).to.be.closeTo(1, 0.005);
        expect(truth.x).to.be.closeTo(0, 1e-9);
        const loc = sim.locator();
        const bound = SpheroOdometry.driftBound(1, drift);
        expect(Math.hypot(loc.x - truth.x, loc.y - truth.y)).to.be.at.most(bound);
        // its length is 1 m scaled by the scale error (up to the noise), its direction biased by headingBias
        expect(Math.hypot(loc.x, loc.y)).to.be.closeTo(1.03, 4 * 0.005 * Math.SQRT2);
        expect((Math.atan2(loc.x, loc.y) * 180) / Math.PI).to.be.closeTo(2, 1.5);
        // and the locator differs from the truth by more than rounding: it drifts
        expect(Math.hypot(loc.x - truth.x, loc.y - truth.y)).to.be.greaterThan(0.01);
        await driver.close();
    });

    it('the streamed locator matches the simulator locator', async () => {
        const { driver, sim, clock } = await inProcessRig({ sim: { seed: 3 } });
        await driver.wake();
        const samples: SpheroSensorEvent[] = [];
        driver.on('sensor', (e) => samples.push(e));
        await driver.startSensorStreaming({ intervalMs: 50, sensors: ['locator'] });
        await runFor(clock, driver.roll(200, 0, 1500));
        await clock.advance(1000);
        const last = samples[samples.length - 1].sample.locator!;
        const loc = sim.locator();
        expect(last.x).to.be.closeTo(loc.x, 1e-6); // float32
        expect(last.y).to.be.closeTo(loc.y, 1e-6);
        await driver.close();
    });

    for (const [name, makeRig] of rigs) {
        it(`runs 60 s of a spiralling rectangle with 50 Hz streaming in virtual time, far faster than real time (${name})`, async () => {
            const { driver, sim, clock } = await makeRig({ sim: { seed: 11 } });
            const started = process.hrtime.bigint();
            await driver.wake();
            let samples = 0;
            driver.on('sensor', () => samples++);
            await driver.startSensorStreaming({ intervalMs: 20 });
            const run = (async (): Promise<void> => {
                let x = 4200;
                let y = 3200;
                let heading = 0;
                while (clock.now() < 60000 && x > 0) {
                    await driver.roll(150, heading, heading % 180 === 0 ? y : x);
                    heading = (heading + 90) % 360;
                    if (heading === 0) {
                        x -= 168;
                        y -= 128;
                    }
                }
                await driver.stop();
            })();
            await runFor(clock, run, 120000, 1000);
            if (clock.now() < 60000) await clock.advance(60000 - clock.now());
            const elapsedMs = Number(process.hrtime.bigint() - started) / 1e6;
            expect(clock.now()).to.be.at.least(60000);
            expect(samples).to.be.at.least(2990);
            const truth = sim.groundTruth();
            expect(truth.length).to.be.at.least(6000);
            for (let i = 1; i < truth.length; i++) expect(truth[i].timestamp).to.be.greaterThan(truth[i - 1].timestamp);
            // virtual time does not wait: 60 s run in a small fraction of that even on a loaded machine
            // (about 1.1-1.9 s here with 2 cores shared by several test runs; the speed itself is a benchmark's business)
            expect(elapsedMs, `took ${elapsedMs} ms`).to.be.lessThan(10000);
            await driver.close();
        });
    }

    it('is deterministic for a seed and differs between seeds', async () => {
        const locatorAfterRun = async (seed: number): Promise<{ x: number; y: number }> => {
            const { driver, sim, clock } = await inProcessRig({ sim: { seed } });
            await driver.wake();
            await driver.startSensorStreaming({ intervalMs: 100 });
            await runFor(clock, driver.roll(180, 45, 2000));
            await runFor(clock, driver.roll(180, 200, 1500));
            await driver.close();
            return sim.locator();
        };
        const a = await locatorAfterRun(5);
        const b = await locatorAfterRun(5);
        const c = await locatorAfterRun(6);
        expect(a).to.deep.equal(b);
        expect(a).to.not.deep.equal(c);
    });

    it('exposes the ground truth trajectory with timestamps, heading, yaw and speed', async () => {
        const { driver, sim, clock } = await inProcessRig({ sim: { stepMs: 10 } });
        await driver.wake();
        await runFor(clock, driver.roll(255, 90, 1000));
        const truth = sim.groundTruth();
        expect(truth[0]).to.include({ timestamp: 0, x: 0, y: 0, speed: 0 });
        const top = truth.reduce((m, s) => Math.max(m, s.speed), 0);
        expect(top).to.be.closeTo(1, 1e-9); // speed 255 = 1 m/s
        const last = truth[truth.length - 1];
        expect(last.heading).to.be.closeTo(90, 1e-9);
        expect(last.yaw).to.be.closeTo(0, 1e-9); // heading 90 faces +X
        await driver.close();
    });

    it('respects the acceleration and turn-rate limits', async () => {
        const { driver, sim, clock } = await inProcessRig({ sim: { motion: { maxAcceleration: 1, maxTurnRate: 90 } } });
        await driver.wake();
        await driver.drive(255, 0);
        await clock.advance(500);
        expect(sim.state().speed).to.be.closeTo(0.5, 1e-9);
        await clock.advance(1000);
        expect(sim.state().speed).to.be.closeTo(1, 1e-9);
        await driver.drive(255, 90);
        await clock.advance(500);
        expect(sim.state().heading).to.be.closeTo(45, 1e-9);
        await clock.advance(1000);
        expect(sim.state().heading).to.be.closeTo(90, 1e-9);
        await driver.close();
    });

    it('streams IMU values consistent with the motion', async () => {
        const { driver, clock } = await inProcessRig({ sim: { motion: { maxAcceleration: 2, maxTurnRate: 90 } } });
        await driver.wake();
        const samples: SpheroSensorEvent[] = [];
        driver.on('sensor', (e) => samples.push(e));
        await driver.startSensorStreaming({
            intervalMs: 50,
            sensors: ['accelerometer', 'gyroscope', 'attitude', 'velocity', 'speed', 'quaternion'],
        });
        await driver.drive(255, 0); // accelerate forwards for 0.5 s
        await clock.advance(300);
        const accel = samples[samples.length - 1].sample;
        expect(accel.accelerometer!.y).to.be.closeTo(2 / 9.80665, 0.02);
        expect(accel.gyroscope!.z).to.be.closeTo(0, 1);
        await clock.advance(500);
        await driver.drive(255, 90); // turn right (clockwise) at 90 deg/s while rolling at 1 m/s
        await clock.advance(500);
        const turning = samples[samples.length - 1].sample;
        expect(turning.gyroscope!.z).to.be.closeTo(-90, 1.5); // counter-clockwise positive
        expect(turning.accelerometer!.x).to.be.closeTo((1 * (Math.PI / 2)) / 9.80665, 0.02); // centripetal, to the right
        expect(turning.attitude!.yaw).to.be.lessThan(0).and.greaterThan(-90);
        const q = turning.quaternion!;
        expect(Math.hypot(q.x, q.y, q.z, q.w)).to.be.closeTo(1, 1e-5);
        expect((2 * Math.atan2(q.z, q.w) * 180) / Math.PI).to.be.closeTo(turning.attitude!.yaw, 0.5);
        await clock.advance(1000);
        const straight = samples[samples.length - 1].sample;
        expect(straight.attitude!.yaw).to.be.closeTo(-90, 0.5);
        expect(straight.velocity!.x).to.be.closeTo(1.02 * Math.cos((1 * Math.PI) / 180), 0.05); // heading 90 = +x
        expect(straight.speed!).to.be.closeTo(1.02, 0.05);
        await driver.close();
    });

    it('stops at the walls of an arena and reports the collision', async () => {
        const { driver, sim, clock } = await inProcessRig({ sim: { arena: { minX: -1, maxX: 1, minY: -0.5, maxY: 0.5 } } });
        await driver.wake();
        const collisions: SpheroCollisionEvent[] = [];
        driver.on('collision', (e) => collisions.push(e));
        await driver.configureCollisionDetection({ deadTime: 50 });
        await driver.drive(255, 0);
        await clock.advance(2000);
        expect(collisions.length).to.equal(1);
        expect(collisions[0].collision.yAxis).to.equal(true);
        expect(collisions[0].timestamp).to.be.within(700, 800); // 0.5 m at up to 1 m/s after a 0.5 s ramp
        const s = sim.state();
        expect(s.y).to.equal(0.5);
        expect(s.speed).to.equal(0);
        await driver.close();
    });

    it('models a drive timeout, which the driver keeps alive while rolling', async () => {
        const { driver, sim, clock } = await inProcessRig({ sim: { driveTimeoutMs: 2000 } });
        await driver.wake();
        await driver.drive(255, 0);
        await clock.advance(3000);
        expect(sim.state().speed).to.equal(0); // stopped by itself
        const y0 = sim.state().y;
        await runFor(clock, driver.roll(255, 0, 5000)); // keep-alive every 1000 ms
        expect(sim.state().y - y0).to.be.greaterThan(4.4);
        await driver.close();
    });

    it('rolls backwards with a negative speed', async () => {
        const { driver, sim, clock } = await inProcessRig();
        await driver.wake();
        await runFor(clock, driver.roll(-255, 0, 1000));
        await clock.advance(1000);
        const s = sim.state();
        expect(s.y).to.be.closeTo(-1, 0.01);
        expect(s.heading).to.be.closeTo(0, 1e-9); // still facing heading 0
        await driver.close();
    });

    it('stops after `count` samples', async () => {
        const { driver, clock } = await inProcessRig();
        await driver.wake();
        let n = 0;
        driver.on('sensor', () => n++);
        await driver.startSensorStreaming({ intervalMs: 100, count: 5 });
        await clock.advance(2000);
        expect(n).to.equal(5);
        await driver.close();
    });

    it('ignores mask bits the Mini does not stream (e.g. the example mask 0x0007FC78)', async () => {
        const { driver, clock, driverLog, simLog } = await inProcessRig();
        await driver.wake();
        const got: SpheroSensorEvent[] = [];
        driver.on('sensor', (e) => got.push(e));
        await driver.setSensorStreamingMask(250, 0x0007fc78);
        await clock.advance(500);
        expect(got.length).to.equal(2);
        expect(Object.keys(got[0].sample).sort()).to.deep.equal(['accelerometer', 'attitude', 'locator', 'velocity']);
        expect(driver.stats.malformedNotifications).to.equal(0);
        expect(driverLog.messages.filter((m) => m.includes('not streamed')).length).to.equal(1);
        expect(simLog.messages.filter((m) => m.includes('not streamed')).length).to.equal(1);
        await driver.close();
    });

    it('keeps streaming on its own clock with nobody reading, and stops when the link closes', async () => {
        const clock = new VirtualTimeService();
        const [host, toy] = InProcessTransport.pair();
        const sim = new SpheroMiniSimulator({ clock, logger: collectingLogger(), startAwake: true });
        sim.attach(toy);
        const driver = new SpheroDriver(host, { clock, logger: collectingLogger() });
        await driver.startSensorStreaming({ intervalMs: 100 });
        await clock.advance(1000);
        expect(sim.stats.notificationsSent).to.equal(10);
        await driver.close();
        await clock.advance(1000);
        expect(sim.stats.notificationsSent).to.equal(10);
        expect(clock.pendingTimers).to.equal(0);
    });
});

describe('SpheroHeading', () => {
    it('converts Sphero heading (deg, clockwise) to OpenHPS yaw (rad, counter-clockwise from +X)', () => {
        expect(SpheroHeading.toYaw(0)).to.be.closeTo(Math.PI / 2, 1e-12);
        expect(SpheroHeading.toYaw(90)).to.be.closeTo(0, 1e-12);
        expect(SpheroHeading.toYaw(180)).to.be.closeTo(-Math.PI / 2, 1e-12);
        expect(SpheroHeading.toYaw(270)).to.be.closeTo(Math.PI, 1e-12);
        expect(SpheroHeading.toYaw(45)).to.be.closeTo(Math.PI / 4, 1e-12);
        expect(SpheroHeading.toYaw(-90)).to.be.closeTo(Math.PI, 1e-12);
        for (let h = 0; h < 360; h += 15) expect(SpheroHeading.fromYaw(SpheroHeading.toYaw(h))).to.be.closeTo(h, 1e-9);
    });
});

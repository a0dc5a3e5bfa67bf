import { expect } from 'chai';
import { TimeService, TimeUnit, VirtualTimeService } from '@openhps/core';
import { InProcessTransport, SpheroDriver, SpheroMiniSimulator } from '../src';
import { collectingLogger } from './helpers';

/** Wakes a simulated toy on `time` and rolls it for 1000 ms; checks it is still rolling at 999 ms. */
async function rollOneSecond(time: VirtualTimeService): Promise<{ sim: SpheroMiniSimulator; driver: SpheroDriver }> {
    const [host, toy] = InProcessTransport.pair();
    const sim = new SpheroMiniSimulator({ clock: time, logger: collectingLogger() });
    sim.attach(toy);
    const driver = new SpheroDriver(host, { clock: time, logger: collectingLogger() });
    const wake = driver.wake();
    await time.advance(0);
    await wake;
    let done = false;
    const roll = driver.roll(255, 0, 1000).then(() => (done = true));
    await time.advance(999, TimeUnit.MILLISECOND);
    expect(done).to.equal(false);
    await time.advance(1, TimeUnit.MILLISECOND);
    await roll;
    return { sim, driver };
}

describe('Sphero clock (a core TimeService)', () => {
    it('a roll on virtual time takes its virtual duration', async () => {
        const time = new VirtualTimeService({ start: 1000 });
        const { sim, driver } = await rollOneSecond(time);
        expect(time.now()).to.equal(2000);
        expect(sim.state().timestamp).to.equal(2000);
        expect(sim.state().y).to.be.closeTo(0.75, 0.01); // 2 m/s² up to 1 m/s: 0.25 m in the first 0.5 s, then 0.5 m
        await driver.close();
    });

    it('a microsecond VirtualTimeService is read and scheduled in milliseconds', async () => {
        const time = new VirtualTimeService({ unit: TimeUnit.MICROSECOND, start: 1_000_000 });
        const { sim, driver } = await rollOneSecond(time);
        expect(time.now()).to.equal(2_000_000);
        expect(sim.state().timestamp).to.equal(2000);
        expect(sim.state().y).to.be.closeTo(0.75, 0.01);
        await driver.close();
    });

    it('defaults to a real-time TimeService in milliseconds', async () => {
        const [host] = InProcessTransport.pair();
        const driver = new SpheroDriver(host, { logger: collectingLogger() });
        expect(driver.clock).to.be.instanceOf(TimeService);
        expect(driver.clock.unit).to.equal(TimeUnit.MILLISECOND);
        expect(Math.abs(driver.clock.now() - Date.now())).to.be.lessThan(50);
        await driver.close();
    });
});

import { expect } from 'chai';
import { TimeService, VirtualTimeService } from '@openhps/core';
import { InProcessTransport, RealSpheroClock, SpheroClock, SpheroDriver, SpheroMiniSimulator } from '../src';
import { collectingLogger } from './helpers';

describe('SpheroClock', () => {
    it("core's TimeService and VirtualTimeService are SpheroClocks: a roll on virtual time takes its virtual duration", async () => {
        const clocks: SpheroClock[] = [new TimeService(), new VirtualTimeService()]; // compiles: the interface is a subset
        expect(clocks[0].now()).to.be.closeTo(Date.now(), 50);
        const time = new VirtualTimeService({ start: 1000 });
        const [host, toy] = InProcessTransport.pair();
        const sim = new SpheroMiniSimulator({ clock: time, logger: collectingLogger() });
        sim.attach(toy);
        const driver = new SpheroDriver(host, { clock: time, logger: collectingLogger() });
        const wake = driver.wake();
        await time.advance(0);
        await wake;
        let done = false;
        const roll = driver.roll(255, 0, 1000).then(() => (done = true));
        await time.advance(999);
        expect(done).to.equal(false);
        await time.advance(1);
        await roll;
        expect(time.now()).to.equal(2000);
        expect(sim.state().timestamp).to.equal(2000);
        expect(sim.state().y).to.be.closeTo(0.75, 0.01); // 2 m/s² up to 1 m/s: 0.25 m in the first 0.5 s, then 0.5 m
        await driver.close();
    });
});

describe('RealSpheroClock', () => {
    it('uses wall-clock time and Node timers', async () => {
        const clock = new RealSpheroClock();
        const t0 = clock.now();
        expect(Math.abs(t0 - Date.now())).to.be.lessThan(50);
        await new Promise<void>((resolve) => clock.setTimeout(resolve, 1));
        const h = clock.setTimeout(() => {
            throw new Error('should have been cancelled');
        }, 1);
        clock.clearTimeout(h);
        await new Promise((r) => setTimeout(r, 5));
    });
});

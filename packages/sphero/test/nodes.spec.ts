import { expect } from 'chai';
import {
    ModelBuilder, VirtualTimeService, CallbackSinkNode, DataFrame, Absolute2DPosition, AngleUnit, VelocityProcessingNode, Accelerometer,
    Gyroscope, LengthUnit, Model, DataObject,
} from '@openhps/core';
import { InProcessTransport, SpheroDriver, SpheroMiniSimulator, SpheroSensorSource, SpheroInputSource } from '../src';

async function setup(time: VirtualTimeService) {
    const clock = time; // the model's TimeService is the toy's clock
    const [host, toy] = InProcessTransport.pair({ delivery: 'microtask' });
    const sim = new SpheroMiniSimulator({ clock, seed: 7, logger: () => undefined });
    sim.attach(toy);
    const driver = new SpheroDriver(host, { clock, logger: () => undefined });
    return { sim, driver };
}

describe('Sphero nodes on virtual time', () => {
    it('SpheroSensorSource pushes 10 Hz frames with the locator position in cm and IMU objects', async () => {
        const time = new VirtualTimeService();
        const { sim, driver } = await setup(time);
        const frames: DataFrame[] = [];
        const source = new SpheroSensorSource({ driver, intervalMs: 100 });
        const model = await ModelBuilder.create()
            .addService(time)
            .from(source)
            .to(new CallbackSinkNode((f) => { frames.push(f as DataFrame); }))
            .build();
        await time.advance(500); // wake, masks
        const before = frames.length;
        const rolling = driver.roll(255, 90, 1000); // 1 m/s to the right of the aim for 1 s
        await time.advance(2000);
        await rolling;
        expect(frames.length - before).to.be.within(19, 21);
        const last = frames[frames.length - 1];
        const p = last.source!.position as Absolute2DPosition;
        expect(p.unit).to.equal(LengthUnit.CENTIMETER);
        const truth = sim.state();
        // the locator drifts (2 % scale, 1 degree bias by default) but stays within a few cm over 1 m
        expect(Math.hypot(p.x / 100 - truth.x, p.y / 100 - truth.y)).to.be.lessThan(0.06);
        expect(p.x).to.be.greaterThan(80);
        // heading 90 is +X: an OpenHPS yaw of about 0
        expect(Math.abs(p.orientation!.toYawPitchRoll(AngleUnit.DEGREE).yaw)).to.be.lessThan(3);
        expect(last.getObjects(Accelerometer)).to.have.length(1);
        expect(last.getObjects(Gyroscope)[0].parentUID).to.equal('sphero');
        await model.destroy();
        await driver.close();
    });

    it('SpheroInputSource pushes the commanded motion; dead reckoning follows the command', async () => {
        const time = new VirtualTimeService();
        const { sim, driver } = await setup(time);
        const input = new SpheroInputSource({ driver, updateInterval: 50 });
        const out: DataFrame[] = [];
        const model: Model = await ModelBuilder.create()
            .addService(time)
            .from(input)
            .via(new VelocityProcessingNode({ accuracyGrowth: 0 }))
            .to(new CallbackSinkNode((f) => { out.push(f as DataFrame); }))
            .build();
        await driver.wake();
        const done = input.roll(150, 0, 2000); // heading 0: along the aim (+Y), 0.588 m/s
        await time.advance(2500);
        await done;
        const stored = (await model.findDataService(DataObject)!.findByUID('sphero'))!.position!;
        const v = stored.toVector3(LengthUnit.METER);
        expect(v.x).to.be.closeTo(0, 1e-9);
        expect(v.y).to.be.closeTo((150 / 255) * 2, 0.01);
        expect(input.speedOf(150)).to.be.closeTo(0.588, 0.001);
        // and the simulated toy really drove there (within its acceleration limits)
        expect(sim.state().y).to.be.closeTo((150 / 255) * 2, 0.15);
        expect(out.length).to.be.greaterThan(30);
        await model.destroy();
        await driver.close();
    });

    it('SpheroInputSource with announce also pushes the new command when a roll starts', async () => {
        const frames = async (announce: boolean) => {
            const time = new VirtualTimeService();
            const input = new SpheroInputSource({ updateInterval: 50, announce });
            const out: { t: number; speed: number; yaw: number }[] = [];
            const model: Model = await ModelBuilder.create()
                .addService(time)
                .from(input)
                .to(new CallbackSinkNode((f) => {
                    const p = (f as DataFrame).source!.position!;
                    out.push({ t: (f as DataFrame).createdTimestamp, speed: p.velocity.linear.x, yaw: p.orientation!.toEuler().yaw });
                }))
                .build();
            const done = input.roll(150, 90, 100); // heading 90: yaw -90 degrees
            await time.advance(200);
            await done;
            await model.destroy();
            return out.map((o) => `${o.t - out[0].t}:${o.speed.toFixed(3)}@${Math.round((o.yaw * 180) / Math.PI)}`);
        };
        // without: the first frame closes the previous command (at rest), the command comes 50 ms later
        expect(await frames(false)).to.deep.equal(['0:0.000@90', '50:0.588@0', '100:0.588@0']);
        // with: the new command at its start as well
        expect(await frames(true)).to.deep.equal(['0:0.000@90', '0:0.588@0', '50:0.588@0', '100:0.588@0']);
    });
});

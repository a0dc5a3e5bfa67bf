import { expect } from 'chai';
import {
    Absolute2DPosition, CallbackSinkNode, DataFrame, DataObject, LengthUnit, Model, ModelBuilder, ReferenceSpace, VirtualTimeService,
} from '@openhps/core';
import { SpheroDataObject, SpheroInputSource, SpheroInputSourceOptions } from '../src';

async function rig(options: SpheroInputSourceOptions = {}) {
    const time = new VirtualTimeService();
    const input = new SpheroInputSource(options);
    const frames: { t: number; x: number; y: number; speed: number; accuracy: number; name?: string }[] = [];
    const raw: DataFrame[] = [];
    const model: Model = await ModelBuilder.create()
        .addService(time)
        .from(input)
        .to(new CallbackSinkNode((f) => {
            const frame = f as DataFrame;
            raw.push(frame);
            const p = frame.source!.position as Absolute2DPosition;
            const v = p.toVector3(LengthUnit.CENTIMETER);
            frames.push({ t: frame.createdTimestamp, x: v.x, y: v.y, speed: p.velocity.linear.x, accuracy: p.accuracy.valueOf() as number, name: frame.source!.displayName });
        }))
        .build();
    return { time, input, frames, raw, model };
}

describe('SpheroInputSource (options and edges)', () => {
    it('speedOf: speed/255 × topSpeed, clamped to ±255', async () => {
        const input = new SpheroInputSource({ topSpeed: 2 });
        expect(input.speedOf(255)).to.equal(2);
        expect(input.speedOf(51)).to.be.closeTo(0.4, 1e-12);
        expect(input.speedOf(-300)).to.equal(-2);
        expect(new SpheroInputSource().speedOf(510)).to.equal(1);
    });

    it('pushes every 50 ms by default; the first position is the origin with 1 cm accuracy', async () => {
        const { time, input, frames, model } = await rig();
        const t0 = time.now();
        const done = input.roll(255, 90, 150);
        await time.advance(200);
        await done;
        expect(frames.map((f) => f.t - t0)).to.deep.equal([0, 50, 100, 150]);
        expect(frames[0]).to.include({ x: 0, y: 0, accuracy: 1 });
        await model.destroy();
    });

    it('accuracy is an option', async () => {
        const { time, input, frames, model } = await rig({ accuracy: 7 });
        const done = input.roll(100, 0, 50);
        await time.advance(100);
        await done;
        expect(frames[0].accuracy).to.equal(7);
        await model.destroy();
    });

    it('pull: nothing at rest, the commanded motion while rolling', async () => {
        const { time, input, model } = await rig({ updateInterval: 1000 });
        expect(await input.onPull()).to.equal(undefined);
        const done = input.roll(255, 0, 500);
        await time.advance(100);
        const pulled = (await input.onPull())!;
        expect(pulled.source!.position!.velocity.linear.x).to.equal(1);
        await time.advance(500);
        await done;
        expect(await input.onPull()).to.equal(undefined);
        await model.destroy();
    });

    it('destroying the model stops the ticks of a roll in progress', async () => {
        const { time, input, frames, model } = await rig();
        void input.roll(100, 0, 1000).catch(() => undefined);
        await time.advance(120);
        const n = frames.length;
        expect(n).to.equal(3); // 0, 50, 100
        await model.destroy();
        expect(time.pendingTimers).to.equal(1); // the roll's duration; the ticks are gone
        await time.advance(500);
        expect(frames.length).to.equal(n);
    });

    it('a roll started while another is running: both resolve', async () => {
        const { time, input, model } = await rig();
        const first = input.roll(100, 0, 300);
        await time.advance(100);
        const second = input.roll(200, 90, 100);
        await time.advance(500);
        await Promise.all([first, second]);
        await model.destroy();
    });

    it('frames carry only its own object: stored fields are not merged in (persistence off)', async () => {
        const { time, input, frames, model } = await rig({ object: new SpheroDataObject('sphero') });
        const stored = new DataObject('sphero', 'Stored name');
        stored.setPosition(new Absolute2DPosition(30, 40, LengthUnit.CENTIMETER));
        await model.findDataService(DataObject)!.insert('sphero', stored);
        const done = input.roll(100, 0, 50);
        await time.advance(100);
        await done;
        // the stored position is where the commands start from, but the stored name is not taken
        expect(frames[0]).to.include({ x: 30, y: 40 });
        expect(frames[0].name).to.equal(undefined);
        await model.destroy();
    });

    it('referenceSpace: positions are set in the toy space', async () => {
        const space = new ReferenceSpace(undefined, 'aim').translation(100, 0).unit(LengthUnit.CENTIMETER);
        const { time, input, raw, model } = await rig({ referenceSpace: space });
        const done = input.roll(100, 0, 50);
        await time.advance(100);
        await done;
        const local = raw[0].source!.getPosition(space)!.toVector3(LengthUnit.CENTIMETER);
        const global = raw[0].source!.position!.toVector3(LengthUnit.CENTIMETER);
        expect(local.x).to.be.closeTo(0, 1e-9);
        expect(local.y).to.be.closeTo(0, 1e-9);
        expect(Math.abs(global.x - local.x)).to.be.closeTo(100, 1e-9);
        await model.destroy();
    });
});

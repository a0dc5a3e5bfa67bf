import { expect } from 'chai';
import {
    ModelBuilder,
    Model,
    DataFrame,
    DataObject,
    Absolute2DPosition,
    CallbackNode,
    CallbackSinkNode,
    VirtualTimeService,
    TimeService,
} from '../../src';

/** A model whose middle node creates a new object with a new position, and whose sink keeps what arrives. */
async function build(time?: TimeService): Promise<{ model: Model; out: DataFrame[] }> {
    const out: DataFrame[] = [];
    const builder = ModelBuilder.create();
    if (time) builder.addService(time);
    const model = await builder
        .from()
        .via(
            new CallbackNode((frame) => {
                const made = new DataObject('made-in-node').setPosition(new Absolute2DPosition(1, 1));
                frame.addObject(made);
            }),
        )
        .to(
            new CallbackSinkNode((f) => {
                out.push(f as DataFrame);
            }),
        )
        .build();
    return { model, out };
}

describe('time belongs to a model', () => {
    // virtual time far from the wall clock, so a timestamp tells which clock gave it
    const START = 1000;
    const isWallClock = (t: number, before: number) => t >= before && t <= Date.now();

    it('two models, one virtual and one real, in one process stamp frames with their own clocks', async () => {
        const real = await build();
        const time = new VirtualTimeService({ start: START });
        const virtual = await build(time); // built last: it must not become everyone's clock
        await time.advance(500);

        const before = Date.now();
        // created outside any model: stamped by the model that handles them
        const toVirtual = new DataFrame(new DataObject('v').setPosition(new Absolute2DPosition(0, 0)));
        const toReal = new DataFrame(new DataObject('r').setPosition(new Absolute2DPosition(0, 0)));
        await virtual.model.push(toVirtual);
        await real.model.push(toReal);
        await virtual.model.whenIdle();
        await real.model.whenIdle();

        const v = virtual.out[0];
        expect(v.createdTimestamp).to.equal(1500);
        expect(v.source!.createdTimestamp).to.equal(1500);
        expect(v.source!.position!.timestamp).to.equal(1500);
        // what a node creates takes the time of the node's model
        expect(v.getObjectByUID('made-in-node')!.createdTimestamp).to.equal(1500);
        expect(v.getObjectByUID('made-in-node')!.position!.timestamp).to.equal(1500);

        const r = real.out[0];
        expect(isWallClock(r.createdTimestamp, before), `real frame stamped ${r.createdTimestamp}`).to.equal(true);
        expect(isWallClock(r.source!.position!.timestamp, before)).to.equal(true);
        expect(isWallClock(r.getObjectByUID('made-in-node')!.position!.timestamp, before)).to.equal(true);

        // outside any model the clock is the real-time default, not the last model built
        expect(TimeService.default).to.not.equal(time);
        expect(isWallClock(new DataFrame().createdTimestamp, before)).to.equal(true);

        // a given timestamp is kept
        const given = new DataFrame();
        given.createdTimestamp = 42;
        await virtual.model.push(given);
        await virtual.model.whenIdle();
        expect(virtual.out[1].createdTimestamp).to.equal(42);
        await real.model.destroy();
        await virtual.model.destroy();
    });

    it('a destroyed virtual clock does not stamp new frames', async () => {
        const time = new VirtualTimeService({ start: START });
        const virtual = await build(time);
        await virtual.model.push(new DataFrame(new DataObject('a')));
        await virtual.model.whenIdle();
        expect(virtual.out[0].createdTimestamp).to.equal(START);
        await virtual.model.destroy();

        const before = Date.now();
        const frame = new DataFrame(new DataObject('after'));
        const position = new Absolute2DPosition(1, 2);
        expect(isWallClock(frame.createdTimestamp, before), `stamped ${frame.createdTimestamp}`).to.equal(true);
        expect(isWallClock(frame.source!.createdTimestamp, before)).to.equal(true);
        expect(isWallClock(position.timestamp, before)).to.equal(true);
        // and a real model built afterwards stamps with its own clock too
        const real = await build();
        await real.model.push(new DataFrame(new DataObject('b')));
        await real.model.whenIdle();
        expect(isWallClock(real.out[0].createdTimestamp, before)).to.equal(true);
        await real.model.destroy();
    });

    it('what a node creates after an await is stamped with its model\'s time when a sink stores it', async () => {
        const time = new VirtualTimeService({ start: START });
        const real = await build(); // another model in the process, on the wall clock
        const model = await ModelBuilder.create()
            .addService(time)
            .from()
            .via(
                new CallbackNode(async (frame) => {
                    await new Promise((resolve) => setImmediate(resolve)); // outside any model from here
                    frame.source!.setPosition(new Absolute2DPosition(3, 4));
                }),
            )
            .to()
            .build();
        await time.advance(20);
        await model.push(new DataFrame(new DataObject('late')));
        await model.whenIdle();
        const stored = await model.findDataService(DataObject)!.findByUID('late');
        expect(stored!.position!.timestamp).to.equal(1020);
        await model.destroy();
        await real.model.destroy();
    });

    it('timers of a time service run with it as the current clock; run() makes it current', async () => {
        const time = new VirtualTimeService({ start: START });
        const seen: number[] = [];
        time.setTimeout(() => seen.push(new DataFrame().createdTimestamp), 250);
        await time.advance(300);
        expect(seen).to.deep.equal([1250]);
        expect(TimeService.current).to.equal(undefined);
        expect(time.run(() => new Absolute2DPosition(0, 0).timestamp)).to.equal(1300);
        const real = new TimeService({ clock: () => 7 });
        expect(real.run(() => TimeService.now())).to.equal(7);
        expect(TimeService.current).to.equal(undefined);
    });
});

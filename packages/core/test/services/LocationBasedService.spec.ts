import { expect } from 'chai';
import {
    Absolute2DPosition,
    AbsolutePosition,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    LocationBasedService,
    Model,
    ModelBuilder,
    PositionUnavailableError,
    ReferenceSpace,
    ServiceNotFoundError,
    Scheduler,
    TimeService,
    TimeUnit,
    VirtualTimeService,
} from '../../src';

/** A scheduler that only records (the model's timers never run by themselves). */
function manualScheduler() {
    const calls: Array<{ cb: () => void; delay: number }> = [];
    const cleared: unknown[] = [];
    const scheduler: Scheduler = {
        setTimeout: (cb, delay) => {
            calls.push({ cb, delay });
            return calls.length;
        },
        clearTimeout: (h) => {
            cleared.push(h);
        },
    };
    return { calls, cleared, scheduler };
}

/** A model on virtual time whose source answers each pull with `answer()` (a frame, or nothing). */
async function build<T extends TimeService = VirtualTimeService>(answer: () => DataFrame | undefined, time: T = new VirtualTimeService() as TimeService as T) {
    const lbs = new LocationBasedService();
    let pulls = 0;
    const model: Model = await ModelBuilder.create()
        .withLogger(() => undefined) // the failing pulls are expected
        .addService(time, lbs)
        .from(
            new CallbackSourceNode(
                () => {
                    pulls++;
                    return answer();
                },
                { uid: 'gps' },
            ),
        )
        .to()
        .build();
    const objects = model.findDataService(DataObject)!;
    return { model, lbs, time, objects, pulls: () => pulls };
}

const at = (uid: string, x: number) => new DataFrame(new DataObject(uid).setPosition(new Absolute2DPosition(x, 0)));
const xOf = (p: AbsolutePosition | undefined) => (p as Absolute2DPosition).x;

async function rejection(p: Promise<unknown>): Promise<Error> {
    return p.then(
        () => expect.fail('resolved'),
        (e) => e,
    );
}

describe('LocationBasedService.getCurrentPosition', () => {
    it('outside a built model it says it must be added to one', async () => {
        const lbs = new LocationBasedService();
        const e = await rejection(lbs.getCurrentPosition('phone'));
        expect(e).to.be.instanceOf(ServiceNotFoundError);
        expect(e.message).to.equal('LocationBasedService must be added to a built model');
        expect(() => lbs.watchPosition('phone', () => undefined)).to.throw(
            ServiceNotFoundError,
            'LocationBasedService must be added to a built model',
        );
    });

    it('a stored position exactly maximumAge old is used; older, or maximumAge 0, pulls (the clock in seconds)', async () => {
        let x = 0;
        const { model, lbs, time, pulls } = await build(
            () => at('phone', ++x),
            new VirtualTimeService({ unit: TimeUnit.SECOND, start: 100 }),
        );
        expect(xOf(await lbs.getCurrentPosition(new DataObject('phone')))).to.equal(1); // by instance, stored at 100 s
        expect(pulls()).to.equal(1);
        await time.advance(1); // now 101 s: the stored position is 1 s = 1000 ms old
        expect(xOf(await lbs.getCurrentPosition('phone', { maximumAge: 1000 }))).to.equal(1);
        expect(pulls()).to.equal(1);
        expect(xOf(await lbs.getCurrentPosition('phone', { maximumAge: 999 }))).to.equal(2);
        expect(pulls()).to.equal(2);
        // just stored (age 0), but maximumAge 0: a fresh one
        expect(xOf(await lbs.getCurrentPosition('phone', { maximumAge: 0 }))).to.equal(3);
        expect(xOf(await lbs.getCurrentPosition('phone'))).to.equal(4);
        await model.destroy();
    });

    it('a stored object without a position is not an answer', async () => {
        let x = 0;
        const { model, lbs, objects, pulls } = await build(() => at('phone', ++x));
        await objects.insert('phone', new DataObject('phone'));
        expect(xOf(await lbs.getCurrentPosition('phone', { maximumAge: 1e9 }))).to.equal(1);
        expect(pulls()).to.equal(1);
        await model.destroy();
    });

    it('waits for this object with a position: other objects and a position-less insert do not answer', async () => {
        const { model, lbs, time, objects } = await build(() => undefined);
        const listeners = objects.listenerCount('insert');
        const pending = lbs.getCurrentPosition('phone', { timeout: 1000 });
        let result: AbsolutePosition | undefined;
        pending.then((p) => (result = p));
        await objects.insert('other', new DataObject('other').setPosition(new Absolute2DPosition(9, 9)));
        await objects.insert('phone', new DataObject('phone'));
        await time.advance(10);
        expect(result).to.equal(undefined);
        await objects.insert('phone', new DataObject('phone').setPosition(new Absolute2DPosition(4, 0)));
        expect(xOf(await pending)).to.equal(4);
        // done: its listener and its timer are gone
        expect(objects.listenerCount('insert')).to.equal(listeners);
        expect(time.pendingTimers).to.equal(0);
        await model.destroy();
    });

    it('answers in the reference space asked for, from storage and fresh', async () => {
        const room = new ReferenceSpace(undefined, 'room').translation(10, 0, 0); // room = global + (10, 0)
        let x = 0;
        const { model, lbs } = await build(() => at('phone', ++x));
        expect(xOf(await lbs.getCurrentPosition('phone', { referenceSpace: room }))).to.equal(11);
        expect(xOf(await lbs.getCurrentPosition('phone', { maximumAge: 1000, referenceSpace: room }))).to.equal(11);
        expect(xOf(await lbs.getCurrentPosition('phone', { maximumAge: 1000 }))).to.equal(1);
        await model.destroy();
    });

    it('times out after `timeout` ms of the model clock (in seconds here), naming the object', async () => {
        const { model, lbs, time, objects } = await build(() => undefined, new VirtualTimeService({ unit: TimeUnit.SECOND }));
        const listeners = objects.listenerCount('insert');
        let error: Error | undefined;
        lbs.getCurrentPosition('phone', { timeout: 1500 }).catch((e) => (error = e));
        await time.advance(1);
        expect(error).to.equal(undefined);
        await time.advance(0.5);
        expect(error).to.be.instanceOf(PositionUnavailableError);
        expect(error!.message).to.equal('No position of "phone" within 1500 ms');
        expect(objects.listenerCount('insert')).to.equal(listeners);
        await model.destroy();
    });

    it('without a timeout nothing is scheduled or cancelled on the model clock', async () => {
        const { calls, cleared, scheduler } = manualScheduler();
        const { model, lbs, objects } = await build(() => undefined, new TimeService({ clock: () => 0, scheduler }));
        const pending = lbs.getCurrentPosition('phone');
        await objects.insert('phone', new DataObject('phone').setPosition(new Absolute2DPosition(3, 0)));
        expect(xOf(await pending)).to.equal(3);
        expect(calls).to.deep.equal([]);
        expect(cleared).to.deep.equal([]);
        // with one, its timer is cancelled once the position is there
        const timed = lbs.getCurrentPosition('phone', { timeout: 50 });
        await objects.insert('phone', new DataObject('phone').setPosition(new Absolute2DPosition(4, 0)));
        expect(xOf(await timed)).to.equal(4);
        expect(calls.map((c) => c.delay)).to.deep.equal([50]);
        expect(cleared).to.deep.equal([1]);
        await model.destroy();
    });

    it('without a finite timeout there is no timer', async () => {
        const { model, lbs, time, objects } = await build(() => undefined);
        const a = lbs.getCurrentPosition('phone', { timeout: Infinity });
        const b = lbs.getCurrentPosition('phone');
        await time.advance(10);
        expect(time.pendingTimers).to.equal(0);
        await objects.insert('phone', new DataObject('phone').setPosition(new Absolute2DPosition(2, 0)));
        expect(xOf(await a)).to.equal(2);
        expect(xOf(await b)).to.equal(2);
        await model.destroy();
    });

    it('a failing pull rejects with the reason, and stops waiting', async () => {
        const { model, lbs, time, objects } = await build(() => {
            throw new Error('no signal');
        });
        const listeners = objects.listenerCount('insert');
        const e = await rejection(lbs.getCurrentPosition('phone', { timeout: 1000 }));
        expect(e).to.be.instanceOf(PositionUnavailableError);
        expect(e.message).to.equal('Pulling a position of "phone" failed: Node "gps" failed: no signal');
        expect((e as PositionUnavailableError).cause).to.be.instanceOf(Error);
        expect(((e as PositionUnavailableError).cause as Error).message).to.equal('Node "gps" failed: no signal');
        expect(objects.listenerCount('insert')).to.equal(listeners);
        expect(time.pendingTimers).to.equal(0);
        await model.destroy();
    });
});

describe('LocationBasedService.watchPosition', () => {
    it('reports new positions of that object only, in the space asked for; no timer without an interval', async () => {
        const room = new ReferenceSpace(undefined, 'room').translation(10, 0, 0);
        const { model, lbs, time, objects } = await build(() => undefined);
        const plain: number[] = [];
        const inRoom: number[] = [];
        const a = lbs.watchPosition(new DataObject('tag'), (p) => plain.push(xOf(p)));
        const b = lbs.watchPosition('tag', (p) => inRoom.push(xOf(p)), { referenceSpace: room });
        // positive and distinct, as the Geolocation API's watch ids
        expect(a).to.be.greaterThan(0);
        expect(b).to.be.greaterThan(0);
        expect(a).to.not.equal(b);
        expect(time.pendingTimers).to.equal(0);
        await objects.insert('tag', new DataObject('tag').setPosition(new Absolute2DPosition(1, 0)));
        await objects.insert('other', new DataObject('other').setPosition(new Absolute2DPosition(5, 0)));
        await objects.insert('tag', new DataObject('tag'));
        expect(plain).to.deep.equal([1]);
        expect(inRoom).to.deep.equal([11]);
        // clearing one watch leaves the other
        lbs.clearWatch(a);
        lbs.clearWatch(12345); // unknown: nothing happens
        await objects.insert('tag', new DataObject('tag').setPosition(new Absolute2DPosition(2, 0)));
        expect(plain).to.deep.equal([1]);
        expect(inRoom).to.deep.equal([11, 12]);
        await model.destroy();
    });

    it('with an interval it pulls every interval ms of the model clock; a failing pull is reported', async () => {
        let x = 0;
        let fail = false;
        const { model, lbs, time } = await build(
            () => {
                if (fail) throw new Error('offline');
                return at('tag', ++x);
            },
            new VirtualTimeService({ unit: TimeUnit.SECOND }),
        );
        const seen: Array<number | string> = [];
        const id = lbs.watchPosition('tag', (p, e) => seen.push(e ? `error: ${e.message}` : xOf(p)), { interval: 500 });
        await time.advance(1);
        expect(seen).to.deep.equal([1, 2]);
        fail = true;
        await time.advance(0.5);
        expect(seen).to.deep.equal([1, 2, 'error: Node "gps" failed: offline']);
        lbs.clearWatch(id);
        expect(time.pendingTimers).to.equal(0);
        await model.destroy();
    });

    it("the model's destroy ends every watch", async () => {
        let x = 0;
        const { model, lbs, time, objects } = await build(() => at('tag', ++x));
        const listeners = objects.listenerCount('insert');
        const seen: number[] = [];
        lbs.watchPosition('tag', (p) => seen.push(xOf(p)), { interval: 100 });
        lbs.watchPosition('tag', (p) => seen.push(xOf(p)));
        expect(objects.listenerCount('insert')).to.equal(listeners + 2);
        await model.destroy();
        expect(objects.listenerCount('insert')).to.equal(listeners);
        expect(time.pendingTimers).to.equal(0);
        await objects.insert('tag', new DataObject('tag').setPosition(new Absolute2DPosition(7, 0)));
        expect(seen).to.deep.equal([]);
    });
});

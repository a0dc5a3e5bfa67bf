import { expect } from 'chai';
import { ModelBuilder, CallbackSinkNode, DataFrame, DataObject, Model } from '../../src';

/** Whether a promise has settled after a few turns of the event loop. */
async function settledAfterTurns(p: Promise<unknown>, turns = 3): Promise<boolean> {
    let done = false;
    p.then(
        () => (done = true),
        () => (done = true),
    );
    for (let i = 0; i < turns; i++) await new Promise((r) => setImmediate(r));
    return done;
}

describe("a model's activity: pendingCount, track, hold and whenIdle", () => {
    let model: Model;
    let release: Array<() => void>;

    beforeEach(async () => {
        release = [];
        model = await ModelBuilder.create()
            .from()
            .to(new CallbackSinkNode(() => new Promise<void>((r) => release.push(r))))
            .build();
    });
    afterEach(() => model.destroy());

    it('counts the pushes in progress; whenIdle waits for the last one', async () => {
        expect(model.pendingCount()).to.equal(0);
        const a = model.push(new DataFrame(new DataObject('a')));
        const b = model.push(new DataFrame(new DataObject('b')));
        await new Promise((r) => setImmediate(r));
        expect(model.pendingCount()).to.be.greaterThan(0);
        const idle = model.whenIdle();
        expect(await settledAfterTurns(idle)).to.equal(false);
        release.shift()!();
        expect(await settledAfterTurns(idle)).to.equal(false); // b still in the sink
        while (release.length) release.shift()!();
        await Promise.all([a, b]);
        await idle;
        expect(model.pendingCount()).to.equal(0);
    });

    it('track(promise) counts the work until it settles, also when it rejects, and returns the same promise', async () => {
        let finish!: () => void;
        const work = new Promise<void>((r) => (finish = r));
        expect(model.track(work)).to.equal(work);
        expect(model.pendingCount()).to.equal(1);
        const failing = Promise.reject(new Error('device gone'));
        failing.catch(() => undefined);
        model.track(failing);
        expect(model.pendingCount()).to.equal(2);
        await new Promise((r) => setImmediate(r));
        expect(model.pendingCount()).to.equal(1);
        const idle = model.whenIdle();
        expect(await settledAfterTurns(idle)).to.equal(false);
        finish();
        await idle;
        expect(model.pendingCount()).to.equal(0);
    });

    it('hold() counts until its release is called; later calls of the release do nothing', async () => {
        const releaseA = model.hold();
        const releaseB = model.hold();
        expect(model.pendingCount()).to.equal(2);
        releaseA();
        releaseA();
        expect(model.pendingCount()).to.equal(1);
        const idle = model.whenIdle();
        expect(await settledAfterTurns(idle)).to.equal(false);
        releaseB();
        await idle;
        expect(model.pendingCount()).to.equal(0);
    });
});

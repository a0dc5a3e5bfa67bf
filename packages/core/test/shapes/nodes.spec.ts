import { expect } from 'chai';
import {
    BalanceNode,
    BroadcastNode,
    CallbackNode,
    CallbackSinkNode,
    CloneNode,
    DataFrame,
    DataObject,
    DelayNode,
    FrameChunkNode,
    FrameFilterNode,
    FrameFlattenNode,
    InvalidValueError,
    MemoryBufferNode,
    ModelBuilder,
    PushOptions,
    SampleNode,
    ThrottleNode,
    TimedPullNode,
    TimeUnit,
    VirtualTimeService,
} from '../../src';
import { virtualModel } from './helpers';

const frame = (uid: string) => new DataFrame(new DataObject(uid));
const uids = (frames: DataFrame[]) => frames.map((f) => f.source!.uid);

/** A model on virtual time whose sink records every push as it came (an array push stays one entry). */
async function batchModel(node: any) {
    const time = new VirtualTimeService();
    const pushes: string[][] = [];
    const model = await ModelBuilder.create()
        .addService(time)
        .from()
        .via(node)
        .to(new CallbackSinkNode((frames: DataFrame[]) => void pushes.push(uids(frames)), { batch: true }))
        .build();
    return { model, time, pushes };
}

describe('shape nodes, one at a time', () => {
    it('the timing nodes break feedback cycles and keep the other options they are given', () => {
        const nodes = [
            new DelayNode(1, TimeUnit.MILLISECOND, { name: 'n' }),
            new FrameChunkNode(2, undefined, TimeUnit.MILLISECOND, { name: 'n' }),
            new FrameFilterNode(() => true, { name: 'n' }),
            new MemoryBufferNode({ name: 'n' }),
            new SampleNode(1, TimeUnit.MILLISECOND, { name: 'n' }),
            new ThrottleNode(undefined, TimeUnit.MILLISECOND, { name: 'n' }),
        ];
        for (const n of nodes) {
            expect(n.breaksCycles, n.constructor.name).to.equal(true);
            expect(n.name, n.constructor.name).to.equal('n');
        }
        expect(new DelayNode(1, TimeUnit.MILLISECOND, { breaksCycles: false }).breaksCycles).to.equal(false);
    });

    it('arguments they cannot keep are InvalidValueErrors naming the value; the limits themselves are accepted', () => {
        expect(() => new DelayNode(-1)).to.throw(InvalidValueError, 'Delay must be >= 0 (got -1)');
        expect(() => new DelayNode(NaN)).to.throw(InvalidValueError, 'Delay must be >= 0 (got NaN)');
        expect(() => new DelayNode(0)).to.not.throw();
        expect(() => new FrameChunkNode(0)).to.throw(InvalidValueError, 'Chunk size must be at least 1 (got 0)');
        expect(() => new FrameChunkNode(NaN)).to.throw(InvalidValueError, 'Chunk size must be at least 1 (got NaN)');
        expect(() => new FrameChunkNode(1)).to.not.throw();
        expect(() => new SampleNode(0)).to.throw(InvalidValueError, 'Sample interval must be > 0 (got 0)');
        expect(() => new SampleNode(NaN)).to.throw(InvalidValueError, 'Sample interval must be > 0 (got NaN)');
        expect(() => new SampleNode(0.5)).to.not.throw();
        expect(() => new TimedPullNode(0)).to.throw(InvalidValueError, 'Pull interval must be > 0 (got 0)');
        expect(() => new TimedPullNode(NaN)).to.throw(InvalidValueError, 'Pull interval must be > 0 (got NaN)');
        expect(() => new TimedPullNode(0.5)).to.not.throw();
    });

    it('the interval nodes can be destroyed before they ever ran in a model', async () => {
        const sample = new SampleNode(5);
        const pull = new TimedPullNode(5);
        await sample.destroy();
        await pull.destroy();
        expect([sample.isDestroyed, pull.isDestroyed]).to.deep.equal([true, true]);
    });

    describe('DelayNode', () => {
        it('holds each frame for the delay in its unit; destroying the model cancels what is still held', async () => {
            const { model, time, out } = await virtualModel((s) => s.via(new DelayNode(0.01, TimeUnit.SECOND)));
            await model.push(frame('a'));
            await time.advance(5);
            await model.push(frame('b'));
            await time.advance(5); // a at 10 ms
            expect(uids(out)).to.deep.equal(['a']);
            expect(time.pendingTimers).to.equal(1);
            await model.destroy();
            expect(time.pendingTimers).to.equal(0);
            await time.advance(20);
            expect(uids(out)).to.deep.equal(['a']);
        });
    });

    describe('FrameChunkNode', () => {
        it('a chunk of exactly size frames leaves at once, and then no timer is left waiting', async () => {
            const { model, time, pushes } = await batchModel(new FrameChunkNode(2, 10));
            await model.push(frame('a'));
            await model.whenIdle();
            expect(time.pendingTimers).to.equal(1);
            await model.push(frame('b'));
            await model.whenIdle();
            expect(pushes).to.deep.equal([['a', 'b']]);
            expect(time.pendingTimers).to.equal(0);
            await time.advance(20);
            expect(pushes).to.deep.equal([['a', 'b']]);
            await model.destroy();
        });

        it('one timer per partial chunk, counted from its first frame; none without a timeout', async () => {
            const { model, time, pushes } = await batchModel(new FrameChunkNode(3, 10));
            await model.push(frame('a'));
            await time.advance(4);
            await model.push(frame('b'));
            await model.whenIdle();
            expect(time.pendingTimers).to.equal(1);
            await time.advance(6); // 10 ms after a
            expect(pushes).to.deep.equal([['a', 'b']]);
            expect(time.pendingTimers).to.equal(0);
            await model.destroy();

            const plain = await batchModel(new FrameChunkNode(3));
            await plain.model.push(frame('x'));
            await plain.model.whenIdle();
            expect(plain.time.pendingTimers).to.equal(0);
            await plain.time.advance(1000);
            expect(plain.pushes).to.deep.equal([]);
            await plain.model.destroy();
        });

        it('flush pushes what was collected and nothing when empty; destroying cancels the timer', async () => {
            const node = new FrameChunkNode(5, 10);
            const { model, time, pushes } = await batchModel(node);
            node.flush();
            await model.whenIdle();
            expect(pushes).to.deep.equal([]);
            await model.push(frame('a'));
            await model.whenIdle();
            node.flush();
            await model.whenIdle();
            expect(pushes).to.deep.equal([['a']]);
            expect(time.pendingTimers).to.equal(0);
            await model.push(frame('b'));
            await model.whenIdle();
            expect(time.pendingTimers).to.equal(1);
            await model.destroy();
            expect(time.pendingTimers).to.equal(0);
        });

        it('flush outside a model pushes nothing and needs no time service', () => {
            expect(() => new FrameChunkNode(2, 10).flush()).to.not.throw();
        });

        it('an array push larger than the size is cut into chunks of size', async () => {
            const { model, pushes } = await batchModel(new FrameChunkNode(2));
            await model.push(['a', 'b', 'c', 'd', 'e'].map(frame));
            await model.whenIdle();
            expect(pushes).to.deep.equal([
                ['a', 'b'],
                ['c', 'd'],
            ]);
            await model.destroy();
        });
    });

    describe('FrameFlattenNode', () => {
        it('an array becomes one push per frame; a single frame stays one push', async () => {
            const { model, pushes } = await batchModel(new FrameFlattenNode());
            await model.push([frame('a'), frame('b')]);
            await model.push(frame('c'));
            await model.whenIdle();
            expect(pushes).to.deep.equal([['a'], ['b'], ['c']]);
            await model.destroy();
        });
    });

    describe('MemoryBufferNode', () => {
        it('beyond its capacity the oldest frame is dropped with a drop event; it answers pulls', async () => {
            const node = new MemoryBufferNode({ capacity: 2 });
            expect(node.answersPull).to.equal(true);
            const dropped: string[] = [];
            node.on('drop', (f: DataFrame) => dropped.push(f.source!.uid));
            const { model, out } = await virtualModel((s) => s.via(node));
            await model.push(frame('a'));
            await model.push(frame('b'));
            expect(dropped).to.deep.equal([]);
            expect(node.size).to.equal(2);
            await model.push(frame('c'));
            expect(dropped).to.deep.equal(['a']);
            expect(node.size).to.equal(2);
            await model.pull();
            await model.whenIdle();
            expect(uids(out)).to.deep.equal(['b']);
            await model.destroy();
        });

        it('without a capacity it keeps every frame; an empty buffer passes the pull upstream', async () => {
            const node = new MemoryBufferNode();
            let pulled = 0;
            const time = new VirtualTimeService();
            const out: DataFrame[] = [];
            const model = await ModelBuilder.create()
                .addService(time)
                .from()
                .via(
                    new CallbackNode(
                        () => undefined,
                        () => {
                            pulled++;
                        },
                    ),
                )
                .via(node)
                .to(new CallbackSinkNode((f: DataFrame) => void out.push(f)))
                .build();
            for (let i = 0; i < 5; i++) await model.push(frame(`f${i}`));
            expect(node.size).to.equal(5);
            for (let i = 0; i < 5; i++) await model.pull();
            await model.whenIdle();
            expect(uids(out)).to.deep.equal(['f0', 'f1', 'f2', 'f3', 'f4']);
            expect(pulled).to.equal(0);
            await model.pull();
            await model.whenIdle();
            expect(pulled).to.equal(1);
            expect(out).to.have.length(5);
            await model.destroy();
        });
    });

    describe('SampleNode', () => {
        it('a frame replaced before the tick is dropped with a drop event; destroying stops the ticks', async () => {
            const node = new SampleNode(10);
            const dropped: string[] = [];
            node.on('drop', (f: DataFrame) => dropped.push(f.source!.uid));
            const { model, time, out } = await virtualModel((s) => s.via(node));
            await model.push(frame('a'));
            expect(dropped).to.deep.equal([]);
            await model.push(frame('b'));
            expect(dropped).to.deep.equal(['a']);
            await time.advance(10);
            expect(uids(out)).to.deep.equal(['b']);
            expect(time.pendingTimers).to.equal(1);
            await model.destroy();
            expect(time.pendingTimers).to.equal(0);
        });
    });

    describe('TimedPullNode', () => {
        it('skips a tick while the previous pull is still running, unless throttlePull is false', async () => {
            for (const throttlePull of [undefined, false]) {
                let started = 0;
                let release: () => void = () => undefined;
                const time = new VirtualTimeService();
                const model = await ModelBuilder.create()
                    .addService(time)
                    .from()
                    .via(
                        new CallbackNode(
                            () => undefined,
                            () => {
                                started++;
                                return new Promise<void>((resolve) => (release = resolve));
                            },
                        ),
                    )
                    .via(new TimedPullNode(10, TimeUnit.MILLISECOND, { throttlePull }))
                    .to()
                    .build();
                await time.advance(10, undefined, { idle: false });
                expect(started).to.equal(1);
                await time.advance(10, undefined, { idle: false }); // the first pull has not resolved
                expect(started, `throttlePull ${throttlePull}`).to.equal(throttlePull === false ? 2 : 1);
                release();
                await new Promise((r) => setImmediate(r));
                await time.advance(10, undefined, { idle: false });
                expect(started).to.equal(throttlePull === false ? 3 : 2);
                release();
                await model.destroy();
                expect(time.pendingTimers).to.equal(0);
            }
        });

        it('a failing pull is reported as an error upstream', async () => {
            const errors: unknown[] = [];
            const time = new VirtualTimeService();
            const model = await ModelBuilder.create()
                .addService(time)
                .from()
                .via(
                    new CallbackNode(
                        () => undefined,
                        () => Promise.reject(new Error('sensor gone')),
                    ),
                )
                .via(new TimedPullNode(10))
                .to()
                .build();
            model.on('error', (e: unknown) => errors.push(e));
            await time.advance(10);
            await model.whenIdle();
            expect(errors).to.have.length(1);
            expect(String((errors[0] as Error).message)).to.contain('sensor gone');
            await model.destroy();
        });
    });

    describe('CloneNode, BalanceNode and BroadcastNode', () => {
        it('clone without repack is an exact copy: same uid and timestamp, another instance', async () => {
            const { model, out } = await virtualModel((s) => s.via(new CloneNode()));
            const f = frame('orig');
            f.createdTimestamp = 7;
            await model.push(f);
            await model.whenIdle();
            expect(out).to.have.length(1);
            expect(out[0]).to.not.equal(f);
            expect(out[0].uid).to.equal(f.uid);
            expect(out[0].createdTimestamp).to.equal(7);
            expect(out[0].source).to.not.equal(f.source);
            await model.destroy();
        });

        it('balance with no outlets does nothing; its pushes name the balance as their source', async () => {
            await new BalanceNode().push(frame('alone'));
            const seen: (string | undefined)[] = [];
            const balance = new BalanceNode();
            const model = await ModelBuilder.create()
                .from()
                .via(balance)
                .to(new CallbackSinkNode((_f: DataFrame, o?: PushOptions) => void seen.push(o?.sourceNode)))
                .build();
            await model.push(frame('x'));
            await model.whenIdle();
            expect(seen).to.deep.equal([balance.uid]);
            await model.destroy();
        });

        it('balance skips a busy branch for the least busy one', async () => {
            const a: string[] = [],
                b: string[] = [];
            const finish: (() => void)[] = [];
            const slow = new CallbackNode((f) => {
                a.push(f.source!.uid);
                return new Promise<void>((resolve) => finish.push(resolve));
            });
            const fast = new CallbackNode((f) => {
                b.push(f.source!.uid);
            });
            const model = await ModelBuilder.create().from().balance(slow, fast).to().build();
            const settle = async () => {
                for (let i = 0; i < 10; i++) await new Promise((r) => setImmediate(r));
            };
            void model.push(frame('1')); // to a, which stays busy
            await settle();
            expect(slow.activePushes).to.equal(1);
            void model.push(frame('2')); // round robin: b
            await settle();
            void model.push(frame('3')); // a's turn, but a is busy: b
            await settle();
            expect(a).to.deep.equal(['1']);
            expect(b).to.deep.equal(['2', '3']);
            finish.forEach((f) => f());
            await settle();
            void model.push(frame('4')); // after 3 went to b: a (idle again)
            await settle();
            expect(a).to.deep.equal(['1', '4']);
            finish.forEach((f) => f());
            await model.whenIdle();
            await model.destroy();
        });

        it('balance counts queued pushes as load too', async () => {
            const seen: string[][] = [[], []];
            const finish: (() => void)[] = [];
            // both branches take one push at a time and queue the rest
            const busy = (i: number) =>
                new CallbackNode(
                    (f) => {
                        seen[i].push(f.source!.uid);
                        return new Promise<void>((resolve) => finish.push(resolve));
                    },
                    undefined,
                    { concurrency: 1, overflow: 'queue' },
                );
            const a = busy(0),
                b = busy(1);
            const model = await ModelBuilder.create().from().balance(a, b).to().build();
            const settle = async () => {
                for (let i = 0; i < 10; i++) await new Promise((r) => setImmediate(r));
            };
            for (const uid of ['1', '2', '3']) {
                void model.push(frame(uid));
                await settle();
            }
            // 1 to a, 2 to b, 3 to a (both had load 1; a is first from the current position): a has
            // one running and one queued (load 2), b one running (load 1)
            expect([a.activePushes, a.queuedPushes, b.activePushes, b.queuedPushes]).to.deep.equal([1, 1, 1, 0]);
            void model.push(frame('4'));
            await settle();
            expect(b.queuedPushes).to.equal(1); // 4 went to the less loaded b
            expect(a.queuedPushes).to.equal(1);
            while (finish.length > 0) {
                finish.shift()!();
                await settle();
            }
            expect(seen).to.deep.equal([
                ['1', '3'],
                ['2', '4'],
            ]);
            await model.whenIdle();
            await model.destroy();
        });

        it('broadcast gives the first branch the pushed frame and every other branch a copy, arrays included', async () => {
            const got: DataFrame[][] = [[], [], []];
            const seen: (string | undefined)[] = [];
            const branch = (i: number) =>
                new CallbackNode((f: DataFrame, o?: PushOptions) => {
                    got[i].push(f);
                    seen.push(o?.sourceNode);
                });
            const model = await ModelBuilder.create().from().broadcast(branch(0), branch(1), branch(2)).to().build();
            const broadcast = model.findAllNodes(BroadcastNode)[0];
            const f = frame('one');
            await model.push(f);
            await model.whenIdle();
            expect(got.map((g) => g.length)).to.deep.equal([1, 1, 1]);
            expect(got[0][0]).to.equal(f);
            expect(got[1][0]).to.not.equal(f);
            expect(got[2][0]).to.not.equal(f);
            expect(got[1][0].uid).to.equal(f.uid);
            expect(got[1][0].source).to.not.equal(f.source);
            expect(seen).to.deep.equal([broadcast.uid, broadcast.uid, broadcast.uid]);
            const pair = [frame('p'), frame('q')];
            await model.push(pair);
            await model.whenIdle();
            expect(got.map((g) => uids(g.slice(1)))).to.deep.equal([
                ['p', 'q'],
                ['p', 'q'],
                ['p', 'q'],
            ]);
            expect(got[0][1]).to.equal(pair[0]);
            expect(got[1][1]).to.not.equal(pair[0]);
            expect(got[2][2]).to.not.equal(pair[1]);
            await model.destroy();
        });
    });
});

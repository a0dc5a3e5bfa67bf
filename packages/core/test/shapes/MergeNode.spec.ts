import { expect } from 'chai';
import {
    Absolute2DPosition,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    GraphBuilder,
    LinearVelocity,
    MergeContext,
    MergeNode,
    MergeOptions,
    Model,
    ModelBuilder,
    Node,
    RelativeAngle,
    RelativeDistance,
    TimeUnit,
    VirtualTimeService,
    weightedAverage,
} from '../../src';
import { positioned } from './helpers';

/** A merge of the inlets a and b on virtual time, with the frames it pushed. */
async function merging(
    options: MergeOptions = {},
    key?: (f: DataFrame, o: any) => unknown,
    inlets = ['a', 'b'],
    time = new VirtualTimeService(),
) {
    const out: DataFrame[] = [];
    const model: Model = await ModelBuilder.create()
        .addService(time)
        .addShape(
            GraphBuilder.create()
                .from(...inlets)
                .merge(key, options)
                .to(new CallbackSinkNode((f: DataFrame) => void out.push(f))),
        )
        .build();
    const push = (name: string, frame: DataFrame | DataFrame[]) => model.findNodeByName(name)!.push(frame);
    return { model, time, out, push, node: model.findAllNodes(MergeNode)[0] };
}
const x = (f: DataFrame, uid = f.source!.uid) => (f.getObjectByUID(uid)!.position as Absolute2DPosition).x;

describe('MergeNode groups and merged frames', () => {
    it('breaks cycles only when it needs two or more contributors; accepts both sameSlot values', () => {
        expect(new MergeNode().breaksCycles).to.equal(false);
        expect(new MergeNode(undefined, { minCount: 1 }).breaksCycles).to.equal(false);
        expect(new MergeNode(undefined, { minCount: 2 }).breaksCycles).to.equal(true);
        expect(new MergeNode(undefined, { minCount: 3 }).breaksCycles).to.equal(true);
        expect(new MergeNode(undefined, { minCount: 2, breaksCycles: false }).breaksCycles).to.equal(false);
        expect(() => new MergeNode(undefined, { sameSlot: 'flush' })).to.not.throw();
        expect(() => new MergeNode(undefined, { sameSlot: 'replace' })).to.not.throw();
    });

    it('by default the slot is the node that pushed and frames are grouped by frame uid', async () => {
        const { model, out, push } = await merging();
        const f = positioned('obj', 0, 0, 1, 0);
        const g = f.clone(); // the same frame along another branch
        (g.source!.position as Absolute2DPosition).x = 4;
        await push('a', f);
        await push('b', g);
        await model.whenIdle();
        expect(out).to.have.length(1);
        expect(out[0].uid).to.equal(f.uid);
        expect(x(out[0])).to.be.closeTo(2, 1e-12);
        await model.destroy();
    });

    it('a frame that a same-slot flush feeds back at once (through a cycle) opens the next group', async () => {
        // s -> merge -> loop -> sink, and loop -> merge: the merge expects a frame from s and one from loop.
        // The second push of f from s finds s filled: the group {s: f} is flushed (out[0]), loop feeds the copy
        // straight back, where it opens the next group {loop: copy}; f then joins that group, which is full
        // (out[1], the mean of x = 0 and x = 4 is 2), and its copy opens the next one again
        const time = new VirtualTimeService();
        const out: DataFrame[] = [];
        const merge = new MergeNode(undefined, { breaksCycles: true });
        const loop = new Node({ name: 'loop' });
        const model = await ModelBuilder.create()
            .addService(time)
            .from('s')
            .via(merge)
            .via(loop)
            .to(new CallbackSinkNode((f: DataFrame) => void out.push(f)))
            .from(loop)
            .to(merge)
            .build();
        const f = positioned('obj', 0, 0, 1, 0);
        await model.findNodeByName('s')!.push(f);
        expect([out.length, merge.pendingGroups]).to.eql([0, 1]);
        const again = f.clone();
        (again.source!.position as Absolute2DPosition).x = 4;
        await model.findNodeByName('s')!.push(again);
        expect(out.map((o) => x(o))).to.eql([0, 2]);
        expect(merge.pendingGroups).to.equal(1);
        await model.destroy();
    });

    it('grouped by frame uid, different frames are different groups', async () => {
        const { model, time, out, push } = await merging({ timeout: 10 });
        await push('a', positioned('obj', 0, 0, 1, 0));
        await push('b', positioned('obj', 4, 0, 1, 0));
        await model.whenIdle();
        expect(out).to.have.length(0); // each waits for the other inlet
        await time.advance(10);
        expect(out.map((f) => x(f))).to.deep.equal([0, 4]);
        await model.destroy();
    });

    it('grouped by frame uid, every object both carry is merged: the source stays the source', async () => {
        const { model, out, push } = await merging();
        const f = positioned('obj', 0, 0, 1, 0);
        f.addObject(positioned('q', 10, 0, 1, 0).source!);
        const g = f.clone();
        (g.source!.position as Absolute2DPosition).x = 2;
        (g.getObjectByUID('q')!.position as Absolute2DPosition).x = 20;
        await push('a', f);
        await push('b', g);
        await model.whenIdle();
        expect(out).to.have.length(1);
        expect(out[0].source!.uid).to.equal('obj');
        expect((out[0].source!.position as Absolute2DPosition).x).to.be.closeTo(1, 1e-12);
        expect(x(out[0], 'q')).to.be.closeTo(15, 1e-12);
        expect(out[0].getObjects().map((o) => o.uid)).to.deep.equal(['obj', 'q']);
        await model.destroy();
    });

    it('grouped by frame uid, frames without a source object merge their objects', async () => {
        const { model, out, push } = await merging();
        const f = new DataFrame();
        f.addObject(positioned('q', 10, 0, 1, 0).source!);
        const g = f.clone();
        (g.getObjectByUID('q')!.position as Absolute2DPosition).x = 20;
        await push('a', f);
        await push('b', g);
        await model.whenIdle();
        expect(out).to.have.length(1);
        expect(out[0].source).to.equal(undefined);
        expect(x(out[0], 'q')).to.be.closeTo(15, 1e-12);
        await model.destroy();
    });

    it('outside a model (no time service) positions are aligned in milliseconds', async () => {
        let aligned: number[] = [];
        const node = new MergeNode(undefined, {
            expected: 2,
            objectFilter: (o) => o.uid === 'obj',
            strategy: (objects) => {
                aligned = objects.map((o) => (o.position as Absolute2DPosition).x);
                return objects[1];
            },
        });
        // a at 0 ms moving 1 m/s, b at 1000 ms: a is brought 1 m forward
        const a = positioned('obj', 0, 0, 1, 0);
        a.source!.position!.velocity.linear = new LinearVelocity(1, 0, 0);
        await node.push(a, { sourceNode: 'a' });
        await node.push(positioned('obj', 2, 0, 1, 1000), { sourceNode: 'b' });
        expect(aligned).to.have.length(2);
        expect(aligned[0]).to.be.closeTo(1, 1e-12);
        expect(aligned[1]).to.equal(2);
    });

    it("objects that only an older contributor carries are added; the newest contributor's other objects win", async () => {
        const { model, out, push } = await merging({ objectFilter: (o) => o.uid === 'obj' });
        const older = positioned('obj', 0, 0, 1, 0);
        older.createdTimestamp = 1;
        const onlyOld = new DataObject('only-old');
        const sharedOld = new DataObject('shared');
        sharedOld.displayName = 'old';
        older.addObject(onlyOld).addObject(sharedOld);
        const newer = positioned('obj', 2, 0, 1, 0);
        newer.createdTimestamp = 2;
        const sharedNew = new DataObject('shared');
        sharedNew.displayName = 'new';
        newer.addObject(sharedNew);
        await push('a', newer); // the newest comes first in slot order
        await push('b', older);
        await model.whenIdle();
        expect(out).to.have.length(1);
        expect(out[0].uid).to.equal(newer.uid);
        expect(out[0].getObjectByUID('shared')!.displayName).to.equal('new');
        expect(out[0].hasObject('only-old')).to.equal(true);
        expect(out[0].getObjectByUID('only-old')).to.not.equal(onlyOld); // a copy
        await model.destroy();
    });

    it('grouped by frame uid, an object that only one branch carries is kept and not merged', async () => {
        const calls: string[][] = [];
        const strategy = (objects: DataObject[], context: MergeContext) => {
            calls.push(objects.map((o) => o.uid));
            expect(context.frames).to.have.length(objects.length);
            return weightedAverage(objects, context);
        };
        const { model, out, push } = await merging({ strategy });
        const f = positioned('obj', 0, 0, 1, 0);
        const g = f.clone();
        (g.source!.position as Absolute2DPosition).x = 2;
        const extra = new DataObject('extra');
        extra.displayName = 'only in g';
        g.addObject(extra);
        await push('a', f);
        await push('b', g);
        await model.whenIdle();
        expect(out).to.have.length(1);
        expect(calls).to.deep.equal([['obj', 'obj']]);
        expect(out[0].getObjectByUID('extra')!.displayName).to.equal('only in g');
        expect(x(out[0])).to.be.closeTo(1, 1e-12);
        await model.destroy();
    });

    it('the strategy gets the slots and frames of its objects, in slot order', async () => {
        let seen: MergeContext | undefined;
        const { model, push } = await merging({
            objectFilter: (o) => o.uid === 'obj',
            strategy: (objects, context) => ((seen = context), objects[0]),
        });
        const fa = positioned('obj', 0, 0, 1, 0);
        const fb = positioned('obj', 1, 0, 1, 0);
        await push('a', fa);
        await push('b', fb);
        await model.whenIdle();
        const a = model.findNodeByName('a')!,
            b = model.findNodeByName('b')!;
        expect(seen!.slots).to.deep.equal([a.uid, b.uid]);
        expect(seen!.frames).to.have.length(2);
        expect(seen!.frames[0]).to.equal(fa);
        expect(seen!.frames[1]).to.equal(fb);
        await model.destroy();
    });

    it('two selected objects in one frame are merged each in its own group', async () => {
        const { model, out, push } = await merging({ objectFilter: (o) => o.uid === 'p' || o.uid === 'q' });
        const two = (px: number, qx: number, t: number) => {
            const f = positioned('p', px, 0, 1, t);
            f.addObject(positioned('q', qx, 0, 1, t).source!);
            return f;
        };
        await push('a', two(0, 10, 0));
        await push('b', two(2, 20, 0));
        await model.whenIdle();
        expect(out).to.have.length(2);
        const p = out.find((f) => f.source!.uid === 'p')!;
        const q = out.find((f) => f.source!.uid === 'q')!;
        expect(x(p, 'p')).to.be.closeTo(1, 1e-12);
        expect(x(q, 'q')).to.be.closeTo(15, 1e-12);
        await model.destroy();
    });

    it('the output is a copy of the contributor created last; of equal times the later slot', async () => {
        const { model, out, push } = await merging({ objectFilter: (o) => o.uid === 'obj' });
        const a = positioned('obj', 0, 0, 1, 0);
        a.createdTimestamp = 5;
        const b = positioned('obj', 2, 0, 1, 0);
        b.createdTimestamp = 3;
        await push('a', a);
        await push('b', b);
        const c = positioned('obj', 0, 0, 1, 0);
        c.createdTimestamp = 8;
        const d = positioned('obj', 2, 0, 1, 0);
        d.createdTimestamp = 8;
        await push('a', c);
        await push('b', d);
        await model.whenIdle();
        expect(out.map((f) => f.uid)).to.deep.equal([a.uid, d.uid]);
        expect(out[0]).to.not.equal(a);
        await model.destroy();
    });

    it('strategy newest takes the newest position; weighted-average by name is the default', async () => {
        const n = await merging({ objectFilter: (o) => o.uid === 'obj', strategy: 'newest', timeAlign: false });
        await n.push('a', positioned('obj', 7, 0, 0.1, 9));
        await n.push('b', positioned('obj', 1, 0, 5, 2));
        await n.model.whenIdle();
        expect(x(n.out[0])).to.equal(7);
        await n.model.destroy();
        const w = await merging({ objectFilter: (o) => o.uid === 'obj', strategy: 'weighted-average' });
        await w.push('a', positioned('obj', 0, 0, 1, 0));
        await w.push('b', positioned('obj', 3, 0, 2, 0));
        await w.model.whenIdle();
        expect(x(w.out[0])).to.be.closeTo(1, 1e-12); // weights 1 and 1/2
        await w.model.destroy();
    });

    it('the timeout is read in its unit; destroying the model cancels the timers of open groups', async () => {
        const { model, time, out, push, node } = await merging({
            objectFilter: (o) => o.uid === 'obj',
            timeout: 0.02,
            timeoutUnit: TimeUnit.SECOND,
        });
        await push('a', positioned('obj', 1, 0, 1, 0));
        await model.whenIdle();
        expect(node.pendingGroups).to.equal(1);
        await time.advance(19);
        expect(out).to.have.length(0);
        await time.advance(1);
        expect(out).to.have.length(1);
        expect(node.pendingGroups).to.equal(0);
        await push('a', positioned('obj', 1, 0, 1, 30));
        await model.whenIdle();
        expect(time.pendingTimers).to.equal(1);
        await model.destroy();
        expect(time.pendingTimers).to.equal(0);
        expect(node.pendingGroups).to.equal(0);
    });

    describe('time alignment', () => {
        // a: at x = 0 at t = 0 ms moving 1 m/s along x, accuracy 1; b: at x = 2 at t = 1000 ms, still.
        // Aligned to 1000 ms a is at x = 1 with accuracy 1 + 0.1 * 1 m = 1.1, so
        // x = (1 / 1.1 + 2) / (1 / 1.1 + 1) = 3.2 / 2.1
        const pair = () => {
            const a = positioned('obj', 0, 0, 1, 0);
            a.source!.position!.velocity.linear = new LinearVelocity(1, 0, 0);
            const b = positioned('obj', 2, 0, 1, 1000);
            return [a, b];
        };

        for (const order of ['older first', 'newer first']) {
            it(`brings the older position forward by its velocity, its accuracy growing (${order})`, async () => {
                const { model, out, push } = await merging({ objectFilter: (o) => o.uid === 'obj' });
                const [a, b] = pair();
                if (order === 'older first') {
                    await push('a', a);
                    await push('b', b);
                } else {
                    await push('a', b);
                    await push('b', a);
                }
                await model.whenIdle();
                const p = out[0].source!.position as Absolute2DPosition;
                expect(p.x).to.be.closeTo(3.2 / 2.1, 1e-12);
                expect(p.timestamp).to.equal(1000);
                // merged accuracy: (1/1.1 * 1.1 + 1 * 1) / (1/1.1 + 1) = 2 / (2.1 / 1.1)
                expect(p.accuracy.valueOf()).to.be.closeTo(2.2 / 2.1, 1e-12);
                await model.destroy();
            });
        }

        it('the time difference is what is aligned, with positions timestamped in seconds on a time service in seconds', async () => {
            // a at t = 10 s moving 1 m/s, b at t = 11 s: a moves 1 m to x = 1 (as in the pair above)
            const { model, out, push } = await merging(
                { objectFilter: (o) => o.uid === 'obj' },
                undefined,
                ['a', 'b'],
                new VirtualTimeService({ unit: TimeUnit.SECOND }),
            );
            const a = positioned('obj', 0, 0, 1, 10);
            a.source!.position!.velocity.linear = new LinearVelocity(1, 0, 0);
            await push('a', a);
            await push('b', positioned('obj', 2, 0, 1, 11));
            await model.whenIdle();
            expect(x(out[0])).to.be.closeTo(3.2 / 2.1, 1e-12);
            await model.destroy();
        });

        it('accuracyGrowth sets the growth; timeAlign: false merges the positions as they are', async () => {
            const g = await merging({ objectFilter: (o) => o.uid === 'obj', accuracyGrowth: 1 });
            const [a, b] = pair();
            await g.push('a', a);
            await g.push('b', b);
            await g.model.whenIdle();
            // a's accuracy becomes 2: x = (1/2 + 2) / (1/2 + 1) = 5/3
            expect(x(g.out[0])).to.be.closeTo(5 / 3, 1e-12);
            await g.model.destroy();
            const off = await merging({ objectFilter: (o) => o.uid === 'obj', timeAlign: false });
            const [c, d] = pair();
            await off.push('a', c);
            await off.push('b', d);
            await off.model.whenIdle();
            expect(x(off.out[0])).to.be.closeTo(1, 1e-12);
            await off.model.destroy();
        });

        it('an object without a position is left as it is', async () => {
            const seen: (number | undefined)[] = [];
            const { model, push } = await merging({
                objectFilter: (o) => o.uid === 'obj',
                strategy: (objects) => {
                    objects.forEach((o) => seen.push(o.position?.timestamp));
                    return objects[0];
                },
            });
            const [a] = pair();
            await push('a', a);
            await push('b', new DataFrame(new DataObject('obj')));
            await model.whenIdle();
            expect(seen).to.deep.equal([0, undefined]);
            await model.destroy();
        });
    });

    it('relative positions of different kinds to one reference are all kept', async () => {
        const { model, out, push } = await merging({ objectFilter: (o) => o.uid === 'obj' });
        const a = positioned('obj', 0, 0, 1, 0);
        a.source!.addRelativePosition(new RelativeDistance('beacon', 4));
        const b = positioned('obj', 0, 0, 1, 1);
        b.source!.addRelativePosition(new RelativeAngle('beacon', 0.5));
        await push('a', a);
        await push('b', b);
        await model.whenIdle();
        const rel = out[0].source!.getRelativePositions();
        expect(rel.map((r) => [r.constructor.name, r.referenceObjectUID, r.referenceValue])).to.deep.equal([
            ['RelativeDistance', 'beacon', 4],
            ['RelativeAngle', 'beacon', 0.5],
        ]);
        await model.destroy();
    });

    it("the merged object adds contributors' relative positions the first time a kind and reference appear", async () => {
        // three contributors: a and b both range beacon, a and b differ in kind for lamp; c (the newest,
        // the merged object) has none of them
        const { model, out, push } = await merging({ objectFilter: (o) => o.uid === 'obj' }, undefined, ['a', 'b', 'c']);
        const a = positioned('obj', 0, 0, 1, 0);
        a.source!.addRelativePosition(new RelativeDistance('beacon', 4));
        a.source!.addRelativePosition(new RelativeDistance('lamp', 1));
        const b = positioned('obj', 0, 0, 1, 1);
        b.source!.addRelativePosition(new RelativeDistance('beacon', 6));
        b.source!.addRelativePosition(new RelativeAngle('lamp', 0.25));
        const c = positioned('obj', 0, 0, 1, 2);
        await push('a', a);
        await push('b', b);
        await push('c', c);
        await model.whenIdle();
        const rel = out[0].source!.getRelativePositions();
        expect(rel.map((r) => [r.constructor.name, r.referenceObjectUID, r.referenceValue])).to.deep.equal([
            ['RelativeDistance', 'beacon', 4],
            ['RelativeDistance', 'lamp', 1],
            ['RelativeAngle', 'lamp', 0.25],
        ]);
        await model.destroy();
    });

    it("of two relative positions of one kind to one reference, the newest contributor's is kept once", async () => {
        const { model, out, push } = await merging({ objectFilter: (o) => o.uid === 'obj' });
        const a = positioned('obj', 0, 0, 1, 0);
        a.source!.addRelativePosition(new RelativeDistance('beacon', 4));
        const b = positioned('obj', 0, 0, 1, 1);
        b.source!.addRelativePosition(new RelativeDistance('beacon', 6));
        await push('a', a);
        await push('b', b);
        await model.whenIdle();
        const rel = out[0].source!.getRelativePositions();
        expect(rel.map((r) => [r.referenceObjectUID, r.referenceValue])).to.deep.equal([['beacon', 6]]);
        await model.destroy();
    });
});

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
    RelativeAngle,
    RelativeDistance,
    TimeUnit,
    VirtualTimeService,
    weightedAverage,
} from '../../src';
import { positioned } from './helpers';

/** A merge of the inlets a and b on virtual time, with the frames it pushed. */
async function merging(options: MergeOptions = {}, key?: (f: DataFrame, o: any) => unknown) {
    const time = new VirtualTimeService();
    const out: DataFrame[] = [];
    const model: Model = await ModelBuilder.create()
        .addService(time)
        .addShape(
            GraphBuilder.create()
                .from('a', 'b')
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

import { expect } from 'chai';
import {
    Absolute2DPosition,
    CallbackNode,
    CallbackSinkNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    InvalidValueError,
    ModelBuilder,
    ObjectProcessingNode,
    RelativeDistance,
    RelativeRSSI,
    SourceNode,
    VirtualTimeService,
    TimeUnit,
} from '../../src';

/** A model from `source` through `via` to a sink; what the sink receives, one entry per push (an array push is one entry). */
async function pipeline(source: SourceNode | undefined, via?: CallbackNode | ObjectProcessingNode) {
    const received: Array<DataFrame | DataFrame[]> = [];
    let builder: any = ModelBuilder.create().from(...(source ? [source] : []));
    if (via) builder = builder.via(via);
    const model = await builder
        .to(
            new CallbackSinkNode((f: DataFrame | DataFrame[]) => {
                received.push(f);
            }),
        )
        .build();
    return { model, received, frames: () => received.flatMap((r) => (Array.isArray(r) ? r : [r])) };
}

describe('source, processing and object-processing nodes', () => {
    it('a source gives frames without a source its own; setting it replaces the one given in the options', async () => {
        const phone = new DataObject('phone');
        const node = new CallbackSourceNode(() => new DataFrame(), { source: phone });
        const { model, frames } = await pipeline(node);
        await model.pull();
        expect(frames()[0].source!.uid).to.equal('phone');
        node.source = new DataObject('tablet');
        await model.pull();
        expect(frames()[1].source!.uid).to.equal('tablet');
        const own = new DataFrame(new DataObject('watch'));
        await node.push(own);
        await model.whenIdle();
        expect(frames()[2].source!.uid).to.equal('watch'); // a frame with a source keeps it
        await model.destroy();
    });

    it('pull({ count }) pulls that many frames, stops at the first undefined, and refuses a count below 1', async () => {
        let calls = 0;
        const node = new CallbackSourceNode(() => (++calls <= 2 ? new DataFrame(new DataObject(`o${calls}`)) : undefined));
        const { model, frames } = await pipeline(node);
        const errors: unknown[] = [];
        model.on('error', (e: unknown) => errors.push(e));
        await model.pull({ count: 5 });
        expect(calls).to.equal(3); // two frames, then undefined ends the loop
        expect(frames().map((f) => f.source!.uid)).to.eql(['o1', 'o2']);
        for (const count of [0, -1, NaN]) {
            await expect(node.pull({ count })).to.be.rejectedWith(InvalidValueError, `Invalid pull count ${count}`);
        }
        expect(errors).to.have.length(3); // also reported on the model, once each
        await model.destroy();
    });

    it('a source fills what a pushed object lacks from its stored copy, and keeps what it has', async () => {
        const node = new CallbackSourceNode(() => undefined);
        const { model, frames } = await pipeline(node);
        const stored = new DataObject('phone', 'Stored name');
        stored.setPosition(new Absolute2DPosition(1, 2));
        stored.parentUID = 'user';
        stored.addRelativePosition(new RelativeDistance('beacon-a', 3));
        stored.addRelativePosition(new RelativeRSSI('beacon-b', -60));
        await model.findDataService(DataObject)!.insert(stored.uid, stored);

        const pushed = new DataObject('phone');
        pushed.addRelativePosition(new RelativeDistance('beacon-a', 9)); // its own reading of beacon-a wins
        await node.push(new DataFrame(pushed));
        await model.whenIdle();
        const out = frames()[0].source!;
        expect([out.displayName, out.parentUID, out.position!.toVector3().toArray()]).to.eql(['Stored name', 'user', [1, 2, 0]]);
        expect(out.getRelativePositions().map((r) => [r.referenceObjectUID, r.constructor.name, r.referenceValue])).to.eql([
            ['beacon-a', 'RelativeDistance', 9],
            ['beacon-b', 'RelativeRSSI', -60],
        ]);
        expect(out).to.not.equal(pushed); // a copy: what was pushed is not changed
        expect(pushed.displayName).to.equal(undefined);

        const named = new DataObject('phone', 'Pushed name');
        named.parentUID = 'other';
        named.setPosition(new Absolute2DPosition(5, 5));
        await node.push(new DataFrame(named));
        await model.whenIdle();
        const kept = frames()[1].source!;
        expect([kept.displayName, kept.parentUID, kept.position!.toVector3().toArray()]).to.eql(['Pushed name', 'other', [5, 5, 0]]);
        expect(SourceNode.mergeObject(named, undefined as any)).to.equal(named);
        await model.destroy();
    });

    it('with persistence: false nothing is read from the store; every object of the frame is copied', async () => {
        const node = new CallbackSourceNode(() => undefined, { persistence: false });
        const { model, frames } = await pipeline(node);
        await model.findDataService(DataObject)!.insert('phone', new DataObject('phone', 'Stored name'));
        const tag = new DataObject('tag');
        await node.push(new DataFrame(new DataObject('phone')).addObject(tag));
        await model.whenIdle();
        const out = frames()[0];
        expect(out.source!.displayName).to.equal(undefined);
        expect(out.getObjectByUID('tag')).to.not.equal(tag);
        expect(out.getObjects().map((o) => o.uid)).to.eql(['phone', 'tag']);
        await model.destroy();
    });

    it('an array pushed into a source is prepared frame by frame', async () => {
        const phone = new DataObject('phone');
        const node = new CallbackSourceNode(() => undefined, { source: phone });
        const { model, frames } = await pipeline(node);
        await node.push([new DataFrame(), new DataFrame(new DataObject('watch'))]);
        await model.whenIdle();
        expect(frames().map((f) => f.source!.uid)).to.eql(['phone', 'watch']);
        await model.destroy();
    });

    it('a processing node forwards an array without the frames it dropped, and nothing when it dropped all', async () => {
        const drop = new CallbackNode((f: DataFrame) => (f.source!.uid.startsWith('drop') ? null : f));
        const { model, frames } = await pipeline(undefined, drop);
        await model.push([new DataFrame(new DataObject('keep')), new DataFrame(new DataObject('drop-1'))]);
        await model.push([new DataFrame(new DataObject('drop-2')), new DataFrame(new DataObject('drop-3'))]);
        await model.push(new DataFrame(new DataObject('drop-4')));
        await model.whenIdle();
        expect(frames().map((f) => f.source!.uid)).to.eql(['keep']);
        await model.destroy();
    });

    it('an object-processing node puts a returned replacement in the frame (as the source if it was), and skips filtered objects', async () => {
        class Renamer extends ObjectProcessingNode {
            public seen: string[] = [];
            public processObject(object: DataObject): DataObject {
                this.seen.push(object.uid);
                if (object.uid === 'same') return object;
                const replacement = new DataObject(`${object.uid}-new`);
                return replacement;
            }
        }
        const node = new Renamer({ objectFilter: (o) => o.uid !== 'skipped' });
        const { model, frames } = await pipeline(undefined, node as any);
        const frame = new DataFrame(new DataObject('phone'));
        frame.addObject(new DataObject('tag')).addObject(new DataObject('same')).addObject(new DataObject('skipped'));
        await model.push(frame);
        await model.whenIdle();
        const out = frames()[0];
        expect(node.seen).to.eql(['phone', 'tag', 'same']);
        expect(out.source!.uid).to.equal('phone-new');
        expect(
            out
                .getObjects()
                .map((o) => o.uid)
                .sort(),
        ).to.eql(['phone-new', 'same', 'skipped', 'tag-new']);
        // an object-processing node also takes frames without a source
        await model.push(new DataFrame().addObject(new DataObject('loose')));
        await model.whenIdle();
        expect(
            frames()[1]
                .getObjects()
                .map((o) => o.uid),
        ).to.eql(['loose-new']);
        await model.destroy();
    });
    it("a frame pushed straight into a node takes the time of the node's model", async () => {
        const time = new VirtualTimeService({ start: 5000 });
        const middle = new CallbackNode();
        const out: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .addService(time)
            .from()
            .via(middle)
            .to(new CallbackSinkNode((f) => void out.push(f as DataFrame)))
            .build();
        const frame = new DataFrame(new DataObject('made-outside'));
        await middle.push(frame);
        await model.whenIdle();
        expect(out[0].createdTimestamp).to.equal(5000);
        expect(out[0].source!.createdTimestamp).to.equal(5000);
        await model.destroy();
    });
    it('a frame that has a timestamp is not stamped by the nodes: its new objects take the time of the sink', async () => {
        const time = new VirtualTimeService({ start: 1000 });
        const out: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .addService(time)
            .from()
            .via(new CallbackNode())
            .delay(50, TimeUnit.MILLISECOND)
            .to(new CallbackSinkNode((f) => void out.push(...(Array.isArray(f) ? f : [f]))))
            .build();
        const single = new DataFrame(new DataObject('single'));
        single.createdTimestamp = 7;
        const batch = [new DataFrame(new DataObject('b1')), new DataFrame(new DataObject('b2'))];
        batch[0].createdTimestamp = 8;
        const fresh = new DataFrame(new DataObject('fresh'));
        await model.push(single);
        await model.push(batch);
        await model.push(fresh);
        await time.advance(50);
        await model.whenIdle();
        // the frames keep their times; each object is stamped by the sink, 50 ms after the push
        // (the frames of b2 and fresh had no time: they took the push's, 1000, and so did their objects)
        expect(out.map((f) => [f.source!.uid, f.createdTimestamp, f.source!.createdTimestamp])).to.eql([
            ['single', 7, 1050],
            ['b1', 8, 1050],
            ['b2', 1000, 1000],
            ['fresh', 1000, 1000],
        ]);
        await model.destroy();
    });
});

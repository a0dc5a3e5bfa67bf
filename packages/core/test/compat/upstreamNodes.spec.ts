import { expect } from 'chai';
import {
    ModelBuilder,
    GraphBuilder,
    DataFrame,
    DataObject,
    CallbackSinkNode,
    CallbackSourceNode,
    CallbackNode,
    ListSourceNode,
    AccuracyModifierNode,
    Absolute2DPosition,
    LengthUnit,
    Accelerometer,
    Gyroscope,
    ReferenceSpace,
    ReferenceSpaceConversionNode,
    TimedPullNode,
    TimeUnit,
    VirtualTimeService,
    InvalidValueError,
    NodeError,
    ServiceNotFoundError,
    Model,
    NodeData,
    NodeDataService,
    MultilaterationNode,
    RelativeDistance,
} from '../../src';

/** A sink that records the uid of every frame's source. */
function recorder(): { sink: CallbackSinkNode; uids: string[] } {
    const uids: string[] = [];
    return { uids, sink: new CallbackSinkNode((f: DataFrame) => void uids.push(f.source?.uid ?? '(none)')) };
}

describe('upstream 1.x node and model patterns (issue 21)', () => {
    describe('model.pull({ count, sourceNode })', () => {
        it('count: a source answers up to count times, stopping when it has no more data', async () => {
            const { sink, uids } = recorder();
            const frames = ['a', 'b', 'c', 'd', 'e'].map((uid) => new DataFrame(new DataObject(uid)));
            const model = await ModelBuilder.create().from(new ListSourceNode(frames)).to(sink).build();
            await model.pull({ count: 3 });
            await model.whenIdle();
            expect(uids).to.deep.equal(['a', 'b', 'c']);
            await model.pull({ count: 5 }); // only two left
            await model.whenIdle();
            expect(uids).to.deep.equal(['a', 'b', 'c', 'd', 'e']);
            await expect(model.pull({ count: 0 })).to.be.rejectedWith(/Invalid pull count 0/);
            await expect(model.pull({ count: NaN })).to.be.rejectedWith(InvalidValueError, /Invalid pull count NaN/);
            await model.destroy();
        });

        it('sourceNode: only the node with that uid (or name) is pulled; an unknown one is an InvalidValueError', async () => {
            const { sink, uids } = recorder();
            const source = (uid: string) => new CallbackSourceNode(() => new DataFrame(new DataObject(`from-${uid}`)), { uid });
            const named = new CallbackSourceNode(() => new DataFrame(new DataObject('from-named')), { name: 'named' });
            const model = await ModelBuilder.create().from(source('1'), source('2'), named).to(sink).build();
            await model.pull({ sourceNode: '2' });
            await model.whenIdle();
            expect(uids).to.deep.equal(['from-2']);
            await model.pull({ sourceNode: 'named' });
            await model.whenIdle();
            expect(uids).to.deep.equal(['from-2', 'from-named']);
            await model.pull();
            await model.whenIdle();
            expect(uids.slice(2).sort()).to.deep.equal(['from-1', 'from-2', 'from-named']);
            await expect(model.pull({ sourceNode: 'nope' })).to.be.rejectedWith(InvalidValueError, /No node "nope" to pull/);
            await model.destroy();
        });
    });

    it('a source given its object as options.source stamps it on frames without one; inputData is its list', async () => {
        const { sink, uids } = recorder();
        const source = new ListSourceNode([new DataFrame(), new DataFrame(new DataObject('own'))]);
        (source.options as any).source = new DataObject('scans.csv'); // upstream sets it after super()
        expect(source.source!.uid).to.equal('scans.csv');
        expect(source.inputData.length).to.equal(2);
        source.inputData = [new DataFrame(), ...source.inputData];
        expect(source.size).to.equal(3);
        expect(() => (source.inputData = 'x' as any)).to.throw(InvalidValueError, /must be an array of frames, got x/);
        const model = await ModelBuilder.create().from(source).to(sink).build();
        await model.pull({ count: 3 });
        await model.whenIdle();
        expect(uids).to.deep.equal(['scans.csv', 'scans.csv', 'own']);
        await model.destroy();
    });

    it('multilateration positions the objects with ranges when the frame\'s source has none (a scanner\'s frame)', async () => {
        const beacons = ([['A', 0, 0], ['B', 4, 0], ['C', 0, 3]] as const).map(([uid, x, y]) => {
            const b = new DataObject(uid);
            b.setPosition(new Absolute2DPosition(x, y));
            return b;
        });
        const tracked = new DataObject('tracked');
        for (const [uid, d] of [['A', 2.5], ['B', 2.5], ['C', 2.5]] as const) tracked.addRelativePosition(new RelativeDistance(uid, d));
        const frame = new DataFrame(new DataObject('scanner'));
        frame.addObject(tracked);
        for (const b of beacons) frame.addObject(b);
        let out: DataFrame | undefined;
        const sink = new CallbackSinkNode((f: DataFrame) => void (out = f));
        const model = await ModelBuilder.create().from().via(new MultilaterationNode()).to(sink).build();
        await model.push(frame);
        await model.whenIdle();
        const p = out!.getObjectByUID('tracked')!.getPosition() as Absolute2DPosition;
        expect(p.x).to.be.closeTo(2, 1e-6); // the point 2.5 m from (0,0), (4,0) and (0,3)
        expect(p.y).to.be.closeTo(1.5, 1e-6);
        expect(out!.source!.getPosition()).to.equal(undefined);
        expect(out!.getObjectByUID('A')!.getRelativePositions()).to.have.length(0);
        await model.destroy();
    });

    it('node.getNodeData(object, default) / setNodeData(object, data) use the model\'s NodeDataService', async () => {
        const node = new CallbackNode(() => undefined);
        const model = await ModelBuilder.create().from().via(node).to().build();
        const phone = new DataObject('phone');
        expect(await node.getNodeData(phone, { test: 'abc' })).to.deep.equal({ test: 'abc' });
        expect(await node.getNodeData('phone')).to.equal(undefined);
        await node.setNodeData(phone, { count: 3 });
        expect(await node.getNodeData('phone', { count: 0 })).to.deep.equal({ count: 3 });
        expect(await model.findDataService<NodeDataService>(NodeData)!.findData(node.uid, 'phone')).to.deep.equal({ count: 3 });
        await model.destroy();
        expect(() => new CallbackNode().getNodeData(phone)).to.throw(ServiceNotFoundError, /needs a NodeDataService for its node data/);
    });

    it('an empty DataFrame pulled from a source reaches the sink (it has no source and no objects)', async () => {
        const { sink, uids } = recorder();
        const model = await ModelBuilder.create().from(new ListSourceNode([new DataFrame()])).to(sink).build();
        await model.pull();
        await model.whenIdle();
        expect(uids).to.deep.equal(['(none)']);
        await model.destroy();
    });

    it('a model built without nodes is from().to(): pushes, also of arrays, resolve and reach its outlet', async () => {
        const model = await ModelBuilder.create().build();
        const out: number[] = [];
        const later = await ModelBuilder.create()
            .from()
            .via(model)
            .to(new CallbackSinkNode((f: DataFrame) => void out.push(f.objectCount)))
            .build();
        await later.push([new DataFrame(), new DataFrame(new DataObject('x'))]);
        await later.whenIdle();
        expect(out).to.deep.equal([0, 1]);
        await later.destroy();
    });

    describe('AccuracyModifierNode with upstream options', () => {
        async function modified(options: any, accuracy?: number): Promise<number> {
            let result = NaN;
            const model = await ModelBuilder.create()
                .from()
                .via(new AccuracyModifierNode(options))
                .to(new CallbackSinkNode((f: DataFrame) => void (result = f.source!.position!.accuracy.valueOf())))
                .build();
            const object = new DataObject('dummy');
            const position = new Absolute2DPosition(3, 4);
            if (accuracy !== undefined) position.accuracy = accuracy;
            object.setPosition(position);
            await model.push(new DataFrame(object));
            await model.destroy();
            return result;
        }

        it('magnitude is the factor and offsetUnit the unit of the offset alone: 1 m * 2 + 2 cm = 2.02 m', async () => {
            const opts = { defaultValue: 0, magnitude: 2, offset: 2, offsetUnit: LengthUnit.CENTIMETER };
            expect(await modified(opts)).to.equal(2.02);
            expect(await modified(opts, 3)).to.equal(6.02);
            expect(await modified({ factor: 2, offset: 2, unit: LengthUnit.CENTIMETER })).to.equal(202); // the project's form: in cm
        });

        it('factor with magnitude, or an offsetUnit that is not a unit, is an InvalidValueError', () => {
            expect(() => new AccuracyModifierNode({ factor: 2, magnitude: 2 })).to.throw(InvalidValueError, /factor or magnitude, not both/);
            expect(() => new AccuracyModifierNode({ offset: 2, offsetUnit: 'cm' as any })).to.throw(InvalidValueError, /invalid offsetUnit cm/);
            expect(() => new AccuracyModifierNode({ magnitude: NaN })).to.throw(InvalidValueError, /invalid magnitude NaN/);
        });
    });

    it('frame.getSensor(Type, ...args) adds a missing sensor made with args; without args it only looks', () => {
        const frame = new DataFrame(new DataObject('phone'));
        expect(frame.getSensor(Accelerometer)).to.equal(undefined);
        const created = frame.getSensor(Accelerometer, 'acc');
        expect(created).to.be.instanceOf(Accelerometer);
        expect(created!.uid).to.equal('acc');
        expect(frame.getObjects().map((o) => o.uid)).to.deep.equal(['phone', 'acc']);
        expect(frame.getSensor(Accelerometer, 'other')).to.equal(created); // present: returned, nothing added
        expect(frame.getSensor(Gyroscope)).to.equal(undefined);
        expect(frame.objectCount).to.equal(2);
    });

    it("model.emit('destroy') / emitAsync('destroy') destroys the model once idle: its nodes stop, a TimedPull pulls no more", async () => {
        const time = new VirtualTimeService();
        let pulls = 0;
        const model = await ModelBuilder.create()
            .addService(time)
            .from(new CallbackSourceNode(() => void pulls++ as undefined))
            .via(new TimedPullNode(100, TimeUnit.MILLISECOND))
            .to()
            .build();
        await time.advance(250);
        expect(pulls).to.equal(2);
        await model.emitAsync('destroy');
        expect(model.isDestroyed).to.equal(true);
        expect(model.findAllNodes(TimedPullNode)[0].isDestroyed).to.equal(true);
        await time.advance(1000);
        expect(pulls).to.equal(2);

        // emit('destroy') right after a pull: the pull's frames still reach the sink, then the model stops
        const seen: string[] = [];
        const other = await ModelBuilder.create()
            .from(new ListSourceNode([new DataFrame(new DataObject('last'))]))
            .to(new CallbackSinkNode((f: DataFrame) => void seen.push(f.source!.uid)))
            .build();
        const destroyed = new Promise((resolve) => other.on('destroy', resolve));
        void other.pull();
        expect(other.emit('destroy')).to.equal(true);
        expect(other.isDestroyed).to.equal(false);
        await destroyed;
        expect(other.isDestroyed).to.equal(true);
        expect(seen).to.deep.equal(['last']);
    });

    describe('ReferenceSpaceConversionNode with a space given by uid', () => {
        async function convert(addToFrame: boolean, store: 'before' | 'after' | 'never') {
            const space = new ReferenceSpace(undefined).translation(10, 10, 0);
            const got: number[][] = [];
            const model = await ModelBuilder.create()
                .from()
                .via(new ReferenceSpaceConversionNode(space.uid))
                .to(new CallbackSinkNode((f: DataFrame) => {
                    const p = f.getObjectByUID('test')!.getPosition() as Absolute2DPosition;
                    got.push([p.x, p.y]);
                }))
                .build();
            if (store === 'before') await model.findDataService(ReferenceSpace)!.insert(space.uid, space);
            const object = new DataObject('test');
            object.setPosition(new Absolute2DPosition(3, 3));
            const frame = new DataFrame(object);
            if (addToFrame) frame.addReferenceSpace(space);
            const push = model.push(frame);
            return { model, push, got, space };
        }

        it('finds the space the frame carries (addReferenceSpace), then one stored after the build', async () => {
            const carried = await convert(true, 'never');
            await carried.push;
            expect(carried.got).to.deep.equal([[-7, -7]]);
            await carried.model.destroy();
            const stored = await convert(false, 'before');
            await stored.push;
            expect(stored.got).to.deep.equal([[-7, -7]]);
            await stored.model.destroy();
        });

        it('a space neither in the frame nor stored fails the push with a ServiceNotFoundError naming the uid', async () => {
            const missing = await convert(false, 'never');
            const error = await missing.push.then(
                () => undefined,
                (e) => e,
            );
            expect(error).to.be.instanceOf(NodeError);
            expect(error.cause).to.be.instanceOf(ServiceNotFoundError);
            expect(error.cause.message).to.equal(`No reference space "${missing.space.uid}"`);
            await missing.model.destroy();
        });

        it('addReferenceSpace of something that is not a space is an InvalidValueError', () => {
            expect(() => new DataFrame().addReferenceSpace(new DataObject('x') as any)).to.throw(InvalidValueError, /needs a ReferenceSpace/);
        });
    });

    it('GraphBuilder.build() builds the shape as a model that another model uses as a node', async () => {
        const seen: string[] = [];
        const graph: Model = await GraphBuilder.create()
            .from()
            .via(new CallbackNode((f: DataFrame) => void seen.push(`inner:${f.source!.uid}`)))
            .to()
            .build();
        expect(graph).to.be.instanceOf(Model);
        const { sink, uids } = recorder();
        const model = await ModelBuilder.create().from().via(graph).to(sink).build();
        await model.push(new DataFrame(new DataObject('a')));
        await model.whenIdle();
        expect(seen).to.deep.equal(['inner:a']);
        expect(uids).to.deep.equal(['a']);
        await model.destroy();
    });
});

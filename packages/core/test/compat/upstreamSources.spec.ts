import { expect } from 'chai';
import {
    Absolute2DPosition,
    CallbackSinkNode,
    DataFrame,
    DataFrameService,
    DataObject,
    DataObjectService,
    DataServiceProxy,
    HistorySourceNode,
    InvalidValueError,
    MemoryDataService,
    ModelBuilder,
    RelativeDistance,
    RelativePositionFilter,
    RelativeRSSI,
    GraphValidationError,
    PlaceholderNode,
    GraphBuilder,
    CallbackSourceNode,
    CallbackNode,
} from '../../src';

// Upstream 1.x sources, filters and service methods: HistorySourceNode, RelativePositionFilter,
// DataFrameService.insertFrame/findByDataObject, DataServiceProxy, DataObject.relativePositions.

describe('upstream sources, filters and service methods', () => {
    it('HistorySourceNode pushes the requested stored objects on pull, and nothing for unknown uids', async () => {
        const frames: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .from(new HistorySourceNode())
            .to(new CallbackSinkNode((f) => void frames.push(f)))
            .build();
        const stored = new DataObject('phone', 'Maxim').setPosition(new Absolute2DPosition(3, 4));
        await model.findDataService(DataObject)!.insert(stored.uid, stored);
        await model.pull({ requestedObjects: ['phone', 'missing'] });
        await model.pull({ requestedObjects: ['missing'] });
        await model.pull();
        expect(frames).to.have.length(1);
        expect(frames[0].getObjects().map((o) => o.uid)).to.deep.equal(['phone']);
        expect(frames[0].getObjects()[0].getPosition()!.toVector3().toArray()).to.deep.equal([3, 4, 0]);
        await model.destroy();
    });

    it('RelativePositionFilter drops values outside [min, max], Kalman-smooths the rest per reference, restarts after maxTimeDifference', async () => {
        const out: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(new RelativePositionFilter(RelativeDistance, { R: 1, Q: 1, minValue: 0, maxValue: 100, maxTimeDifference: 1000 }))
            .to(new CallbackSinkNode((f) => void out.push(f)))
            .build();
        const frameAt = (t: number, d: Record<string, number>): DataFrame => {
            const o = new DataObject('tag');
            for (const [ref, value] of Object.entries(d)) {
                const r = new RelativeDistance(ref, value);
                r.timestamp = t;
                o.addRelativePosition(r);
            }
            o.addRelativePosition(new RelativeRSSI('b1', -70)); // another kind: untouched
            return new DataFrame(o);
        };
        await model.push(frameAt(0, { a: 10, b: 120 }));
        await model.push(frameAt(500, { a: 20 }));
        await model.push(frameAt(5000, { a: 30 }));
        const values = out.map((f) => f.source!.getRelativePositions().map((r) => [r.referenceObjectUID, r.referenceValue]));
        // first: a starts at 10, b (120 > 100) is removed
        expect(values[0]).to.deep.equal([['a', 10], ['b1', -70]]);
        // then x = 10 + k (20 - 10) with P = 1 + Q = 2, k = 2 / (2 + R) = 2/3
        expect(values[1][0][1]).to.be.closeTo(16.6667, 1e-4);
        // 4.5 s later (> 1 s): a new filter starts at the measurement
        expect(values[2][0][1]).to.equal(30);
        expect(() => new RelativePositionFilter(RelativeDistance, { minValue: 5, maxValue: 1 })).to.throw(InvalidValueError);
        await model.destroy();
    });

    it('DataFrameService.insertFrame stores a frame under its uid; findByDataObject finds frames holding an object, oldest first', async () => {
        const service = new DataFrameService(new MemoryDataService(DataFrame));
        const a = new DataObject('a');
        const f1 = new DataFrame(a);
        f1.createdTimestamp = 1;
        const f2 = new DataFrame(new DataObject('b'));
        f2.createdTimestamp = 2;
        f2.addObject(new DataObject('a'));
        const f3 = new DataFrame(new DataObject('c'));
        f3.createdTimestamp = 3;
        for (const f of [f3, f2, f1]) await service.insertFrame(f);
        expect((await service.findByUID(f2.uid))!.uid).to.equal(f2.uid);
        expect((await service.findByDataObject('a')).map((f) => f.createdTimestamp)).to.deep.equal([1, 2]);
        expect((await service.findByDataObject(a)).length).to.equal(2);
        expect(() => service.insertFrame({} as any)).to.throw(InvalidValueError);
    });

    it('DataServiceProxy forwards reads and bound method calls to the service; relativePositions reads the list', async () => {
        const service = new DataObjectService(new MemoryDataService(DataObject));
        const proxy = new Proxy(service, new DataServiceProxy());
        expect(proxy.dataType).to.equal(DataObject);
        await proxy.insert('x', new DataObject('x'));
        expect((await service.findByUID('x'))!.uid).to.equal('x');
        const o = new DataObject('o').addRelativePosition(new RelativeDistance('r', 2.5));
        expect(o.relativePositions.map((r) => r.referenceValue)).to.deep.equal([2.5]);
    });

    it('a node build that rejects with a non-Error rejects the model build with that reason; an Error is wrapped with its cause', async () => {
        const failing = (reason: unknown): PlaceholderNode => {
            const n = new PlaceholderNode('p');
            n.once('build', () => Promise.reject(reason));
            return n;
        };
        let caught: unknown;
        await ModelBuilder.create().from().via(failing('Test')).to().build().catch((e) => (caught = e));
        expect(caught).to.equal('Test');
        const cause = new RangeError('no sensor');
        await ModelBuilder.create().from().via(failing(cause)).to().build().catch((e) => (caught = e));
        expect(caught).to.be.instanceOf(GraphValidationError);
        expect((caught as Error).message).to.match(/failed to build: no sensor/);
        expect((caught as any).cause).to.equal(cause);
    });

    it('model.push without a from() inlet enters the nodes nothing feeds (a shape that starts at a source)', async () => {
        const seen: string[] = [];
        const model = await ModelBuilder.create()
            .addShape(
                GraphBuilder.create()
                    .from(new CallbackSourceNode(() => undefined))
                    .via(new CallbackNode((f: DataFrame) => void seen.push(`via:${f.source!.uid}`)))
                    .to(new CallbackSinkNode((f) => void seen.push(`sink:${f.source!.uid}`))),
            )
            .build();
        await model.push(new DataFrame(new DataObject('x')));
        expect(seen).to.deep.equal(['via:x', 'sink:x']);
        await model.destroy();
    });
});

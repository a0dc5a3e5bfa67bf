import { expect } from 'chai';
import {
    Absolute2DPosition,
    CalibrationData,
    CalibrationService,
    DataFrame,
    DataFrameService,
    DataObject,
    DataObjectService,
    DataServiceDriver,
    InvalidValueError,
    KeyValueDataService,
    MemoryDataService,
    ModelBuilder,
    NodeData,
    NodeDataService,
    Service,
    TimeService,
    VirtualTimeService,
} from '../../src';

/** An in-memory driver that records its build and destroy. */
class RecordingDriver extends MemoryDataService<string, DataObject> {
    public events: string[] = [];
    constructor() {
        super(DataObject);
        this.on('build', () => {
            this.events.push('build');
        });
        this.on('destroy', () => {
            this.events.push('destroy');
        });
    }
}

/** A rejection's error (fails when the promise resolves). */
async function rejection(p: Promise<unknown>): Promise<Error> {
    return p.then(
        () => expect.fail('resolved'),
        (e) => e,
    );
}

function object(uid: string, created: number, fields: Record<string, unknown> = {}): DataObject {
    const o = new DataObject(uid);
    o.createdTimestamp = created;
    Object.assign(o, fields);
    return o;
}

describe('DataService: its driver and its events', () => {
    it("a model's build gives the driver the model and builds it; destroy destroys it", async () => {
        const driver = new RecordingDriver();
        const service = new DataObjectService(driver);
        const model = await ModelBuilder.create().addService(service).from().to().build();
        expect(driver.model).to.equal(model);
        expect(driver.events).to.deep.equal(['build']);
        await model.destroy();
        expect(driver.events).to.deep.equal(['build', 'destroy']);
    });

    it('emits deleteAll with the query (undefined without one)', async () => {
        const service = new DataObjectService(new MemoryDataService(DataObject));
        const seen: unknown[] = [];
        service.on('deleteAll', (q: unknown) => seen.push(q));
        await service.insertObject(new DataObject('a', 'A'));
        await service.insertObject(new DataObject('b', 'B'));
        const query = { displayName: 'A' };
        await service.deleteAll(query);
        expect(seen).to.deep.equal([query]);
        expect(seen[0]).to.equal(query);
        expect((await service.findAll()).map((o) => o.uid)).to.deep.equal(['b']);
        await service.deleteAll();
        expect(seen).to.deep.equal([query, undefined]);
        expect(await service.count()).to.equal(0);
    });
});

describe('MemoryDataService: findOne and sorting', () => {
    it('findOne keeps the sort option (the first of the sorted results)', async () => {
        const s = new MemoryDataService<string, any>(Object as any);
        await s.insert('a', { uid: 'a', x: 2 });
        await s.insert('b', { uid: 'b', x: 9 });
        await s.insert('c', { uid: 'c', x: 5 });
        expect((await s.findOne(undefined, { sort: [['x', -1]] }))!.uid).to.equal('b');
        expect((await s.findOne(undefined, { sort: [['x', 1]] }))!.uid).to.equal('a');
        expect((await s.findOne({ x: { $gt: 2 } }, { sort: [['x', 1]] }))!.uid).to.equal('c');
    });

    it('ties on the first sort key are decided by the next key, and keep insertion order after the last', async () => {
        const s = new MemoryDataService<string, any>(Object as any);
        await s.insert('p', { uid: 'p', a: 1, b: 2 });
        await s.insert('q', { uid: 'q', a: 0, b: 5 });
        await s.insert('r', { uid: 'r', a: 1, b: 1 });
        await s.insert('t', { uid: 't', a: 1, b: 1 });
        const uids = (xs: any[]) => xs.map((x) => x.uid);
        expect(
            uids(
                await s.findAll(undefined, {
                    sort: [
                        ['a', 1],
                        ['b', 1],
                    ],
                }),
            ),
        ).to.deep.equal(['q', 'r', 't', 'p']);
        expect(
            uids(
                await s.findAll(undefined, {
                    sort: [
                        ['a', 1],
                        ['b', -1],
                    ],
                }),
            ),
        ).to.deep.equal(['q', 'p', 'r', 't']);
        expect(uids(await s.findAll(undefined, { sort: [['a', -1]] }))).to.deep.equal(['p', 'r', 't', 'q']);
        expect(uids(await s.findAll(undefined, { sort: [['a', 1]] }))).to.deep.equal(['q', 'p', 'r', 't']);
    });
});

describe('DataObjectService: time and position queries at their edges', () => {
    it('findBefore / findAfter sort by creation time, whatever the insertion order', async () => {
        const s = new DataObjectService(new MemoryDataService(DataObject));
        for (const [uid, t] of [
            ['c', 30],
            ['a', 10],
            ['d', 40],
            ['b', 20],
        ] as const)
            await s.insertObject(object(uid, t));
        expect((await s.findBefore(35)).map((o) => o.uid)).to.deep.equal(['a', 'b', 'c']);
        expect((await s.findBefore(20)).map((o) => o.uid)).to.deep.equal(['a']);
        expect((await s.findAfter(15)).map((o) => o.uid)).to.deep.equal(['b', 'c', 'd']);
        expect((await s.findAfter(30)).map((o) => o.uid)).to.deep.equal(['d']);
    });

    it('findBefore / findAfter refuse a timestamp that is not finite, with the timestamp in the message', () => {
        const s = new DataObjectService(new MemoryDataService(DataObject));
        expect(() => s.findBefore(NaN)).to.throw(InvalidValueError, 'findBefore needs a finite timestamp, got NaN');
        expect(() => s.findAfter(NaN)).to.throw(InvalidValueError, 'findAfter needs a finite timestamp, got NaN');
        expect(() => s.findAfter(Infinity)).to.throw(InvalidValueError, 'findAfter needs a finite timestamp, got Infinity');
    });

    it('findByPosition: a position exactly at the distance (plus the 1e-9 tolerance) is found', async () => {
        const s = new DataObjectService(new MemoryDataService(DataObject));
        const edge = 0.5 + 1e-9; // the limit, as the service computes it
        await s.insertObject(new DataObject('edge').setPosition(new Absolute2DPosition(edge, 0)));
        await s.insertObject(new DataObject('out').setPosition(new Absolute2DPosition(0, 0.5 + 2e-9)));
        expect((await s.findByPosition(new Absolute2DPosition(0, 0), 0.5)).map((o) => o.uid)).to.deep.equal(['edge']);
    });

    it('findByPosition names what it needs', async () => {
        const s = new DataObjectService(new MemoryDataService(DataObject));
        expect((await rejection(s.findByPosition({ x: 1 } as any))).message).to.equal('findByPosition needs an AbsolutePosition');
        expect((await rejection(s.findByPosition(new Absolute2DPosition(0, 0), Infinity))).message).to.equal(
            'findByPosition needs a finite distance >= 0, got Infinity',
        );
    });

    it('findByPosition skips objects without a position even when the driver does not filter them out', async () => {
        const everything = [new DataObject('none'), new DataObject('here').setPosition(new Absolute2DPosition(1, 1))];
        // a driver that ignores queries (returns all it has)
        class Unfiltered extends MemoryDataService<string, DataObject> {
            public async findAll(): Promise<DataObject[]> {
                return everything;
            }
        }
        const s = new DataObjectService(new Unfiltered(DataObject) as DataServiceDriver<string, DataObject>);
        expect((await s.findByPosition(new Absolute2DPosition(1, 1))).map((o) => o.uid)).to.deep.equal(['here']);
    });
});

describe('DataFrameService: insertFrame and findByDataObject', () => {
    it('insertFrame stores a frame under its uid and refuses anything else', async () => {
        const frames = new DataFrameService();
        const f = new DataFrame(new DataObject('s'));
        expect(await frames.insertFrame(f)).to.equal(f);
        expect((await frames.findByUID(f.uid))!.uid).to.equal(f.uid);
        expect(() => frames.insertFrame({ uid: 'x' } as any)).to.throw(
            InvalidValueError,
            'insertFrame needs a DataFrame, got [object Object]',
        );
        expect(await frames.count()).to.equal(1);
    });

    it('findByDataObject finds the frames holding an object (as source or not, with others), oldest first', async () => {
        const frames = new DataFrameService();
        const at = (t: number, ...uids: string[]) => {
            const f = new DataFrame(new DataObject(uids[0]));
            for (const u of uids.slice(1)) f.addObject(new DataObject(u));
            f.createdTimestamp = t;
            return frames.insertFrame(f);
        };
        await at(30, 'phone');
        await at(10, 'beacon', 'phone');
        await at(20, 'beacon');
        await at(5, 'phone', 'beacon');
        const times = (fs: DataFrame[]) => fs.map((f) => f.createdTimestamp);
        expect(times(await frames.findByDataObject('phone'))).to.deep.equal([5, 10, 30]);
        expect(times(await frames.findByDataObject(new DataObject('beacon')))).to.deep.equal([5, 10, 20]);
        expect(await frames.findByDataObject('nobody')).to.deep.equal([]);
    });

    it('findByDataObject refuses what is neither an object nor a uid', async () => {
        const frames = new DataFrameService();
        for (const bad of [undefined, 5, {}]) {
            const e = await rejection(frames.findByDataObject(bad as any));
            expect(e).to.be.instanceOf(InvalidValueError);
            expect(e.message).to.equal('findByDataObject needs a data object or its uid');
        }
    });
});

describe('NodeData and NodeDataService', () => {
    it('NodeData is keyed node:object; empty by default', () => {
        const d = new NodeData('n1', 'o1', { v: [1] });
        expect([d.uid, d.nodeUID, d.objectUID]).to.deep.equal(['n1:o1', 'n1', 'o1']);
        expect(d.data).to.deep.equal({ v: [1] });
        const empty = new NodeData();
        expect([empty.uid, empty.nodeUID, empty.objectUID, empty.data]).to.deep.equal([':', '', '', undefined]);
    });

    it("stores, finds and deletes a node's state per object, or all of a node's", async () => {
        const s = new NodeDataService();
        expect(await s.insertData('n1', 'o1', { v: 1 })).to.deep.equal({ v: 1 });
        await s.insertData('n1', 'o2', { v: 2 });
        await s.insertData('n2', 'o1', { v: 3 });
        expect(await s.findData('n1', 'o2')).to.deep.equal({ v: 2 });
        expect(await s.findData('n2', 'o1')).to.deep.equal({ v: 3 });
        expect((await s.findByUID('n1:o1'))!.nodeUID).to.equal('n1');
        expect(await s.findData('n3', 'o1')).to.equal(undefined);
        await s.deleteData('n1', 'o1');
        expect(await s.findData('n1', 'o1')).to.equal(undefined);
        expect(await s.findData('n1', 'o2')).to.deep.equal({ v: 2 });
        await s.insertData('n1', 'o1', { v: 4 });
        await s.deleteData('n1');
        expect(await s.findData('n1', 'o1')).to.equal(undefined);
        expect(await s.findData('n1', 'o2')).to.equal(undefined);
        expect(await s.findData('n2', 'o1')).to.deep.equal({ v: 3 });
        expect(await s.count()).to.equal(1);
    });
});

describe('CalibrationData and CalibrationService.store / load', () => {
    it('CalibrationData defaults: no key, no samples, the current time', () => {
        const fixed = new TimeService({ clock: () => 77 });
        const d = fixed.run(() => new CalibrationData());
        expect([d.uid, d.data, d.samples, d.timestamp]).to.deep.equal(['', undefined, 0, 77]);
        const e = new CalibrationData('k', [1, 2], 5, 9);
        expect([e.uid, e.data, e.samples, e.timestamp]).to.deep.equal(['k', [1, 2], 5, 9]);
    });

    it("store stamps with the model's time, outside a model with the current time; load gives the data back", async () => {
        const time = new VirtualTimeService({ start: 1000 });
        const service = new CalibrationService();
        const model = await ModelBuilder.create().addService(time).addService(service).from().to().build();
        const stored = await service.store('cam/space', { k: 2 }, 12);
        expect([stored.uid, stored.samples, stored.timestamp]).to.deep.equal(['cam/space', 12, 1000]);
        expect((await service.findByUID('cam/space'))!.timestamp).to.equal(1000);
        expect(await service.load('cam/space')).to.deep.equal({ k: 2 });
        expect(await service.load('missing')).to.equal(undefined);
        await model.destroy();

        const alone = new CalibrationService();
        const fixed = new TimeService({ clock: () => 55 });
        const s = await fixed.run(() => alone.store('x', 1));
        expect([s.uid, s.data, s.samples, s.timestamp]).to.deep.equal(['x', 1, 0, 55]);
    });
});

describe('Service names and KeyValueDataService uids', () => {
    it('a service is named after its class unless named', () => {
        class MyService extends Service {}
        const s = new MyService();
        expect(s.name).to.equal('MyService');
        s.name = 'custom';
        expect(s.name).to.equal('custom');
    });

    it('a KeyValueDataService without a uid gets a random one', () => {
        const a = new KeyValueDataService();
        const b = new KeyValueDataService();
        expect(a.uid).to.be.a('string');
        expect(a.uid.length).to.be.greaterThan(0);
        expect(a.uid).to.not.equal(b.uid);
        expect(new KeyValueDataService('settings').uid).to.equal('settings');
    });

    it('a bad key is named in the message', async () => {
        const kv = new KeyValueDataService('settings');
        expect((await rejection(kv.setValue('', 1))).message).to.equal('KeyValueDataService: the key must be a non-empty string (got )');
        expect((await rejection(kv.getValue(3 as any))).message).to.equal(
            'KeyValueDataService: the key must be a non-empty string (got 3)',
        );
    });
});

import { expect } from 'chai';
import {
    CallbackNode,
    CallbackSinkNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    HistorySourceNode,
    InvalidValueError,
    ListSourceNode,
    LoggingSinkNode,
    ModelBuilder,
    ObjectProcessingNode,
    ProcessingNode,
    RelativeDistance,
    RelativeRSSI,
    ServiceNotFoundError,
    SourceNode,
} from '../../src';
import { OutletNode } from '../../src/nodes/sinks/OutletNode';

class Tagged extends DataFrame {}

describe('sources, sinks and processing nodes outside a model', () => {
    it('a sink, an outlet and a logging sink without a model handle a push (nothing to store, nobody to log to)', async () => {
        const got: DataFrame[] = [];
        const sink = new CallbackSinkNode((f: DataFrame) => void got.push(f));
        const frame = new DataFrame(new DataObject('o'));
        await sink.push(frame);
        expect(got).to.eql([frame]);
        await new OutletNode().push(new DataFrame());
        await new LoggingSinkNode().push(new DataFrame());
    });

    it('a source without a model passes its frames on (nothing stored to merge)', async () => {
        const source = new CallbackSourceNode(() => undefined);
        const got: string[] = [];
        const sink = new CallbackSinkNode((f: DataFrame) => void got.push(f.source!.uid));
        source._link(sink);
        await source.push(new DataFrame(new DataObject('phone')));
        expect(got).to.eql(['phone']);
    });

    it('a CallbackNode without a pull callback forwards a pull to the source before it', async () => {
        let pulls = 0;
        const source = new CallbackSourceNode(() => {
            pulls++;
            return undefined;
        });
        const middle = new CallbackNode();
        const model = await ModelBuilder.create().from(source).via(middle).to().build();
        await middle.pull();
        expect(pulls).to.equal(1);
        await model.destroy();
    });
});

describe('sources, exactly', () => {
    it('a source whose onPull gives null pushes nothing and stops, without an error', async () => {
        let calls = 0;
        const source = new CallbackSourceNode(() => {
            calls++;
            return null as any;
        });
        const got: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .from(source)
            .to(new CallbackSinkNode((f: DataFrame) => void got.push(f)))
            .build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        await source.pull({ count: 3 });
        await model.whenIdle();
        expect([calls, got.length, errors.length]).to.eql([1, 0, 0]);
        await model.destroy();
    });

    it("a source keeps the frame's source as its source when the frame has other objects", async () => {
        const source = new CallbackSourceNode(() => undefined);
        const got: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .from(source)
            .to(new CallbackSinkNode((f: DataFrame) => void got.push(f)))
            .build();
        await source.push(new DataFrame(new DataObject('phone')).addObject(new DataObject('tag')).addObject(new DataObject('watch')));
        await model.whenIdle();
        expect(got[0].source!.uid).to.equal('phone');
        expect(got[0].getObjects().map((o) => o.uid)).to.eql(['phone', 'tag', 'watch']);
        await model.destroy();
    });

    it('mergeObject keeps each own relative position (by reference and kind) and adds the stored ones it lacks', () => {
        const mine = new DataObject('phone');
        mine.addRelativePosition(new RelativeDistance('beacon-a', 9));
        mine.addRelativePosition(new RelativeDistance('beacon-c', 4));
        const stored = new DataObject('phone');
        stored.addRelativePosition(new RelativeDistance('beacon-a', 3)); // mine has it: kept as 9
        stored.addRelativePosition(new RelativeRSSI('beacon-a', -50)); // same reference, other kind: added
        stored.addRelativePosition(new RelativeDistance('beacon-b', 5)); // same kind, other reference: added
        const merged = SourceNode.mergeObject(mine, stored);
        expect(merged).to.equal(mine);
        expect(
            merged
                .getRelativePositions()
                .map((r) => [r.referenceObjectUID, r.constructor.name, r.referenceValue])
                .sort((x, y) => String(x).localeCompare(String(y))),
        ).to.eql([
            ['beacon-a', 'RelativeDistance', 9],
            ['beacon-a', 'RelativeRSSI', -50],
            ['beacon-b', 'RelativeDistance', 5],
            ['beacon-c', 'RelativeDistance', 4],
        ]);
        expect(SourceNode.mergeObject(mine, null as any)).to.equal(mine);
    });

    it('a ListSourceNode copies the list it is given, starts empty without one, and counts what is left', async () => {
        expect(new ListSourceNode().size).to.equal(0);
        expect(await new ListSourceNode().onPull()).to.equal(undefined);
        const a = new DataFrame();
        const b = new DataFrame();
        const given = [a];
        const source = new ListSourceNode(given);
        given.push(b);
        expect(source.size).to.equal(1);
        expect(await source.onPull()).to.equal(a);
        expect(given).to.eql([a, b]);
        expect(source.add(b, a).size).to.equal(2);
    });
});

describe('HistorySourceNode', () => {
    async function history(node: HistorySourceNode<any>) {
        const got: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .from(node)
            .to(new CallbackSinkNode((f: DataFrame) => void got.push(f), { persistence: false }))
            .build();
        const store = model.findDataService(DataObject)!;
        await store.insert('phone', new DataObject('phone', 'Phone'));
        await store.insert('tag', new DataObject('tag', 'Tag'));
        return { model, got };
    }

    it('pushes the stored objects it is asked for as one frame, in the order asked, without the unknown uids', async () => {
        const node = new HistorySourceNode();
        const { model, got } = await history(node);
        await model.pull({ requestedObjects: ['tag', 'nobody', 'phone'] });
        await model.whenIdle();
        expect(got).to.have.length(1);
        expect(got[0]).to.be.instanceOf(DataFrame);
        expect(got[0].getObjects().map((o) => [o.uid, o.displayName])).to.eql([
            ['tag', 'Tag'],
            ['phone', 'Phone'],
        ]);
        await model.destroy();
    });

    it('pushes nothing without requestedObjects or when none of them is stored', async () => {
        const node = new HistorySourceNode();
        const { model, got } = await history(node);
        await model.pull();
        await model.pull({ requestedObjects: [] });
        await model.pull({ requestedObjects: ['nobody'] });
        await model.whenIdle();
        expect(got).to.eql([]);
        expect(await node.onPull()).to.equal(undefined);
        await model.destroy();
    });

    it('makes frames of its frameType', async () => {
        const node = new HistorySourceNode<Tagged>({ frameType: Tagged });
        const { model, got } = await history(node);
        await model.pull({ requestedObjects: ['phone'] });
        await model.whenIdle();
        expect(got[0]).to.be.instanceOf(Tagged);
        expect(got[0].getObjects().map((o) => o.uid)).to.eql(['phone']);
        await model.destroy();
    });

    it('refuses requestedObjects that are not an array of uids, and needs a model', async () => {
        const node = new HistorySourceNode();
        for (const bad of ['phone', [1], ['phone', undefined], {}]) {
            await expect(node.onPull({ requestedObjects: bad as any }), JSON.stringify(bad)).to.be.rejectedWith(
                InvalidValueError,
                'requestedObjects must be an array of object uids',
            );
        }
        await expect(node.onPull({ requestedObjects: ['phone'] })).to.be.rejectedWith(
            ServiceNotFoundError,
            'HistorySourceNode needs a data object service in its model',
        );
    });
});

describe('processing nodes, exactly', () => {
    it('a processing node that drops every frame of an array forwards no (empty) array, and a dropped frame is no error', async () => {
        const batches: DataFrame[][] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(new CallbackNode(() => null))
            .to(new CallbackSinkNode((fs: DataFrame[]) => void batches.push(fs), { batch: true }))
            .build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        await model.push([new DataFrame(), new DataFrame()]);
        await model.push(new DataFrame());
        await model.whenIdle();
        expect(batches).to.eql([]);
        expect(errors).to.eql([]);
        await model.destroy();
    });

    it('a processing node whose process returns undefined drops the frame, without an error', async () => {
        class Drop extends ProcessingNode<DataFrame> {
            public process(): undefined {
                return undefined;
            }
        }
        const got: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(new Drop())
            .to(new CallbackSinkNode((f: DataFrame) => void got.push(f)))
            .build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        await model.push(new DataFrame());
        await model.whenIdle();
        expect([got.length, errors.length]).to.eql([0, 0]);
        await model.destroy();
    });

    it('an object-processing node keeps the order of the objects it replaces by uid, and keeps one it returns nothing for', async () => {
        class Replace extends ObjectProcessingNode {
            public processObject(object: DataObject): DataObject {
                if (object.uid === 'kept') {
                    object.displayName = 'changed in place';
                    return undefined as any; // a JavaScript processor that returns nothing
                }
                return new DataObject(object.uid, `new ${object.uid}`);
            }
        }
        const got: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(new Replace())
            .to(new CallbackSinkNode((f: DataFrame) => void got.push(f)))
            .build();
        const frame = new DataFrame(new DataObject('a')).addObject(new DataObject('kept')).addObject(new DataObject('c'));
        await model.push(frame);
        await model.whenIdle();
        expect(got[0].getObjects().map((o) => [o.uid, o.displayName])).to.eql([
            ['a', 'new a'],
            ['kept', 'changed in place'],
            ['c', 'new c'],
        ]);
        expect(got[0].source!.displayName).to.equal('new a');
        await model.destroy();
    });
});

describe('sinks, exactly', () => {
    it('a sink whose model has no data service for an object rejects the push with a ServiceNotFoundError naming it', async () => {
        const sink = new CallbackSinkNode(() => undefined, { name: 'sink' });
        const model = await ModelBuilder.create()
            .withLogger(() => undefined)
            .from()
            .to(sink)
            .build();
        model.findDataService = (() => undefined) as any; // a model that stores no data objects
        await expect(sink.push(new DataFrame(new DataObject('o')))).to.be.rejectedWith(
            /Node "sink" failed on frame .*: No data service stores DataObject \(object o\)$/,
        );
        const e = await sink.push(new DataFrame(new DataObject('p'))).then(
            () => undefined,
            (err) => err,
        );
        expect(e.cause).to.be.instanceOf(ServiceNotFoundError);
        await model.destroy();
    });

    it('a LoggingSinkNode logs an array push under an empty frame uid', async () => {
        const logged: string[] = [];
        const sink = new LoggingSinkNode(undefined, { name: 'log' });
        const model = await ModelBuilder.create()
            .withLogger((_level, message) => void logged.push(message))
            .from()
            .to(sink)
            .build();
        await sink.push([new DataFrame(), new DataFrame()]);
        expect(logged).to.eql(['Frame  reached log']);
        await model.destroy();
    });
});

import { expect } from 'chai';
import * as path from 'path';
import {
    ModelBuilder,
    WorkerNode,
    DataFrame,
    DataObject,
    TimedPull,
    TimeUnit,
    VirtualTimeService,
    GraphValidationError,
    WorkerError,
    DataService,
    Service,
    GraphShapeBuilder,
    KeyValueDataService,
    NodeData,
    NodeDataService,
} from '../../src';
import { collector, workerModel } from './helpers';

describe("WorkerNode: the paper's threaded graph (a graph declared in its own file)", () => {
    it('runs Listing "Threaded graph creation": pulls to the node named "video" go to a pool of four workers', async () => {
        const time = new VirtualTimeService();
        const { sink, frames } = collector(10);
        const model = await ModelBuilder.create()
            .addService(time)
            .addNode(
                new WorkerNode('fixtures/video.ts', {
                    poolSize: 4,
                    name: 'video',
                }),
            )
            .from('video')
            .via(new TimedPull(1, TimeUnit.MILLISECOND))
            .to(sink)
            .build();
        await time.advance(10); // ten pulls, one per virtual millisecond, each answered by a worker's source
        expect(frames).to.have.length(10);
        const cameras = new Set(frames.map((f) => f.source!.uid));
        expect(cameras.size).to.equal(4); // every worker's source answered
        expect(frames.every((f) => /^frame \d+ of thread \d+$/.test(f.source!.displayName!))).to.equal(true);
        // the frames were stored by the main thread's sink, with their virtual timestamps
        expect(frames.map((f) => f.createdTimestamp)).to.deep.equal([1, 2, 3, 4, 5, 6, 7, 8, 9, 10]);
        await model.destroy();
    });

    it("finds the file relative to the caller's directory, then the working directory; .js files load as they are", async () => {
        const fromCwd = new WorkerNode(path.relative(process.cwd(), path.join(__dirname, 'fixtures', 'graph.js')), { poolSize: 1 });
        expect(fromCwd.worker).to.equal(path.join(__dirname, 'fixtures', 'graph.js'));
        const withoutExtension = new WorkerNode('fixtures/graph', { poolSize: 1 });
        expect(withoutExtension.worker).to.equal(path.join(__dirname, 'fixtures', 'graph.js'));
        const { model, done } = await workerModel(withoutExtension, { count: 3 });
        for (const uid of ['a', 'b', 'c']) await model.push(new DataFrame(new DataObject(uid)));
        const out = await done;
        expect(out.map((f) => f.source!.uid).sort()).to.deep.equal(['a', 'b', 'c']);
        expect(out.every((f) => /^js \d+$/.test(f.source!.displayName!))).to.equal(true);
        await model.destroy();
    });

    it('options.directory is the base of a relative file and of require() in a builder function', async () => {
        const fixtures = path.join(__dirname, 'fixtures');
        expect(new WorkerNode('graph.js', { directory: fixtures }).worker).to.equal(path.join(fixtures, 'graph.js'));
        const { model, done } = await workerModel(
            new WorkerNode(
                (builder: GraphShapeBuilder) => {
                    const { CallbackNode } = require('@openhps/core');
                    const graph = require('./graph.js'); // relative to options.directory
                    builder.via(
                        new CallbackNode((frame: DataFrame) => {
                            frame.source!.displayName = graph.default.constructor.name;
                        }),
                    );
                },
                { poolSize: 1, directory: fixtures },
            ),
            { count: 1 },
        );
        await model.push(new DataFrame(new DataObject('a')));
        expect((await done)[0].source!.displayName).to.equal('GraphBuilder');
        await model.destroy();
    });

    it("proxies the main thread's services: reads, writes, events, node data and user services", async () => {
        class Calculator extends Service {
            public add(a: number, b: number): number {
                return a + b;
            }
        }
        const { model, done } = await workerModel(new WorkerNode('fixtures/services.ts', { poolSize: 1 }), {
            count: 2,
            services: [new Calculator()],
        });
        const objects = model.findDataService<DataService<string, DataObject>>(DataObject)!;
        const insertedOnMain: string[] = [];
        objects.on('insert', (uid: string) => insertedOnMain.push(uid));
        await objects.insert('beacon', new DataObject('beacon', 'beacon on the main thread'));
        await model.whenIdle(); // the worker has received the insert event
        await model.push(new DataFrame(new DataObject('phone')));
        await model.push(new DataFrame(new DataObject('phone')));
        const [first, second] = (await done).map((f) => JSON.parse(f.source!.displayName!));
        await model.whenIdle();
        // the worker's own write comes back as an event of the main service, in order, before the write resolves
        expect(first).to.deep.equal({ beacon: 'beacon on the main thread', sum: 5, count: 1, inserted: ['beacon', 'seen-phone'] });
        expect(second.count).to.equal(2); // node data kept on the main thread, so any worker continues it
        // an object stored inside the worker is found on the main thread, and its insert event fired there
        const stored = await objects.findByUID('seen-phone');
        expect(stored).to.be.instanceOf(DataObject);
        expect(stored!.displayName).to.equal('stored by a worker');
        expect(insertedOnMain).to.include('seen-phone');
        await model.destroy();
    });

    it("a worker model with a key-value store of its own still reaches the main thread's store by its uid", async () => {
        const settings = new KeyValueDataService('main-settings');
        const { model, done } = await workerModel(new WorkerNode('fixtures/keyvalue.ts', { poolSize: 1 }), {
            count: 1,
            services: [settings],
        });
        await settings.setValue('name', 'lab');
        await model.push(new DataFrame(new DataObject('phone')));
        const [frame] = await done;
        expect(JSON.parse(frame.source!.displayName!)).to.deep.equal({ main: 'lab', own: 'phone', kind: true });
        // the worker's own store stays in the worker; the node data it keyed by the object is on the main thread
        expect(await settings.getValue('seen')).to.equal(undefined);
        const nodeData = model.findDataService<NodeDataService>(NodeData)!;
        expect(await nodeData.findData('settings-node', 'phone')).to.deep.equal({ name: 'lab' });
        await model.destroy();
    });

    it("a graph file that throws while loading fails build() with the worker's stack", async () => {
        const error = await ModelBuilder.create()
            .from()
            .via(new WorkerNode('fixtures/broken.js', { poolSize: 2, name: 'broken' }))
            .to()
            .build()
            .then(
                () => undefined,
                (e) => e,
            );
        expect(error).to.be.instanceOf(GraphValidationError);
        expect(error.message).to.match(/Node "broken" failed to build: Worker \d of "broken" failed to start: calibration file missing/);
        const cause = error.cause as WorkerError;
        expect(cause).to.be.instanceOf(WorkerError);
        expect(cause.remoteStack).to.match(/loadCalibration/);
        expect(cause.remoteStack).to.include(path.join(__dirname, 'fixtures', 'broken.js'));
        expect(cause.stack).to.include('loadCalibration');
    });
});

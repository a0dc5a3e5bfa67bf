import { expect } from 'chai';
import * as core from '../../src';
import {
    ModelBuilder,
    WorkerNode,
    WorkerError,
    WorkerNotSupportedError,
    GraphShapeBuilder,
    DataFrame,
    DataObject,
    CallbackSourceNode,
    VirtualTimeService,
    InvalidValueError,
    Absolute2DPosition,
    RelativeDistance,
    LengthUnit,
    DataService,
} from '../../src';
import { collector, events, workerModel } from './helpers';

describe("WorkerNode: the paper's threaded node (builder function)", () => {
    it('runs Listing "Threaded node creation" as printed, with a pool of 4 workers', async () => {
        expect(core.TrilaterationNode).to.be.a('function'); // the paper's name of MultilaterationNode
        const { sink, done } = collector(1);
        const model = await ModelBuilder.create()
            .addService(/* ... */)
            .from(/* ... */)
            .via(
                new WorkerNode(
                    (builder: GraphShapeBuilder) => {
                        const { TrilaterationNode } = require('@openhps/core');
                        builder.via(new TrilaterationNode());
                    },
                    {
                        poolSize: 4,
                    },
                ),
            )
            .to(sink)
            .build();
        const objects = model.findDataService<DataService<string, DataObject>>(DataObject)!;
        const beacons: [string, number, number][] = [
            ['b1', 0, 0],
            ['b2', 10, 0],
            ['b3', 0, 10],
        ];
        for (const [uid, x, y] of beacons) {
            const b = new DataObject(uid);
            b.setPosition(new Absolute2DPosition(x, y, LengthUnit.METER));
            await objects.insert(uid, b);
        }
        const phone = new DataObject('phone');
        const frame = new DataFrame(phone);
        for (const [uid, x, y] of beacons) {
            const b = new DataObject(uid);
            b.setPosition(new Absolute2DPosition(x, y, LengthUnit.METER));
            frame.addObject(b);
            phone.addRelativePosition(new RelativeDistance(uid, Math.hypot(3 - x, 4 - y), LengthUnit.METER));
        }
        await model.push(frame);
        const [out] = await done;
        const p = out.source!.getPosition()!.toVector3(LengthUnit.METER);
        expect(p.x).to.be.closeTo(3, 1e-6);
        expect(p.y).to.be.closeTo(4, 1e-6);
        await model.destroy();
    });

    it('the same listing with a CallbackNode: 100 pushes in, 100 frames out, none twice, spread over the pool', async () => {
        const { model, done } = await workerModel(
            new WorkerNode(
                (builder: GraphShapeBuilder) => {
                    const { CallbackNode } = require('@openhps/core');
                    const { threadId } = require('worker_threads');
                    builder.via(
                        new CallbackNode((frame: DataFrame) => {
                            frame.source!.displayName = `thread ${threadId}`;
                        }),
                    );
                },
                { poolSize: 4 },
            ),
            { count: 100 },
        );
        const sent = Array.from({ length: 100 }, (_, i) => new DataFrame(new DataObject(`object-${i}`)));
        await Promise.all(sent.map((f) => model.push(f)));
        const received = await done;
        await model.whenIdle();
        expect(received).to.have.length(100);
        expect(new Set(received.map((f) => f.uid))).to.deep.equal(new Set(sent.map((f) => f.uid)));
        const threads = new Set(received.map((f) => f.source!.displayName));
        expect(threads.size).to.equal(4);
        expect(threads.has(undefined as any)).to.equal(false);
        // the frames came back as copies: the main thread's objects were never touched
        expect(sent.every((f) => f.source!.displayName === undefined)).to.equal(true);
        await model.destroy();
    });

    it('require() in the builder resolves from the file that created the WorkerNode; args are passed', async () => {
        const { model, done } = await workerModel(
            new WorkerNode(
                (builder: GraphShapeBuilder, _model: unknown, args: { suffix: string }) => {
                    const { CallbackNode } = require('@openhps/core');
                    const helpers = require('./helpers'); // relative to this spec file
                    builder.via(
                        new CallbackNode((frame: DataFrame) => {
                            frame.source!.displayName = `${typeof helpers.collector} ${args.suffix} ${__filename.endsWith('WorkerNode.spec.ts')}`;
                        }),
                    );
                },
                { poolSize: 1, args: { suffix: 'ok' } },
            ),
            { count: 1 },
        );
        await model.push(new DataFrame(new DataObject('a')));
        const [out] = await done;
        expect(out.source!.displayName).to.equal('function ok true');
        await model.destroy();
    });

    it('a push resolves when the worker graph has accepted the frame; results continue on the main thread', async () => {
        const { sink, done } = collector(1);
        const worker = new WorkerNode(
            (builder: GraphShapeBuilder) => {
                const { CallbackNode } = require('@openhps/core');
                builder
                    .via(
                        new CallbackNode((frame: DataFrame) => {
                            frame.source!.displayName = 'first';
                        }),
                    )
                    .via(
                        new CallbackNode(async function (this: any, frame: DataFrame) {
                            await this.model.findService('Gate').wait();
                            frame.source!.displayName += ' second';
                        }),
                    );
            },
            { poolSize: 1 },
        );
        let open!: () => void;
        const gate = new Promise<void>((r) => (open = r));
        class Gate extends core.Service {
            public wait(): Promise<void> {
                return gate;
            }
        }
        const model = await ModelBuilder.create().addService(new Gate()).from().via(worker).to(sink).build();
        await model.push(new DataFrame(new DataObject('a'))); // resolves while the second node waits
        expect(worker.workers[0].held).to.equal(0);
        open();
        const [out] = await done;
        expect(out.source!.displayName).to.equal('first second');
        await model.destroy();
    });

    it('pulls go to the nodes before the WorkerNode (the worker graph has no sources)', async () => {
        const { sink, done } = collector(2);
        let n = 0;
        const source = new CallbackSourceNode(() => new DataFrame(new DataObject(`pulled-${n++}`)));
        const model = await ModelBuilder.create()
            .from(source)
            .via(
                new WorkerNode(
                    (builder: GraphShapeBuilder) => {
                        const { CallbackNode } = require('@openhps/core');
                        builder.via(new CallbackNode(() => undefined));
                    },
                    { poolSize: 1 },
                ),
            )
            .to(sink)
            .build();
        await sink.pull();
        await sink.pull();
        const out = await done;
        expect(out.map((f) => f.source!.uid).sort()).to.deep.equal(['pulled-0', 'pulled-1']);
        await model.destroy();
    });

    it("workers read the main thread's clock: virtual time, and timers that run on it", async () => {
        const time = new VirtualTimeService({ start: 1000 });
        const { model, frames } = await workerModel(
            new WorkerNode(
                (builder: GraphShapeBuilder) => {
                    const { CallbackNode, DelayNode, DataFrame: Frame, DataObject: Obj } = require('@openhps/core');
                    builder
                        .via(
                            new CallbackNode(function (this: any, frame: DataFrame) {
                                frame.source!.displayName = `stamped ${this.model.timeService.now()} created ${new Frame(new Obj('x')).createdTimestamp}`;
                            }),
                        )
                        .via(new DelayNode(50));
                },
                { poolSize: 2 },
            ),
            { count: 2, services: [time] },
        );
        model.push(new DataFrame(new DataObject('a')));
        await model.whenIdle(); // the worker asked the main clock for a timer and is idle
        expect(frames).to.have.length(0);
        time.setTime(1010);
        model.push(new DataFrame(new DataObject('b')));
        await model.whenIdle();
        await time.advance(39); // 1049
        expect(frames).to.have.length(0);
        await time.advance(1); // 1050: the first delayed frame is due
        expect(frames.map((f) => f.source!.uid)).to.deep.equal(['a']);
        await time.advance(10); // 1060: the second
        expect(frames.map((f) => f.source!.displayName)).to.deep.equal(['stamped 1000 created 1000', 'stamped 1010 created 1010']);
        await model.destroy();
    });

    it("workers on a real clock stamp frames with the main thread's time", async () => {
        const { model, done } = await workerModel(
            new WorkerNode(
                (builder: GraphShapeBuilder) => {
                    const { CallbackNode } = require('@openhps/core');
                    builder.via(
                        new CallbackNode(function (this: any, frame: DataFrame) {
                            frame.source!.displayName = String(this.model.timeService.now());
                        }),
                    );
                },
                { poolSize: 1 },
            ),
            { count: 1 },
        );
        const before = model.timeService.now();
        await model.push(new DataFrame(new DataObject('a')));
        const [out] = await done;
        const after = model.timeService.now();
        const stamped = Number(out.source!.displayName);
        expect(stamped).to.be.at.least(before);
        expect(stamped).to.be.at.most(after);
        await model.destroy();
    });

    it('destroy() terminates every worker', async () => {
        const worker = new WorkerNode(
            (builder: GraphShapeBuilder) => {
                const { CallbackNode } = require('@openhps/core');
                builder.via(new CallbackNode(() => undefined));
            },
            { poolSize: 2 },
        );
        const { model } = await workerModel(worker);
        expect(worker.workers.map((w) => w.state)).to.deep.equal(['ready', 'ready']);
        await model.destroy();
        expect(worker.workers.map((w) => w.state)).to.deep.equal(['stopped', 'stopped']);
        expect((worker as any).pool.handles.every((h: any) => h.thread === undefined)).to.equal(true);
    });

    it('where worker threads are missing, the constructor throws a WorkerNotSupportedError', () => {
        class NoThreads extends WorkerNode {
            public static isSupported(): boolean {
                return false;
            }
        }
        expect(() => new NoThreads(() => undefined)).to.throw(WorkerNotSupportedError, /not supported in this environment/);
        expect(WorkerNode.isSupported()).to.equal(true);
    });

    it('rejects invalid options and missing files when it is created', () => {
        expect(() => new WorkerNode(() => undefined, { poolSize: 0 })).to.throw(InvalidValueError, /poolSize/);
        expect(() => new WorkerNode('fixtures/nothing-here.ts')).to.throw(InvalidValueError, /cannot find the graph file/);
    });

    it('exports its error types', () => {
        expect(new WorkerError('x', 'n')).to.be.instanceOf(core.NodeError);
    });

    it('an error further on in the worker graph is an error event; the push still resolves', async () => {
        const model = await ModelBuilder.create()
            .from()
            .via(
                new WorkerNode(
                    (builder: GraphShapeBuilder) => {
                        const { CallbackNode } = require('@openhps/core');
                        builder.via(new CallbackNode(() => undefined)).via(
                            new CallbackNode(
                                () => {
                                    throw new TypeError('bad reading');
                                },
                                undefined,
                                { name: 'second' },
                            ),
                        );
                    },
                    { poolSize: 1 },
                ),
            )
            .to()
            .build();
        const errors = events<WorkerError>(model, 'error');
        const frame = new DataFrame(new DataObject('a'));
        await model.push(frame);
        const [e] = await errors;
        expect(e).to.be.instanceOf(WorkerError);
        expect(e.frameUID).to.equal(frame.uid);
        expect(e.message).to.match(/Node "second" failed on frame .*: bad reading/);
        expect(e.remoteStack).to.match(/TypeError: bad reading/);
        await model.destroy();
    });
});

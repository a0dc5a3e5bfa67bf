import { expect } from 'chai';
import {
    ModelBuilder,
    WorkerNode,
    WorkerError,
    GraphShapeBuilder,
    DataFrame,
    DataObject,
    CallbackSourceNode,
    BackpressureError,
    GraphValidationError,
    Service,
    DataService,
    InvalidValueError,
    OverflowPolicy,
} from '../../src';
import { collector, events, workerModel } from './helpers';

/** A main-thread service a worker can wait at, until the test opens it. */
class Gate extends Service {
    private opened = false;
    private waiters: Array<() => void> = [];
    public wait(): Promise<void> {
        if (this.opened) return Promise.resolve();
        const p = new Promise<void>((r) => this.waiters.push(r));
        this.emit('waiting', this.waiters.length);
        return p;
    }
    public open(): void {
        this.opened = true;
        for (const w of this.waiters.splice(0)) w();
    }
    public get waiting(): number {
        return this.waiters.length;
    }
}

describe('WorkerNode: faults and back-pressure', () => {
    it("a worker that throws on frame k reports that frame's error, and the pool keeps going", async () => {
        const { sink, done } = collector(99);
        const source = new CallbackSourceNode(() => undefined);
        const model = await ModelBuilder.create()
            .from(source)
            .via(
                new WorkerNode(
                    (builder: GraphShapeBuilder) => {
                        const { CallbackNode } = require('@openhps/core');
                        builder.via(
                            new CallbackNode(
                                (frame: DataFrame) => {
                                    if (frame.source!.uid === 'object-42') throw new RangeError('sensor value out of range');
                                },
                                undefined,
                                { name: 'validate' },
                            ),
                        );
                    },
                    { poolSize: 2, name: 'validator' },
                ),
            )
            .to(sink)
            .build();
        const errors = events<WorkerError>(model, 'error');
        const sent = Array.from({ length: 100 }, (_, i) => new DataFrame(new DataObject(`object-${i}`)));
        for (const f of sent) await source.push(f);
        const [received, [error]] = await Promise.all([done, errors]);
        await model.whenIdle();
        expect(received).to.have.length(99);
        expect(received.map((f) => f.source!.uid)).to.not.include('object-42');
        expect(new Set(received.map((f) => f.uid)).size).to.equal(99);
        expect(error).to.be.instanceOf(WorkerError);
        expect(error.frameUID).to.equal(sent[42].uid);
        expect(error.message).to.match(/^Worker \d of "validator" Node "validate" failed on frame .*: sensor value out of range$/);
        expect(error.remoteName).to.equal('NodeError');
        expect(error.remoteStack).to.include('RangeError: sensor value out of range');
        await model.destroy();
    });

    it('a worker killed with process.exit is reported and replaced; the frame it held is given to another worker', async () => {
        const worker = new WorkerNode(
            (builder: GraphShapeBuilder) => {
                const { CallbackNode, DataObject: Obj } = require('@openhps/core');
                builder.via(
                    new CallbackNode(async function (this: any, frame: DataFrame) {
                        if (frame.source!.uid !== 'fatal') return;
                        const objects = this.model.findDataService(Obj);
                        if (await objects.findByUID('crashed-once')) return; // the second worker survives it
                        await objects.insert('crashed-once', new Obj('crashed-once'));
                        process.exit(3);
                    }),
                );
            },
            { poolSize: 1, name: 'fragile' },
        );
        const { model, done } = await workerModel(worker, { count: 3 });
        const before = worker.workers[0].threadId;
        const errors = events<WorkerError>(model, 'error');
        const pushes = ['a', 'fatal', 'b'].map((uid) => model.push(new DataFrame(new DataObject(uid))));
        const [[error]] = await Promise.all([errors, ...pushes]);
        const out = await done;
        expect(error).to.be.instanceOf(WorkerError);
        expect(error.exitCode).to.equal(3);
        expect(error.message).to.equal('Worker 0 of "fragile" exited with code 3');
        expect(out.map((f) => f.source!.uid).sort()).to.deep.equal(['a', 'b', 'fatal']);
        expect(worker.restarts).to.equal(1);
        expect(worker.workers[0].state).to.equal('ready');
        expect(worker.workers[0].threadId).to.not.equal(before);
        await model.destroy();
    });

    it('with maxRetries 0 the push of the frame a crashed worker held rejects; later frames are handled by the new worker', async () => {
        const worker = new WorkerNode(
            (builder: GraphShapeBuilder) => {
                const { CallbackNode } = require('@openhps/core');
                builder.via(
                    new CallbackNode((frame: DataFrame) => {
                        if (frame.source!.uid === 'fatal') process.exit(1);
                    }),
                );
            },
            { poolSize: 1, maxRetries: 0, name: 'fragile' },
        );
        const { model, done } = await workerModel(worker, { count: 2 });
        const crash = events<WorkerError>(model, 'error');
        const fatal = new DataFrame(new DataObject('fatal'));
        const rejection = await model.push(fatal).then(
            () => undefined,
            (e) => e,
        );
        expect(rejection).to.be.instanceOf(WorkerError);
        expect(rejection.frameUID).to.equal(fatal.uid);
        expect(rejection.message).to.match(/crashed while holding frame/);
        expect((await crash)[0].exitCode).to.equal(1);
        await model.push(new DataFrame(new DataObject('after-1')));
        await model.push(new DataFrame(new DataObject('after-2')));
        expect((await done).map((f) => f.source!.uid)).to.deep.equal(['after-1', 'after-2']);
        expect(worker.restarts).to.equal(1);
        await model.destroy();
    });

    it('an uncaught exception crashes the worker: reported with its stack, replaced, the frame tried again then rejected', async () => {
        const worker = new WorkerNode(
            (builder: GraphShapeBuilder) => {
                const { CallbackNode } = require('@openhps/core');
                builder.via(
                    new CallbackNode((frame: DataFrame) => {
                        if (frame.source!.uid === 'boom')
                            setImmediate(function driverCallback() {
                                throw new Error('driver thread died');
                            });
                    }),
                );
            },
            { poolSize: 1, name: 'driver' },
        );
        const { model, done } = await workerModel(worker, { count: 1 });
        const crashes = events<WorkerError>(model, 'error', 2);
        const boom = new DataFrame(new DataObject('boom'));
        const rejection = await model.push(boom).then(
            () => undefined,
            (e) => e,
        );
        const [first, second] = await crashes;
        expect(first.message).to.equal('Worker 0 of "driver" crashed: driver thread died');
        expect(first.remoteStack).to.match(/driverCallback/);
        expect(first.exitCode).to.equal(1);
        expect(second.message).to.equal(first.message); // the second worker got the frame too
        expect(rejection).to.be.instanceOf(WorkerError);
        expect(rejection.frameUID).to.equal(boom.uid);
        expect(rejection.message).to.match(/crashed while holding frame .* \(given to a worker 2 times\)/);
        expect(worker.restarts).to.equal(2);
        await model.push(new DataFrame(new DataObject('calm')));
        expect((await done).map((f) => f.source!.uid)).to.deep.equal(['calm']);
        await model.destroy();
    });

    it("a builder function that throws fails build() with the worker's stack", async () => {
        const error = await ModelBuilder.create()
            .from()
            .via(
                new WorkerNode(
                    function buildBrokenGraph() {
                        throw new Error('no such sensor');
                    },
                    { poolSize: 2, name: 'broken' },
                ),
            )
            .to()
            .build()
            .then(
                () => undefined,
                (e) => e,
            );
        expect(error).to.be.instanceOf(GraphValidationError);
        expect(error.message).to.match(/failed to build: Worker \d of "broken" failed to start: no such sensor/);
        expect((error.cause as WorkerError).remoteStack).to.match(/buildBrokenGraph/);
    });

    describe('a bounded queue per worker', () => {
        async function gatedModel(overflow: OverflowPolicy | 'block' | undefined) {
            const gate = new Gate();
            const worker = new WorkerNode(
                (builder: GraphShapeBuilder) => {
                    const { CallbackNode } = require('@openhps/core');
                    builder.via(
                        new CallbackNode(async function (this: any) {
                            await this.model.findService('Gate').wait();
                        }),
                    );
                },
                { poolSize: 1, workerConcurrency: 1, workerQueueSize: 1, workerOverflow: overflow },
            );
            const { model, frames: received } = await workerModel(worker, { services: [gate] });
            const frames = ['f1', 'f2', 'f3'].map((uid) => new DataFrame(new DataObject(uid)));
            return { gate, worker, model, frames, received };
        }

        it('a worker with room takes the oldest frames waiting for a busy one', async () => {
            const gate = new Gate();
            const worker = new WorkerNode(
                (builder: GraphShapeBuilder) => {
                    const { CallbackNode } = require('@openhps/core');
                    builder.via(
                        new CallbackNode(async function (this: any, frame: DataFrame) {
                            if (frame.source!.uid === 'slow') await this.model.findService('Gate').wait();
                        }),
                    );
                },
                { poolSize: 2, workerConcurrency: 1, workerQueueSize: 10 },
            );
            const { model, done, frames: received } = await workerModel(worker, { count: 5, services: [gate] });
            const pushes = ['slow', 'f1', 'f2', 'f3', 'f4', 'f5'].map((uid) => model.push(new DataFrame(new DataObject(uid))));
            await done; // every other frame went through while one worker holds 'slow'
            expect(received.map((f) => f.source!.uid)).to.have.members(['f1', 'f2', 'f3', 'f4', 'f5']);
            expect(worker.workers.map((w) => w.queued)).to.deep.equal([0, 0]);
            gate.open();
            await Promise.all(pushes);
            await model.whenIdle();
            expect(received.map((f) => f.source!.uid)).to.include('slow');
            await model.destroy();
        });

        for (const policy of ['queue', 'block', undefined] as const)
            it(`${policy ?? 'no workerOverflow (queue, the default)'}: the push waits until there is room${policy === 'block' ? ' (the deprecated name of queue)' : ''}`, async () => {
                const { gate, worker, model, frames, received } = await gatedModel(policy);
                const settled: string[] = [];
                const pushes = frames.map((f) => model.push(f).then(() => settled.push(f.source!.uid)));
                await events(gate, 'waiting'); // f1 is in the worker, waiting at the gate
                expect(worker.workers[0]).to.include({ held: 1, queued: 1 }); // f2 waits for the worker, f3 for room
                expect(settled).to.deep.equal([]);
                gate.open();
                await Promise.all(pushes);
                await model.whenIdle();
                expect(settled).to.deep.equal(['f1', 'f2', 'f3']);
                expect(received.map((f) => f.source!.uid)).to.deep.equal(['f1', 'f2', 'f3']);
                await model.destroy();
            });

        it('drop-oldest: the oldest waiting frame is dropped (its push resolves, a drop event names it)', async () => {
            const { gate, worker, model, frames, received } = await gatedModel('drop-oldest');
            const dropped: DataFrame[] = [];
            worker.on('drop', (f: DataFrame) => dropped.push(f));
            const pushes = frames.map((f) => model.push(f));
            await pushes[1]; // f2 was dropped for f3
            expect(dropped.map((f) => f.source!.uid)).to.deep.equal(['f2']);
            expect(dropped[0]).to.equal(frames[1]); // the drop event carries the frame that was pushed
            gate.open();
            await Promise.all(pushes);
            await model.whenIdle();
            expect(received.map((f) => f.source!.uid)).to.deep.equal(['f1', 'f3']);
            await model.destroy();
        });

        it('drop-newest: the incoming frame is dropped (its push resolves, a drop event carries that frame)', async () => {
            const { gate, worker, model, frames, received } = await gatedModel('drop-newest');
            const dropped: DataFrame[] = [];
            worker.on('drop', (f: DataFrame) => dropped.push(f));
            const pushes = frames.map((f) => model.push(f));
            await pushes[2]; // f3 found f2 waiting and the queue full
            expect(dropped).to.have.length(1);
            expect(dropped[0]).to.equal(frames[2]);
            expect(worker.workers[0]).to.include({ held: 1, queued: 1 });
            gate.open();
            await Promise.all(pushes);
            await model.whenIdle();
            expect(received.map((f) => f.source!.uid)).to.deep.equal(['f1', 'f2']);
            await model.destroy();
        });

        it('an unknown workerOverflow fails the build with an InvalidValueError', async () => {
            const error = await gatedModel('drop' as OverflowPolicy).then(
                () => undefined,
                (e) => e,
            );
            expect(error?.cause ?? error).to.be.instanceOf(InvalidValueError);
            expect((error?.cause ?? error).message).to.equal(
                'WorkerNode workerOverflow must be one of queue, drop-oldest, drop-newest, reject (got "drop")',
            );
        });

        it('reject: the push rejects with a BackpressureError', async () => {
            const { gate, worker, model, frames, received } = await gatedModel('reject');
            const pushes = frames.map((f) =>
                model.push(f).then(
                    () => 'ok',
                    (e) => e,
                ),
            );
            const third = await pushes[2];
            // through the model's inlet it arrives wrapped, as any node's error does; pushed directly it is the BackpressureError
            expect(third.cause).to.be.instanceOf(BackpressureError);
            const direct = await worker.push(new DataFrame(new DataObject('f4'))).then(
                () => 'ok',
                (e) => e,
            );
            expect(direct).to.be.instanceOf(BackpressureError);
            expect(direct.message).to.match(/is full/);
            gate.open();
            expect(await Promise.all(pushes.slice(0, 2))).to.deep.equal(['ok', 'ok']);
            await model.whenIdle();
            expect(received.map((f) => f.source!.uid)).to.deep.equal(['f1', 'f2']);
            await model.destroy();
        });
    });

    it('frames of a model with a data service in the worker stay in the worker (its own services win)', async () => {
        const { model, done } = await workerModel(
            new WorkerNode(
                (builder: GraphShapeBuilder, modelBuilder: ModelBuilder) => {
                    const { CallbackNode, DataObjectService, DataObject: Obj } = require('@openhps/core');
                    modelBuilder.addService(new DataObjectService());
                    builder.via(
                        new CallbackNode(async function (this: any, frame: DataFrame) {
                            await this.model.findDataService(Obj).insert('local', new Obj('local'));
                            frame.source!.displayName = String(await this.model.findDataService(Obj).count());
                        }),
                    );
                },
                { poolSize: 1 },
            ),
            { count: 1 },
        );
        await model.push(new DataFrame(new DataObject('a')));
        const [out] = await done;
        expect(Number(out.source!.displayName)).to.be.greaterThan(0);
        expect(await model.findDataService<DataService<string, DataObject>>(DataObject)!.findByUID('local')).to.equal(undefined);
        await model.destroy();
    });
});

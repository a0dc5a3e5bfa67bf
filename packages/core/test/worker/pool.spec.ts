import { expect } from 'chai';
import {
    DataFrame,
    DataFrameService,
    DataObject,
    DataObjectService,
    DataSerializer,
    DataService,
    KeyValueDataService,
    MemoryDataService,
    Model,
    ModelBuilder,
    SerializableObject,
    Service,
    ServiceCallForbiddenError,
    TimeService,
    TimeUnit,
    TrajectoryService,
    VirtualTimeService,
    WorkerError,
} from '../../src';
import { WorkerServiceHost } from '../../src/worker/WorkerServiceHost';
import { WorkerInvocations } from '../../src/worker/WorkerInvocations';
import { WorkerPool, WorkerPoolOwner, WorkerPoolSettings } from '../../src/worker/WorkerPool';
import { WorkerHandle } from '../../src/worker/WorkerHandle';
import { encode } from '../../src/worker/protocol';
import { FakeThread } from './fakeThread';

// The main-thread side of a WorkerNode's pool (WorkerPool, with its WorkerServiceHost) against
// fake worker threads: each records the batches the pool posts to it, and the test sends it the
// messages a worker's runner (WorkerRunnerCore) sends. The owner is a fake WorkerNode around a
// real model on a virtual clock. Everything runs on promises and the microtask queue: `turn()`
// waits for one macrotask, so that every promise chained so far has settled.

/** A WorkerNode as the pool sees it: it records what the pool gives it. */
function fakeOwner(model: Model<any, any> | undefined, hasOutlets = true) {
    return {
        uid: 'node-1',
        name: 'pool',
        model,
        _hasOutlets: hasOutlets,
        emitted: [] as unknown[][],
        upstream: [] as Array<[string, any]>,
        outputs: [] as Array<DataFrame | DataFrame[]>,
        pulls: 0,
        emit(event: string, ...args: unknown[]): boolean {
            this.emitted.push([event, ...args]);
            return true;
        },
        emitUpstream(event: string, payload: unknown): void {
            this.upstream.push([event, payload]);
        },
        _output(frames: DataFrame | DataFrame[]): void {
            this.outputs.push(frames);
        },
        _pullInlets(): void {
            this.pulls++;
        },
    };
}
type Owner = ReturnType<typeof fakeOwner>;

const INIT: WorkerPoolSettings['init'] = {
    runner: '/runner.js',
    kind: 'function',
    source: '() => builder',
    filename: '/caller.ts',
    args: { a: 1 },
    batchTime: 5,
    methods: [{ name: 'scale', source: '(x) => x' }],
};

/** One macrotask turn: every promise chained so far has settled. */
function turn(): Promise<void> {
    return new Promise((resolve) => setImmediate(resolve));
}

/** A promise's outcome so far (read after `turn()`). */
function watch(promise: Promise<unknown>): { state: string; value?: any } {
    const seen: { state: string; value?: any } = { state: 'pending' };
    promise.then(
        (value) => Object.assign(seen, { state: 'resolved', value }),
        (value) => Object.assign(seen, { state: 'rejected', value }),
    );
    return seen;
}

/** The error a promise rejects with (fails if it resolves). */
async function rejection(promise: Promise<unknown>): Promise<any> {
    return promise.then(
        () => expect.fail('resolved'),
        (e) => e,
    );
}

interface Setup {
    model: Model<any, any>;
    owner: Owner;
    pool: WorkerPool;
    threads: FakeThread[];
    /** The thread of a slot now. */
    thread(index: number): FakeThread;
    time: VirtualTimeService;
}

const models: Model<any, any>[] = [];

/** A model on a virtual clock (at 1000 ms), its fake WorkerNode and a pool that is not started. */
async function setup(settings: Partial<WorkerPoolSettings> = {}, options: { hasOutlets?: boolean; services?: any[] } = {}): Promise<Setup> {
    const time = new VirtualTimeService({ start: 1000 });
    const builder = ModelBuilder.create().addService(time);
    for (const s of options.services ?? []) builder.addService(s);
    const model = await builder.from().to().build();
    models.push(model);
    const owner = fakeOwner(model, options.hasOutlets ?? true);
    const threads: FakeThread[] = [];
    const pool = new WorkerPool(owner as WorkerPoolOwner, {
        poolSize: 2,
        concurrency: 8,
        queueSize: 100,
        overflow: 'queue',
        maxRetries: 1,
        maxRestarts: 3,
        proxyServices: true,
        startupTimeout: 60000,
        init: INIT,
        createThread: (init) => {
            const t = new FakeThread({ init, answerDestroy: true });
            threads.push(t);
            return t;
        },
        ...settings,
    });
    return { model, owner, pool, threads, thread: (i) => pool.handles[i].thread as FakeThread, time };
}

/** A started pool: every worker reported ready. */
async function started(
    settings: Partial<WorkerPoolSettings> = {},
    options: { hasOutlets?: boolean; services?: any[] } = {},
): Promise<Setup> {
    const s = await setup(settings, options);
    const start = s.pool.start();
    for (const t of s.threads) t.ready();
    await start;
    return s;
}

function frame(uid: string): DataFrame {
    const f = new DataFrame(new DataObject(`object-${uid}`));
    f.uid = uid;
    return f;
}

afterEach(async () => {
    for (const m of models.splice(0)) await m.destroy().catch(() => undefined);
});

describe('WorkerPool: starting the workers', () => {
    it('starts every slot with its init data (services, time, reference space, outputs, name, index), and resolves when all are ready', async () => {
        const s = await setup({ poolSize: 3, proxyServices: false });
        const start = watch(s.pool.start());
        expect(s.threads.length).to.equal(3);
        expect(s.pool.handles.map((h) => [h.index, h.state, h.threadId])).to.deep.equal([
            [0, 'starting', s.threads[0].threadId],
            [1, 'starting', s.threads[1].threadId],
            [2, 'starting', s.threads[2].threadId],
        ]);
        const services = s.threads[0].init!.services;
        expect(services.map((d) => d.base).sort()).to.deep.equal(['DataObjectService', 'DataService', 'NodeDataService']);
        for (const [i, t] of s.threads.entries()) {
            expect(t.init).to.deep.equal({
                ...INIT,
                services,
                proxyServices: false,
                time: { unit: TimeUnit.MILLISECOND.name, virtual: true, now: 1000 },
                referenceSpace: DataSerializer.serialize(s.model.referenceSpace),
                forwardOutputs: true,
                name: 'pool',
                index: i,
            });
        }
        s.threads[0].ready();
        s.threads[2].ready(true);
        await turn();
        expect(start.state).to.equal('pending'); // slot 1 is not ready yet
        expect(s.pool.hasSources).to.equal(true); // slot 2's graph has sources
        s.threads[1].ready();
        await turn();
        expect(start.state).to.equal('resolved');
        expect(s.pool.handles.map((h) => h.state)).to.deep.equal(['ready', 'ready', 'ready']);
        expect(s.owner.upstream).to.deep.equal([]);
    });

    it('has no sources before it is started (no slots)', async () => {
        const s = await setup();
        expect([s.pool.hasSources, s.pool.handles.length]).to.deep.equal([false, 0]);
    });

    it('a real-time clock and a node without outlets: virtual false, the real time, forwardOutputs false; no sources', async () => {
        const model = await ModelBuilder.create().from().to().build();
        models.push(model);
        const threads: FakeThread[] = [];
        const owner = fakeOwner(model, false);
        const pool = new WorkerPool(owner as WorkerPoolOwner, {
            poolSize: 1,
            concurrency: 1,
            queueSize: 1,
            overflow: 'queue',
            maxRetries: 0,
            maxRestarts: 0,
            proxyServices: true,
            startupTimeout: 60000,
            init: INIT,
            createThread: (init) => {
                threads.push(new FakeThread({ init, answerDestroy: true }));
                return threads[threads.length - 1];
            },
        });
        const before = Date.now();
        const start = pool.start();
        const { time, forwardOutputs, proxyServices } = threads[0].init!;
        expect(model.timeService).to.be.instanceOf(TimeService);
        expect([time.unit, time.virtual, forwardOutputs, proxyServices]).to.deep.equal([TimeUnit.MILLISECOND.name, false, false, true]);
        expect(time.now).to.be.within(before, Date.now());
        threads[0].ready();
        await start;
        expect(pool.hasSources).to.equal(false);
    });

    it('a worker that fails to start (init-error) stops the others and rejects with a WorkerError naming it', async () => {
        const s = await setup({ poolSize: 3 });
        const start = s.pool.start();
        s.threads[0].ready();
        s.threads[2].ready();
        s.threads[1].send({ t: 'init-error', error: { name: 'TypeError', message: 'bad graph', stack: 'TypeError: bad graph\n  at g' } });
        expect(s.threads[1].terminated).to.equal(1); // terminated at once
        const error = await rejection(start);
        expect(error).to.be.instanceOf(WorkerError);
        expect(error.message).to.equal('Worker 1 of "pool" failed to start: bad graph');
        expect([error.nodeUID, error.workerIndex, error.threadId, error.remoteName]).to.deep.equal([
            'node-1',
            1,
            s.threads[1].threadId,
            'TypeError',
        ]);
        // the others were asked to destroy their models, then terminated; the failed one is terminated again
        for (const t of s.threads) expect(t.of('destroy')).to.deep.equal([{ t: 'destroy' }]);
        expect(s.threads.map((t) => t.terminated)).to.deep.equal([1, 2, 1]);
        expect(s.pool.handles.map((h) => h.state)).to.deep.equal(['stopped', 'stopped', 'stopped']);
        // its exit (after the terminate) changes nothing
        s.threads[1].emit('exit', 1);
        expect(s.owner.upstream).to.deep.equal([]);
        expect(s.threads.length).to.equal(3);
    });

    it('a thread that cannot be created, or exits before it is ready (with or without an error first), fails the start', async () => {
        const s = await setup({ poolSize: 1 });
        s.pool['settings'].createThread = () => {
            throw new Error('no threads left');
        };
        expect((await rejection(s.pool.start())).message).to.equal('Worker 0 of "pool" failed to start: no threads left');

        const t = await setup({ poolSize: 2 });
        const start = t.pool.start();
        t.threads[1].ready();
        t.threads[0].emit('exit', 3);
        const error = await rejection(start);
        expect(error.message).to.equal('Worker 0 of "pool" failed to start: exited with code 3 before it was ready');
        expect(t.owner.upstream).to.deep.equal([]);

        const u = await setup({ poolSize: 1 });
        const again = u.pool.start();
        u.threads[0].emit('error', new RangeError('out of memory'));
        u.threads[0].emit('exit', 1);
        const cause = await rejection(again);
        expect(cause.message).to.equal('Worker 0 of "pool" failed to start: out of memory');
        expect(cause.remoteName).to.equal('RangeError');
    });

    it('a worker that exits while the others still start is not restarted (the pool is not started yet)', async () => {
        const s = await setup({ poolSize: 2 });
        const start = s.pool.start();
        s.threads[0].ready();
        await turn();
        s.threads[0].emit('exit', 1);
        s.threads[1].ready();
        await start;
        expect(s.threads.length).to.equal(2);
        expect([s.pool.restarts, s.owner.upstream.length]).to.deep.equal([0, 0]);
    });
});

describe('WorkerPool: pushes and pulls', () => {
    it('a push goes to the least busy worker as a serialised frame with its options, with the main thread time, and resolves on its ack', async () => {
        const s = await started();
        s.time.setTime(2500);
        const a = frame('a');
        const first = watch(s.pool.push(a, { x: 1 }));
        const second = watch(s.pool.push([frame('b'), frame('c')]));
        const pull = watch(s.pool.pull({ y: 'z' }));
        await turn();
        expect(s.thread(0).batches).to.deep.equal([
            { s: 1, time: 2500, m: [{ t: 'push', id: 1, frames: DataSerializer.serialize(a), options: { x: 1 } }] },
            { s: 2, time: 2500, m: [{ t: 'pull', id: 3, options: { y: 'z' } }] },
        ]);
        expect(
            s
                .thread(1)
                .of('push')
                .map((m) => [m.id, (m.frames as any[]).map((f) => f.uid)]),
        ).to.deep.equal([[2, ['b', 'c']]]);
        expect([first.state, second.state, pull.state]).to.deep.equal(['pending', 'pending', 'pending']);
        s.thread(0).send({ t: 'ack', id: 3 }, { t: 'ack', id: 1 });
        s.thread(1).send({ t: 'ack', id: 2 });
        await turn();
        expect([first.state, second.state, pull.state]).to.deep.equal(['resolved', 'resolved', 'resolved']);
        // the frames the workers accepted are reported if they crash before they are idle
        expect([Array.from(s.pool.handles[0].accepted), Array.from(s.pool.handles[1].accepted)]).to.deep.equal([['a'], ['b', 'c']]);
        const d = s.pool.push(frame('d')); // slot 1: both hold nothing, slot 1 comes first in the round
        await turn();
        s.thread(1).send({ t: 'ack', id: 4 });
        await d;
        expect(Array.from(s.pool.handles[1].accepted)).to.deep.equal(['b', 'c', 'd']);
        // an ack of nothing held (a late one) is ignored
        s.thread(0).send({ t: 'ack', id: 1, error: { name: 'Error', message: 'late' } });
        expect(s.owner.upstream).to.deep.equal([]);
    });

    it("an ack with an error rejects with the worker's error, deserialised and naming the worker and the frame", async () => {
        const s = await started();
        const push = s.pool.push(frame('f1'));
        await turn();
        s.thread(0).send({
            t: 'ack',
            id: 1,
            error: { name: 'RangeError', message: 'too far', stack: 'RangeError: too far\n  at n', nodeUID: 'n-w' },
        });
        const error = await rejection(push);
        expect(error).to.be.instanceOf(WorkerError);
        expect([error.message, error.frameUID, error.nodeUID, error.remoteNodeUID, error.remoteName, error.threadId]).to.deep.equal([
            'Worker 0 of "pool" too far',
            'f1',
            'node-1',
            'n-w',
            'RangeError',
            s.thread(0).threadId,
        ]);
        expect(s.pool.handles[0].accepted.size).to.equal(0);
    });

    it('a worker at its concurrency gets the next job after an ack; the accepted frames are bounded at 10000', async () => {
        const s = await started({ poolSize: 1, concurrency: 1 });
        const h = s.pool.handles[0];
        for (let i = 0; i < 10000; i++) h.accepted.add(`old-${i}`);
        const first = watch(s.pool.push(frame('p1')));
        const second = watch(s.pool.push(frame('p2')));
        await turn();
        expect(s.thread(0).ids('push')).to.deep.equal([1]);
        s.thread(0).send({ t: 'ack', id: 1 });
        await turn();
        expect(first.state).to.equal('resolved');
        expect(second.state).to.equal('pending');
        expect(s.thread(0).ids('push')).to.deep.equal([1, 2]);
        expect(h.accepted.size).to.equal(10000);
        expect([h.accepted.has('old-0'), h.accepted.has('old-1'), h.accepted.has('p1')]).to.deep.equal([false, true, true]);
    });

    it('a busy worker counts as work of the model until it reports idle after the last batch', async () => {
        const s = await started();
        expect(s.model.pendingCount()).to.equal(0);
        const p0 = s.pool.push(frame('a'));
        s.pool.push(frame('b')).catch(() => undefined);
        await turn();
        expect(s.model.pendingCount()).to.equal(2); // both workers are busy
        s.thread(0).send({ t: 'ack', id: 1 }, { t: 'idle', s: 1 });
        await p0;
        expect(s.model.pendingCount()).to.equal(1);
        expect(s.pool.handles.map((h) => h.busy)).to.deep.equal([false, true]);
        s.thread(1).send({ t: 'idle', s: 0 }); // idle after an earlier batch: still busy
        expect(s.model.pendingCount()).to.equal(1);
        s.thread(1).send({ t: 'idle', s: 1 });
        expect(s.model.pendingCount()).to.equal(0);
    });

    it('onBusy holds the model once per worker, and nothing without a model', async () => {
        const s = await started();
        const h = s.pool.handles[0];
        s.pool.onBusy(h, true);
        s.pool.onBusy(h, true);
        expect(s.model.pendingCount()).to.equal(1);
        s.pool.onBusy(h, false);
        expect(s.model.pendingCount()).to.equal(0);
        s.pool.onBusy(h, false);
        expect(s.model.pendingCount()).to.equal(0);
        s.owner.model = undefined;
        s.pool.onBusy(h, true);
        s.owner.model = s.model;
        s.pool.onBusy(h, false);
        expect(s.model.pendingCount()).to.equal(0);
    });
});

describe('WorkerPool: messages from a worker', () => {
    it('out frames go to the owner (and are no longer reported as accepted); a frame that cannot be read is an error', async () => {
        const s = await started();
        const h = s.pool.handles[0];
        const [a, b, c] = [frame('a'), frame('b'), frame('c')];
        for (const uid of ['a', 'b', 'c', 'd']) h.accepted.add(uid);
        s.thread(0).send({ t: 'out', frames: DataSerializer.serialize(a) }, { t: 'out', frames: DataSerializer.serialize([b, c]) });
        expect(s.owner.outputs.length).to.equal(2);
        expect((s.owner.outputs[0] as DataFrame).uid).to.equal('a');
        expect((s.owner.outputs[0] as DataFrame).source!.uid).to.equal('object-a');
        expect((s.owner.outputs[1] as DataFrame[]).map((f) => f.uid)).to.deep.equal(['b', 'c']);
        expect(Array.from(h.accepted)).to.deep.equal(['d']);
        s.thread(0).send({ t: 'out', frames: { __type: 'NoSuchType' } as any });
        expect(s.owner.outputs.length).to.equal(2);
        expect(s.owner.upstream.length).to.equal(1);
        const [event, error] = s.owner.upstream[0];
        expect(event).to.equal('error');
        expect(error).to.be.instanceOf(WorkerError);
        expect(error.message).to.match(/^Worker 0 of "pool" sent a frame that cannot be read: .*NoSuchType/);
    });

    it('events go upstream (an error as a WorkerError naming the worker), pulls to the inlets, logs to the model logger', async () => {
        const s = await started();
        const logs: unknown[][] = [];
        s.model.logger = (level, message) => logs.push([level, message]);
        s.thread(1).send(
            { t: 'event', name: 'completed', payload: encode({ frameUID: 'x' }) },
            { t: 'event', name: 'error', payload: encode(new TypeError('boom')) },
            { t: 'pull' },
            { t: 'log', level: 'warn', message: 'careful' },
            { t: 'pull' },
        );
        expect(s.owner.upstream[0]).to.deep.equal(['completed', { frameUID: 'x' }]);
        const error = s.owner.upstream[1][1];
        expect(s.owner.upstream[1][0]).to.equal('error');
        expect(error).to.be.instanceOf(WorkerError);
        expect([error.message, error.workerIndex, error.remoteName]).to.deep.equal(['Worker 1 of "pool" boom', 1, 'TypeError']);
        expect(s.owner.pulls).to.equal(2);
        expect(logs).to.deep.equal([['warn', '[pool#1] careful']]);
    });

    it('ret messages go to invokeMethod (none there: ignored)', async () => {
        const s = await started();
        s.thread(0).send({ t: 'ret', id: 1, ok: true });
        const seen: unknown[][] = [];
        s.pool.invocations = { onReturn: (h, m) => seen.push([h.index, m]), fail: () => undefined };
        s.thread(1).send({ t: 'ret', id: 2, ok: true, value: encode(4) });
        expect(seen).to.deep.equal([[1, { t: 'ret', id: 2, ok: true, value: encode(4) }]]);
    });
});

describe('WorkerPool: a worker that exits', () => {
    it('a crash is reported with the frames it accepted, its jobs go to another worker, and a new thread starts in its slot', async () => {
        const s = await started({ poolSize: 2 });
        const failed: unknown[] = [];
        s.pool.invocations = { onReturn: () => undefined, fail: (h, why) => failed.push([h?.index, why]) };
        const a = watch(s.pool.push(frame('a')));
        const b = watch(s.pool.push(frame('b')));
        const c = watch(s.pool.push(frame('c'))); // slot 0 again (both hold one)
        await turn();
        const old = s.thread(0);
        old.send({ t: 'ack', id: 1 }, { t: 'timer', id: 7, delay: 50 });
        await turn();
        expect(a.state).to.equal('resolved');
        expect(s.model.pendingCount()).to.equal(2);
        old.emit('exit', 9);
        // the crash
        expect(s.owner.upstream.length).to.equal(1);
        expect(s.owner.upstream[0][0]).to.equal('error');
        const error = s.owner.upstream[0][1];
        expect(error).to.be.instanceOf(WorkerError);
        expect([error.message, error.nodeUID, error.workerIndex, error.threadId, error.exitCode, error.frameUIDs]).to.deep.equal([
            'Worker 0 of "pool" exited with code 9',
            'node-1',
            0,
            old.threadId,
            9,
            ['a'],
        ]);
        expect(s.pool.restarts).to.equal(1);
        expect(s.pool.handles[0].state).to.equal('restarting');
        expect(s.pool.handles[0].accepted.size).to.equal(0);
        expect(failed).to.deep.equal([[0, 'crashed']]);
        // the timer was released and the worker is no longer busy; its job c went to slot 1, the ready one
        expect(s.time.pendingTimers).to.equal(0);
        expect(s.model.pendingCount()).to.equal(1);
        await turn();
        expect(s.thread(1).ids('push')).to.deep.equal([2, 3]);
        // a new thread in slot 0, started with slot 0's init data
        expect(s.threads.length).to.equal(3);
        expect(s.threads[2].init!.index).to.equal(0);
        expect(s.pool.handles[0].thread).to.equal(s.threads[2]);
        s.threads[2].ready();
        await turn();
        expect(s.pool.handles[0].state).to.equal('ready');
        // what the old thread still says is ignored
        old.send({ t: 'ack', id: 3 });
        old.emit('exit', 1);
        await turn();
        expect([b.state, c.state]).to.deep.equal(['pending', 'pending']);
        expect(s.pool.restarts).to.equal(1);
        s.thread(1).send({ t: 'ack', id: 2 }, { t: 'ack', id: 3 });
        await turn();
        expect([b.state, c.state]).to.deep.equal(['resolved', 'resolved']);
    });

    it('with one worker, its jobs wait in order for the new thread; an uncaught error is the cause of the crash', async () => {
        const s = await started({ poolSize: 1 });
        const jobs = [watch(s.pool.push(frame('a'))), watch(s.pool.pull()), watch(s.pool.push(frame('c')))];
        await turn();
        const old = s.thread(0);
        old.emit('error', new SyntaxError('unexpected token'));
        old.emit('exit', 1);
        const error = s.owner.upstream[0][1];
        expect(error.message).to.equal('Worker 0 of "pool" crashed: unexpected token');
        expect([error.remoteName, error.exitCode, error.workerIndex]).to.deep.equal(['SyntaxError', 1, 0]);
        expect(s.pool.handles[0].queue.length).to.equal(3);
        s.threads[1].ready();
        await turn();
        expect(s.threads[1].messages.map((m) => [m.t, (m as any).id])).to.deep.equal([
            ['push', 1],
            ['pull', 2],
            ['push', 3],
        ]);
        // a second crash, before any ack: given to a worker twice, more than maxRetries (1)
        s.threads[1].emit('exit', 2);
        await turn();
        expect(jobs.map((j) => j.state)).to.deep.equal(['rejected', 'rejected', 'rejected']);
        const [a, pull, c] = jobs.map((j) => j.value);
        expect(a).to.be.instanceOf(WorkerError);
        expect([a.message, a.nodeUID, a.frameUID]).to.deep.equal([
            'Worker 0 of "pool" crashed while holding frame a (given to a worker 2 times)',
            'node-1',
            'a',
        ]);
        expect(pull.message).to.equal('Worker 0 of "pool" crashed while holding a pull (given to a worker 2 times)');
        expect(c.frameUID).to.equal('c');
        expect(s.pool.restarts).to.equal(2);
        expect(s.owner.upstream[1][1].message).to.equal('Worker 0 of "pool" exited with code 2');
    });

    it('maxRetries 0: a crash rejects what the worker held at once (given to a worker 1 time)', async () => {
        const s = await started({ poolSize: 2, maxRetries: 0 });
        const a = watch(s.pool.push(frame('a')));
        await turn();
        s.thread(0).emit('exit', 1);
        await turn();
        expect(a.state).to.equal('rejected');
        expect(a.value.message).to.equal('Worker 0 of "pool" crashed while holding frame a (given to a worker 1 time)');
        expect(s.thread(1).messages).to.deep.equal([]);
    });

    it('a push of several frames that is given up names how many frames it held (not "a pull")', async () => {
        const s = await started({ poolSize: 1, maxRetries: 0 });
        const several = watch(s.pool.push([frame('a'), frame('b')]));
        await turn();
        s.thread(0).emit('exit', 1);
        await turn();
        expect(several.state).to.equal('rejected');
        expect(several.value).to.be.instanceOf(WorkerError);
        expect([several.value.message, several.value.frameUID]).to.deep.equal([
            'Worker 0 of "pool" crashed while holding 2 frames (given to a worker 1 time)',
            undefined,
        ]);
    });

    it('restarts: a failed start is retried up to maxRestarts in a row (a ready worker starts counting again), then the slot is dead', async () => {
        const s = await started({ poolSize: 1, maxRestarts: 1 });
        const errors = () => s.owner.upstream.map(([event, e]) => `${event}: ${e.message}`);
        s.thread(0).emit('exit', 1); // crash, restart 1
        s.threads[1].send({ t: 'init-error', error: { name: 'Error', message: 'no graph' } });
        s.threads[1].emit('exit', 1); // after its init-error: nothing more
        await turn();
        expect(errors()).to.deep.equal([
            'error: Worker 0 of "pool" exited with code 1',
            'error: Worker 0 of "pool" failed to start: no graph',
        ]);
        expect(s.pool.handles[0].failures).to.equal(1);
        expect(s.pool.handles[0].state).to.equal('restarting');
        expect(s.threads.length).to.equal(3); // started again
        s.threads[2].ready();
        await turn();
        expect([s.pool.handles[0].state, s.pool.handles[0].failures]).to.deep.equal(['ready', 0]);
        expect(s.pool.restarts).to.equal(1);
        // crash again: one failed start is allowed again
        s.threads[2].emit('exit', 1);
        s.threads[3].send({ t: 'init-error', error: { name: 'Error', message: 'no graph' } });
        await turn();
        expect(s.threads.length).to.equal(5);
        const held = watch(s.pool.push(frame('q')));
        await turn();
        expect(s.pool.handles[0].queue.length).to.equal(1); // waits for the restarting slot
        s.threads[4].send({ t: 'init-error', error: { name: 'Error', message: 'still no graph' } });
        await turn();
        expect(s.pool.handles[0].state).to.equal('dead');
        expect(s.threads.length).to.equal(5);
        expect(s.pool.restarts).to.equal(2);
        expect(errors().slice(-1)).to.deep.equal(['error: Worker 0 of "pool" failed to start: still no graph']);
        // what waited for it is given to the others: there are none
        expect(held.state).to.equal('rejected');
        expect(held.value.message).to.equal('No worker of "pool" is running');
        expect(s.pool.handles[0].queue.length).to.equal(0);
    });

    it('a dead slot gives what waits for it to a worker that runs', async () => {
        const s = await started({ poolSize: 2, maxRestarts: 0, concurrency: 1, maxRetries: 5 });
        s.thread(1).emit('exit', 1); // slot 1 restarts (thread 2)
        const a = watch(s.pool.push(frame('a'))); // slot 0, the only ready one
        const b = watch(s.pool.push(frame('b'))); // queued for slot 0 (concurrency 1)
        await turn();
        s.thread(0).emit('exit', 1); // slot 0 restarts (thread 3); no worker is ready: a waits for slot 1
        expect(s.pool.handles.map((h) => h.queue.length)).to.deep.equal([1, 1]);
        s.threads[2].ready(); // slot 1 takes a
        await turn();
        expect(s.threads[2].ids('push')).to.deep.equal([1]);
        const c = watch(s.pool.push(frame('c'))); // queued for slot 1, the ready one
        s.threads[3].send({ t: 'init-error', error: { name: 'Error', message: 'no' } });
        await turn();
        expect(s.pool.handles[0].state).to.equal('dead');
        // b, which waited longer, goes first in slot 1's queue
        expect(s.pool.handles.map((h) => h.queue.length)).to.deep.equal([0, 2]);
        expect([b.state, c.state]).to.deep.equal(['pending', 'pending']);
        s.threads[2].send({ t: 'ack', id: 1 });
        await turn();
        expect(a.state).to.equal('resolved');
        expect(s.threads[2].ids('push')).to.deep.equal([1, 2]);
        s.threads[2].send({ t: 'ack', id: 2 });
        await turn();
        expect(s.threads[2].ids('push')).to.deep.equal([1, 2, 3]);
        s.threads[2].send({ t: 'ack', id: 3 });
        await turn();
        expect([b.state, c.state]).to.deep.equal(['resolved', 'resolved']);
    });
});

describe('WorkerPool: stop', () => {
    it('destroys every worker, resolves what is held or waits (the queues and the waiting line), and lets later jobs go', async () => {
        const s = await started({ poolSize: 2, concurrency: 1, queueSize: 1 });
        const failed: unknown[] = [];
        s.pool.invocations = { onReturn: () => undefined, fail: (h, why) => failed.push([h?.index, why]) };
        const jobs = [1, 2, 3, 4, 5].map((i) => watch(s.pool.push(frame(`f${i}`)))); // 2 held, 2 queued, 1 waiting
        s.thread(0).send({ t: 'sub', service: s.model.timeService.uid, event: 'tick' }, { t: 'timer', id: 1, delay: 10 });
        await turn();
        expect(s.pool.handles.map((h) => [h.inFlight.size, h.queue.length])).to.deep.equal([
            [1, 1],
            [1, 1],
        ]);
        const [t0, t1] = [s.thread(0), s.thread(1)];
        const stop = watch(s.pool.stop());
        await turn();
        expect(stop.state).to.equal('resolved');
        expect(jobs.map((j) => j.state)).to.deep.equal(['resolved', 'resolved', 'resolved', 'resolved', 'resolved']);
        for (const t of [t0, t1]) {
            expect(t.of('destroy')).to.deep.equal([{ t: 'destroy' }]);
            expect(t.terminated).to.equal(1);
        }
        expect(s.pool.handles.map((h) => [h.state, h.inFlight.size, h.queue.length, h.thread])).to.deep.equal([
            ['stopped', 0, 0, undefined],
            ['stopped', 0, 0, undefined],
        ]);
        expect(failed).to.deep.equal([[undefined, 'was stopped']]);
        expect(s.time.pendingTimers).to.equal(0);
        expect(s.model.timeService.listenerCount('tick')).to.equal(0);
        expect(s.model.pendingCount()).to.equal(0);
        // later jobs are let go; late messages of the stopped threads are ignored
        const late = watch(s.pool.push(frame('late')));
        t0.send({ t: 'ack', id: 1, error: { name: 'Error', message: 'late' } }, { t: 'out', frames: DataSerializer.serialize(frame('o')) });
        t0.emit('exit', 1);
        await turn();
        expect(late.state).to.equal('resolved');
        expect([s.owner.upstream, s.owner.outputs, s.threads.length]).to.deep.equal([[], [], 2]);
    });

    it('a thread that exits (instead of answering destroy) ends its stop, and is not restarted', async () => {
        const s = await started({ poolSize: 1 });
        const t = s.thread(0);
        t.answerDestroy = false;
        const stop = watch(s.pool.stop());
        await turn();
        expect(stop.state).to.equal('pending');
        t.emit('exit', 0);
        await turn();
        expect(stop.state).to.equal('resolved');
        expect([s.owner.upstream, s.pool.restarts, s.threads.length, t.terminated]).to.deep.equal([[], 0, 1, 1]);
    });

    it('a slot restarting when the pool stops: its new thread is destroyed, and its failing or crashing start is not reported', async () => {
        const s = await started({ poolSize: 2 });
        s.thread(0).emit('exit', 1);
        expect(s.owner.upstream.length).to.equal(1);
        const fresh = s.threads[2];
        fresh.answerDestroy = false;
        const stop = watch(s.pool.stop());
        await turn();
        expect(fresh.of('destroy')).to.deep.equal([{ t: 'destroy' }]);
        fresh.send({ t: 'init-error', error: { name: 'Error', message: 'too late' } });
        await turn();
        expect(s.owner.upstream.length).to.equal(1);
        fresh.emit('exit', 1);
        await turn();
        expect(stop.state).to.equal('resolved');
        expect([s.owner.upstream.length, s.pool.restarts, s.threads.length]).to.deep.equal([1, 1, 3]);
    });

    it('a new thread that becomes ready while the pool stops, then exits, is not taken for a crash', async () => {
        const s = await started({ poolSize: 1 });
        s.thread(0).emit('exit', 1);
        const fresh = s.threads[1];
        fresh.answerDestroy = false;
        const stop = watch(s.pool.stop());
        fresh.ready();
        await turn();
        fresh.emit('exit', 1);
        await turn();
        expect(stop.state).to.equal('resolved');
        expect([s.owner.upstream.length, s.pool.restarts, s.threads.length]).to.deep.equal([1, 1, 2]);
        // the slot is stopped: invokeMethod finds no worker (it does not wait for ever on a slot without a thread)
        expect(s.pool.handles[0].state).to.equal('stopped');
        const call = await rejection(new WorkerInvocations(s.pool, s.owner).invoke('scale', []));
        expect(call.message).to.equal('No worker of "pool" is running');
    });
});

/** A main-thread service that is not a DataService: workers may call its public methods. */
class Greeter extends Service {
    public pending: Array<(v: string) => void> = [];
    public greet(name: string): string {
        return `hello ${name}`;
    }
    public fail(): never {
        throw new RangeError('no greeting');
    }
    /** Resolves when the test says so. */
    public later(): Promise<string> {
        return new Promise((resolve) => this.pending.push(resolve));
    }
    /** Not a DataService's insert: its result is sent back. */
    public insert(value: number): number {
        return value * 2;
    }
    public _hidden(): string {
        return 'private';
    }
}

@SerializableObject({ name: 'PoolSpecStoredName' })
class Stored {}
class Plain {}

describe('WorkerServiceHost: the main-thread services of the workers', () => {
    it("describes the model's services: data services by their core class and stored type, others with their public methods", async () => {
        const greeter = new Greeter();
        const settings = new KeyValueDataService('settings');
        const trajectories = new TrajectoryService();
        const frames = new DataFrameService();
        const stored = new DataService(new MemoryDataService(Stored as any));
        const plain = new DataService(new MemoryDataService(Plain as any));
        const objects = new DataObjectService();
        const driver = new MemoryDataService(DataObject); // a driver added as a service is not described
        const model = await ModelBuilder.create()
            .addService(greeter, settings, trajectories, frames, stored, plain, objects, driver)
            .from()
            .to()
            .build();
        models.push(model);
        const described = new WorkerServiceHost(() => model).describe();
        const own = (uid: string) => described.find((d) => d.uid === uid);
        expect(own(greeter.uid)).to.deep.equal({
            uid: greeter.uid,
            name: 'Greeter',
            kind: 'service',
            methods: ['greet', 'fail', 'later', 'insert'],
        });
        const data = (s: Service, base: string, dataType: string) => ({ uid: s.uid, name: s.name, kind: 'data', base, dataType });
        expect(own('settings')).to.deep.equal(data(settings, 'KeyValueDataService', 'Object'));
        expect(own(trajectories.uid)).to.deep.equal(data(trajectories, 'TrajectoryService', 'TrajectoryEntry'));
        expect(own(frames.uid)).to.deep.equal(data(frames, 'DataFrameService', 'DataFrame'));
        expect(own(stored.uid)).to.deep.equal(data(stored, 'DataService', 'PoolSpecStoredName'));
        expect(own(plain.uid)).to.deep.equal(data(plain, 'DataService', 'Plain'));
        expect(own(objects.uid)).to.deep.equal(data(objects, 'DataObjectService', 'DataObject'));
        // the defaults the builder added: a NodeDataService and the reference spaces' DataService; never the clock or a driver
        const nodeData = model.services.find((x) => x.name === 'NodeDataService')!;
        expect(own(nodeData.uid)).to.deep.equal(data(nodeData, 'NodeDataService', 'NodeData'));
        expect(described.map((d) => d.uid)).to.deep.equal(
            model.services.filter((x) => !(x instanceof TimeService) && x !== driver).map((x) => x.uid),
        );
        expect(described.length).to.equal(9);
    });

    it('a data service without a stored type has none in its description', async () => {
        const untyped = new DataService(new MemoryDataService(undefined as any));
        const model = await ModelBuilder.create().addService(untyped).from().to().build();
        models.push(model);
        const d = new WorkerServiceHost(() => model).describe().find((x) => x.uid === untyped.uid)!;
        expect([d.base, d.dataType]).to.deep.equal(['DataService', undefined]);
    });

    it('answers calls with their results (an inserted object is not sent back) or their errors; forbidden calls are refused', async () => {
        const greeter = new Greeter();
        const s = await started({ poolSize: 1 }, { services: [greeter] });
        const objects = s.model.findDataService(DataObject)!;
        const t = s.thread(0);
        t.send(
            { t: 'call', id: 1, service: greeter.uid, method: 'greet', args: [encode('Ann')] },
            { t: 'call', id: 2, service: objects.uid, method: 'insert', args: [encode('o1'), encode(new DataObject('o1', 'phone'))] },
            { t: 'call', id: 3, service: greeter.uid, method: 'insert', args: [encode(21)] },
            { t: 'call', id: 4, service: greeter.uid, method: 'fail', args: [] },
            { t: 'call', id: 5, service: greeter.uid, method: 'emit', args: [encode('x')] },
            { t: 'call', id: 6, service: greeter.uid, method: '_hidden', args: [] },
            { t: 'call', id: 7, service: 'nope', method: 'greet', args: [] },
        );
        await turn();
        t.send({ t: 'call', id: 8, service: objects.uid, method: 'findByUID', args: [encode('o1')] });
        await turn();
        const res = new Map(t.of('res').map((m) => [m.id, m]));
        expect(res.get(1)).to.deep.equal({ t: 'res', id: 1, ok: true, value: encode('hello Ann') });
        expect(res.get(2)).to.deep.equal({ t: 'res', id: 2, ok: true, value: undefined });
        expect(((await objects.findByUID('o1')) as DataObject).displayName).to.equal('phone');
        expect(res.get(3)).to.deep.equal({ t: 'res', id: 3, ok: true, value: encode(42) });
        expect(res.get(4)!.ok).to.equal(false);
        expect([res.get(4)!.error!.name, res.get(4)!.error!.message]).to.deep.equal(['RangeError', 'no greeting']);
        const refused = (id: number) => [res.get(id)!.ok, res.get(id)!.error!.name, res.get(id)!.error!.message];
        expect(refused(5)).to.deep.equal([
            false,
            'ServiceCallForbiddenError',
            'Method emit of service Greeter cannot be called by a worker',
        ]);
        expect(refused(6)).to.deep.equal([
            false,
            'ServiceCallForbiddenError',
            'Method _hidden of service Greeter cannot be called by a worker',
        ]);
        expect(refused(7)).to.deep.equal([false, 'ServiceCallForbiddenError', 'No service nope on the main thread']);
        const found = res.get(8)!;
        expect(found.ok).to.equal(true);
        expect(found.value!.k).to.equal(1);
        expect(DataSerializer.deserialize((found.value as any).v).displayName).to.equal('phone');
        expect(new ServiceCallForbiddenError('x')).to.be.instanceOf(Error);
    });

    it('a worker may call the methods described to it when it started (a method added later is not)', async () => {
        const greeter = new Greeter();
        const s = await started({ poolSize: 1 }, { services: [greeter] });
        expect(s.thread(0).init!.services.find((d) => d.uid === greeter.uid)!.methods).to.deep.equal(['greet', 'fail', 'later', 'insert']);
        (greeter as any).shout = (x: string) => x.toUpperCase(); // a public own method, after the start
        s.thread(0).send({ t: 'call', id: 1, service: greeter.uid, method: 'shout', args: [encode('a')] });
        await turn();
        const [res] = s.thread(0).of('res');
        expect([res.ok, res.error!.message]).to.deep.equal([false, 'Method shout of service Greeter cannot be called by a worker']);
    });

    it('runs timers on any TimeService of the model: set and cleared through its scheduler, an unknown timer not', async () => {
        const scheduled: Array<{ cb: () => void; delay: number; handle: number }> = [];
        const cleared: unknown[] = [];
        const time = new TimeService({
            clock: () => 5,
            scheduler: {
                setTimeout: (cb, delay) => scheduled[scheduled.push({ cb, delay, handle: 40 + scheduled.length }) - 1].handle,
                clearTimeout: (handle) => cleared.push(handle),
            },
        });
        const model = await ModelBuilder.create().addService(time).from().to().build();
        models.push(model);
        const host = new WorkerServiceHost(() => model);
        const posted: unknown[] = [];
        const h = { generation: 1, timers: new Map(), subscriptions: [], post: (m: unknown) => posted.push(m) } as unknown as WorkerHandle;
        host.setTimer(h, 1, 30);
        host.setTimer(h, 2, 60);
        expect(scheduled.map((x) => x.delay)).to.deep.equal([30, 60]);
        host.clearTimer(h, 2);
        host.clearTimer(h, 3);
        expect(cleared).to.deep.equal([41]);
        scheduled[0].cb();
        expect(posted).to.deep.equal([{ t: 'fire', id: 1 }]);
        expect(h.timers.size).to.equal(0);
        host.release(h);
        expect(cleared).to.deep.equal([41]);
    });

    it('an answer to a thread that is gone is dropped, also when a new thread took its slot', async () => {
        const greeter = new Greeter();
        const s = await started({ poolSize: 1 }, { services: [greeter] });
        const old = s.thread(0);
        old.send({ t: 'call', id: 1, service: greeter.uid, method: 'later', args: [] });
        old.send({ t: 'call', id: 2, service: greeter.uid, method: 'later', args: [] });
        await turn();
        greeter.pending[0]('first');
        await turn();
        expect(old.of('res')).to.deep.equal([{ t: 'res', id: 1, ok: true, value: encode('first') }]);
        old.emit('exit', 1);
        const fresh = s.threads[1];
        fresh.ready();
        await turn();
        greeter.pending[1]('second');
        await turn();
        expect(old.of('res').length).to.equal(1);
        expect(fresh.of('res')).to.deep.equal([]);
    });

    it('forwards the events a worker subscribed to, until its thread is gone', async () => {
        const greeter = new Greeter();
        const s = await started({ poolSize: 1 }, { services: [greeter] });
        const t = s.thread(0);
        t.send({ t: 'sub', service: greeter.uid, event: 'greeted' }, { t: 'sub', service: 'nope', event: 'greeted' });
        expect(s.pool.handles[0].subscriptions.length).to.equal(1);
        const object = new DataObject('d1');
        greeter.emit('greeted', 'Ann', object);
        greeter.emit('other', 'Bob');
        await turn();
        expect(t.of('evt')).to.deep.equal([{ t: 'evt', service: greeter.uid, event: 'greeted', args: [encode('Ann'), encode(object)] }]);
        expect(greeter.listenerCount('greeted')).to.equal(1);
        t.emit('exit', 1);
        expect(greeter.listenerCount('greeted')).to.equal(0);
        expect(s.pool.handles[0].subscriptions).to.deep.equal([]);
        greeter.emit('greeted', 'Cid');
        s.threads[1].ready();
        await turn();
        expect(t.of('evt').length).to.equal(1);
        expect(s.threads[1].of('evt')).to.deep.equal([]);
    });

    it("runs a worker's timers on the model's TimeService: fired, cleared, released with the thread", async () => {
        const s = await started({ poolSize: 1 });
        const t = s.thread(0);
        const h = s.pool.handles[0];
        t.send({ t: 'timer', id: 1, delay: 100 }, { t: 'timer', id: 2, delay: 50 }, { t: 'timer', id: 3, delay: 10 });
        t.send({ t: 'clear', id: 2 }, { t: 'clear', id: 99 });
        expect(Array.from(h.timers.keys())).to.deep.equal([1, 3]);
        expect(s.time.pendingTimers).to.equal(2);
        await s.time.advance(99, undefined, { idle: false });
        await turn();
        expect(t.of('fire')).to.deep.equal([{ t: 'fire', id: 3 }]);
        expect(Array.from(h.timers.keys())).to.deep.equal([1]);
        await s.time.advance(1, undefined, { idle: false });
        await turn();
        expect(t.of('fire')).to.deep.equal([
            { t: 'fire', id: 3 },
            { t: 'fire', id: 1 },
        ]);
        expect(h.timers.size).to.equal(0);
        // a timer of a thread that exits is cleared
        t.send({ t: 'timer', id: 4, delay: 10 });
        expect(s.time.pendingTimers).to.equal(1);
        t.emit('exit', 1);
        expect([s.time.pendingTimers, h.timers.size]).to.deep.equal([0, 0]);
    });

    it('a timer or an event for a thread that is gone (a later generation in the slot) is not sent', async () => {
        const greeter = new Greeter();
        const s = await started({ poolSize: 1 }, { services: [greeter] });
        const host = new WorkerServiceHost(() => s.model);
        const h = s.pool.handles[0];
        host.setTimer(h, 1, 10);
        host.subscribe(h, greeter.uid, 'greeted');
        h.generation++; // the host alone: as if a new thread were in the slot, before the pool released the old one
        greeter.emit('greeted', 'Ann');
        await s.time.advance(10, undefined, { idle: false });
        await turn();
        expect(s.thread(0).messages).to.deep.equal([]);
        expect(h.timers.size).to.equal(0);
    });
});

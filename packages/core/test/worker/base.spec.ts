import { expect } from 'chai';
import {
    BackpressureError,
    CallbackSinkNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    Model,
    ModelBuilder,
    NodeError,
    SerializableMember,
    SerializableObject,
    WorkerNodeOptions,
} from '../../src';
import { WorkerNodeBase } from '../../src/worker/WorkerNodeBase';
import type { ToWorker } from '../../src/worker/protocol';
import { FakeThread } from './fakeThread';

// What WorkerNodeBase adds to its pool, without a worker thread: a subclass that starts fake
// threads (as the browser's WorkerNode starts Web Workers), in real models. Its pushes, pulls,
// the pulls its workers ask for and the errors a full pool gives.

/** An object with a free-form member (plain data when serialised). */
@SerializableObject({ name: 'WorkerBaseSpecPayload' })
class Payload extends DataObject {
    @SerializableMember()
    public data?: object;
}

/** A WorkerNode whose workers are FakeThreads, ready as soon as they are made. */
class FakeWorkerNode extends WorkerNodeBase {
    public threads: FakeThread[] = [];

    constructor(options: WorkerNodeOptions = {}, hasSources = false) {
        super(options);
        const poolSize = this.checkedPoolSize();
        this.on('build', () =>
            this.startPool(poolSize, {
                kind: 'function',
                source: '() => undefined',
                filename: '',
                runner: '',
                createThread: (init) => {
                    const thread = new FakeThread({ init, answerDestroy: true });
                    this.threads.push(thread);
                    queueMicrotask(() => thread.ready(hasSources));
                    return thread;
                },
            }),
        );
    }

    protected defaultPoolSize(): number {
        return 1;
    }

    /** The messages of one kind posted to the first worker. */
    public posted<T extends ToWorker['t']>(t: T): Array<Extract<ToWorker, { t: T }>> {
        return this.threads[0].of(t);
    }
}

/** Settle every promise chained so far (one macrotask). */
const turn = () => new Promise<void>((resolve) => setImmediate(resolve));

/** The outcome of a promise once settled so far: 'pending', 'resolved' or the error. */
function watch(p: Promise<unknown>): { outcome: unknown } {
    const w: { outcome: unknown } = { outcome: 'pending' };
    p.then(
        () => (w.outcome = 'resolved'),
        (e) => (w.outcome = e),
    );
    return w;
}

describe('WorkerNodeBase: the WorkerNode of any environment, with fake workers', () => {
    const models: Model<any, any>[] = [];
    afterEach(async () => {
        for (const m of models.splice(0)) await m.destroy();
    });

    /** source -> node -> sink (or without the sink: the node is the model's last node). */
    async function build(node: FakeWorkerNode, options: { sink?: boolean; failingSource?: boolean } = {}) {
        let pulls = 0;
        const source = new CallbackSourceNode(() => {
            pulls++;
            if (options.failingSource) throw new Error('the sensor is gone');
            return undefined;
        });
        const builder = ModelBuilder.create().from(source);
        const model = await (
            options.sink === false ? builder.to(node) : builder.via(node).to(new CallbackSinkNode(() => undefined))
        ).build();
        models.push(model);
        const errors: Error[] = [];
        model.on('error', (e: Error) => errors.push(e));
        return { model, errors, pulls: () => pulls };
    }

    it('its workers forward their outputs only when the node has outlets', async () => {
        const withSink = new FakeWorkerNode();
        await build(withSink);
        expect(withSink.threads[0].init!.forwardOutputs).to.equal(true);
        const last = new FakeWorkerNode();
        await build(last, { sink: false });
        expect(last.threads[0].init!.forwardOutputs).to.equal(false);
    });

    it('a full pool rejects a push with the BackpressureError itself, not wrapped in a NodeError', async () => {
        const node = new FakeWorkerNode({ workerConcurrency: 1, workerQueueSize: 0, workerOverflow: 'reject' });
        const { errors } = await build(node);
        const first = watch(node.push(new DataFrame(new DataObject('a'))));
        const second = node.push(new DataFrame(new DataObject('b'))).catch((e) => e);
        const e = await second;
        expect(e).to.be.instanceOf(BackpressureError);
        expect(e).to.not.be.instanceOf(NodeError);
        expect((e as Error).message).to.equal(`WorkerNode "${node.name}" is full (1 workers, 1 held and 0 queued each)`);
        // the first is still held, and an error of the worker's graph is a NodeError
        expect(first.outcome).to.equal('pending');
        const [push] = node.posted('push');
        node.threads[0].send({ t: 'ack', id: push.id, error: { name: 'Error', message: 'bad frame' } });
        await turn();
        expect(first.outcome).to.be.instanceOf(NodeError);
        expect((first.outcome as Error).message).to.contain('bad frame');
        // both failures are error events of the model too, once each
        expect(errors).to.deep.equal([e, first.outcome]);
    });

    it('a push that cannot be sent (its frames do not serialise) fails as a NodeError naming the node', async () => {
        const node = new FakeWorkerNode();
        const { errors } = await build(node);
        const payload = new Payload('tag');
        const cycle: Record<string, unknown> = {};
        cycle.self = cycle;
        payload.data = cycle;
        const frame = new DataFrame(payload);
        const e = await node.push(frame).catch((err) => err);
        expect(e).to.be.instanceOf(NodeError);
        expect((e as Error).message).to.equal(
            `Node "${node.name}" failed on frame ${frame.uid}: Cycle detected while serialising plain data`,
        );
        expect(errors).to.deep.equal([e]);
        expect(node.posted('push')).to.deep.equal([]);
    });

    it('a pull before the model is built pulls nothing and resolves', async () => {
        const node = new FakeWorkerNode({}, true);
        await node.pull();
        expect(node.threads).to.deep.equal([]);
        expect(node.answersPull).to.equal(false);
    });

    it('without workerOverflow a push waits for room (queue, the default) instead of failing', async () => {
        const node = new FakeWorkerNode({ workerConcurrency: 1, workerQueueSize: 0 });
        await build(node);
        const first = watch(node.push(new DataFrame(new DataObject('a'))));
        const second = watch(node.push(new DataFrame(new DataObject('b'))));
        await turn();
        expect([first.outcome, second.outcome]).to.deep.equal(['pending', 'pending']);
        expect(node.posted('push').length).to.equal(1);
        node.threads[0].send({ t: 'ack', id: node.posted('push')[0].id });
        await turn();
        expect(first.outcome).to.equal('resolved');
        expect(node.posted('push').length).to.equal(2); // the waiting one is sent now
        node.threads[0].send({ t: 'ack', id: node.posted('push')[1].id });
        await turn();
        expect(second.outcome).to.equal('resolved');
    });

    it('a pull reaches the nodes before it, and the workers only when their graphs have sources', async () => {
        const plain = new FakeWorkerNode();
        const a = await build(plain);
        expect(plain.answersPull).to.equal(false);
        await plain.pull();
        expect(a.pulls()).to.equal(1);
        expect(plain.posted('pull')).to.deep.equal([]);

        const sourcing = new FakeWorkerNode({}, true);
        expect(sourcing.answersPull).to.equal(false); // no pool before the build
        const b = await build(sourcing);
        expect(sourcing.answersPull).to.equal(true);
        const pull = watch(sourcing.pull({ count: 2 }));
        await turn();
        expect(b.pulls()).to.equal(1);
        const [sent] = sourcing.posted('pull');
        expect(sent.options).to.deep.include({ count: 2 });
        expect(pull.outcome).to.equal('pending'); // until the worker acknowledges it
        sourcing.threads[0].send({ t: 'ack', id: sent.id });
        await turn();
        expect(pull.outcome).to.equal('resolved');
    });

    it('a WorkerNode without inlets (the first node) pulls only its workers', async () => {
        const node = new FakeWorkerNode({}, true);
        const model = await ModelBuilder.create()
            .from(node)
            .to(new CallbackSinkNode(() => undefined))
            .build();
        models.push(model);
        expect(node.inlets.length).to.equal(0);
        const pull = watch(node.pull());
        await turn();
        node.threads[0].send({ t: 'ack', id: node.posted('pull')[0].id });
        await turn();
        expect(pull.outcome).to.equal('resolved');
        // a worker asking for a pull has no node before it to pull: nothing happens
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        node.threads[0].send({ t: 'pull' });
        await turn();
        expect(errors).to.deep.equal([]);
    });

    it("a worker's pull pulls the nodes before the WorkerNode; their failure is an error event of the model", async () => {
        const node = new FakeWorkerNode();
        const ok = await build(node);
        node.threads[0].send({ t: 'pull' });
        await turn();
        expect(ok.pulls()).to.equal(1);
        expect(ok.errors).to.deep.equal([]);

        const failing = new FakeWorkerNode();
        const { errors, pulls } = await build(failing, { failingSource: true });
        failing.threads[0].send({ t: 'pull' });
        await turn();
        expect(pulls()).to.equal(1);
        expect(errors.length).to.equal(1);
        expect(errors[0]).to.be.instanceOf(NodeError);
        expect(errors[0].message).to.contain('the sensor is gone');
    });
});

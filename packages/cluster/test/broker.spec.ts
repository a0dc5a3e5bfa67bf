/**
 * ClusterSourceNode, ClusterSinkNode and FramePublisher on the private RabbitMQ node, one small
 * model per test on the model's virtual time (VirtualTimeService): the standby delay, the
 * completion limit, the reconnection delays and the watchdog are timers of the model, and a loopback
 * TCP proxy between the source and the broker cuts, refuses or holds its connections.
 */
import { expect } from 'chai';
import * as net from 'net';
import type { Channel, ChannelModel } from 'amqplib';
import {
    CallbackNode,
    DataFrame,
    DataObject,
    DataObjectService,
    DataSerializer,
    DataService,
    MemoryDataService,
    Model,
    ModelBuilder,
    VirtualTimeService,
} from '@openhps/core';
import {
    ClusterError,
    ClusterNodeDataService,
    ClusterPublisherNode,
    ClusterSinkNode,
    ClusterSourceNode,
    ClusterSourceNodeOptions,
    DeadLetterEvent,
    FramePublisher,
    FrameReceipt,
} from '@openhps/cluster';
import { needRabbitMQ, RabbitMQNode, testServices } from '../../../test/services';

/** A TCP proxy on loopback to the broker: `cut()` drops every connection; `mode` refuses or holds new ones. */
class Proxy {
    public mode: 'forward' | 'refuse' | 'hold' = 'forward';
    /** The model time of every connection attempt. */
    public readonly attempts: number[] = [];
    private readonly sockets = new Set<net.Socket>();
    private server?: net.Server;
    public port = 0;

    constructor(
        private readonly target: number,
        private readonly now: () => number,
    ) {}

    public async open(): Promise<void> {
        this.server = net.createServer((client) => {
            this.attempts.push(this.now());
            this.sockets.add(client);
            client.on('close', () => this.sockets.delete(client));
            client.on('error', () => undefined);
            if (this.mode === 'refuse') return void client.destroy();
            if (this.mode === 'hold') return;
            const upstream = net.connect(this.target, '127.0.0.1');
            this.sockets.add(upstream);
            upstream.on('close', () => (this.sockets.delete(upstream), client.destroy()));
            upstream.on('error', () => undefined);
            client.on('close', () => upstream.destroy());
            client.pipe(upstream).pipe(client);
        });
        await new Promise<void>((resolve) => this.server!.listen(0, '127.0.0.1', resolve));
        this.port = (this.server!.address() as net.AddressInfo).port;
    }

    public get url(): string {
        return `amqp://guest:guest@127.0.0.1:${this.port}`;
    }

    /** Connections open through the proxy (both sides of each). */
    public get live(): number {
        return this.sockets.size;
    }

    /** Drop every connection (the broker went away, as far as the client can tell). */
    public cut(): void {
        for (const s of Array.from(this.sockets)) s.destroy();
    }

    public async close(): Promise<void> {
        this.cut();
        await new Promise<void>((resolve) => this.server?.close(() => resolve()) ?? resolve());
    }
}

/** The next `event` of `emitter`, with its first argument. */
function next<T = unknown>(emitter: { once(event: string, fn: (arg: T) => void): unknown }, event: string): Promise<T> {
    return new Promise((resolve) => emitter.once(event, resolve));
}

/** Resolves once `check()` is true, asking again after every 20 ms of real time (broker state); rejects after 10 s. */
async function until(check: () => boolean | Promise<boolean>, what: string): Promise<void> {
    const end = Date.now() + 10000;
    while (!(await check())) {
        if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
        await new Promise((r) => setTimeout(r, 20));
    }
}

let counter = 0;

interface Harness {
    model: Model;
    source: ClusterSourceNode;
    sink: ClusterSinkNode;
    time: VirtualTimeService;
    receipts: DataService<string, FrameReceipt>;
    /** The uids of the frames the processing node got, in order. */
    started: string[];
}

describe('cluster: ClusterSourceNode, ClusterSinkNode and FramePublisher (virtual time, a proxy to the broker)', function () {
    let node: RabbitMQNode;
    let conn: ChannelModel;
    let ch: Channel;
    let exchange: string;
    let publisher: FramePublisher | undefined;
    /** The kind of partition queue of this test's publisher. */
    let queueType: 'classic' | 'quorum';
    const cleanup: (() => Promise<unknown>)[] = [];

    before(async function () {
        this.timeout(180000);
        needRabbitMQ(this);
        node = await testServices.rabbitmq();
        const amqp = await import('amqplib');
        conn = await amqp.connect(node.url);
        ch = await conn.createChannel();
    });

    after(async () => {
        await conn?.close();
    });

    beforeEach(() => {
        exchange = `t.src.${process.pid}.${++counter}`;
        publisher = undefined;
        queueType = 'classic';
    });

    afterEach(async () => {
        for (const f of cleanup.splice(0).reverse()) await f().catch(() => undefined);
        for (const q of [0, 1, 2, 3].map((p) => `${exchange}.p${p}`).concat(`${exchange}.dead`)) await ch.deleteQueue(q);
        await ch.deleteExchange(exchange);
        await ch.deleteExchange(`${exchange}.dead`);
    });

    /** A model: source -> `process` (default: pass on) -> sink, receipts in memory, on virtual time. */
    async function build(
        options: Partial<ClusterSourceNodeOptions>,
        process?: (frame: DataFrame) => Promise<DataFrame | null | void> | DataFrame | null | void,
    ): Promise<Harness> {
        const time = new VirtualTimeService();
        const started: string[] = [];
        const receipts = new DataService<string, FrameReceipt>(new MemoryDataService(FrameReceipt));
        const source = new ClusterSourceNode({ url: node.url, exchange, partitions: 1, ...options } as ClusterSourceNodeOptions);
        const sink = new ClusterSinkNode({ receipt: (f) => ({ object: f.source.uid }) });
        const model = await ModelBuilder.create()
            .addService(time)
            .addService(new ClusterNodeDataService())
            .addService(receipts)
            .from(source)
            .via(
                new CallbackNode(async (frame) => {
                    started.push(frame.uid);
                    return process ? process(frame) : undefined;
                }),
            )
            .to(sink)
            .build();
        cleanup.push(() => model.destroy());
        return { model, source, sink, time, receipts, started };
    }

    /** Publish through this test's publisher (made at the first call) straight to the broker. */
    async function publish(...frames: DataFrame[]): Promise<void> {
        if (!publisher) {
            const p = (publisher = new FramePublisher({ url: node.url, exchange, partitions: 1, queueType }));
            cleanup.push(() => p.close());
        }
        await Promise.all(frames.map((f) => publisher!.publish(f)));
    }

    const frameOf = (object: string, uid: string) => {
        const f = new DataFrame(new DataObject(object));
        f.uid = uid;
        return f;
    };
    const messages = async (q: string) => (await ch.checkQueue(q)).messageCount;
    const consumers = async (q: string) => (await ch.checkQueue(q)).consumerCount;

    it('checks its options: prefetch, maxAttempts and the replica share, with the value in the message', () => {
        const bad: [object, string][] = [
            [{ prefetch: 0 }, 'prefetch must be a positive integer, not 0'],
            [{ prefetch: 1.5 }, 'prefetch must be a positive integer, not 1.5'],
            [{ maxAttempts: 0 }, 'maxAttempts must be a positive integer, not 0'],
            [{ maxAttempts: 2.5 }, 'maxAttempts must be a positive integer, not 2.5'],
            [{ replica: { index: 0, count: 0 } }, 'replica must be { index, count } with 0 <= index < count, not {"index":0,"count":0}'],
            [{ replica: { index: 0, count: 1.5 } }, 'not {"index":0,"count":1.5}'],
            [{ replica: { index: -1, count: 2 } }, 'not {"index":-1,"count":2}'],
            [{ replica: { index: 0.5, count: 2 } }, 'not {"index":0.5,"count":2}'],
            [{ replica: { index: 2, count: 2 } }, 'not {"index":2,"count":2}'],
        ];
        for (const [options, message] of bad) {
            expect(() => new ClusterSourceNode({ url: 'amqp://x', ...options }), message)
                .to.throw(ClusterError, message)
                .with.property('code', 'INVALID_OPTIONS');
        }
        for (const replica of [
            { index: 0, count: 1 },
            { index: 1, count: 2 },
        ]) {
            expect(new ClusterSourceNode({ url: 'amqp://x', replica, prefetch: 1, maxAttempts: 1 }).topology.queues).to.have.length(8);
        }
        const idle = new ClusterSourceNode({ url: 'amqp://x' });
        expect([idle.connected, idle.inProcess, idle.ownedPartitions]).to.deep.equal([false, 0, []]);
    });

    it('pulls produce nothing; a publisher checks its frames and refuses to work once closed', async () => {
        const pull = new ClusterSourceNode({ url: 'amqp://x' }).onPull();
        expect(pull).to.be.instanceOf(Promise);
        expect(await pull).to.equal(undefined);
        expect(() => FramePublisher.routingKey('x' as any))
            .to.throw(ClusterError, 'not a DataFrame: x')
            .with.property('code', 'NO_OBJECT_UID');
        const noUid = new DataFrame(new DataObject(''));
        expect(() => FramePublisher.routingKey(noUid))
            .to.throw(ClusterError, `frame ${noUid.uid} has no source object uid to route it by (set frame.source)`)
            .with.property('code', 'NO_OBJECT_UID');
        const p = new FramePublisher({ url: node.url, exchange, partitions: 1 });
        await p.connect();
        await p.connect(); // connected: nothing more
        await p.publish(frameOf('o', 'f1'));
        expect(p.published).to.equal(1);
        await p.close();
        await p.close();
        for (const e of [await p.connect().catch((x) => x), await p.publish(frameOf('o', 'f2')).catch((x) => x)])
            expect(e).to.be.instanceOf(ClusterError).with.property('message', 'the publisher was closed');
        for (const e of [await p.connect().catch((x) => x), await p.publish(frameOf('o', 'f2')).catch((x) => x)])
            expect(e).to.have.property('code', 'CLOSED');
        expect(p.published).to.equal(1);
        const got = await ch.get(`${exchange}.p0`, { noAck: true });
        if (got === false) expect.fail(`no message in ${exchange}.p0`);
        expect(got.properties).to.include({ messageId: 'f1', contentType: 'application/json', deliveryMode: 2 });
        expect(got.properties.headers).to.deep.equal({ 'x-openhps-object': 'o' });
        expect(got.fields.routingKey).to.equal('o');
        expect((DataSerializer.parse(got.content.toString()) as DataFrame).uid).to.equal('f1');
    });

    it('a publisher connects once for concurrent publishes and again after the broker closed its connection', async () => {
        const proxy = new Proxy(node.port, () => 0);
        await proxy.open();
        cleanup.push(() => proxy.close());
        const p = new FramePublisher({ url: proxy.url, exchange, partitions: 1 });
        cleanup.push(() => p.close());
        await Promise.all([p.publish(frameOf('o', 'a')), p.publish(frameOf('o', 'b')), p.connect()]);
        await p.connect(); // connected: no second connection
        expect(proxy.attempts).to.have.length(1);
        proxy.cut();
        await until(() => (p as any)._channel === undefined, 'the publisher to see the closed connection');
        await p.publish(frameOf('o', 'c'));
        expect(proxy.attempts).to.have.length(2);
        expect(p.published).to.equal(3);
        expect(await messages(`${exchange}.p0`)).to.equal(3);
        await p.close();
        await until(() => proxy.live === 0, 'the connection closed');
        // a topology the broker refuses (classic queues declared, quorum asked for): TOPOLOGY, and the connection is closed
        const quorum = new FramePublisher({ url: proxy.url, exchange, partitions: 1, queueType: 'quorum' });
        const refused = await quorum.publish(frameOf('o', 'd')).catch((e) => e);
        expect(refused).to.be.instanceOf(ClusterError).with.property('code', 'TOPOLOGY');
        await until(() => proxy.live === 0, 'the refused connection closed');
        expect(quorum.published).to.equal(0);
        // the same for a source: its model does not build, and its connection is closed
        const source = new ClusterSourceNode({ url: proxy.url, exchange, partitions: 1, queueType: 'quorum' });
        const built = await ModelBuilder.create()
            .addService(new DataService(new MemoryDataService(FrameReceipt)))
            .from(source)
            .to(new ClusterSinkNode())
            .build()
            .catch((e) => e);
        expect(built.cause ?? built)
            .to.be.instanceOf(ClusterError)
            .with.property('code', 'TOPOLOGY');
        await until(() => proxy.live === 0, 'the source connection closed');
        // a publish the broker refuses (its exchange was deleted): CONNECTION, naming the frame
        const gone = new FramePublisher({ url: node.url, exchange, partitions: 1 });
        cleanup.push(() => gone.close());
        await gone.connect();
        await ch.deleteExchange(exchange);
        const lost = await gone.publish(frameOf('o', 'e')).catch((e) => e);
        expect(lost).to.be.instanceOf(ClusterError).with.property('code', 'CONNECTION');
        expect(lost.message).to.match(/^the broker did not confirm frame e: .+/);
    });

    it('a ClusterPublisherNode publishes every frame of a push, without persisting the objects', async () => {
        const publisherNode = new ClusterPublisherNode({ url: node.url, exchange, partitions: 1 });
        expect(publisherNode.options.persistence).to.equal(false);
        await publisherNode.onPush([frameOf('a', 'x1'), frameOf('b', 'x2')]);
        await publisherNode.onPush(frameOf('a', 'x3'));
        expect(publisherNode.publisher.published).to.equal(3);
        await publisherNode.publisher.close();
        expect(await messages(`${exchange}.p0`)).to.equal(3);
        // in a model: connected when it is built, closed when it is destroyed
        const proxy = new Proxy(node.port, () => 0);
        await proxy.open();
        cleanup.push(() => proxy.close());
        const inModel = new ClusterPublisherNode({ url: proxy.url, exchange, partitions: 1 });
        const model = await ModelBuilder.create().from().to(inModel).build();
        expect(proxy.attempts).to.have.length(1);
        await model.destroy();
        expect(await inModel.publisher.publish(frameOf('a', 'x4')).catch((e) => e.message)).to.equal('the publisher was closed');
        await until(() => proxy.live === 0, 'the connection closed');
    });

    it('a sink without a DataService of FrameReceipt fails the build with a typed error', async () => {
        const error = await ModelBuilder.create()
            .from()
            .to(new ClusterSinkNode())
            .build()
            .catch((e) => e);
        // the model reports the node's build error as its cause
        expect(error.cause).to.be.instanceOf(ClusterError).with.property('code', 'INVALID_OPTIONS');
        expect(error.cause.message).to.equal('ClusterSinkNode needs a DataService of FrameReceipt (on a driver the replicas share)');
    });

    it('consumes its share at once and the other partitions after standbyDelay of model time; start() is idempotent', async () => {
        const h = await build({ partitions: 4, replica: { index: 1, count: 2 }, standbyDelay: 500, autoStart: false });
        const queues = [0, 1, 2, 3].map((p) => `${exchange}.p${p}`);
        expect(h.source.connected).to.equal(true);
        for (const q of queues) expect(await consumers(q), q).to.equal(0);
        let consuming: string[] | undefined;
        h.source.on('consuming', (q: string[]) => (consuming = q));
        h.source.start();
        h.source.start();
        await until(() => h.time.pendingTimers === 1, 'the standby timer');
        expect((await Promise.all(queues.map(consumers))).join()).to.equal('0,1,0,1');
        await h.time.advance(499);
        expect(consuming).to.equal(undefined);
        expect(await consumers(queues[0])).to.equal(0);
        await h.time.advance(1);
        await until(() => consuming !== undefined, 'consuming');
        expect(consuming).to.deep.equal(queues);
        expect((await Promise.all(queues.map(consumers))).join()).to.equal('1,1,1,1');
    });

    it('without a share every partition is consumed at once; a source closed during the standby delay consumes no more', async () => {
        const all = await build({ partitions: 2 });
        await until(async () => (await consumers(`${exchange}.p1`)) === 1, 'both partitions');
        expect(await consumers(`${exchange}.p0`)).to.equal(1);
        expect(all.time.pendingTimers).to.equal(0);
        await all.model.destroy();
        // the standby delay is 1000 ms unless set
        const late = await build({ partitions: 2, replica: { index: 0, count: 2 } });
        await until(() => late.time.pendingTimers === 1, 'the standby timer');
        await late.time.advance(999);
        expect(await consumers(`${exchange}.p1`)).to.equal(0);
        const consuming = next(late.source, 'consuming');
        await late.time.advance(1);
        await consuming;
        expect(await consumers(`${exchange}.p1`)).to.equal(1);
        await late.model.destroy();
        const standby = await build({ partitions: 2, replica: { index: 0, count: 2 } });
        await until(() => standby.time.pendingTimers === 1, 'the standby timer');
        await standby.source.close();
        expect(standby.source.connected).to.equal(false);
        await standby.time.advance(1000);
        expect(await consumers(`${exchange}.p1`)).to.equal(0);
    });

    it("one object's frames one after the other, other objects' frames meanwhile, at most prefetch unacknowledged", async () => {
        const gates = new Map<string, () => void>();
        const h = await build({ prefetch: 3 }, (f) => new Promise<void>((resolve) => gates.set(f.uid, resolve)));
        await publish(frameOf('a', 'a0'), frameOf('a', 'a1'), frameOf('b', 'b0'), frameOf('c', 'c0'));
        await until(() => h.started.length === 2, 'a0 and b0');
        expect(h.started).to.deep.equal(['a0', 'b0']);
        expect(h.source.inProcess).to.equal(3);
        expect(h.source.ownedPartitions).to.deep.equal([`${exchange}.p0`]);
        expect(await messages(`${exchange}.p0`)).to.equal(1); // c0: beyond the prefetch
        gates.get('a0')!();
        await until(() => h.started.length === 4, 'a1 and c0');
        expect(h.started.slice(2).sort()).to.deep.equal(['a1', 'c0']);
        expect(h.sink.stored).to.equal(1);
        expect(h.source.processed).to.equal(1);
        for (const uid of ['b0', 'a1', 'c0']) gates.get(uid)!();
        await until(() => h.source.processed === 4, 'every frame');
        await until(() => h.source.inProcess === 0, 'the acknowledgements');
        expect(h.source.acknowledgements).to.be.within(2, 4);
        expect((h.source as any)._chains.size).to.equal(0);
        const receipt = await h.receipts.findByUID('a1');
        expect(receipt).to.include({ uid: 'a1', storedAt: h.time.now() });
        expect(receipt!.objectUIDs).to.deep.equal(['a']);
        expect(receipt!.data).to.deep.equal({ object: 'a' });
        await until(async () => (await ch.checkQueue(`${exchange}.p0`)).messageCount === 0, 'an empty partition');
    });

    it('prefetch bounds each partition on its own', async () => {
        const two = await build({ partitions: 2, prefetch: 2 }, () => new Promise<void>(() => undefined));
        await until(async () => (await consumers(`${exchange}.p1`)) === 1, 'both partitions');
        for (let i = 0; i < 6; i++) {
            const q = `${exchange}.p${(i + 1) % 2}`; // p1 first: ownedPartitions is sorted
            ch.sendToQueue(q, Buffer.from(DataSerializer.stringify(frameOf(`o${i}`, `f${i}`))), { messageId: `f${i}` });
        }
        // sent to the queues by name: the routing key, which orders the frames, is the queue's name
        await until(() => two.source.inProcess === 4 && two.started.length === 2, 'two frames of each partition');
        expect(two.started.slice().sort()).to.deep.equal(['f0', 'f1']); // f0 to p1, f1 to p0
        expect(two.source.inProcess).to.equal(4);
        expect(two.source.ownedPartitions).to.deep.equal([`${exchange}.p0`, `${exchange}.p1`]);
    });

    it('by default 16 frames are in process, 30 s of model time per attempt, 3 attempts', async () => {
        const h = await build({}, () => null);
        const dead: DeadLetterEvent[] = [];
        h.source.on('deadletter', (e: DeadLetterEvent) => dead.push(e));
        await publish(...Array.from({ length: 20 }, (_, i) => frameOf(`o${i}`, `d${i}`)));
        await until(() => h.started.length === 16, '16 frames');
        await until(() => h.time.pendingTimers === 16, 'their timers');
        expect(h.source.inProcess).to.equal(16);
        await h.time.advance(29999);
        expect(h.started).to.have.length(16);
        await h.time.advance(1);
        await until(() => h.started.length === 32, 'the second attempts');
        await until(() => h.time.pendingTimers === 16, 'their timers');
        await h.time.advance(30000);
        await until(() => h.started.length === 48, 'the third attempts');
        await until(() => h.time.pendingTimers === 16, 'their timers');
        expect(dead).to.deep.equal([]);
        await h.time.advance(30000);
        await until(() => dead.length === 16 && h.started.length === 52, 'the dead letters and the last 4 frames');
        expect(dead.every((d) => d.attempts === 3)).to.equal(true);
    });

    it('a quorum queue counts the deliveries that ended with a replica gone as attempts (x-delivery-count)', async () => {
        queueType = 'quorum';
        const first = await build({ queueType }, () => new Promise<void>(() => undefined));
        await publish(frameOf('a', 'q1'));
        await until(() => first.started.length === 1, 'the first delivery');
        await first.source.close();
        const second = await build({ queueType: 'quorum', maxAttempts: 3 }, () => {
            throw new Error('fails');
        });
        const dead: DeadLetterEvent[] = [];
        second.source.on('deadletter', (e: DeadLetterEvent) => dead.push(e));
        await until(() => dead.length === 1, 'the dead letter');
        // one delivery before: two attempts left
        expect(second.started).to.deep.equal(['q1', 'q1']);
        expect(dead[0].attempts).to.equal(3);
        await second.model.destroy();
        // as many deliveries before as maxAttempts: dead-lettered without an attempt
        const third = await build({ queueType, maxAttempts: 1 }, () => new Promise<void>(() => undefined));
        await publish(frameOf('b', 'q2'));
        await until(() => third.started.length === 1, 'its first delivery');
        await third.source.close();
        const fourth = await build({ queueType, maxAttempts: 1 });
        const none: DeadLetterEvent[] = [];
        fourth.source.on('deadletter', (e: DeadLetterEvent) => none.push(e));
        await until(() => none.length === 1, 'the dead letter');
        expect(fourth.started).to.deep.equal([]);
        expect([none[0].frameUID, none[0].attempts, (none[0].error as Error).message]).to.deep.equal(['q2', 1, 'no attempt made']);
    });

    it('a partition queue deleted under the source (the broker cancels the consumer) is ignored', async () => {
        const h = await build({ partitions: 2 });
        await until(async () => (await consumers(`${exchange}.p1`)) === 1, 'both partitions');
        await ch.deleteQueue(`${exchange}.p1`);
        ch.sendToQueue(`${exchange}.p0`, Buffer.from(DataSerializer.stringify(frameOf('a', 'after'))), { messageId: 'after' });
        await until(() => h.source.processed === 1, 'a frame of the other partition');
        expect(h.source.connected).to.equal(true);
    });

    it('a message that is not a frame is dead-lettered at once, named by its message id', async () => {
        const h = await build({});
        const dead: DeadLetterEvent[] = [];
        h.source.on('deadletter', (e: DeadLetterEvent) => dead.push(e));
        await until(async () => (await consumers(`${exchange}.p0`)) === 1, 'the consumer');
        const q = `${exchange}.p0`;
        ch.sendToQueue(q, Buffer.from('{"not":"json'), { messageId: 'm1' });
        ch.sendToQueue(q, Buffer.from(DataSerializer.stringify(new DataObject('x'))));
        await until(() => dead.length === 2, 'two dead letters');
        expect(h.source.invalid).to.equal(2);
        expect(h.source.deadLettered).to.equal(0);
        expect(dead.map((d) => [d.frameUID, d.queue, d.attempts])).to.deep.equal([
            ['m1', q, 1],
            [undefined, q, 1],
        ]);
        for (const d of dead) expect(d.error).to.be.instanceOf(ClusterError).with.property('code', 'INVALID_MESSAGE');
        expect((dead[0].error as Error).message).to.match(new RegExp(`^message m1 on ${q.replace(/\./g, '\\.')} is not a frame: .+`));
        expect((dead[1].error as Error).message).to.equal(`message (no id) on ${q} is not a frame: a object instead of a DataFrame`);
        await until(async () => (await messages(`${exchange}.dead`)) === 2, 'the dead-letter queue');
        expect(h.started).to.deep.equal([]);
    });

    it('retries a failing frame on a fresh copy, then dead-letters it after maxAttempts; a frame that succeeds on a retry is stored', async () => {
        const seen: (number | null)[] = [];
        const tries = new Map<string, number>();
        const modelErrors: unknown[] = [];
        const h = await build({ maxAttempts: 3 }, (f) => {
            const n = (tries.get(f.uid) ?? 0) + 1;
            tries.set(f.uid, n);
            if (f.uid === 'bad') seen.push((f.source as any).mark ?? null);
            (f.source as any).mark = n;
            if (f.uid === 'bad' || n < 2) throw new Error(`boom ${f.uid} ${n}`);
        });
        const dead: DeadLetterEvent[] = [];
        h.source.on('deadletter', (e: DeadLetterEvent) => dead.push(e));
        h.model.on('error', (e) => modelErrors.push(e));
        await publish(frameOf('o', 'bad'), frameOf('o', 'good'));
        await until(() => h.source.processed === 1, 'the good frame');
        expect(modelErrors).to.deep.equal([]); // the source handled every failure
        expect(seen).to.deep.equal([null, null, null]);
        expect(tries.get('good')).to.equal(2);
        expect(dead.map((d) => [d.frameUID, d.attempts])).to.deep.equal([['bad', 3]]);
        expect((dead[0].error as Error).message).to.match(/boom bad 3/);
        expect([h.source.deadLettered, h.sink.stored, h.sink.duplicates]).to.deep.equal([1, 1, 0]);
        await until(async () => (await messages(`${exchange}.dead`)) === 1, 'the dead letter');
    });

    it('a failure two nodes after the source is retried too; a failing frame the source did not push reaches the model', async () => {
        const time = new VirtualTimeService();
        const source = new ClusterSourceNode({ url: node.url, exchange, partitions: 1, maxAttempts: 2 });
        const first = new CallbackNode(() => undefined, undefined, { name: 'first' });
        const tries: string[] = [];
        const model = await ModelBuilder.create()
            .addService(time)
            .addService(new DataService(new MemoryDataService(FrameReceipt)))
            .from(source)
            .via(first)
            .via(
                new CallbackNode((f) => {
                    tries.push(f.uid);
                    if (tries.filter((u) => u === f.uid).length < 2) throw new Error(`deep ${f.uid}`);
                }),
            )
            .to(new ClusterSinkNode())
            .build();
        cleanup.push(() => model.destroy());
        const modelErrors: unknown[] = [];
        model.on('error', (e) => modelErrors.push(e));
        await publish(frameOf('a', 'g1'));
        await until(() => source.processed === 1, 'the frame, on its second attempt');
        expect(tries).to.deep.equal(['g1', 'g1']);
        expect(modelErrors).to.deep.equal([]);
        // pushed into the model past the source: not one of its frames
        await first.push(frameOf('b', 'other')).catch(() => undefined);
        await until(() => modelErrors.length === 1, 'the model error');
        expect(String((modelErrors[0] as Error).message)).to.match(/deep other/);
    });

    it('close() during an attempt ends it: not retried, not dead-lettered, given back to the broker', async () => {
        const h = await build({ maxAttempts: 1 }, () => new Promise<void>(() => undefined));
        const dead: DeadLetterEvent[] = [];
        h.source.on('deadletter', (e: DeadLetterEvent) => dead.push(e));
        await publish(frameOf('a', 'open'));
        await until(() => h.started.length === 1, 'the attempt');
        await h.source.close();
        await new Promise((resolve) => setImmediate(resolve)); // the attempt's rejection has run
        expect([dead.length, h.source.deadLettered, h.started.length, h.time.pendingTimers]).to.deep.equal([0, 0, 1, 0]);
        await until(async () => (await messages(`${exchange}.p0`)) === 1, 'the frame back in its partition');
    });

    it('a frame that does not reach a sink within completionTimeout of model time fails its attempt', async () => {
        const h = await build({ completionTimeout: 1000, maxAttempts: 2 }, () => null);
        const dead: DeadLetterEvent[] = [];
        h.source.on('deadletter', (e: DeadLetterEvent) => dead.push(e));
        await publish(frameOf('o', 'lost'));
        await until(() => h.started.length === 1 && h.time.pendingTimers === 1, 'the first attempt');
        await h.time.advance(999);
        expect(h.started).to.have.length(1);
        await h.time.advance(1);
        await until(() => h.started.length === 2, 'the second attempt');
        expect(dead).to.deep.equal([]);
        await until(() => h.time.pendingTimers === 1, 'its timer');
        await h.time.advance(1000);
        await until(() => dead.length === 1, 'the dead letter');
        expect(dead[0].attempts).to.equal(2);
        expect(dead[0].error).to.be.instanceOf(ClusterError).with.property('code', 'INVALID_MESSAGE');
        expect((dead[0].error as Error).message).to.equal('frame lost did not reach a sink within 1000 ms');
        expect(h.time.pendingTimers).to.equal(0);
    });

    it('a redelivered frame with a receipt is acknowledged without processing; one without is processed again', async () => {
        const hold = new Map<string, () => void>();
        const first = await build({}, (f) => new Promise<void>((resolve) => hold.set(f.uid, resolve)));
        await publish(frameOf('a', 'r1'), frameOf('b', 'r2'));
        await until(() => first.started.length === 2, 'both frames in process');
        // the frames are not acknowledged: closing the source gives them back to the broker
        await first.source.close();
        expect(first.source.processed + first.source.deadLettered).to.equal(0);
        await until(async () => (await messages(`${exchange}.p0`)) === 2, 'the frames back in their partition');
        const second = await build({ autoStart: false });
        await second.receipts.insert('r1', new FrameReceipt('r1', ['a'], 5));
        second.source.start();
        await until(() => second.source.duplicates + second.source.processed === 2, 'both frames');
        expect([second.source.duplicates, second.source.processed, second.sink.stored]).to.deep.equal([1, 1, 1]);
        expect(second.started).to.deep.equal(['r2']);
        // acknowledged, not rejected: nothing was dead-lettered
        await until(async () => (await messages(`${exchange}.p0`)) === 0, 'the partition emptied');
        expect(await messages(`${exchange}.dead`)).to.equal(0);
        await until(async () => (await messages(`${exchange}.p0`)) === 0, 'an empty partition');
        for (const r of hold.values()) r();
    });

    it('the sink stores the objects stamped with model time, calls store once per frame, then writes the receipt; or not, as told', async () => {
        const run = async (sinkOptions: ConstructorParameters<typeof ClusterSinkNode>[0], object: string) => {
            const time = new VirtualTimeService({ start: 5000 });
            const objects = new DataObjectService(new MemoryDataService(DataObject));
            const receipts = new DataService<string, FrameReceipt>(new MemoryDataService(FrameReceipt));
            const source = new ClusterSourceNode({ url: node.url, exchange, partitions: 1, completionTimeout: 1000, maxAttempts: 1 });
            const sink = new ClusterSinkNode(sinkOptions);
            const model = await ModelBuilder.create()
                .addService(time)
                .addService(objects)
                .addService(receipts)
                .from(source)
                // a node adds an object, which the sink stamps (the frame's own objects were stamped when they were serialised)
                .via(new CallbackNode((f) => void f.addObject(new DataObject(`${object}-added`))))
                .to(sink)
                .build();
            cleanup.push(() => model.destroy());
            const dead: DeadLetterEvent[] = [];
            source.on('deadletter', (e: DeadLetterEvent) => dead.push(e));
            return { time, objects, receipts, source, sink, model, dead, object };
        };
        const stored: string[] = [];
        const a = await run({ store: (f) => void stored.push(f.uid), receipt: (f) => `kept ${f.source.uid}` }, 'a');
        await publish(frameOf('a', 's1'));
        await until(() => a.source.processed === 1, 'the frame');
        expect((await a.objects.findByUID('a-added'))!.createdTimestamp).to.equal(5000);
        expect(await a.objects.findByUID('a')).to.be.instanceOf(DataObject);
        const receipt = (await a.receipts.findByUID('s1'))!;
        expect([receipt.uid, receipt.objectUIDs, receipt.storedAt, receipt.data]).to.deep.equal(['s1', ['a', 'a-added'], 5000, 'kept a']);
        await publish(frameOf('a', 's1'));
        await until(() => a.source.processed === 2, 'the frame again');
        expect(stored).to.deep.equal(['s1']);
        expect([a.sink.stored, a.sink.duplicates]).to.deep.equal([1, 1]);
        await a.model.destroy();
        // persistence false: the objects are not stored, the receipt is
        const b = await run({ persistence: false }, 'b');
        await publish(frameOf('b', 's2'));
        await until(() => b.source.processed === 1, 'the frame');
        expect(await b.objects.findByUID('b')).to.equal(undefined);
        expect(await b.objects.findByUID('b-added')).to.equal(undefined);
        expect((await b.receipts.findByUID('s2'))!.data).to.equal(undefined);
        await b.model.destroy();
        // completedEvent false: stored, but the source never hears of it
        const c = await run({ completedEvent: false }, 'c');
        await publish(frameOf('c', 's3'));
        await until(() => c.sink.stored === 1 && c.time.pendingTimers === 1, 'the frame stored');
        await c.time.advance(1000);
        await until(() => c.dead.length === 1, 'the dead letter');
        expect(c.source.processed).to.equal(0);
    });

    it('close() right after a frame was stored still acknowledges it: the broker does not give it to the next replica', async () => {
        const h = await build({});
        // close in the turn the frame was settled, before the batched acknowledgement went out
        let closing: Promise<void> | undefined;
        let processed = 0;
        Object.defineProperty(h.source, 'processed', {
            get: () => processed,
            set: (n: number) => {
                processed = n;
                queueMicrotask(() => (closing = h.source.close()));
            },
        });
        await publish(frameOf('a', 'last'));
        await until(() => closing !== undefined, 'the frame');
        await closing;
        expect(h.sink.stored).to.equal(1);
        expect(await messages(`${exchange}.p0`)).to.equal(0);
    });

    it('a frame published again after it was stored is processed but not stored twice (the sink has its receipt)', async () => {
        const h = await build({});
        await publish(frameOf('a', 'twice'));
        await until(() => h.source.processed === 1, 'the first');
        await publish(frameOf('a', 'twice'));
        await until(() => h.source.processed === 2, 'the second');
        expect([h.sink.stored, h.sink.duplicates, h.source.duplicates]).to.deep.equal([1, 1, 0]);
    });

    it('reconnects after 100, 200, 400 ... ms of model time, at most 5000 apart; the delays start again after a success', async () => {
        const time = new VirtualTimeService();
        const proxy = new Proxy(node.port, () => time.now());
        await proxy.open();
        cleanup.push(() => proxy.close());
        const h = await (async () => {
            const source = new ClusterSourceNode({ url: proxy.url, exchange, partitions: 1 });
            const sink = new ClusterSinkNode();
            const model = await ModelBuilder.create()
                .addService(time)
                .addService(new DataService(new MemoryDataService(FrameReceipt)))
                .from(source)
                .to(sink)
                .build();
            cleanup.push(() => model.destroy());
            return { source, sink };
        })();
        await publish(frameOf('a', 'before'));
        await until(() => h.source.processed === 1, 'the first frame');
        const disconnected: unknown[] = [];
        h.source.on('disconnected', (e) => disconnected.push(e));
        proxy.mode = 'refuse';
        proxy.cut();
        await until(() => disconnected.length === 1, 'the disconnection');
        expect(disconnected[0]).to.be.instanceOf(ClusterError).with.property('message', 'the broker closed the connection');
        expect(disconnected[0]).to.have.property('code', 'CONNECTION');
        expect([h.source.connected, h.source.ownedPartitions]).to.deep.equal([false, []]);
        const at = [0, 100, 300, 700, 1500, 3100, 6300, 11300, 16300];
        for (let i = 1; i < at.length; i++) {
            await time.advance(at[i] - at[i - 1] - 1);
            expect(proxy.attempts, `before attempt ${i}`).to.have.length(i);
            await time.advance(1);
            await until(() => disconnected.length === i + 1, `attempt ${i} to fail`);
        }
        expect(proxy.attempts.slice(1)).to.deep.equal(at.slice(1));
        expect(h.source.reconnects).to.equal(0);
        proxy.mode = 'forward';
        await publish(frameOf('b', 'during'));
        const reconnected = next(h.source, 'reconnected');
        await time.advance(5000);
        await reconnected;
        expect([h.source.reconnects, h.source.connected]).to.deep.equal([1, true]);
        await until(() => h.source.processed === 2, 'the frame published meanwhile');
        // a second outage starts from the first delay again
        proxy.mode = 'refuse';
        const t = time.now();
        proxy.cut();
        await until(() => disconnected.length === at.length + 1, 'the second disconnection');
        await time.advance(100);
        await until(() => disconnected.length === at.length + 2, 'its first attempt');
        expect(proxy.attempts[proxy.attempts.length - 1]).to.equal(t + 100);
        expect(time.pendingTimers).to.equal(1);
        await h.source.close();
        expect(time.pendingTimers).to.equal(0);
        await time.advance(10000);
        expect(proxy.attempts[proxy.attempts.length - 1]).to.equal(t + 100);
    });

    it('gives up on a broker that takes the connection but does not answer after 10 s of model time, and tries again', async () => {
        const time = new VirtualTimeService();
        const proxy = new Proxy(node.port, () => time.now());
        await proxy.open();
        cleanup.push(() => proxy.close());
        const source = new ClusterSourceNode({ url: proxy.url, exchange, partitions: 1, reconnectDelay: 50 });
        const model = await ModelBuilder.create()
            .addService(time)
            .addService(new DataService(new MemoryDataService(FrameReceipt)))
            .from(source)
            .to(new ClusterSinkNode())
            .build();
        cleanup.push(() => model.destroy());
        const disconnected: Error[] = [];
        source.on('disconnected', (e: Error) => disconnected.push(e));
        proxy.mode = 'hold';
        proxy.cut();
        await until(() => disconnected.length === 1, 'the disconnection');
        await time.advance(50);
        await until(() => proxy.attempts.length === 2, 'the held attempt');
        await time.advance(9999);
        expect(disconnected).to.have.length(1);
        await time.advance(1);
        expect(disconnected.map((e) => e.message)).to.deep.equal([
            'the broker closed the connection',
            'the broker did not answer within 10 s',
        ]);
        expect(disconnected.map((e) => (e as ClusterError).code)).to.deep.equal(['CONNECTION', 'CONNECTION']);
        // the held attempt fails late: it is not counted again
        proxy.cut();
        expect(time.pendingTimers).to.equal(1);
        proxy.mode = 'forward';
        const reconnected = next(source, 'reconnected');
        await time.advance(100);
        await reconnected;
        expect(disconnected).to.have.length(2);
        expect([source.reconnects, proxy.attempts.length]).to.deep.equal([1, 3]);
        await source.close();
        await until(() => proxy.live === 0, 'the connection closed');
        expect(proxy.attempts[2]).to.equal(10050 + 100);
    });
});

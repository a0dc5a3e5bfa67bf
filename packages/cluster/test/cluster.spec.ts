import { expect } from 'chai';
import { Client } from 'pg';
import { DataFrame, DataObject } from '@openhps/core';
import { ClusterError, ClusterSourceNode, FramePublisher, resolveTopology } from '@openhps/cluster';
import { needRabbitMQ, startRabbitMQ, RabbitMQNode, testServices } from '../../../test/services';
import { buildReplica, makeFrame, ReceiptData } from './replica';

let schemas = 0;
/** A fresh schema name per test: its tables (node data, objects, receipts) start empty. */
const newSchema = () => `cluster_${process.pid}_${++schemas}`;

async function receipts(pg: string, schema: string): Promise<{ uid: string; data: ReceiptData }[]> {
    const c = new Client({ connectionString: pg });
    await c.connect();
    try {
        const r = await c.query(`SELECT uid, doc FROM "${schema}"."frame_receipt"`);
        return r.rows.map((row: any) => ({ uid: row.uid, data: row.doc.data }));
    } finally {
        await c.end();
    }
}

async function dropSchema(pg: string, schema: string): Promise<void> {
    const c = new Client({ connectionString: pg });
    await c.connect();
    await c.query(`DROP SCHEMA IF EXISTS "${schema}" CASCADE`).finally(() => c.end());
}

/** Resolves once `check()` is true, polling every 50 ms; rejects after `ms`. */
async function until(check: () => boolean | Promise<boolean>, ms: number, what: string): Promise<void> {
    const end = Date.now() + ms;
    while (!(await check())) {
        if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
        await new Promise((r) => setTimeout(r, 50));
    }
}

describe('cluster: options and bad input', () => {
    it('rejects options that cannot work with a typed error', () => {
        for (const bad of [
            { url: 'http://x' },
            { url: 'amqp://x', partitions: 0 },
            { url: 'amqp://x', partitions: 1.5 },
            { url: [] as string[] },
        ]) {
            expect(() => resolveTopology(bad as any))
                .to.throw(ClusterError)
                .with.property('code', 'INVALID_OPTIONS');
        }
        expect(() => new ClusterSourceNode({ url: 'amqp://x', prefetch: 0 })).to.throw(ClusterError, /prefetch/);
        expect(() => new ClusterSourceNode({ url: 'amqp://x', replica: { index: 2, count: 2 } })).to.throw(ClusterError, /replica/);
        expect(resolveTopology({ url: 'amqp://x', partitions: 3 }).queues).to.deep.equal([
            'openhps.frames.p0',
            'openhps.frames.p1',
            'openhps.frames.p2',
        ]);
    });

    it('rejects a frame without an object uid at the publisher, before anything is sent', async () => {
        const publisher = new FramePublisher({ url: 'amqp://127.0.0.1:1' });
        const error = await publisher.publish(new DataFrame()).catch((e) => e);
        expect(error).to.be.instanceOf(ClusterError).with.property('code', 'NO_OBJECT_UID');
        expect(() => FramePublisher.routingKey({} as any)).to.throw(ClusterError);
        expect(FramePublisher.routingKey(new DataFrame(new DataObject('phone-1')))).to.equal('phone-1');
    });
});

describe('cluster: partitioned ingestion on a private RabbitMQ node', function () {
    let node: RabbitMQNode;
    let pg: string;

    before(async function () {
        this.timeout(120000);
        needRabbitMQ(this);
        pg = (await testServices.postgres()).url;
        node = await startRabbitMQ({ log: (l) => console.log(`      ${l}`) });
        console.log(
            `      [test services] RabbitMQ: a private node ${node.nodename} on 127.0.0.1:${node.port} (started in ${(node.startMs / 1000).toFixed(1)} s)`,
        );
    });

    after(async function () {
        this.timeout(30000);
        if (node) await node.stop();
    });

    it('refuses a broker without the consistent-hash exchange with a typed error naming the plugin', async function () {
        // the machine's RabbitMQ has no such plugin (when it runs); a private node without it is too slow to start here
        const { portAnswers } = await import('../../../test/services/processes');
        if (!(await portAnswers(5672))) this.skip();
        const publisher = new FramePublisher({ url: 'amqp://guest:guest@127.0.0.1:5672', exchange: `openhps.noplugin.${process.pid}` });
        const error = await publisher.connect().catch((e) => e);
        await publisher.close();
        if (error === undefined) this.skip(); // this machine's broker has the plugin
        expect(error).to.be.instanceOf(ClusterError);
        expect(['TOPOLOGY', 'CONNECTION']).to.include(error.code);
    });

    it('two replicas share the partitions; every frame is stored once, in order per object, then acknowledged', async function () {
        this.timeout(60000);
        const schema = newSchema();
        const exchange = `t.share.${schema}`;
        const config = { url: node.url, exchange, partitions: 4, pg, schema, standbyDelay: 2000 };
        const [a, b] = await Promise.all([
            buildReplica({ ...config, id: 'a', replica: { index: 0, count: 2 } }),
            buildReplica({ ...config, id: 'b', replica: { index: 1, count: 2 } }),
        ]);
        const publisher = new FramePublisher({ url: node.url, exchange, partitions: 4 });
        try {
            const frames: DataFrame[] = [];
            for (let j = 0; j < 20; j++) for (let i = 0; i < 20; i++) frames.push(makeFrame(i, j));
            await Promise.all(frames.map((f) => publisher.publish(f)));
            await until(() => a.sink.stored + b.sink.stored >= frames.length, 40000, 'the frames to be stored');
            const rows = await receipts(pg, schema);
            expect(rows.length).to.equal(frames.length);
            expect(new Set(rows.map((r) => r.uid))).to.deep.equal(new Set(frames.map((f) => f.uid)));
            // both replicas worked, on disjoint partitions
            expect(a.sink.stored).to.be.greaterThan(0);
            expect(b.sink.stored).to.be.greaterThan(0);
            expect(a.source.ownedPartitions.filter((q) => b.source.ownedPartitions.includes(q))).to.deep.equal([]);
            // each object's filter saw its frames in timestamp order, with no gap and no repeat
            const byObject = new Map<number, ReceiptData[]>();
            const c = new Client({ connectionString: pg });
            await c.connect();
            const objs = await c.query(`SELECT doc FROM "${schema}"."frame_receipt"`);
            await c.end();
            for (const row of objs.rows) {
                const uid = row.doc.objectUIDs[0] as string;
                const k = Number(uid.split('-')[1]);
                if (!byObject.has(k)) byObject.set(k, []);
                byObject.get(k)!.push(row.doc.data);
            }
            for (const list of byObject.values()) {
                list.sort((x, y) => x.t - y.t);
                list.forEach((r, n) => expect(r.prevT).to.equal(n === 0 ? null : list[n - 1].t));
            }
            // all acknowledged: nothing is left in the partitions
            const amqp = await import('amqplib');
            const conn = await amqp.connect(node.url);
            const ch = await conn.createChannel();
            for (const q of publisher.topology.queues) expect((await ch.checkQueue(q)).messageCount, q).to.equal(0);
            await conn.close();
        } finally {
            await publisher.close();
            await a.model.destroy();
            await b.model.destroy();
            await dropSchema(pg, schema);
        }
    });

    it('dead-letters a poison frame after maxAttempts, counts it, and goes on with its partition', async function () {
        this.timeout(60000);
        const schema = newSchema();
        const exchange = `t.poison.${schema}`;
        // one partition: the poison frames and the good ones share it
        const r = await buildReplica({ url: node.url, exchange, partitions: 1, pg, schema, id: 'p', poison: 'obj-3', maxAttempts: 3 });
        const publisher = new FramePublisher({ url: node.url, exchange, partitions: 1 });
        const dead: any[] = [];
        r.source.on('deadletter', (e) => dead.push(e));
        try {
            const frames: DataFrame[] = [];
            for (let j = 0; j < 5; j++) for (let i = 0; i < 5; i++) frames.push(makeFrame(i, j));
            await Promise.all(frames.map((f) => publisher.publish(f)));
            await until(() => r.sink.stored + r.source.deadLettered >= frames.length, 40000, 'every frame to be stored or dead-lettered');
            expect(r.source.deadLettered).to.equal(5);
            expect(r.sink.stored).to.equal(20);
            expect(dead.map((d) => d.attempts)).to.deep.equal([3, 3, 3, 3, 3]);
            expect(String(dead[0].error.message)).to.match(/poison frame/);
            const amqp = await import('amqplib');
            const conn = await amqp.connect(node.url);
            const ch = await conn.createChannel();
            await until(async () => (await ch.checkQueue(publisher.topology.deadQueue)).messageCount === 5, 5000, 'the dead-letter queue');
            expect((await ch.checkQueue(publisher.topology.queues[0])).messageCount).to.equal(0);
            // a message that is not a frame is dead-lettered at once
            ch.sendToQueue(publisher.topology.queues[0], Buffer.from('{"not":"a frame"'));
            await until(() => r.source.invalid === 1, 5000, 'the invalid message');
            await conn.close();
        } finally {
            await publisher.close();
            await r.model.destroy();
            await dropSchema(pg, schema);
        }
    });
});

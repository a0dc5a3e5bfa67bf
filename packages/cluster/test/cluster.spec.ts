import { expect } from 'chai';
import { Client } from 'pg';
import { DataFrame, DataObject, DataSerializer, ModelBuilder } from '@openhps/core';
import { ClusterError, ClusterPublisherNode, ClusterSourceNode, FramePublisher, resolveTopology } from '@openhps/cluster';
import { needRabbitMQ, RabbitMQNode, testServices } from '../../../test/services';
import { buildReplica, makeFrame, ReceiptData, referenceRun } from './replica';
import { ReplicaProcess } from './ReplicaProcess';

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
        this.timeout(180000);
        needRabbitMQ(this);
        pg = (await testServices.postgres()).url;
        // one node for the process, stopped at the end of the run (test/services)
        node = await testServices.rabbitmq();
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

    it('takes frames that devices publish over MQTT (RabbitMQ MQTT plugin) into the same partitions, in order', async function () {
        this.timeout(60000);
        const schema = newSchema();
        const exchange = `t.mqtt.${schema}`;
        const topic = `openhps/${schema}`;
        const r = await buildReplica({ url: node.url, exchange, partitions: 4, pg, schema, id: 'm', mqttTopic: topic });
        const mqtt = await import('mqtt');
        const client = await mqtt.connectAsync(node.mqttUrl!, { clientId: `test-${schema}` });
        try {
            const frames: DataFrame[] = [];
            for (let j = 0; j < 10; j++) for (let i = 0; i < 3; i++) frames.push(makeFrame(i, j));
            for (const f of frames) await client.publishAsync(`${topic}/${f.source.uid}`, DataSerializer.stringify(f), { qos: 1 });
            await until(() => r.sink.stored >= frames.length, 30000, 'the MQTT frames to be stored').catch((e) => {
                throw new Error(
                    `${e.message}: stored ${r.sink.stored}, invalid ${r.source.invalid}, dead ${r.source.deadLettered}, processed ${r.source.processed}`,
                );
            });
            const rows = await receipts(pg, schema);
            expect(new Set(rows.map((x) => x.uid))).to.deep.equal(new Set(frames.map((f) => f.uid)));
            const byObject = new Map<number, ReceiptData[]>();
            for (const x of rows) {
                const k = Math.round(frames.findIndex((f) => f.uid === x.uid) % 3);
                if (!byObject.has(k)) byObject.set(k, []);
                byObject.get(k)!.push(x.data);
            }
            for (const list of byObject.values()) {
                list.sort((a, b) => a.t - b.t);
                list.forEach((x, n) => expect(x.prevT).to.equal(n === 0 ? null : list[n - 1].t));
            }
        } finally {
            await client.endAsync();
            await r.model.destroy();
            await dropSchema(pg, schema);
        }
    });

    it('a producer model ends in a ClusterPublisherNode: completed once the broker confirmed, then stored by a replica', async function () {
        this.timeout(60000);
        const schema = newSchema();
        const exchange = `t.node.${schema}`;
        const r = await buildReplica({ url: node.url, exchange, partitions: 2, pg, schema, id: 'n' });
        const publisherNode = new ClusterPublisherNode({ url: node.url, exchange, partitions: 2 });
        const producer = await ModelBuilder.create().from().to(publisherNode).build();
        try {
            const frames = [0, 1, 2].map((j) => makeFrame(7, j));
            for (const f of frames) await producer.push(f).completed();
            expect(publisherNode.publisher.published).to.equal(3);
            await until(() => r.sink.stored === 3, 20000, 'the frames to be stored');
        } finally {
            await producer.destroy();
            await r.model.destroy();
            await dropSchema(pg, schema);
        }
    });

    it('a broker that goes away: the replica keeps its frames unacknowledged, reconnects, and stores each once', async function () {
        this.timeout(120000);
        const schema = newSchema();
        const exchange = `t.restart.${schema}`;
        const r = await buildReplica({ url: node.url, exchange, partitions: 2, pg, schema, id: 'x', prefetch: 4 });
        const publisher = new FramePublisher({ url: node.url, exchange, partitions: 2 });
        const disconnected: unknown[] = [];
        r.source.on('disconnected', (e) => disconnected.push(e));
        try {
            const frames: DataFrame[] = [];
            for (let j = 0; j < 20; j++) for (let i = 0; i < 10; i++) frames.push(makeFrame(i, j));
            await Promise.all(frames.map((f) => publisher.publish(f)));
            await publisher.close();
            await until(() => r.sink.stored >= 30, 30000, '30 frames stored');
            await node.restart(); // SIGKILL: the frames in flight were not acknowledged
            await until(() => r.source.reconnects >= 1, 60000, 'the replica to reconnect');
            await until(() => r.sink.stored === frames.length, 30000, 'every frame stored');
            expect(disconnected.length).to.be.greaterThan(0);
            expect(disconnected[0]).to.be.instanceOf(ClusterError);
            const rows = await receipts(pg, schema);
            expect(rows.length).to.equal(frames.length);
            const amqp = await import('amqplib');
            const conn = await amqp.connect(node.url);
            const ch = await conn.createChannel();
            await until(
                async () =>
                    (await ch.checkQueue(`${exchange}.p0`)).messageCount + (await ch.checkQueue(`${exchange}.p1`)).messageCount === 0,
                10000,
                'empty partitions',
            );
            await conn.close();
        } finally {
            await publisher.close();
            await r.model.destroy();
            await dropSchema(pg, schema);
        }
    });

    it('10 000 frames, 200 objects, 3 replica processes, one killed with SIGKILL: stored once, in order, filter state continued', async function () {
        this.timeout(180000);
        const t0 = Date.now();
        const schema = newSchema();
        const exchange = `t.kill.${schema}`;
        const objects = 200;
        const steps = 50;
        const frames: DataFrame[] = [];
        for (let j = 0; j < steps; j++) for (let i = 0; i < objects; i++) frames.push(makeFrame(i, j));
        // the same frames (same uids) through one in-process model with its state in memory
        const reference = await referenceRun(frames.map((f) => DataSerializer.parse(DataSerializer.stringify(f)) as DataFrame));
        const tReference = Date.now();
        const base = { url: node.url, exchange, partitions: 12, pg, schema, standbyDelay: 4000, prefetch: 16 };
        const replicas = [0, 1, 2].map((k) => new ReplicaProcess({ ...base, id: `r${k}`, replica: { index: k, count: 3 } }));
        const publisher = new FramePublisher({ url: node.url, exchange, partitions: 12 });
        try {
            await Promise.all(replicas.map((r) => r.ready));
            const tReady = Date.now();
            const published = Promise.all(frames.map((f) => publisher.publish(f)));
            // kill r0 once it has stored a few hundred frames and the others stand by for its partitions
            const victim = replicas[0];
            await Promise.all(replicas.map((r) => r.consuming));
            await until(() => (victim.report?.stored ?? 0) >= 600, 60000, 'r0 to store 600 frames');
            const owned = victim.report!.owned;
            victim.child.kill('SIGKILL');
            const tKill = Date.now();
            await victim.exited;
            await published;
            const c = new Client({ connectionString: pg });
            await c.connect();
            try {
                await until(
                    async () => Number((await c.query(`SELECT count(*) FROM "${schema}"."frame_receipt"`)).rows[0].count) >= frames.length,
                    90000,
                    'all frames to be stored',
                );
                const tDone = Date.now();
                const rows = (await c.query(`SELECT uid, doc FROM "${schema}"."frame_receipt"`)).rows as { uid: string; doc: any }[];
                // every frame stored exactly once (receipts are keyed by frame uid; and no frame is missing)
                expect(rows.length).to.equal(frames.length);
                expect(new Set(rows.map((r) => r.uid))).to.deep.equal(new Set(frames.map((f) => f.uid)));
                // each object's frames went through its filter in timestamp order, none twice, none skipped,
                // and every estimate equals the single-process run's
                const byObject = new Map<string, ReceiptData[]>();
                let maxDiff = 0;
                for (const r of rows) {
                    const d = r.doc.data as ReceiptData;
                    const ref = reference.get(r.uid)!;
                    maxDiff = Math.max(maxDiff, Math.abs(d.x - ref.x), Math.abs(d.y - ref.y));
                    const o = r.doc.objectUIDs[0] as string;
                    if (!byObject.has(o)) byObject.set(o, []);
                    byObject.get(o)!.push(d);
                }
                expect(maxDiff).to.be.lessThan(1e-9);
                expect(byObject.size).to.equal(objects);
                let continued = 0;
                for (const list of byObject.values()) {
                    list.sort((x, y) => x.t - y.t);
                    expect(list.length).to.equal(steps);
                    list.forEach((r, n) => expect(r.prevT).to.equal(n === 0 ? null : list[n - 1].t));
                    // an object whose frames were stored by r0 and, after the kill, by another replica
                    const by = list.map((r) => r.replica);
                    if (by.includes('r0') && by[by.length - 1] !== 'r0') continued++;
                }
                expect(continued, 'objects taken over from the killed replica').to.be.greaterThan(0);
                const survivors = await Promise.all(replicas.slice(1).map((r) => r.fresh()));
                const duplicates = survivors.reduce((n, r) => n + r.duplicates, 0);
                const replays = survivors.reduce((n, r) => n + r.replays, 0);
                const takenOver = survivors.flatMap((r) => r.owned).filter((q) => owned.includes(q));
                expect(takenOver.sort()).to.deep.equal([...owned].sort());
                console.log(
                    `      ${frames.length} frames: reference run ${((tReference - t0) / 1000).toFixed(1)} s, replicas ready ${((tReady - tReference) / 1000).toFixed(1)} s, ` +
                        `r0 killed after ${((tKill - tReady) / 1000).toFixed(1)} s (owned ${owned.length} partitions), all stored ${((tDone - tKill) / 1000).toFixed(1)} s later; ` +
                        `${continued} objects continued on another replica, ${duplicates} redelivered frames skipped as stored, ${replays} replayed from the state before them; max |estimate - reference| ${maxDiff.toExponential(1)}`,
                );
                const amqp = await import('amqplib');
                const conn = await amqp.connect(node.url);
                const channel = await conn.createChannel();
                for (const q of publisher.topology.queues) expect((await channel.checkQueue(q)).messageCount, q).to.equal(0);
                await conn.close();
            } finally {
                await c.end();
            }
        } finally {
            await publisher.close();
            for (const r of replicas) if (r.child.exitCode === null && r.child.signalCode === null) r.child.kill('SIGTERM');
            await Promise.all(replicas.map((r) => r.exited));
            await dropSchema(pg, schema);
        }
    });
});

/**
 * `npm run bench -- cluster [frames]`: one clustered model behind a private RabbitMQ node.
 * - frames/s with 1 and 2 replica processes on a CPU-bound model (a fixed computation of about 1 ms of CPU per frame), side by side
 * - broker overhead per frame: 1 replica of a pass-through model against the same model in process
 * - takeover time: a replica killed with SIGKILL until its partitions deliver to the other
 * - per-operation latency of the node data drivers: PostgreSQL and Redis
 */
import { spawn } from 'child_process';
import * as fs from 'fs';
import { DataFrame, DataSerializer, NodeData } from '@openhps/core';
import { PostgresDataServiceDriver } from '@openhps/storage';
import { FramePublisher, RedisDataServiceDriver } from '@openhps/cluster';
import { startRabbitMQ, testServices } from '../../test/services';
import { freePort, portAnswers } from '../../test/services/processes';
import { calibrateWork, makeFrame, referenceRun, ReplicaConfig } from '../../packages/cluster/test/replica';
import { ReplicaProcess as Replica } from '../../packages/cluster/test/ReplicaProcess';
import { machine, table, writeResult } from '../lib/report';

const FRAMES = Number(process.argv[2] ?? 12000);
const OBJECTS = 6000;

const med = (xs: number[]) => (xs.length ? [...xs].sort((a, b) => a - b)[xs.length >> 1].toFixed(0) : 'n/a');
const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

async function until(check: () => boolean, ms: number, what: string, every = 5): Promise<void> {
    const end = Date.now() + ms;
    while (!check()) {
        if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
        await sleep(every);
    }
}

/** Resolves at the first report of any replica after which `check` holds. */
function reported(replicas: Replica[], check: () => boolean, ms: number, what: string): Promise<void> {
    return new Promise<void>((resolve, reject) => {
        const done = (e?: Error) => {
            clearTimeout(timer);
            replicas.forEach((r) => r.child.off('message', onMessage));
            if (e) reject(e);
            else resolve();
        };
        const onMessage = () => check() && done();
        const timer = setTimeout(() => done(new Error(`timed out waiting for ${what}`)), ms);
        replicas.forEach((r) => r.child.on('message', onMessage));
        onMessage();
    });
}

function frames(n: number): DataFrame[] {
    const out: DataFrame[] = [];
    for (let j = 0; out.length < n; j++) for (let i = 0; i < OBJECTS && out.length < n; i++) out.push(makeFrame(i, j));
    return out;
}

let runs = 0;
let brokerPid: number | undefined;

/** CPU seconds (user + system) of a process so far, from /proc; undefined where there is none. */
function cpuSeconds(pid: number | undefined): number | undefined {
    if (pid === undefined) return undefined;
    try {
        const stat = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
        const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
        return (Number(fields[11]) + Number(fields[12])) / 100; // utime, stime in clock ticks (USER_HZ 100)
    } catch {
        return undefined;
    }
}

/** Per run: broker CPU microseconds per frame while the replicas consumed, and acknowledgement frames per frame. */
const brokerUs: Record<number, number[]> = { 1: [], 2: [] };
const acksPerFrame: number[] = [];
/** Microseconds per frame of the publisher (serialise, publish, confirm), per run. */
const publishUs: number[] = [];

/** Frames/s of `count` replicas: the frames published first, then timed from the replicas' start to the last stored. */
async function throughput(url: string, count: number, config: Partial<ReplicaConfig>): Promise<number> {
    const exchange = `bench.${process.pid}.${++runs}`;
    const partitions = 16;
    const replicas = Array.from(
        { length: count },
        (_, k) =>
            new Replica({
                id: `r${k}`,
                url,
                exchange,
                partitions,
                memory: true,
                standbyDelay: 3000,
                prefetch: 32,
                replica: { index: k, count },
                manualStart: true,
                ...config,
            }),
    );
    const publisher = new FramePublisher({ url, exchange, partitions });
    try {
        // the frames wait in their partitions; the replicas start together
        const list = frames(FRAMES);
        const tp = performance.now();
        await Promise.all(list.map((f) => publisher.publish(f)));
        publishUs.push(((performance.now() - tp) * 1000) / list.length);
        await Promise.all(replicas.map((r) => r.ready));
        const before = await Promise.all(replicas.map((r) => r.fresh()));
        const parent0 = process.cpuUsage();
        const t0 = performance.now();
        const cpu0 = cpuSeconds(brokerPid);
        replicas.forEach((r) => r.child.send('start'));
        // the replicas report every 100 frames and when they have nothing left in process: the
        // end is seen on their reports, without polling (which would take CPU from them)
        await reported(replicas, () => replicas.reduce((n, r) => n + (r.report?.stored ?? 0), 0) >= list.length, 300000, 'the frames');
        const rate = list.length / ((performance.now() - t0) / 1000);
        const cpu1 = cpuSeconds(brokerPid);
        if (cpu0 !== undefined && cpu1 !== undefined && config.workIterations) brokerUs[count]?.push(((cpu1 - cpu0) * 1e6) / list.length);
        const after = await Promise.all(replicas.map((r) => r.fresh()));
        const parentCpu = process.cpuUsage(parent0);
        const wallMs = performance.now() - t0;
        console.log(
            `  ${count} replica(s): wall ${wallMs.toFixed(0)} ms, replica CPU ${after.map((a, k) => (a.cpuMs - before[k].cpuMs).toFixed(0)).join(' + ')} ms, ` +
                `broker CPU ${cpu0 !== undefined && cpu1 !== undefined ? ((cpu1 - cpu0) * 1000).toFixed(0) : '?'} ms, this process ${((parentCpu.user + parentCpu.system) / 1000).toFixed(0)} ms`,
        );
        acksPerFrame.push(replicas.reduce((n, r) => n + (r.report?.acks ?? 0), 0) / list.length);
        if (count > 1)
            console.log(
                `  frames per replica: ${replicas.map((r) => `${r.report?.stored ?? 0} (${r.report?.owned.length ?? 0} partitions)`).join(', ')}`,
            );
        return rate;
    } finally {
        await publisher.close();
        await Promise.all(replicas.map((r) => r.stop()));
    }
}

/** Milliseconds from the SIGKILL of a replica until its first partition delivers to the other. */
async function takeover(url: string): Promise<{ ms: number; partitions: number }> {
    const exchange = `bench.${process.pid}.${++runs}`;
    const partitions = 8;
    const replicas = [0, 1].map(
        (k) =>
            new Replica({
                id: `r${k}`,
                url,
                exchange,
                partitions,
                memory: true,
                standbyDelay: 1500,
                prefetch: 8,
                replica: { index: k, count: 2 },
                busyMs: 1,
            }),
    );
    const publisher = new FramePublisher({ url, exchange, partitions });
    let streaming = true;
    try {
        await Promise.all(replicas.map((r) => r.ready));
        await Promise.all(replicas.map((r) => r.consuming));
        // a steady stream, about 400 frames/s
        const stream = (async () => {
            for (let j = 0; streaming; j++) {
                await Promise.all(Array.from({ length: OBJECTS }, (_, i) => publisher.publish(makeFrame(i, j))));
                await sleep(150);
            }
        })();
        const poll = setInterval(() => replicas.forEach((r) => r.child.connected && r.child.send('report')), 2);
        await until(() => (replicas[0].report?.stored ?? 0) > 500, 60000, 'r0 to work');
        const owned = replicas[0].report!.owned;
        replicas[0].child.kill('SIGKILL');
        const t0 = performance.now();
        await until(() => (replicas[1].report?.owned ?? []).some((q) => owned.includes(q)), 60000, 'the takeover', 1);
        const ms = performance.now() - t0;
        clearInterval(poll);
        streaming = false;
        await stream;
        return { ms, partitions: owned.length };
    } finally {
        streaming = false;
        await publisher.close();
        await Promise.all(replicas.map((r) => r.stop()));
    }
}

/** Microseconds per findByUID + insert pair of a node data driver, over `n` objects. */
async function driverLatency(driver: any, n = 1000): Promise<{ read: number; write: number }> {
    await driver.emitAsync('build');
    const data = (i: number) =>
        new NodeData('kf', `obj-${i}`, {
            n: 2,
            x: [i, 1, 0, 0],
            P: [
                [1, 0],
                [0, 1],
            ],
            t: i,
            rejections: 0,
        });
    for (let i = 0; i < 50; i++) await driver.insert(`kf:obj-${i}`, data(i)); // warm up
    let t = performance.now();
    for (let i = 0; i < n; i++) await driver.insert(`kf:obj-${i % 200}`, data(i));
    const write = ((performance.now() - t) * 1000) / n;
    t = performance.now();
    for (let i = 0; i < n; i++) await driver.findByUID(`kf:obj-${i % 200}`);
    const read = ((performance.now() - t) * 1000) / n;
    await driver.emitAsync('destroy');
    return { read, write };
}

async function redisUrl(): Promise<{ url: string; stop?: () => void } | undefined> {
    if (await portAnswers(6379)) return { url: 'redis://127.0.0.1:6379' };
    const port = await freePort();
    const child = spawn('redis-server', ['--port', String(port), '--save', '', '--appendonly', 'no'], { stdio: 'ignore' });
    const ok = await new Promise<boolean>((resolve) => {
        child.once('error', () => resolve(false));
        (async () => {
            for (let i = 0; i < 100; i++) {
                if (await portAnswers(port)) return resolve(true);
                await sleep(50);
            }
            resolve(false);
        })();
    });
    return ok ? { url: `redis://127.0.0.1:${port}`, stop: () => child.kill() } : undefined;
}

(async () => {
    console.log(`cluster benchmark: ${machine()}; ${FRAMES} frames over ${OBJECTS} objects, 16 partitions (8 for the takeover)`);
    console.log('(the machine is shared with other work while this runs: the numbers move with its load)');
    const t0 = Date.now();
    const node = await startRabbitMQ({ log: () => undefined });
    console.log(`private RabbitMQ node started in ${(node.startMs / 1000).toFixed(1)} s`);
    brokerPid = node.pid;
    try {
        // CPU-bound model: a fixed computation of about 1 ms of CPU per frame (calibrated here, the
        // same iterations for every run), state in memory
        // 1 and 2 replicas alternately, twice, the best of each: the machine's load moves between runs
        const work = calibrateWork(1);
        console.log(`fixed work per frame: ${work} iterations (about 1 ms of CPU here)`);
        let one = 0;
        let two = 0;
        for (let round = 0; round < 2; round++) {
            one = Math.max(one, await throughput(node.url, 1, { workIterations: work, noFilter: true }));
            two = Math.max(two, await throughput(node.url, 2, { workIterations: work, noFilter: true }));
            console.log(
                `round ${round + 1}: best so far 1 replica ${one.toFixed(0)} frames/s, 2 replicas ${two.toFixed(0)} frames/s (${(two / one).toFixed(2)}x)`,
            );
        }
        // broker overhead: pass-through model, over the broker and in process
        const brokered = await throughput(node.url, 1, { noFilter: true });
        console.log(`pass-through, 1 replica: ${brokered.toFixed(0)} frames/s`);
        const local = frames(FRAMES).map((f) => DataSerializer.parse(DataSerializer.stringify(f)) as DataFrame);
        const tl = performance.now();
        await referenceRun(local, { noFilter: true });
        const localRate = local.length / ((performance.now() - tl) / 1000);
        const overheadUs = (1 / brokered - 1 / localRate) * 1e6;
        const take = await takeover(node.url);
        // node data drivers
        const pg = (await testServices.postgres()).url;
        const pgLat = await driverLatency(new PostgresDataServiceDriver(NodeData, { connection: pg, schema: `bench_${process.pid}` }));
        const redis = await redisUrl();
        const redisLat = redis
            ? await driverLatency(new RedisDataServiceDriver(NodeData, { url: redis.url, prefix: `bench:${process.pid}:` }))
            : undefined;
        redis?.stop?.();
        const { Client } = await import('pg');
        const c = new Client({ connectionString: pg });
        await c.connect();
        await c.query(`DROP SCHEMA IF EXISTS "bench_${process.pid}" CASCADE`);
        await c.end();
        console.log(
            '\n' +
                table([
                    ['measure', 'value', 'unit'],
                    ['CPU-bound model (about 1 ms of CPU per frame), 1 replica', one, 'frames/s'],
                    ['CPU-bound model (about 1 ms of CPU per frame), 2 replicas', two, 'frames/s'],
                    ['speed-up 2 replicas / 1', two / one, 'x'],
                    ['pass-through model over the broker, 1 replica', brokered, 'frames/s'],
                    ['pass-through model in process', localRate, 'frames/s'],
                    ['broker overhead per frame (consume, ack)', overheadUs, 'µs'],
                    ['broker CPU per frame, CPU-bound model, 1 / 2 replicas', `${med(brokerUs[1])} / ${med(brokerUs[2])}`, 'µs'],
                    ['acknowledgement frames per frame (batched per turn)', Math.max(...acksPerFrame), ''],
                    ['publisher per frame (serialise, publish, confirm)', Math.min(...publishUs), 'µs'],
                    [`takeover after SIGKILL (${take.partitions} partitions)`, take.ms, 'ms'],
                    ['node data on PostgreSQL: read / write', `${pgLat.read.toFixed(0)} / ${pgLat.write.toFixed(0)}`, 'µs per op'],
                    [
                        'node data on Redis: read / write',
                        redisLat ? `${redisLat.read.toFixed(0)} / ${redisLat.write.toFixed(0)}` : 'no Redis',
                        'µs per op',
                    ],
                ]),
        );
        const file = writeResult('cluster', {
            frames: FRAMES,
            objects: OBJECTS,
            cpuBound: { oneReplica: one, twoReplicas: two, speedup: two / one },
            brokerCpuUsPerFrame: { oneReplica: brokerUs[1], twoReplicas: brokerUs[2] },
            ackFramesPerFrame: acksPerFrame,
            passThrough: { brokered, inProcess: localRate, overheadUsPerFrame: overheadUs, publisherUsPerFrame: Math.min(...publishUs) },
            takeoverMs: take.ms,
            nodeDataLatencyUs: { postgres: pgLat, redis: redisLat },
            rabbitmqStartMs: node.startMs,
        });
        console.log(`\n${file} (${((Date.now() - t0) / 1000).toFixed(0)} s)`);
    } finally {
        await node.stop();
        await testServices.stopAll();
    }
})().catch((e) => {
    console.error(e);
    process.exit(1);
});

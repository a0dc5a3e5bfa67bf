import { expect } from 'chai';
import { ChildProcess, spawn } from 'child_process';
import * as fs from 'fs';
import * as net from 'net';
import * as os from 'os';
import * as path from 'path';
import { CallbackSinkNode, DataFrame, DataObject, Model, ModelBuilder } from '@openhps/core';
import { EmbeddedBroker, MQTTClient, RemoteSinkNode, RemoteSourceNode } from '../src';

const FRAMES = 10000;

function freePort(): Promise<number> {
    return new Promise((resolve, reject) => {
        const s = net.createServer();
        s.once('error', reject);
        s.listen(0, '127.0.0.1', () => {
            const port = (s.address() as net.AddressInfo).port;
            s.close(() => resolve(port));
        });
    });
}

/** A private Mosquitto on 127.0.0.1:port, without persistence (a restart loses every session). */
class PrivateMosquitto {
    private child?: ChildProcess;
    private conf: string;
    constructor(public port: number) {
        this.conf = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-mosq-')), 'mosquitto.conf');
        fs.writeFileSync(this.conf, `listener ${port} 127.0.0.1\nallow_anonymous true\npersistence false\nmax_queued_messages 100000\n`);
    }

    public async start(): Promise<void> {
        const child = spawn('mosquitto', ['-c', this.conf], { stdio: ['ignore', 'ignore', 'pipe'] });
        this.child = child;
        // mosquitto logs to stderr; it is ready once it opened its listening socket
        await new Promise<void>((resolve, reject) => {
            let text = '';
            const onData = (d: Buffer) => {
                text += d.toString();
                if (/Opening ipv4 listen socket/.test(text)) {
                    child.stderr!.off('data', onData);
                    child.stderr!.resume();
                    resolve();
                }
            };
            child.stderr!.on('data', onData);
            child.once('exit', (code) => reject(new Error(`mosquitto exited with ${code}: ${text}`)));
        });
    }

    public async stop(): Promise<void> {
        const child = this.child;
        if (!child || child.exitCode !== null) return;
        const exited = new Promise((r) => child.once('exit', r));
        child.kill('SIGKILL');
        await exited;
    }
}

interface Pair {
    producer: Model;
    consumer: Model;
    a: MQTTClient;
    b: MQTTClient;
    seen: Map<string, number>;
}

async function pair(url: string): Promise<Pair> {
    const opts = { url, prefix: `fault-${process.pid}`, qos: 1 as const, ackTimeout: 1000, reconnectPeriod: 100, logger: () => undefined };
    const a = new MQTTClient(opts);
    const b = new MQTTClient(opts);
    const seen = new Map<string, number>();
    const consumer = await ModelBuilder.create()
        .from(new RemoteSourceNode({ uid: 'stream', transport: b, persistence: false }))
        .to(
            new CallbackSinkNode((f) => void seen.set((f as DataFrame).uid, (seen.get((f as DataFrame).uid) ?? 0) + 1), {
                persistence: false,
            }),
        )
        .build();
    const producer = await ModelBuilder.create()
        .from()
        .to(new RemoteSinkNode({ uid: 'stream', transport: a, concurrency: 100, overflow: 'queue' }))
        .build();
    return { producer, consumer, a, b, seen };
}

async function stream(p: Pair, restart: () => Promise<void>): Promise<string[]> {
    const sink = p.producer.findNodeByUID('stream')!;
    const uids: string[] = [];
    const pushes: Promise<void>[] = [];
    let restarted: Promise<void> | undefined;
    for (let i = 0; i < FRAMES; i++) {
        const frame = new DataFrame(new DataObject(`tag-${i % 10}`));
        uids.push(frame.uid);
        const push = sink.push(frame);
        pushes.push(push);
        // restart the broker in the middle of the stream, while pushes are in flight
        if (i === FRAMES / 2) restarted = push.then(restart);
    }
    await Promise.all(pushes);
    await restarted;
    return uids;
}

async function close(p: Pair): Promise<void> {
    await p.producer.destroy();
    await p.consumer.destroy();
    await p.a.close();
    await p.b.close();
}

function check(p: Pair, uids: string[]): void {
    expect(p.seen.size).to.equal(FRAMES);
    for (const uid of uids) expect(p.seen.get(uid), uid).to.equal(1);
    expect(p.a.stats.reconnects).to.be.greaterThan(0);
}

/** Stream through a broker at `url`, restarting it mid-stream; check that every frame came once. */
async function throughRestart(url: string, restart: () => Promise<void>, shutdown: () => Promise<unknown>): Promise<void> {
    const p = await pair(url);
    try {
        const uids = await stream(p, restart);
        check(p, uids);
        console.log(`      retries ${p.a.stats.retries}, duplicates answered by the receiver ${p.b.stats.duplicates}`);
    } finally {
        await close(p);
        await shutdown();
    }
}

describe('a broker restart in the middle of 10 000 frames (QoS 1)', function () {
    this.timeout(120000);

    it('private Mosquitto: every frame arrives once, counted by uid', async () => {
        const mosquitto = new PrivateMosquitto(await freePort());
        await mosquitto.start();
        await throughRestart(
            `mqtt://127.0.0.1:${mosquitto.port}`,
            async () => {
                await mosquitto.stop();
                await mosquitto.start();
            },
            () => mosquitto.stop(),
        );
    });

    it('embedded broker (aedes): every frame arrives once, counted by uid', async () => {
        const broker = await EmbeddedBroker.start({ port: 0 });
        await throughRestart(
            broker.url,
            async () => {
                await broker.close();
                await broker.listen();
            },
            () => broker.close(),
        );
    });
});

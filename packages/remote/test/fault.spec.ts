import { expect } from 'chai';
import { CallbackSinkNode, DataFrame, DataObject, Model, ModelBuilder } from '@openhps/core';
import { EmbeddedBroker, MQTTClient, RemoteSinkNode, RemoteSourceNode } from '../src';
import { needMosquitto, startMosquitto, startMqttBroker } from '../../../test/services';
import { makeCertificates, passwordFile, producerConsumerAcl } from './tls';

const FRAMES = 10000;

interface Pair {
    producer: Model;
    consumer: Model;
    a: MQTTClient;
    b: MQTTClient;
    seen: Map<string, number>;
}

async function pair(url: string, secure?: { ca: string }): Promise<Pair> {
    const opts = { url, prefix: `fault-${process.pid}`, qos: 1 as const, ackTimeout: 1000, reconnectPeriod: 100, logger: () => undefined };
    const as = (user: string) => (secure ? { id: user, username: user, password: `${user}-pw`, tls: { ca: secure.ca } } : {});
    const a = new MQTTClient({ ...opts, ...as('producer') });
    const b = new MQTTClient({ ...opts, ...as('consumer') });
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
async function throughRestart(
    url: string,
    restart: () => Promise<void>,
    shutdown: () => Promise<unknown>,
    secure?: { ca: string },
): Promise<void> {
    const p = await pair(url, secure);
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

    it('private broker (Mosquitto when installed, else aedes): every frame arrives once, counted by uid', async () => {
        const broker = await startMqttBroker();
        console.log(`      ${broker.description}`);
        await throughRestart(
            broker.url,
            () => broker.restart(),
            () => broker.stop(),
        );
    });

    it('private Mosquitto with TLS, passwords and the ACL of docs/remote.md: every frame arrives once', async function () {
        needMosquitto(this);
        const certs = makeCertificates();
        const prefix = `fault-${process.pid}`;
        const acl = producerConsumerAcl(prefix, 'stream');
        const broker = await startMosquitto({
            allowAnonymous: false,
            files: {
                passwd: passwordFile({ producer: 'producer-pw', consumer: 'consumer-pw' }),
                acl,
                'ca.crt': certs.ca,
                'server.crt': certs.cert,
                'server.key': certs.key,
            },
            ports: ['tls'],
            config: (b) => [
                `password_file ${b.file('passwd')}`,
                `acl_file ${b.file('acl')}`,
                `listener ${b.ports.tls} 127.0.0.1`,
                `cafile ${b.file('ca.crt')}`,
                `certfile ${b.file('server.crt')}`,
                `keyfile ${b.file('server.key')}`,
            ],
            log: () => undefined,
        });
        await throughRestart(
            `mqtts://127.0.0.1:${broker.ports.tls}`,
            () => broker.restart(),
            () => broker.stop(),
            { ca: certs.ca },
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

// Push throughput (frames/s) and latency (p50/p99) of @openhps/remote on loopback, for each
// transport: Mosquitto (127.0.0.1:1883), the embedded aedes broker, socket.io.
// `npm run bench -- remote [frames]`. Both models run in this process on separate connections.
import * as http from 'http';
import { AddressInfo } from 'net';
import * as fs from 'fs';
import * as path from 'path';
import * as os from 'os';
import { spawn } from 'child_process';
import { CallbackSinkNode, DataFrame, DataObject, Absolute3DPosition, ModelBuilder, Model } from '@openhps/core';
import { EmbeddedBroker, MQTTClient, RemoteEndpoint, RemoteSinkNode, RemoteSourceNode, SocketClient, SocketServer } from '@openhps/remote';
import { makeCertificates, passwordFile, producerConsumerAcl } from '../../packages/remote/test/tls';

const DEFAULT_FRAMES = Number(process.argv[2] ?? 2000);
const WINDOW = 100;

interface Result {
    transport: string;
    frames: number;
    framesPerSecond: number;
    p50ms: number;
    p99ms: number;
    windowFramesPerSecond: number;
}

function frame(i: number): DataFrame {
    const o = new DataObject(`phone-${i % 10}`);
    o.setPosition(new Absolute3DPosition(i, i / 2, 1));
    return new DataFrame(o);
}

async function run(name: string, a: RemoteEndpoint, b: RemoteEndpoint, FRAMES = DEFAULT_FRAMES): Promise<Result> {
    let count = 0;
    const consumer: Model = await ModelBuilder.create()
        .from(new RemoteSourceNode({ uid: 'bench', transport: b, persistence: false }))
        .to(new CallbackSinkNode(() => void count++, { persistence: false }))
        .build();
    const producer: Model = await ModelBuilder.create()
        .from()
        .to(new RemoteSinkNode({ uid: 'bench', transport: a, concurrency: WINDOW, overflow: 'queue' }))
        .build();
    const node = producer.findNodeByUID('bench')!;
    for (let i = 0; i < 200; i++) await node.push(frame(i)); // warm-up
    const lat: number[] = [];
    const t0 = process.hrtime.bigint();
    for (let i = 0; i < FRAMES; i++) {
        const s = process.hrtime.bigint();
        await node.push(frame(i));
        lat.push(Number(process.hrtime.bigint() - s) / 1e6);
    }
    const seq = Number(process.hrtime.bigint() - t0) / 1e9;
    const t1 = process.hrtime.bigint();
    await Promise.all(Array.from({ length: FRAMES }, (_, i) => node.push(frame(i))));
    const win = Number(process.hrtime.bigint() - t1) / 1e9;
    lat.sort((x, y) => x - y);
    await producer.destroy();
    await consumer.destroy();
    await a.close();
    await b.close();
    if (count !== 200 + 2 * FRAMES) throw new Error(`${name}: ${count} frames arrived`);
    return {
        transport: name,
        frames: FRAMES,
        framesPerSecond: Math.round(FRAMES / seq),
        p50ms: +lat[Math.floor(lat.length * 0.5)].toFixed(3),
        p99ms: +lat[Math.floor(lat.length * 0.99)].toFixed(3),
        windowFramesPerSecond: Math.round(FRAMES / win),
    };
}

async function main(): Promise<void> {
    const results: Result[] = [];
    const quiet = { logger: () => undefined };
    const prefix = `bench-${process.pid}`;
    results.push(
        await run(
            'mqtt (Mosquitto)',
            new MQTTClient({ prefix, ...quiet }),
            new MQTTClient({ prefix, ...quiet }),
            Math.min(DEFAULT_FRAMES, 200),
        ),
    );
    // a private Mosquitto with set_tcp_nodelay (the system one keeps Nagle's algorithm on: ~40 ms per round trip)
    // beside it, a TLS listener with a password file and the ACL of docs/remote.md
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-bench-'));
    const conf = path.join(dir, 'mosquitto.conf');
    const mport = 18830 + (process.pid % 1000);
    const tport = mport + 1000;
    const certs = makeCertificates();
    const file = (name: string, text: string) => {
        fs.writeFileSync(path.join(dir, name), text, { mode: 0o600 });
        return path.join(dir, name);
    };
    const acl = producerConsumerAcl(prefix, 'bench');
    fs.writeFileSync(
        conf,
        [
            'per_listener_settings true',
            'set_tcp_nodelay true',
            ...(process.getuid?.() === 0 ? ['user root'] : []),
            `listener ${mport} 127.0.0.1`,
            'allow_anonymous true',
            `listener ${tport} 127.0.0.1`,
            'allow_anonymous false',
            `password_file ${file('passwd', passwordFile({ producer: 'producer-pw', consumer: 'consumer-pw' }))}`,
            `acl_file ${file('acl', acl + '\n')}`,
            `cafile ${file('ca.crt', certs.ca)}`,
            `certfile ${file('server.crt', certs.cert)}`,
            `keyfile ${file('server.key', certs.key)}`,
        ].join('\n') + '\n',
    );
    const mosq = spawn('mosquitto', ['-c', conf], { stdio: ['ignore', 'ignore', 'pipe'] });
    await new Promise<void>((resolve) => {
        let text = '';
        mosq.stderr!.on('data', (d: Buffer) => {
            text += d.toString();
            if ((text.match(/Opening ipv4 listen socket/g) ?? []).length >= 2) resolve();
        });
    });
    const murl = `mqtt://127.0.0.1:${mport}`;
    results.push(
        await run(
            'mqtt (Mosquitto, set_tcp_nodelay)',
            new MQTTClient({ url: murl, prefix, ...quiet }),
            new MQTTClient({ url: murl, prefix, ...quiet }),
        ),
    );
    const secure = (user: string) =>
        new MQTTClient({
            url: `mqtts://127.0.0.1:${tport}`,
            tls: { ca: certs.ca },
            id: user,
            username: user,
            password: `${user}-pw`,
            prefix,
            ...quiet,
        });
    results.push(await run('mqtt (Mosquitto, set_tcp_nodelay, TLS + password + ACL)', secure('producer'), secure('consumer')));
    mosq.kill();
    const broker = await EmbeddedBroker.start({ port: 0 });
    results.push(
        await run('mqtt (aedes, embedded)', new MQTTClient({ url: broker.url, ...quiet }), new MQTTClient({ url: broker.url, ...quiet })),
    );
    await broker.close();
    const server = http.createServer();
    await new Promise<void>((r) => server.listen(0, '127.0.0.1', () => r()));
    const port = (server.address() as AddressInfo).port;
    const ss = new SocketServer({ server, auth: 'bench', ...quiet });
    await ss.connect();
    results.push(await run('socket.io', new SocketClient({ url: `http://127.0.0.1:${port}`, token: 'bench', ...quiet }), ss));
    server.close();
    console.log(`push of one frame, acknowledged after the remote model handled it; sequential (latency) and ${WINDOW} in flight`);
    console.table(results);
    fs.writeFileSync(
        path.join(__dirname, 'results.json'),
        JSON.stringify({ date: new Date().toISOString(), node: process.version, results }, null, 2) + '\n',
    );
}

main().then(
    () => process.exit(0),
    (e) => {
        console.error(e);
        process.exit(1);
    },
);

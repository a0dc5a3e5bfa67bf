import { expect } from 'chai';
import * as http from 'http';
import * as net from 'net';
import { AddressInfo } from 'net';
import * as mqtt from 'mqtt';
import { Server as IOServer } from 'socket.io';
import { io as ioClient } from 'socket.io-client';
import { DataObject, DataObjectService, MemoryDataService } from '@openhps/core';
import {
    EmbeddedBroker,
    MQTTClient,
    PROTOCOL_VERSION,
    RemoteAuthError,
    RemoteClosedError,
    RemoteContext,
    RemoteError,
    RemoteIdentifierError,
    RemoteOptionError,
    RemoteService,
    SocketClient,
    SocketServer,
} from '../src';
import { testServices } from '../../../test/services';

// The transports on real loopback links: the MQTT test broker (test/services), the embedded
// aedes broker, socket.io on an http server of the test's own.

const quiet = () => undefined;
let seq = 0;
const newPrefix = () => `openhps-transports-${process.pid}-${Date.now()}-${++seq}`;

function service(n = 1): Promise<DataObjectService<DataObject>> {
    const s = new DataObjectService(new MemoryDataService(DataObject));
    return Promise.all(Array.from({ length: n }, (_, i) => s.insert(`o${i}`, new DataObject(`o${i}`)))).then(() => s);
}

function nextDrop(e: { once: Function }): Promise<{ reason: string; detail: string }> {
    return new Promise((resolve) => e.once('drop', resolve));
}

/** A TCP server that accepts connections and never answers (no MQTT CONNACK, no HTTP). */
async function silentServer(): Promise<{ port: number; close: () => Promise<void> }> {
    const sockets: net.Socket[] = [];
    const server = net.createServer((s) => void sockets.push(s));
    await new Promise<void>((r) => server.listen(0, '127.0.0.1', () => r()));
    return {
        port: (server.address() as AddressInfo).port,
        close: () =>
            new Promise<void>((r) => {
                for (const s of sockets) s.destroy();
                server.close(() => r());
            }),
    };
}

describe('MQTTClient: options, topics and the mqtt.js client', () => {
    it('checks QoS, prefix and client id when created, naming what is wrong', () => {
        expect(() => new MQTTClient({ qos: 3 as any, logger: quiet })).to.throw(RemoteError, 'MQTT QoS must be 0, 1 or 2 (got 3)');
        expect(() => new MQTTClient({ qos: -1 as any, logger: quiet })).to.throw(RemoteError, 'MQTT QoS must be 0, 1 or 2 (got -1)');
        for (const q of [0, 1, 2] as const) expect(new MQTTClient({ qos: q, logger: quiet }).qos).to.equal(q);
        expect(new MQTTClient({ logger: quiet }).qos).to.equal(1);
        const prefixError = (p: string) =>
            `MQTT topic prefix must be non-empty, without wildcards, control characters or a leading "$" (got ${JSON.stringify(p)})`;
        for (const [given, seen] of [
            ['', ''],
            ['/', ''],
            ['a/#', 'a/#'],
            ['a+b', 'a+b'],
            ['$SYS', '$SYS'],
            ['a\u0000', 'a\u0000'],
            ['a\u001fb', 'a\u001fb'],
            ['a\u007f', 'a\u007f'],
            ['a\u009f', 'a\u009f'],
        ]) {
            expect(() => new MQTTClient({ prefix: given, logger: quiet }), JSON.stringify(given)).to.throw(
                RemoteIdentifierError,
                prefixError(seen),
            );
        }
        expect(new MQTTClient({ prefix: 'site/a//', logger: quiet }).prefix).to.equal('site/a');
        expect(new MQTTClient({ prefix: 'x\u0020y\u00a0', logger: quiet }).prefix).to.equal('x\u0020y\u00a0');
        expect(new MQTTClient({ logger: quiet }).prefix).to.equal('openhps');
        expect(() => new MQTTClient({ id: 'ok', clientId: 'a/b', logger: quiet })).to.throw(
            RemoteIdentifierError,
            'The MQTT client id "a/b" contains "/"',
        );
        expect(() => new MQTTClient({ id: 'ok', clientId: 'c#', logger: quiet })).to.throw(
            RemoteIdentifierError,
            'The MQTT client id "c#" contains "#"',
        );
        // the endpoint id defaults to the client id
        expect(new MQTTClient({ clientId: 'cid', logger: quiet }).id).to.equal('cid');
        expect(new MQTTClient({ id: 'eid', clientId: 'cid', logger: quiet }).id).to.equal('eid');
        expect(() => new MQTTClient({ reconnectPeriod: -1, logger: quiet })).to.throw(
            RemoteOptionError,
            'reconnectPeriod must be a finite number >= 0 (got -1)',
        );
        expect(() => new MQTTClient({ connectTimeout: 0, logger: quiet })).to.throw(
            RemoteOptionError,
            'connectTimeout must be a finite number > 0 (got 0)',
        );
        expect(new MQTTClient({ reconnectPeriod: 0, connectTimeout: 1, logger: quiet }).options.reconnectPeriod).to.equal(0);
    });

    it('safeUrl leaves out user info; topic() gives the documented layout', () => {
        const c = new MQTTClient({ id: 'me', prefix: 'p', url: 'mqtt://alice:s3cret@broker.example:1883/x', logger: quiet });
        expect(c.safeUrl).to.equal('mqtt://broker.example:1883/x');
        expect(new MQTTClient({ url: 'ws://bob@h/mqtt', logger: quiet }).safeUrl).to.equal('ws://h/mqtt');
        expect(new MQTTClient({ logger: quiet }).safeUrl).to.equal('mqtt://127.0.0.1:1883');
        expect(c.topic('n', 'push')).to.equal('p/n/push/me');
        expect(c.topic('n', 'event', undefined, '+')).to.equal('p/n/event/+');
        expect(c.topic('n', 'response', 'other')).to.equal('p/n/response/other/me');
        expect(c.topic('n', 'response')).to.equal('p/n/response/me/me');
        expect(c.topic('n', 'response', 'other', 'them')).to.equal('p/n/response/other/them');
        expect(c.client).to.equal(undefined);
    });

    it('gives mqtt.js its options: defaults, and credentials, TLS and mqttOptions as given (mqttOptions win)', async () => {
        const { url, kind } = await testServices.mqtt();
        // protocol version 5 where the broker has it. The embedded aedes broker (a machine without
        // Mosquitto) has MQTT 3.1.1 only: it refuses 5, which shows the option reached it, and the
        // rest is checked at version 4
        const version: 4 | 5 = kind === 'aedes' ? 4 : 5;
        if (kind === 'aedes') {
            const v5 = new MQTTClient({ url, id: `v5-${newPrefix()}`, prefix: newPrefix(), protocolVersion: 5, logger: quiet });
            const refused = await v5.connect().catch((e) => e);
            expect(refused).to.be.instanceOf(RemoteError);
            expect(refused.message).to.contain('Unacceptable protocol version');
            await v5.close();
        }
        const plain = new MQTTClient({ url, id: `plain-${newPrefix()}`, prefix: newPrefix(), logger: quiet });
        const cid = `cid-${process.pid}-${++seq}`;
        const tuned = new MQTTClient({
            url,
            id: `tuned-${process.pid}-${seq}`,
            clientId: cid,
            prefix: newPrefix(),
            clean: false,
            reconnectPeriod: 250,
            connectTimeout: 4000,
            protocolVersion: version,
            tls: { rejectUnauthorized: false, servername: 'broker.test' },
            mqttOptions: { keepalive: 17, reconnectPeriod: 300 },
            logger: quiet,
        });
        try {
            await plain.connect();
            await tuned.connect();
            const p = plain.client!.options;
            expect([
                p.clientId,
                p.clean,
                p.reconnectPeriod,
                p.connectTimeout,
                p.protocolVersion,
                p.resubscribe,
                p.queueQoSZero,
            ]).to.deep.equal([plain.id, true, 1000, 10000, 4, true, true]);
            expect('username' in p || 'password' in p).to.equal(false);
            const t = tuned.client!.options;
            expect([t.clientId, t.clean, t.reconnectPeriod, t.connectTimeout, t.protocolVersion, t.keepalive]).to.deep.equal([
                cid,
                false,
                300,
                4000,
                version,
                17,
            ]);
            expect([t.rejectUnauthorized, t.servername]).to.deep.equal([false, 'broker.test']);
        } finally {
            await plain.close();
            await tuned.close();
        }
        const withLogin = new MQTTClient({
            url: 'mqtt://127.0.0.1:1',
            username: 'u',
            password: 'pw',
            connectTimeout: 200,
            reconnectPeriod: 0,
            logger: quiet,
        });
        await withLogin.connect().catch(() => undefined);
        // the client is dropped after a failed connection; the credentials went to mqtt.js (see the next test)
        expect(withLogin.client).to.equal(undefined);
        await withLogin.close();
    });

    it('a failed connection rejects with the url without credentials and logs the mqtt.js error; a broker that never answers times out', async () => {
        const logs: string[] = [];
        const refused = new MQTTClient({
            url: 'mqtt://alice:s3cret@127.0.0.1:1',
            id: 'refused',
            password: 'hunter2',
            connectTimeout: 3000,
            reconnectPeriod: 0,
            logger: (level, m) => logs.push(`${level}: ${m}`),
        });
        const err = await refused.connect().then(
            () => undefined,
            (e) => e,
        );
        expect(err).to.be.instanceOf(RemoteError);
        expect(err.message).to.match(/^Cannot connect to the MQTT broker at mqtt:\/\/127\.0\.0\.1:1: connect ECONNREFUSED 127\.0\.0\.1:1$/);
        expect(err.cause).to.be.instanceOf(Error);
        expect(logs).to.deep.equal(['warn: @openhps/remote refused: MQTT error at mqtt://127.0.0.1:1: connect ECONNREFUSED 127.0.0.1:1']);
        await refused.close();

        const silent = await silentServer();
        const waiting = new MQTTClient({
            url: `mqtt://127.0.0.1:${silent.port}`,
            connectTimeout: 300,
            reconnectPeriod: 0,
            // mqtt.js's own CONNACK timer later than the client's
            mqttOptions: { connectTimeout: 60000 },
            logger: quiet,
        });
        try {
            await expect(waiting.connect()).to.be.rejectedWith(
                RemoteError,
                `Cannot connect to the MQTT broker at mqtt://127.0.0.1:${silent.port}: no connection within 300 ms`,
            );
            expect(waiting.client).to.equal(undefined);
            // the failed attempt is forgotten: connect() tries again (and fails the same way)
            await expect(waiting.connect()).to.be.rejectedWith(RemoteError, /no connection within 300 ms/);
        } finally {
            await waiting.close();
            await silent.close();
        }
    });

    it('a closed client: connect rejects with a RemoteClosedError, close again does nothing, a never-connected client closes', async () => {
        const c = new MQTTClient({ id: 'never', logger: quiet });
        expect(c.isClosed).to.equal(false);
        await c.close();
        expect(c.isClosed).to.equal(true);
        await c.close();
        await expect(c.connect()).to.be.rejectedWith(RemoteClosedError, 'Endpoint never is closed');
        await expect(c.request('service', 'x', { method: 'count', args: [] })).to.be.rejectedWith(RemoteClosedError);
    });

    describe('on the test broker', () => {
        let url: string;
        let prefix: string;
        const made: MQTTClient[] = [];
        let raw: mqtt.MqttClient | undefined;
        const client = (id: string, extra: Record<string, unknown> = {}) => {
            const c = new MQTTClient({ url, prefix, id, clientId: `${id}-${prefix}`, ackTimeout: 1000, logger: quiet, ...extra });
            made.push(c);
            return c;
        };

        beforeEach(async () => {
            url = (await testServices.mqtt()).url;
            prefix = newPrefix();
        });

        afterEach(async () => {
            await raw?.endAsync();
            raw = undefined;
            for (const c of made.splice(0)) await c.close();
        });

        it('connect() twice gives one connection; its connect event is emitted once', async () => {
            const c = client('once');
            let connects = 0;
            c.on('connect', () => connects++);
            const p1 = c.connect();
            const p2 = c.connect();
            expect(p2).to.equal(p1);
            await p1;
            await c.connect();
            expect(connects).to.equal(1);
            expect(c.client!.connected).to.equal(true);
        });

        it('publishes and subscribes with its QoS', async () => {
            raw = await mqtt.connectAsync(url, { clientId: `raw-${prefix}` });
            const qos: Record<string, number> = {};
            let allThree: () => void = quiet;
            const three = new Promise<void>((r) => (allThree = r));
            raw.on('message', (topic, _p, packet) => {
                qos[topic.split('/').pop()!] = packet.qos;
                if (Object.keys(qos).length === 3) allThree();
            });
            await raw.subscribeAsync(`${prefix}/#`, { qos: 2 });
            for (const q of [0, 1, 2] as const) {
                const c = client(`q${q}`, { qos: q });
                await c.connect();
                c.sendEvent('n', 'tick', q);
            }
            await three;
            expect(qos).to.deep.equal({ q0: 0, q1: 1, q2: 2 });
            // the subscription's QoS: a QoS 2 publish reaches a QoS 0 client at QoS 0
            const q0 = client('sub0', { qos: 0 });
            const packets: number[] = [];
            await q0.registerNode('n', { onRemotePush: async () => undefined, onRemotePull: async () => undefined, onRemoteEvent: quiet });
            q0.client!.on('message', (_t, _p, packet) => void packets.push(packet.qos));
            const got = new Promise<void>((r) => q0.client!.once('message', () => r()));
            await raw.publishAsync(
                `${prefix}/n/event/raw`,
                JSON.stringify({ v: PROTOCOL_VERSION, kind: 'event', uid: 'n', from: 'raw', event: 'tick', payload: 1 }),
                { qos: 2 },
            );
            await got;
            expect(packets).to.deep.equal([0]);
        });

        it('drops a message on a topic outside the layout; ignores one outside its prefix; sends nothing before it is connected', async () => {
            const c = client('layout');
            await c.connect();
            // subscriptions of the caller's own on the mqtt.js client
            await c.client!.subscribeAsync([`${prefix}/#`, `other-${prefix}/#`], { qos: 1 });
            raw = await mqtt.connectAsync(url, { clientId: `raw-${prefix}` });
            const drops: string[] = [];
            let fourth: () => void = quiet;
            const four = new Promise<void>((r) => (fourth = r));
            c.on('drop', (d: { reason: string; detail: string }) => drops.push(`${d.reason}: ${d.detail}`) === 4 && fourth());
            const body = JSON.stringify({ v: PROTOCOL_VERSION, kind: 'event', uid: 'n', from: 'raw', event: 'e', payload: 1 });
            await raw.publishAsync(`other-${prefix}/n/event/raw`, body, { qos: 1 });
            await raw.publishAsync(`${prefix}/n/event`, body, { qos: 1 });
            await raw.publishAsync(`${prefix}/n/event/raw/more`, body, { qos: 1 });
            await raw.publishAsync(`${prefix}/n/response/layout`, body, { qos: 1 });
            await raw.publishAsync(`${prefix}/n/response/layout/raw/x`, body, { qos: 1 });
            await four;
            expect(drops).to.deep.equal([
                `invalid: a message on the topic "${prefix}/n/event", which is not of the layout`,
                `invalid: a message on the topic "${prefix}/n/event/raw/more", which is not of the layout`,
                `invalid: a message on the topic "${prefix}/n/response/layout", which is not of the layout`,
                `invalid: a message on the topic "${prefix}/n/response/layout/raw/x", which is not of the layout`,
            ]);
            expect(c.stats.received).to.equal(0);
            // a topic of the layout is read, with the topic's levels as what it must match
            const dropped = nextDrop(c);
            await raw.publishAsync(`${prefix}/n/event/someone`, body, { qos: 1 });
            const wrong = await dropped;
            expect(wrong.reason).to.equal('invalid');
            expect(wrong.detail).to.contain('claims to be from raw on the link of someone');
            const long = 'x'.repeat(400);
            const cut = nextDrop(c);
            await raw.publishAsync(`${prefix}/${long}`, body, { qos: 1 });
            expect((await cut).detail).to.equal(
                `a message on the topic ${JSON.stringify(`${prefix}/${long}`.slice(0, 300))}, which is not of the layout`,
            );
            // a retained message reaches a new subscription with its retain flag: dropped, its long topic cut.
            // Without the caller's own subscriptions, so that the publish itself does not reach c (it would,
            // as a message without the flag, before or after publishAsync resolves, as the broker likes)
            await c.client!.unsubscribeAsync([`${prefix}/#`, `other-${prefix}/#`]);
            const uid = 'u'.repeat(256);
            const topic = `${prefix}/${uid}/event/raw`;
            await raw.publishAsync(topic, body, { qos: 1, retain: true });
            try {
                const retained = nextDrop(c);
                await c.registerNode(uid, {
                    onRemotePush: async () => undefined,
                    onRemotePull: async () => undefined,
                    onRemoteEvent: quiet,
                });
                expect((await retained).detail).to.equal(`a retained message on ${JSON.stringify(topic.slice(0, 300))}`);
            } finally {
                await raw.publishAsync(topic, '', { qos: 1, retain: true }); // clear it
            }
        });

        it('a response reaches only the endpoint it is addressed to; unregistering twice and unsubscribing what was never subscribed do nothing', async () => {
            const server = client('server');
            await server.exposeService(await service(3), { name: 'objects' });
            const a = client('a');
            const b = client('b');
            await b.connect();
            expect(await new RemoteService(a, 'objects').count()).to.equal(3);
            expect(b.stats.received).to.equal(0);
            expect(a.stats.received).to.equal(1);
            await a.registerNode('n', { onRemotePush: async () => undefined, onRemotePull: async () => undefined, onRemoteEvent: quiet });
            await a.unregisterNode('n');
            await a.unregisterNode('n');
            await a.unregisterNode('never');
            expect(await new RemoteService(a, 'objects').count()).to.equal(3);
        });

        it('sendMessage before connect and unregisterNode after close send and unsubscribe nothing', async () => {
            const c = client('idle');
            c.sendEvent('n', 'e', 1);
            expect(c.stats.sent).to.equal(1); // counted, but there is no client to publish with
            await c.close();
            c.sendEvent('n', 'e', 2);
            expect(c.stats.sent).to.equal(1);
            await c.unregisterNode('n');
        });
    });

    describe('through a broker restart (embedded aedes broker)', () => {
        it('reconnects, re-subscribes and sends the waiting request again; the call resolves once', async () => {
            const broker = await EmbeddedBroker.start({ port: 0 });
            const prefix = newPrefix();
            const server = new MQTTClient({ url: broker.url, prefix, id: 'server', reconnectPeriod: 50, logger: quiet });
            const client = new MQTTClient({ url: broker.url, prefix, id: 'client', reconnectPeriod: 50, ackTimeout: 60000, logger: quiet });
            try {
                const objects = await service(2);
                await server.exposeService(objects, { name: 'objects' });
                const remote = new RemoteService(client, 'objects');
                expect(await remote.count()).to.equal(2);
                const reconnected = new Promise<void>((r) => client.once('reconnect', () => r()));
                const serverBack = new Promise<void>((r) => server.once('reconnect', () => r()));
                await broker.close();
                const call = remote.count();
                await broker.listen();
                await reconnected;
                await serverBack;
                expect(await call).to.equal(2);
                expect(client.stats.reconnects).to.equal(1);
                expect(server.stats.reconnects).to.equal(1);
                expect(client.stats.lateResponses).to.equal(0);
                expect(await remote.count()).to.equal(2);
            } finally {
                await client.close();
                await server.close();
                await broker.close();
            }
        });
    });
});

describe('EmbeddedBroker', () => {
    it('port and url before and after listen; a taken port is a RemoteError; listen again reuses the port', async () => {
        const fresh = new EmbeddedBroker();
        expect(fresh.port).to.equal(1883);
        expect(fresh.url).to.equal('mqtt://127.0.0.1:1883');
        await fresh.close(); // never listened: nothing to close
        expect(new EmbeddedBroker({ port: 4567, host: 'localhost' }).url).to.equal('mqtt://localhost:4567');
        const broker = await EmbeddedBroker.start({ port: 0 });
        try {
            expect(broker.port).to.be.greaterThan(0);
            expect(broker.url).to.equal(`mqtt://127.0.0.1:${broker.port}`);
            const port = broker.port;
            const taken = new EmbeddedBroker({ port });
            const timers = () => process.getActiveResourcesInfo().filter((r) => r === 'Timeout').length;
            const before = timers();
            await expect(taken.listen()).to.be.rejectedWith(
                RemoteError,
                /^EmbeddedBroker cannot listen: listen EADDRINUSE: address already in use 127\.0\.0\.1:\d+$/,
            );
            // nothing of the failed listen is left running (its broker's timers kept the process alive)
            expect(timers()).to.equal(before);
            await broker.close();
            await broker.listen();
            expect(broker.port).to.equal(port);
            const c = await mqtt.connectAsync(broker.url, { reconnectPeriod: 0 });
            expect(c.connected).to.equal(true);
            await c.endAsync();
        } finally {
            await broker.close();
        }
    });
});

describe('SocketServer and SocketClient', () => {
    let httpServer: http.Server;
    let url: string;
    const ends: { close(): Promise<void> }[] = [];
    const track = <T extends { close(): Promise<void> }>(e: T) => {
        ends.push(e);
        return e;
    };

    beforeEach(async () => {
        httpServer = http.createServer();
        await new Promise<void>((r) => httpServer.listen(0, '127.0.0.1', () => r()));
        url = `http://127.0.0.1:${(httpServer.address() as AddressInfo).port}`;
    });

    afterEach(async () => {
        for (const e of ends.splice(0).reverse()) await e.close();
        await new Promise((r) => httpServer.close(r));
    });

    it('a namespace and path of their own; the client trims the url; clientCount follows connections and disconnections', async () => {
        const server = track(new SocketServer({ server: httpServer, id: 'srv', namespace: '/links', path: '/rt', logger: quiet }));
        await server.exposeService(await service(2), { name: 'objects' });
        expect(server.clientCount).to.equal(0);
        const client = track(new SocketClient({ url: `${url}//`, namespace: '/links', path: '/rt', id: 'c1', logger: quiet }));
        expect(await new RemoteService(client, 'objects').count()).to.equal(2);
        expect(server.clientCount).to.equal(1);
        const other = track(new SocketClient({ url, namespace: '/links', path: '/rt', id: 'c2', logger: quiet }));
        await other.connect();
        expect(server.clientCount).to.equal(2);
        const gone = new Promise<void>((r) => server.nsp!.sockets.get(other.socket!.id!)!.once('disconnect', () => r()));
        await other.close();
        await gone;
        expect(server.clientCount).to.equal(1);
        // the default path and namespace are not served
        const lost = track(new SocketClient({ url, id: 'c3', reconnection: false, connectTimeout: 2000, logger: quiet }));
        await expect(lost.connect()).to.be.rejectedWith(RemoteError, /^Cannot connect to http:\/\/127\.0\.0\.1:\d+: /);
    });

    it('gives socket.io its options: reconnection, delays, timeout and the websocket transport', async () => {
        track(new SocketServer({ server: httpServer, id: 'srv', logger: quiet })).connect();
        const defaults = track(new SocketClient({ url, id: 'd', logger: quiet }));
        await defaults.connect();
        const m = defaults.socket!.io;
        expect([m.reconnection(), m.reconnectionDelay(), m.timeout(), m.opts.path, m.opts.transports]).to.deep.equal([
            true,
            500,
            10000,
            '/socket.io',
            ['websocket'],
        ]);
        expect((defaults.socket as any).auth).to.deep.equal({ token: undefined, endpoint: 'd' });
        const tuned = track(
            new SocketClient({
                url,
                id: 't',
                token: 'tk',
                reconnection: false,
                reconnectionDelay: 40,
                connectTimeout: 3000,
                logger: quiet,
            }),
        );
        await tuned.connect();
        const t = tuned.socket!.io;
        expect([t.reconnection(), t.reconnectionDelay(), t.timeout()]).to.deep.equal([false, 40, 3000]);
        expect((tuned.socket as any).auth).to.deep.equal({ token: 'tk', endpoint: 't' });
        expect(() => new SocketClient({ url, reconnectionDelay: -1, logger: quiet })).to.throw(
            RemoteOptionError,
            'reconnectionDelay must be a finite number >= 0 (got -1)',
        );
        expect(() => new SocketClient({ url, connectTimeout: 0, logger: quiet })).to.throw(
            RemoteOptionError,
            'connectTimeout must be a finite number > 0 (got 0)',
        );
    });

    it('an auth function that throws or rejects refuses the client with a RemoteAuthError, counted and logged', async () => {
        const logs: string[] = [];
        const server = track(
            new SocketServer({
                server: httpServer,
                id: 'srv',
                auth: (token) => {
                    if (token === 'sync') throw new Error('auth store down');
                    if (token === 'async') return Promise.reject(new Error('auth store down'));
                    return true;
                },
                logger: (level, m) => logs.push(`${level}: ${m}`),
            }),
        );
        await server.connect();
        for (const token of ['sync', 'async']) {
            const c = track(new SocketClient({ url, id: `c-${token}`, token, reconnection: false, connectTimeout: 5000, logger: quiet }));
            await expect(c.connect(), token).to.be.rejectedWith(
                RemoteAuthError,
                /^The socket\.io server at http:\/\/127\.0\.0\.1:\d+ refused the token$/,
            );
        }
        expect(server.refused).to.equal(2);
        expect(logs.map((l) => l.replace(/from \S+ /, 'from ADDR '))).to.deep.equal([
            'warn: @openhps/remote srv: refused a socket.io client from ADDR (the auth function failed)',
            'warn: @openhps/remote srv: refused a socket.io client from ADDR (the auth function failed)',
        ]);
        const good = track(new SocketClient({ url, id: 'c-good', token: 'fine', logger: quiet }));
        await good.connect();
        expect(server.clientCount).to.equal(1);
    });

    it('refusals: a bad token, the server own id, an invalid id; the token is never logged', async () => {
        const logs: string[] = [];
        let failing = false;
        const server = track(
            new SocketServer({
                server: httpServer,
                id: 'srv',
                auth: (token, endpoint) => {
                    if (failing) return Promise.reject(new Error('auth store down'));
                    return token === `pw-${endpoint}`;
                },
                logger: (level, m) => logs.push(`${level}: ${m}`),
            }),
        );
        await server.connect();
        const bad = track(new SocketClient({ url, id: 'phone', token: 'secret-guess', reconnection: false, logger: quiet }));
        await expect(bad.connect()).to.be.rejectedWith(
            RemoteAuthError,
            /^The socket\.io server at http:\/\/127\.0\.0\.1:\d+ refused the token$/,
        );
        const asServer = track(new SocketClient({ url, id: 'srv', token: 'pw-srv', reconnection: false, logger: quiet }));
        await expect(asServer.connect()).to.be.rejectedWith(RemoteAuthError, /already has a client with the endpoint id srv$/);
        failing = true;
        const failed = track(new SocketClient({ url, id: 'phone', token: 'pw-phone', reconnection: false, logger: quiet }));
        await expect(failed.connect()).to.be.rejectedWith(RemoteAuthError, /refused the token$/);
        failing = false;
        const good = track(new SocketClient({ url, id: 'phone', token: 'pw-phone', logger: quiet }));
        await good.connect();
        expect(server.refused).to.equal(3);
        expect(logs.map((l) => l.replace(/from \S+ /, 'from ADDR '))).to.deep.equal([
            'warn: @openhps/remote srv: refused a socket.io client from ADDR (bad or missing token)',
            'warn: @openhps/remote srv: refused a socket.io client from ADDR (endpoint srv is already connected)',
            'warn: @openhps/remote srv: refused a socket.io client from ADDR (the auth function failed)',
        ]);
        expect(logs.join('\n')).to.not.contain('secret-guess');
        // a client without an endpoint id is bound to its socket id
        const anon = ioClient(`${url}/openhps`, { auth: { token: 'pw-x' }, transports: ['websocket'], reconnection: false });
        const anonError = await new Promise<Error>((r) => anon.once('connect_error', r));
        expect(anonError.message).to.equal('unauthorized'); // its token is for endpoint "x", not its socket id
        anon.disconnect();
        // the token must be a string
        const numeric = ioClient(`${url}/openhps`, { auth: { token: 42, endpoint: 'n' }, transports: ['websocket'], reconnection: false });
        expect((await new Promise<Error>((r) => numeric.once('connect_error', r))).message).to.equal('unauthorized');
        numeric.disconnect();
    });

    it('a string token, an auth function that returns the identity, and a client without an endpoint id', async () => {
        const contexts: Omit<RemoteContext, 'endpoint'>[] = [];
        const server = track(
            new SocketServer({
                server: httpServer,
                id: 'srv',
                auth: (token) => (token === 'alice-token' ? 'alice' : token === 'plain' ? true : false),
                authorize: ({ endpoint: _endpoint, ...ctx }) => {
                    contexts.push(ctx);
                    return true;
                },
                logger: quiet,
            }),
        );
        await server.exposeService(await service(1), { name: 'objects' });
        const alice = track(new SocketClient({ url, id: 'phone', token: 'alice-token', logger: quiet }));
        expect(await new RemoteService(alice, 'objects').count()).to.equal(1);
        const plain = track(new SocketClient({ url, id: 'tablet', token: 'plain', logger: quiet }));
        expect(await new RemoteService(plain, 'objects').count()).to.equal(1);
        expect(contexts).to.deep.equal([
            { sender: 'phone', proven: true, identity: 'alice', kind: 'service', uid: 'objects', method: 'count' },
            { sender: 'tablet', proven: true, kind: 'service', uid: 'objects', method: 'count' },
        ]);
        // a raw client without an endpoint id: bound to its socket id, which its messages must carry
        const raw = ioClient(`${url}/openhps`, { auth: { token: 'plain' }, transports: ['websocket'] });
        await new Promise<void>((r) => raw.once('connect', () => r()));
        const answer = new Promise<any>((r) => raw.once('openhps', (d: string) => r(JSON.parse(d))));
        raw.emit(
            'openhps',
            JSON.stringify({ v: PROTOCOL_VERSION, kind: 'service', uid: 'objects', from: raw.id, id: 'r1', method: 'count', args: [] }),
        );
        expect(await answer).to.deep.include({ kind: 'response', to: raw.id, id: 'r1', ok: true, result: 1 });
        raw.disconnect();

        // a string auth: the token must equal it
        const other = http.createServer();
        await new Promise<void>((r) => other.listen(0, '127.0.0.1', () => r()));
        const otherUrl = `http://127.0.0.1:${(other.address() as AddressInfo).port}`;
        const tokenServer = new SocketServer({ server: other, id: 'srv2', auth: 'fixed', logger: quiet });
        try {
            await tokenServer.exposeService(await service(4), { name: 'objects' });
            const wrong = new SocketClient({ url: otherUrl, token: 'fixed!', reconnection: false, logger: quiet });
            await expect(wrong.connect()).to.be.rejectedWith(RemoteAuthError);
            await wrong.close();
            const right = new SocketClient({ url: otherUrl, token: 'fixed', logger: quiet });
            expect(await new RemoteService(right, 'objects').count()).to.equal(4);
            await right.close();
            expect(tokenServer.refused).to.equal(1);
        } finally {
            await tokenServer.close();
            await new Promise((r) => other.close(r));
        }
    });

    it('two clients claiming one endpoint id while the auth function decides: the first is accepted, the second refused', async () => {
        const pending: ((ok: boolean) => void)[] = [];
        const logs: string[] = [];
        const waiting = new Promise<void>((resolve) => {
            const server = track(
                new SocketServer({
                    server: httpServer,
                    id: 'srv',
                    auth: () =>
                        new Promise<boolean>((decide) => {
                            pending.push(decide);
                            if (pending.length === 2) resolve();
                        }),
                    logger: (level, m) => logs.push(`${level}: ${m}`),
                }),
            );
            server.connect();
        });
        const first = track(new SocketClient({ url, id: 'phone', reconnection: false, logger: quiet }));
        const second = track(new SocketClient({ url, id: 'phone', reconnection: false, logger: quiet }));
        const c1 = first.connect();
        const c2 = second.connect();
        c2.catch(() => undefined);
        await waiting;
        pending[0](true);
        await c1;
        pending[1](true);
        await expect(c2).to.be.rejectedWith(RemoteAuthError, /already has a client with the endpoint id phone$/);
        expect(logs.map((l) => l.replace(/from \S+ /, 'from ADDR '))).to.deep.equal([
            'warn: @openhps/remote srv: refused a socket.io client from ADDR (endpoint phone is already connected)',
        ]);
    });

    it('an invalid endpoint id is logged with its problem; a token that is not a string reaches the auth function as none; the client file is not served', async () => {
        const logs: string[] = [];
        const tokens: unknown[] = [];
        const server = track(
            new SocketServer({
                server: httpServer,
                id: 'srv',
                auth: (token) => {
                    tokens.push(token);
                    return false;
                },
                logger: (level, m) => logs.push(`${level}: ${m}`),
            }),
        );
        await server.connect();
        const refusal = async (auth: Record<string, unknown>) => {
            const raw = ioClient(`${url}/openhps`, { auth, transports: ['websocket'], reconnection: false });
            try {
                return (await new Promise<Error>((r) => raw.once('connect_error', r))).message;
            } finally {
                raw.disconnect();
            }
        };
        expect(await refusal({ endpoint: 'a/b' })).to.equal('invalid endpoint');
        expect(await refusal({ endpoint: 'n', token: 42 })).to.equal('unauthorized');
        expect(tokens).to.deep.equal([undefined]);
        expect(logs.map((l) => l.replace(/from \S+ /, 'from ADDR '))).to.deep.equal([
            'warn: @openhps/remote srv: refused a socket.io client from ADDR (its endpoint id contains "/")',
            'warn: @openhps/remote srv: refused a socket.io client from ADDR (bad or missing token)',
        ]);
        const res = await new Promise<http.IncomingMessage>((r) => http.get(`${url}/socket.io/socket.io.js`, r));
        res.resume();
        expect(res.statusCode).to.equal(400);
    });

    it('a client sends nothing before it is connected, and logs nothing for it', async () => {
        const logs: string[] = [];
        const client = track(new SocketClient({ url, id: 'early', logger: (level, m) => logs.push(`${level}: ${m}`) }));
        client.sendEvent('n', 'completed', { frameUID: 'f' });
        expect(client.stats.sent).to.equal(1);
        expect(logs).to.deep.equal([]);
    });

    it('drops a message that is not text or bytes; reads bytes; an oversized message is dropped, not a disconnection', async () => {
        const server = track(new SocketServer({ server: httpServer, id: 'srv', maxMessageSize: 1000, logger: quiet }));
        await server.exposeService(await service(1), { name: 'objects' });
        const raw = ioClient(`${url}/openhps`, { auth: { endpoint: 'raw' }, transports: ['websocket'] });
        try {
            await new Promise<void>((r) => raw.once('connect', () => r()));
            const answers: any[] = [];
            raw.on('openhps', (d: string) => answers.push(JSON.parse(d)));
            let drop = nextDrop(server);
            raw.emit('openhps', 42);
            expect(await drop).to.deep.equal({ reason: 'malformed', detail: 'a socket.io message of type number' });
            drop = nextDrop(server);
            raw.emit('openhps', { kind: 'service' });
            expect(await drop).to.deep.equal({ reason: 'malformed', detail: 'a socket.io message of type object' });
            const call = (id: string, pad = '') =>
                JSON.stringify({ v: PROTOCOL_VERSION, kind: 'service', uid: 'objects', from: 'raw', id, method: 'count', args: [], pad });
            const answered = new Promise<void>((r) => raw.once('openhps', () => r()));
            raw.emit('openhps', Buffer.from(call('bytes')));
            await answered;
            expect(answers.map((a) => [a.id, a.result])).to.deep.equal([['bytes', 1]]);
            // 1 500 bytes: above maxMessageSize, below socket.io's limit (twice it)
            drop = nextDrop(server);
            raw.emit('openhps', call('big', 'x'.repeat(1500)));
            expect((await drop).reason).to.equal('oversize');
            expect(raw.connected).to.equal(true);
            expect(server.clientCount).to.equal(1);
        } finally {
            raw.disconnect();
        }
    });

    it('the client drops a message from the server that is not text or bytes, and maps its refusals', async () => {
        const io = new IOServer(httpServer, { serveClient: false });
        let refuseWith: string | undefined;
        io.of('/openhps').use((_s, next) => (refuseWith ? next(new Error(refuseWith)) : next()));
        io.of('/openhps').on('connection', (s) => {
            s.emit('openhps', 7);
            s.emit('openhps', true);
        });
        try {
            const client = track(new SocketClient({ url, id: 'c', reconnection: false, logger: quiet }));
            const drops: { reason: string; detail: string }[] = [];
            const two = new Promise<void>((r) =>
                client.on('drop', (d: { reason: string; detail: string }) => {
                    drops.push(d);
                    if (drops.length === 2) r();
                }),
            );
            await client.connect();
            await two;
            expect(drops).to.deep.equal([
                { reason: 'malformed', detail: 'a socket.io message of type number' },
                { reason: 'malformed', detail: 'a socket.io message of type boolean' },
            ]);
            const refusedBy = async (message: string) => {
                refuseWith = message;
                const c = track(new SocketClient({ url, id: 'c2', reconnection: false, logger: quiet }));
                const e = await c.connect().then(
                    () => undefined,
                    (err) => err,
                );
                return e;
            };
            const invalid = await refusedBy('invalid endpoint');
            expect(invalid).to.be.instanceOf(RemoteAuthError);
            expect(invalid.message).to.equal(`The socket.io server at ${url} refused the endpoint id c2`);
            const inUse = await refusedBy('endpoint in use');
            expect(inUse).to.be.instanceOf(RemoteAuthError);
            expect(inUse.message).to.equal(`The socket.io server at ${url} already has a client with the endpoint id c2`);
            const other = await refusedBy('maintenance');
            expect(other).to.be.instanceOf(RemoteError);
            expect(other).to.not.be.instanceOf(RemoteAuthError);
            expect(other.message).to.equal(`Cannot connect to ${url}: maintenance`);
            expect(other.cause.message).to.equal('maintenance');
        } finally {
            io.disconnectSockets(true);
            io.engine.close();
        }
    });

    it('a lost connection: the client reconnects and sends the waiting request again; the call resolves once', async () => {
        const server = track(new SocketServer({ server: httpServer, id: 'srv', logger: quiet }));
        const objects = await service(2);
        await server.exposeService(objects, { name: 'objects' });
        const client = track(new SocketClient({ url, id: 'c', reconnectionDelay: 20, ackTimeout: 60000, logger: quiet }));
        const remote = new RemoteService(client, 'objects');
        expect(await remote.count()).to.equal(2);
        // the server's socket goes away under the client (a transport close: socket.io reconnects)
        const reconnected = new Promise<void>((r) => client.once('reconnect', () => r()));
        const serverSocket = server.nsp!.sockets.get(client.socket!.id!)!;
        serverSocket.conn.close();
        const call = remote.count();
        await reconnected;
        expect(await call).to.equal(2);
        expect(client.stats.reconnects).to.equal(1);
        expect(client.stats.retries).to.equal(1);
        expect(client.stats.lateResponses).to.equal(0);
    });

    it('a connection lost while the server is down: the client keeps trying (its failed attempts do not end it) and reconnects when the server is back', async () => {
        const server = track(new SocketServer({ server: httpServer, id: 'srv', logger: quiet }));
        await server.exposeService(await service(2), { name: 'objects' });
        const client = track(new SocketClient({ url, id: 'c', reconnectionDelay: 20, logger: quiet }));
        const remote = new RemoteService(client, 'objects');
        expect(await remote.count()).to.equal(2);
        const port = (httpServer.address() as AddressInfo).port;
        const failed = new Promise<void>((r) => client.socket!.io.once('reconnect_error', () => r()));
        httpServer.close(); // no new connections
        server.nsp!.sockets.get(client.socket!.id!)!.conn.close();
        await failed;
        const reconnected = new Promise<void>((r) => client.once('reconnect', () => r()));
        await new Promise<void>((r) => httpServer.listen(port, '127.0.0.1', () => r()));
        await reconnected;
        expect(await remote.count()).to.equal(2);
        expect(client.stats.reconnects).to.equal(1);
    });

    it('close disconnects the clients and leaves the http server to its owner: a new SocketServer serves on it', async () => {
        const server = new SocketServer({ server: httpServer, id: 'srv', logger: quiet });
        await server.exposeService(await service(1), { name: 'objects' });
        const client = track(new SocketClient({ url, id: 'c', reconnection: false, logger: quiet }));
        expect(await new RemoteService(client, 'objects').count()).to.equal(1);
        const disconnected = new Promise<string>((r) => client.socket!.once('disconnect', (reason) => r(reason)));
        await server.close();
        expect(await disconnected).to.equal('io server disconnect');
        expect(server.clientCount).to.equal(0);
        expect(httpServer.listening).to.equal(true);
        const again = track(new SocketServer({ server: httpServer, id: 'srv2', path: '/second', logger: quiet }));
        await again.exposeService(await service(3), { name: 'objects' });
        const next = track(new SocketClient({ url, path: '/second', id: 'c2', logger: quiet }));
        expect(await new RemoteService(next, 'objects').count()).to.equal(3);
        // a server that never connected closes, and sends nothing
        const idleLogs: string[] = [];
        const idle = new SocketServer({ server: httpServer, id: 'idle', logger: (level, m) => idleLogs.push(`${level}: ${m}`) });
        idle.sendEvent('x', 'e', 1);
        expect(idle.stats.sent).to.equal(1);
        expect(idleLogs).to.deep.equal([]);
        await idle.close();
    });

    it('a response to a client that is gone is not sent to anyone; events go to every client', async () => {
        const logs: string[] = [];
        const server = track(new SocketServer({ server: httpServer, id: 'srv', logger: (level, m) => logs.push(`${level}: ${m}`) }));
        await server.connect();
        const got: string[] = [];
        const frames: string[] = [];
        const clients = ['c1', 'c2'].map((id) => track(new SocketClient({ url, id, logger: quiet })));
        for (const c of clients) {
            await c.connect();
            c.socket!.on('openhps', (d: string) => frames.push(`${c.id}:${JSON.parse(d).kind}`));
            await c.watchService('objects', (event, payload) => got.push(`${c.id}:${event}:${JSON.stringify(payload)}`));
        }
        const both = new Promise<void>((r) => {
            let n = 0;
            for (const c of clients) c.socket!.once('openhps', () => ++n === 2 && r());
        });
        // a response to an endpoint that is not connected (its client went away), then an event
        (server as any).send({ v: PROTOCOL_VERSION, kind: 'response', uid: 'objects', from: 'srv', to: 'nobody', id: 'x', ok: true });
        server.sendEvent('objects', 'insert', ['u1']);
        await both;
        expect(got.sort()).to.deep.equal(['c1:insert:["u1"]', 'c2:insert:["u1"]']);
        expect(frames.sort()).to.deep.equal(['c1:event', 'c2:event']);
        expect(logs).to.deep.equal([]);
        // a response goes to the client it is addressed to only (each socket delivers in order: the
        // event sent after it arrives last)
        frames.length = 0;
        const events = Promise.all(
            clients.map((c) => new Promise<void>((r) => c.socket!.on('openhps', (d: string) => JSON.parse(d).kind === 'event' && r()))),
        );
        (server as any).send({ v: PROTOCOL_VERSION, kind: 'response', uid: 'objects', from: 'srv', to: 'c1', id: 'y', ok: true });
        server.sendEvent('objects', 'delete', ['u1']);
        await events;
        expect(frames.sort()).to.deep.equal(['c1:event', 'c1:response', 'c2:event']);
        expect(logs).to.deep.equal([]);
    });
});

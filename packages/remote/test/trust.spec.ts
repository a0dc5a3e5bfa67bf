import { expect } from 'chai';
import * as http from 'http';
import { AddressInfo } from 'net';
import * as mqtt from 'mqtt';
import { io as ioClient } from 'socket.io-client';
import { CallbackSinkNode, DataFrame, DataObject, DataObjectService, MemoryDataService, ModelBuilder } from '@openhps/core';
import {
    MQTTClient,
    PROTOCOL_VERSION,
    RemoteAuthError,
    RemoteBusyError,
    RemoteClosedError,
    RemoteEndpoint,
    RemoteContext,
    RemoteForbiddenError,
    RemoteIdentifierError,
    RemoteService,
    RemoteSinkNode,
    RemoteSourceNode,
    SocketClient,
    SocketServer,
    identifierProblem,
    decodeValue,
} from '../src';
import { testServices } from '../../../test/services';
import { waitFor } from './helpers';

const quiet = () => undefined;
let seq = 0;
/** A prefix of its own per test, so retained or late messages of one test never reach another. */
const newPrefix = () => `openhps-trust-${process.pid}-${Date.now()}-${++seq}`;

/** Resolve with the next `drop` event of an endpoint. */
function nextDrop(e: RemoteEndpoint): Promise<{ reason: string; detail: string }> {
    return new Promise((resolve) => e.once('drop', resolve));
}

async function objectService(n = 2): Promise<DataObjectService<DataObject>> {
    const service = new DataObjectService(new MemoryDataService(DataObject));
    for (let i = 0; i < n; i++) await service.insert(`obj-${i}`, new DataObject(`obj-${i}`, `object ${i}`));
    return service;
}

describe('remote trust: identifiers are data, never topic syntax', function () {
    this.timeout(20000);

    it('identifierProblem names what is wrong; endpoints refuse such ids locally with a RemoteIdentifierError', async () => {
        expect(identifierProblem('fusion-1.a_b')).to.equal(undefined);
        expect(identifierProblem('#')).to.equal('contains "#"');
        expect(identifierProblem('a/b')).to.equal('contains "/"');
        expect(identifierProblem('$SYS')).to.equal('contains "$"');
        expect(identifierProblem('a+')).to.equal('contains "+"');
        expect(identifierProblem('a\u0000b')).to.equal('contains control character U+0000');
        expect(identifierProblem('a\nb')).to.equal('contains control character U+000A');
        expect(identifierProblem('')).to.equal('is empty');
        expect(identifierProblem('x'.repeat(257))).to.equal('is longer than 256 characters (257)');
        expect(() => new MQTTClient({ id: 'a/b', logger: quiet })).to.throw(RemoteIdentifierError, /endpoint id "a\/b" contains "\/"/);
        expect(() => new MQTTClient({ prefix: 'x/#', logger: quiet })).to.throw(RemoteIdentifierError, /prefix/);
        const c = new MQTTClient({ logger: quiet });
        await expect(
            c.registerNode('in/#', { onRemotePush: async () => undefined, onRemotePull: async () => undefined, onRemoteEvent: quiet }),
        ).to.be.rejectedWith(RemoteIdentifierError, /node uid "in\/#" contains "\/"/);
        await expect(c.request('service', 'svc+', { method: 'count', args: [] })).to.be.rejectedWith(RemoteIdentifierError, /service name/);
        await c.close();
    });

    describe('over Mosquitto', () => {
        let broker: string;
        let prefix: string;
        let server: MQTTClient;
        let client: MQTTClient;
        let raw: mqtt.MqttClient;
        const seen: { topic: string; msg: any }[] = [];

        beforeEach(async () => {
            broker = (await testServices.mqtt()).url;
            prefix = newPrefix();
            seen.length = 0;
            server = new MQTTClient({ url: broker, prefix, id: 'server', clientId: `server-${prefix}`, logger: quiet });
            client = new MQTTClient({ url: broker, prefix, id: 'client', clientId: `client-${prefix}`, ackTimeout: 500, logger: quiet });
            await server.exposeService(await objectService(), { name: 'objects' });
            raw = await mqtt.connectAsync(broker, { clientId: `rogue-${prefix}` });
            await raw.subscribeAsync(`${prefix}/#`, { qos: 1 });
            raw.on('message', (topic, payload) => seen.push({ topic, msg: JSON.parse(payload.toString()) }));
        });

        afterEach(async () => {
            await raw?.endAsync();
            await client?.close();
            await server?.close();
        });

        it('drops and counts a QoS-1 request with from "#", never answers it, stays connected; the next call resolves', async () => {
            let disconnects = 0;
            server.client!.on('close', () => disconnects++);
            const objects = new RemoteService<DataObject>(client, 'objects');
            expect(await objects.count()).to.equal(2);
            const dropped = nextDrop(server);
            const evil = { v: PROTOCOL_VERSION, kind: 'service', uid: 'objects', from: '#', id: 'evil-1', method: 'count', args: [] };
            await raw.publishAsync(`${prefix}/objects/service/rogue`, JSON.stringify(evil), { qos: 1 });
            expect(await dropped).to.deep.include({ reason: 'invalid' });
            expect(server.stats.droppedBy.invalid).to.equal(1);
            // The server handles its messages in order and the broker its publishes: had it
            // answered the bad request, that answer would reach the broker before these, and a
            // publish to a wildcard topic makes the broker disconnect it.
            for (let i = 0; i < 20; i++) expect(await objects.count()).to.equal(2);
            expect(disconnects).to.equal(0);
            expect(server.stats.reconnects).to.equal(0);
            expect(client.stats.retries).to.equal(0);
            // the observer's copies of the 21 responses come on its own connection, maybe after the client's
            const responses = () => seen.filter((s) => s.msg.kind === 'response').length;
            await waitFor(() => responses() >= 21, raw, 'message');
            expect(seen.filter((s) => s.msg.id === 'evil-1' && s.msg.kind === 'response')).to.deep.equal([]);
            expect(responses()).to.equal(21);
        });

        it('drops a message whose from differs from its topic sender level, and a response whose to differs from its topic', async () => {
            const good = { v: PROTOCOL_VERSION, kind: 'service', uid: 'objects', from: 'client', id: 'spoof-1', method: 'count', args: [] };
            let dropped = nextDrop(server);
            await raw.publishAsync(`${prefix}/objects/service/rogue`, JSON.stringify(good), { qos: 1 });
            expect((await dropped).detail).to.contain('claims to be from client on the link of rogue');
            dropped = nextDrop(server);
            const response = { ...good, kind: 'response', ok: true, from: 'rogue', to: 'someone-else' };
            await raw.publishAsync(`${prefix}/objects/response/server/rogue`, JSON.stringify(response), { qos: 1 });
            expect((await dropped).detail).to.contain('a response message to someone-else on the topic of server');
            expect(server.stats.droppedBy.invalid).to.equal(2);
            expect(seen.filter((s) => s.msg.kind === 'response' && s.msg.from !== 'rogue')).to.deep.equal([]);
        });
    });

    describe('over socket.io', () => {
        let httpServer: http.Server;
        let server: SocketServer;
        let url: string;

        beforeEach(async () => {
            httpServer = http.createServer();
            await new Promise<void>((r) => httpServer.listen(0, '127.0.0.1', () => r()));
            url = `http://127.0.0.1:${(httpServer.address() as AddressInfo).port}`;
            server = new SocketServer({ server: httpServer, id: 'server', logger: quiet });
            await server.exposeService(await objectService(), { name: 'objects' });
        });

        afterEach(async () => {
            await server.close();
            await new Promise((r) => httpServer.close(r));
        });

        it('refuses a handshake endpoint id with topic syntax, and a second client claiming a connected endpoint id', async () => {
            const bad = ioClient(`${url}/openhps`, { auth: { endpoint: '#' }, transports: ['websocket'], reconnection: false });
            const err = await new Promise<Error>((r) => bad.once('connect_error', r));
            expect(err.message).to.equal('invalid endpoint');
            bad.disconnect();
            const first = new SocketClient({ url, id: 'phone', logger: quiet });
            await first.connect();
            const second = new SocketClient({ url, id: 'phone', reconnection: false, logger: quiet });
            await expect(second.connect()).to.be.rejectedWith(RemoteAuthError, /already has a client with the endpoint id phone/);
            expect(server.refused).to.equal(2);
            const objects = new RemoteService(first, 'objects');
            expect(await objects.count()).to.equal(2);
            await second.close();
            await first.close();
        });

        it('drops a message whose from differs from the endpoint bound at the handshake', async () => {
            const raw = ioClient(`${url}/openhps`, { auth: { endpoint: 'rogue' }, transports: ['websocket'] });
            await new Promise<void>((r) => raw.once('connect', () => r()));
            const answers: string[] = [];
            raw.on('openhps', (d: string) => answers.push(d));
            const dropped = nextDrop(server);
            raw.emit(
                'openhps',
                JSON.stringify({
                    v: PROTOCOL_VERSION,
                    kind: 'service',
                    uid: 'objects',
                    from: 'phone',
                    id: 's1',
                    method: 'count',
                    args: [],
                }),
            );
            expect((await dropped).detail).to.contain('claims to be from phone on the link of rogue');
            expect(server.stats.droppedBy.invalid).to.equal(1);
            // the same socket, honest: answered
            raw.emit(
                'openhps',
                JSON.stringify({
                    v: PROTOCOL_VERSION,
                    kind: 'service',
                    uid: 'objects',
                    from: 'rogue',
                    id: 's2',
                    method: 'count',
                    args: [],
                }),
            );
            await new Promise<void>((r) => raw.once('openhps', () => r()));
            expect(answers.map((a) => JSON.parse(a))).to.deep.equal([
                { v: PROTOCOL_VERSION, kind: 'response', uid: 'objects', from: 'server', to: 'rogue', id: 's2', ok: true, result: 2 },
            ]);
            raw.disconnect();
        });
    });
});

describe('remote trust: authorisation', function () {
    this.timeout(20000);

    describe('over Mosquitto', () => {
        let broker: string;
        let prefix: string;
        let server: MQTTClient;
        let client: MQTTClient;
        let local: DataObjectService<DataObject>;
        let raw: mqtt.MqttClient;

        beforeEach(async () => {
            broker = (await testServices.mqtt()).url;
            prefix = newPrefix();
            local = await objectService();
            server = new MQTTClient({ url: broker, prefix, id: 'server', clientId: `server-${prefix}`, logger: quiet });
            client = new MQTTClient({ url: broker, prefix, id: 'client', clientId: `client-${prefix}`, logger: quiet });
            raw = await mqtt.connectAsync(broker, { clientId: `rogue-${prefix}` });
        });

        afterEach(async () => {
            await raw?.endAsync();
            await client?.close();
            await server?.close();
        });

        it("exposes a service read-only by default: an outsider's deleteAll and insert are refused and the data is unchanged", async () => {
            await server.exposeService(local, { name: 'objects' });
            const objects = new RemoteService<DataObject>(client, 'objects');
            await expect(objects.deleteAll()).to.be.rejectedWith(
                RemoteForbiddenError,
                /deleteAll of service objects cannot be called remotely \(the service is exposed read-only/,
            );
            await expect(objects.insert('obj-0', new DataObject('obj-0', 'overwritten'))).to.be.rejectedWith(
                RemoteForbiddenError,
                /insert/,
            );
            await expect(objects.delete('obj-1')).to.be.rejectedWith(RemoteForbiddenError, /delete/);
            expect(server.stats.droppedBy['forbidden-method']).to.equal(3);
            expect(await local.count()).to.equal(2);
            expect((await local.findByUID('obj-0'))!.displayName).to.equal('object 0');
            // reading still works
            expect((await objects.findAll()).map((o) => o.uid).sort()).to.deep.equal(['obj-0', 'obj-1']);
            expect((await objects.findByUID('obj-1'))!.displayName).to.equal('object 1');
        });

        it('allowWrites with an authorize hook: the hook sees the topic-proven sender and decides each call', async () => {
            const contexts: Omit<RemoteContext, 'endpoint'>[] = [];
            await server.exposeService(local, {
                name: 'objects',
                allowWrites: true,
                authorize: ({ endpoint, ...ctx }) => {
                    contexts.push(ctx);
                    return ctx.method === 'count' || ctx.sender === 'editor';
                },
            });
            const editorLink = new MQTTClient({ url: broker, prefix, id: 'editor', clientId: `editor-${prefix}`, logger: quiet });
            try {
                await new RemoteService<DataObject>(editorLink, 'objects').insert('obj-2', new DataObject('obj-2', 'by the editor'));
                const objects = new RemoteService<DataObject>(client, 'objects');
                await expect(objects.deleteAll()).to.be.rejectedWith(
                    RemoteForbiddenError,
                    /Calling deleteAll of service objects is not authorised for client/,
                );
                expect(await objects.count()).to.equal(3);
                expect(server.stats.droppedBy.unauthorized).to.equal(1);
                expect(contexts).to.deep.equal([
                    { sender: 'editor', proven: true, kind: 'service', uid: 'objects', method: 'insert' },
                    { sender: 'client', proven: true, kind: 'service', uid: 'objects', method: 'deleteAll' },
                    { sender: 'client', proven: true, kind: 'service', uid: 'objects', method: 'count' },
                ]);
                expect(await local.count()).to.equal(3);
            } finally {
                await editorLink.close();
            }
        });

        it('ignores a forged response that arrives first (and forged events); the real response resolves the call', async () => {
            const forgedSeen = nextDrop(client);
            const count = local.count.bind(local);
            // the real answer waits until the client has dropped the forged one: the forger always wins the race
            local.count = async (q?: any) => {
                await forgedSeen;
                return count(q);
            };
            await server.exposeService(local, { name: 'objects' });
            await raw.subscribeAsync(`${prefix}/objects/service/+`, { qos: 1 });
            raw.on('message', (_topic, payload) => {
                const req = JSON.parse(payload.toString());
                const forged = {
                    v: PROTOCOL_VERSION,
                    kind: 'response',
                    uid: 'objects',
                    from: 'rogue',
                    to: req.from,
                    id: req.id,
                    ok: true,
                    result: 999,
                };
                raw.publish(`${prefix}/objects/response/${req.from}/rogue`, JSON.stringify(forged), { qos: 1 });
            });
            const objects = new RemoteService<DataObject>(client, 'objects', { endpoint: 'server' });
            expect(await objects.count()).to.equal(2);
            expect((await forgedSeen).reason).to.equal('unexpected-sender');
            expect(client.stats.droppedBy['unexpected-sender']).to.equal(1);

            // events: only from the endpoint the service lives at
            const inserted: string[] = [];
            objects.on('insert', (uid: string) => inserted.push(uid));
            await objects.watch();
            const forgedEvent = nextDrop(client);
            const event = { v: PROTOCOL_VERSION, kind: 'event', uid: 'objects', from: 'rogue', event: 'insert', payload: ['forged'] };
            await raw.publishAsync(`${prefix}/objects/event/rogue`, JSON.stringify(event), { qos: 1 });
            expect((await forgedEvent).detail).to.contain('event insert of objects from rogue; only server is listened to');
            const real = new Promise<void>((r) => objects.once('insert', () => r()));
            await local.insert('obj-9', new DataObject('obj-9'));
            await real;
            expect(inserted).to.deep.equal(['obj-9']);
        });

        it('node pushes are authorised per sender, and a node listens to events of its remoteEndpoint only', async () => {
            const received: string[] = [];
            server = new MQTTClient({
                url: broker,
                prefix,
                id: 'server',
                clientId: `server-${prefix}`,
                logger: quiet,
                authorize: (ctx) => ctx.kind !== 'push' || ctx.sender === 'client',
            });
            const consumer = await ModelBuilder.create()
                .from(new RemoteSourceNode({ uid: 'stream', transport: server, remoteEndpoint: 'client' }))
                .to(new CallbackSinkNode((f) => void received.push((f as DataFrame).source!.uid)))
                .build();
            const otherLink = new MQTTClient({ url: broker, prefix, id: 'other', clientId: `other-${prefix}`, logger: quiet });
            const producers = await Promise.all(
                [client, otherLink].map((transport) =>
                    ModelBuilder.create()
                        .from()
                        .to(new RemoteSinkNode({ uid: 'stream', transport, remoteEndpoint: 'server' }))
                        .build(),
                ),
            );
            try {
                await producers[0].push(new DataFrame(new DataObject('from-client')));
                const err = await producers[1].push(new DataFrame(new DataObject('from-other'))).then(
                    () => undefined,
                    (e) => e,
                );
                expect(err?.message).to.contain('A push of node stream is not authorised for other');
                expect(err.cause).to.be.instanceOf(RemoteForbiddenError); // the model's NodeError wraps it
                expect(received).to.deep.equal(['from-client']);
                // a completed event of another endpoint than client does not reach the consumer's source
                const dropped = nextDrop(server);
                const forged = {
                    v: PROTOCOL_VERSION,
                    kind: 'event',
                    uid: 'stream',
                    from: 'rogue',
                    event: 'completed',
                    payload: { frameUID: 'x' },
                };
                await raw.publishAsync(`${prefix}/stream/event/rogue`, JSON.stringify(forged), { qos: 1 });
                expect((await dropped).detail).to.contain('event completed of stream from rogue; only client is listened to');
            } finally {
                for (const m of producers) await m.destroy();
                await consumer.destroy();
                await otherLink.close();
            }
        });

        it('drops a retained request: endpoints never retain, so it is replayed injection', async () => {
            const evil = {
                v: PROTOCOL_VERSION,
                kind: 'service',
                uid: 'objects',
                from: 'rogue',
                id: 'retained-1',
                method: 'count',
                args: [],
            };
            await raw.publishAsync(`${prefix}/objects/service/rogue`, JSON.stringify(evil), { qos: 1, retain: true });
            const dropped = nextDrop(server);
            await server.exposeService(local, { name: 'objects' });
            expect((await dropped).detail).to.contain('a retained message');
            await raw.publishAsync(`${prefix}/objects/service/rogue`, '', { qos: 1, retain: true }); // clear it
            expect(server.stats.received).to.equal(0);
        });
    });

    describe('over socket.io', () => {
        let httpServer: http.Server;
        let server: SocketServer;
        let url: string;
        let local: DataObjectService<DataObject>;
        const contexts: Omit<RemoteContext, 'endpoint'>[] = [];

        beforeEach(async () => {
            contexts.length = 0;
            httpServer = http.createServer();
            await new Promise<void>((r) => httpServer.listen(0, '127.0.0.1', () => r()));
            url = `http://127.0.0.1:${(httpServer.address() as AddressInfo).port}`;
            server = new SocketServer({
                server: httpServer,
                id: 'server',
                logger: quiet,
                // each token proves one identity and is bound to one endpoint id
                auth: (token, endpoint) =>
                    token === 'alice-token' && endpoint === 'alice'
                        ? 'user:alice'
                        : token === 'bob-token' && endpoint === 'bob'
                          ? 'user:bob'
                          : false,
                authorize: ({ endpoint, ...ctx }) => {
                    contexts.push(ctx);
                    return ctx.method !== 'deleteAll' || ctx.identity === 'user:alice';
                },
            });
            local = await objectService();
            await server.exposeService(local, { name: 'objects', allowWrites: true });
        });

        afterEach(async () => {
            await server.close();
            await new Promise((r) => httpServer.close(r));
        });

        it('the authorize hook gets the identity the handshake proved; a token works only for its endpoint id', async () => {
            const mallory = new SocketClient({ url, id: 'mallory', token: 'alice-token', reconnection: false, logger: quiet });
            await expect(mallory.connect()).to.be.rejectedWith(RemoteAuthError, /refused the token/);
            await mallory.close();
            const bob = new SocketClient({ url, id: 'bob', token: 'bob-token', logger: quiet });
            const alice = new SocketClient({ url, id: 'alice', token: 'alice-token', logger: quiet });
            try {
                await expect(new RemoteService(bob, 'objects').deleteAll()).to.be.rejectedWith(
                    RemoteForbiddenError,
                    /not authorised for bob/,
                );
                expect(await local.count()).to.equal(2);
                await new RemoteService(alice, 'objects').deleteAll();
                expect(await local.count()).to.equal(0);
                expect(contexts).to.deep.equal([
                    { sender: 'bob', proven: true, identity: 'user:bob', kind: 'service', uid: 'objects', method: 'deleteAll' },
                    { sender: 'alice', proven: true, identity: 'user:alice', kind: 'service', uid: 'objects', method: 'deleteAll' },
                ]);
            } finally {
                await alice.close();
                await bob.close();
            }
        });

        it('a request addressed to one client goes to it only, and only its response is accepted', async () => {
            const phone = new SocketClient({ url, id: 'alice', token: 'alice-token', logger: quiet });
            await phone.exposeService(await objectService(5), { name: 'phone-objects' });
            const rogue = ioClient(`${url}/openhps`, { auth: { token: 'bob-token', endpoint: 'bob' }, transports: ['websocket'] });
            await new Promise<void>((r) => rogue.once('connect', () => r()));
            const rogueGot: string[] = [];
            rogue.on('openhps', (d: string) => rogueGot.push(d));
            try {
                const remote = new RemoteService(server, 'phone-objects', { endpoint: 'alice' });
                expect(await remote.count()).to.equal(5);
                expect(rogueGot).to.deep.equal([]);
            } finally {
                rogue.disconnect();
                await phone.close();
            }
        });
    });
});

/** Node's gc, switched on at run time (mocha is not started with --expose-gc). */
function gc(): void {
    require('v8').setFlagsFromString('--expose-gc');
    const collect = require('vm').runInNewContext('gc') as () => void;
    collect();
    collect();
}

describe('remote trust: bounded memory and isolated listeners', function () {
    this.timeout(120000);

    describe('limits and listeners over Mosquitto', () => {
        let broker: string;
        let prefix: string;
        let mqttServer: MQTTClient | undefined;
        let mqttClient: MQTTClient | undefined;

        beforeEach(async () => {
            broker = (await testServices.mqtt()).url;
            prefix = newPrefix();
        });

        afterEach(async () => {
            await mqttClient?.close();
            await mqttServer?.close();
            mqttClient = mqttServer = undefined;
        });

        it('maxPending: a request past the limit rejects with a RemoteBusyError and is not sent', async () => {
            mqttClient = new MQTTClient({ url: broker, prefix, id: 'client', maxPending: 2, logger: quiet });
            const waiting = [
                mqttClient.request('service', 'nobody', { method: 'count', args: [] }),
                mqttClient.request('service', 'nobody', { method: 'count', args: [] }),
            ];
            for (const w of waiting) w.catch(() => undefined);
            await expect(mqttClient.request('service', 'nobody', { method: 'count', args: [] })).to.be.rejectedWith(
                RemoteBusyError,
                /2 requests of client are waiting for their answers \(maxPending 2\)/,
            );
            expect(mqttClient.pendingRequests).to.equal(2);
            await mqttClient.close();
            for (const w of waiting) await expect(w).to.be.rejectedWith(RemoteClosedError);
        });

        it('maxInFlight: a call past the limit is answered with a RemoteBusyError, not run; the next call resolves', async () => {
            let release!: () => void;
            const gate = new Promise<void>((r) => (release = r));
            const local = await objectService();
            const count = local.count.bind(local);
            let runs = 0;
            let started!: () => void;
            const running = new Promise<void>((r) => (started = r));
            local.count = async (q?: any) => {
                runs++;
                started();
                await gate;
                return count(q);
            };
            mqttServer = new MQTTClient({ url: broker, prefix, id: 'server', maxInFlight: 1, logger: quiet });
            await mqttServer.exposeService(local, { name: 'objects' });
            mqttClient = new MQTTClient({ url: broker, prefix, id: 'client', logger: quiet });
            const objects = new RemoteService(mqttClient, 'objects');
            const first = objects.count();
            await running;
            const busy = nextDrop(mqttServer);
            const second = objects.count();
            expect((await busy).reason).to.equal('busy');
            await expect(second).to.be.rejectedWith(RemoteBusyError, /maxInFlight 1/);
            release();
            expect(await first).to.equal(2);
            expect(await objects.count()).to.equal(2);
            expect(runs).to.equal(2);
            expect(mqttServer.inFlightCount).to.equal(0);
        });

        it('a throwing service-event listener is logged and isolated: no uncaughtException, the next call resolves', async () => {
            const local = await objectService();
            mqttServer = new MQTTClient({ url: broker, prefix, id: 'server', logger: quiet });
            await mqttServer.exposeService(local, { name: 'objects' });
            let logged!: (m: string) => void;
            const errorLogged = new Promise<string>((r) => (logged = r));
            mqttClient = new MQTTClient({ url: broker, prefix, id: 'client', logger: (level, m) => level === 'error' && logged(m) });
            const objects = new RemoteService<DataObject>(mqttClient, 'objects');
            objects.on('insert', (_uid: string, object: DataObject) => void object.getPosition()!.unit);
            await objects.watch();
            let uncaught = 0;
            const onUncaught = () => uncaught++;
            process.prependListener('uncaughtException', onUncaught);
            const raw = await mqtt.connectAsync(broker, { clientId: `rogue-${prefix}` });
            try {
                // a forged event with a plain object where a DataObject was expected
                const event = {
                    v: PROTOCOL_VERSION,
                    kind: 'event',
                    uid: 'objects',
                    from: 'rogue',
                    event: 'insert',
                    payload: ['x', { plain: true }],
                };
                await raw.publishAsync(`${prefix}/objects/event/rogue`, JSON.stringify(event), { qos: 1 });
                expect(await errorLogged).to.match(/a listener of insert on service objects failed: .*getPosition/);
                expect(await objects.count()).to.equal(2);
                expect(uncaught).to.equal(0);
                expect(mqttClient.stats.reconnects).to.equal(0);
            } finally {
                process.off('uncaughtException', onUncaught);
                await raw.endAsync();
            }
        });
    });

    it('10 000 findAll calls with distinct ids and ~300 KB results grow the heap by less than 50 MB after GC (Mosquitto)', async function () {
        this.timeout(300000);
        // 10 000 results of 301 KB through the broker: 70-110 s on this shared 2-core machine
        const broker = (await testServices.mqtt()).url;
        const prefix = newPrefix();
        const mqttServer = new MQTTClient({ url: broker, prefix, id: 'server', clientId: `server-${prefix}`, logger: quiet });
        const local = new DataObjectService(new MemoryDataService(DataObject));
        for (let i = 0; i < 10; i++) await local.insert(`big-${i}`, new DataObject(`big-${i}`, `${i}`.padEnd(30 * 1024, 'x')));
        await mqttServer.exposeService(local, { name: 'objects' });
        // the caller is a bare MQTT client: its own memory is not what is measured
        const caller = await mqtt.connectAsync(broker, { clientId: `flood-${prefix}` });
        await caller.subscribeAsync(`${prefix}/objects/response/flood/+`, { qos: 0 });
        let answered = 0;
        let answeredBytes = 0;
        let wake: (() => void) | undefined;
        caller.on('message', (_t, payload) => {
            answered++;
            answeredBytes = payload.length;
            wake?.();
        });
        let sent = 0;
        const calls = async (n: number) => {
            const target = answered + n;
            while (answered < target) {
                while (sent < target && sent - answered < 16) {
                    const req = {
                        v: PROTOCOL_VERSION,
                        kind: 'service',
                        uid: 'objects',
                        from: 'flood',
                        id: `call-${++sent}`,
                        method: 'findAll',
                        args: [],
                    };
                    caller.publish(`${prefix}/objects/service/flood`, JSON.stringify(req), { qos: 0 });
                }
                await new Promise<void>((r) => (wake = r));
            }
        };
        try {
            await calls(200);
            gc();
            const before = process.memoryUsage().heapUsed;
            const started = Date.now();
            await calls(10000);
            const ms = Date.now() - started;
            gc();
            const grown = (process.memoryUsage().heapUsed - before) / 1024 / 1024;
            const cached = mqttServer.cachedResultBytes;
            console.log(
                `      10 000 findAll answered (${Math.round(answeredBytes / 1024)} KB each) in ${ms} ms; ${(cached / 1024 / 1024).toFixed(1)} MiB of results cached; heap +${grown.toFixed(1)} MB after GC`,
            );
            expect(answered).to.equal(10200);
            expect(answeredBytes).to.be.greaterThan(300 * 1024);
            expect(grown).to.be.lessThan(50);
            expect(cached).to.be.at.most(8 * 1024 * 1024);
            expect(cached).to.be.greaterThan(7 * 1024 * 1024); // the budget is used, not skipped
            // a duplicate of an old call is not run again: it gets its outcome
            const dup = new Promise<any>((r) => caller.once('message', (_t, p) => r(JSON.parse(p.toString()))));
            caller.publish(
                `${prefix}/objects/service/flood`,
                JSON.stringify({
                    v: PROTOCOL_VERSION,
                    kind: 'service',
                    uid: 'objects',
                    from: 'flood',
                    id: 'call-1',
                    method: 'findAll',
                    args: [],
                }),
            );
            const answer = await dup;
            expect(answer).to.deep.include({ id: 'call-1', ok: false });
            expect(answer.error.message).to.match(/request call-1 \(findAll\) ran once here; its result \(\d+ bytes\) is no longer kept/);
        } finally {
            await caller.endAsync();
            await mqttServer.close();
        }
    });
});

describe('remote trust: plain values from the wire', function () {
    this.timeout(20000);

    it('decodeValue applies the forbidden-key rule to plain values, at any depth', () => {
        expect(() => decodeValue(JSON.parse('{"__proto__": {"isAdmin": true}}'))).to.throw(/Forbidden key "__proto__" at \$\.__proto__/);
        expect(() => decodeValue(JSON.parse('[1, {"a": {"constructor": {"prototype": 1}}}]'))).to.throw(
            /Forbidden key "constructor" at \$\[1\]\.a\.constructor/,
        );
        expect(() => decodeValue(JSON.parse('{"$or": [{"prototype": 1}]}'))).to.throw(
            /Forbidden key "prototype" at \$\.\$or\[0\]\.prototype/,
        );
        expect(decodeValue({ a: [{ b: 1 }], c: 'constructor' })).to.deep.equal({ a: [{ b: 1 }], c: 'constructor' });
    });

    it('an inserted {"__proto__": {"isAdmin": true}} is refused with a DeserializationError; nothing is stored', async () => {
        const broker = (await testServices.mqtt()).url;
        const prefix = newPrefix();
        const local = new DataObjectService(new MemoryDataService(DataObject));
        const server = new MQTTClient({ url: broker, prefix, id: 'server', logger: quiet });
        await server.exposeService(local, { name: 'objects', allowWrites: true });
        const raw = await mqtt.connectAsync(broker, { clientId: `rogue-${prefix}` });
        try {
            await raw.subscribeAsync(`${prefix}/objects/response/rogue/+`, { qos: 1 });
            const answer = new Promise<any>((r) => raw.once('message', (_t, p) => r(JSON.parse(p.toString()))));
            const text = `{"v":${PROTOCOL_VERSION},"kind":"service","uid":"objects","from":"rogue","id":"p1","method":"insert","args":["evil",{"uid":"evil","__proto__":{"isAdmin":true}}]}`;
            await raw.publishAsync(`${prefix}/objects/service/rogue`, text, { qos: 1 });
            const a = await answer;
            expect(a.ok).to.equal(false);
            expect(a.error.name).to.equal('DeserializationError');
            expect(a.error.message).to.contain('Forbidden key "__proto__" at $.args[1].__proto__');
            expect(server.stats.droppedBy.deserialize).to.equal(1);
            expect(await local.findByUID('evil')).to.equal(undefined);
            expect(await local.count()).to.equal(0);
            expect(({} as any).isAdmin).to.equal(undefined);
        } finally {
            await raw.endAsync();
            await server.close();
        }
    });
});

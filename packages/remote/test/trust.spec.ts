import { expect } from 'chai';
import * as http from 'http';
import { AddressInfo } from 'net';
import * as mqtt from 'mqtt';
import { io as ioClient } from 'socket.io-client';
import { DataObject, DataObjectService, MemoryDataService } from '@openhps/core';
import {
    MQTTClient,
    PROTOCOL_VERSION,
    RemoteAuthError,
    RemoteEndpoint,
    RemoteIdentifierError,
    RemoteService,
    SocketClient,
    SocketServer,
    identifierProblem,
} from '../src';
import { testServices } from '../../../test/services';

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
            expect(seen.filter((s) => s.msg.id === 'evil-1' && s.msg.kind === 'response')).to.deep.equal([]);
            expect(seen.filter((s) => s.msg.kind === 'response')).to.have.length(21);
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

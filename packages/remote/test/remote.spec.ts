import { expect } from 'chai';
import * as mqtt from 'mqtt';
import { io as ioClient } from 'socket.io-client';
import {
    CallbackSinkNode, CallbackSourceNode, DataFrame, DataObject, DataObjectService, MemoryDataService, Model, ModelBuilder,
} from '@openhps/core';
import { MQTTClient, RemoteEndpoint, RemoteError, RemoteService, RemoteSinkNode, RemoteSourceNode, SocketClient, RemoteAuthError, PROTOCOL_VERSION } from '../src';
import { Peer, waitFor } from './helpers';
import { testServices } from '../../../test/services';

const TOKEN = 'test-token-123';

for (const kind of ['mqtt', 'socket'] as const) {
    describe(`remote models in two processes over ${kind === 'mqtt' ? 'an MQTT broker' : 'socket.io'}`, function () {
        this.timeout(30000);
        const prefix = `openhps-test-${process.pid}-${Date.now()}`;
        let peer: Peer;
        let transport: RemoteEndpoint;
        let model: Model;
        const received: DataFrame[] = [];
        const completed: string[] = [];
        const errors: Error[] = [];
        let aPulled = 0;
        const url = () => `http://127.0.0.1:${peer.port}`;

        let broker = '';

        before(async function () {
            this.timeout(180000); // the peer is a child process that compiles the sources: ~50 s on a busy machine
            broker = (await testServices.mqtt()).url;
            peer = await Peer.start({ transport: kind, url: broker, prefix, token: TOKEN });
            transport =
                kind === 'mqtt'
                    ? new MQTTClient({ url: broker, prefix, ackTimeout: 1000, logger: () => undefined })
                    : new SocketClient({ url: url(), token: TOKEN, ackTimeout: 1000, logger: () => undefined });
            model = await ModelBuilder.create()
                .addService(new DataObjectService(new MemoryDataService(DataObject)))
                .addNode(new RemoteSinkNode({ uid: 'in', name: 'in', transport }))
                .from()
                .to('in')
                .from(new CallbackSourceNode(() => new DataFrame(new DataObject(`a-pulled-${++aPulled}`, 'from a'))))
                .to('in')
                .from(new RemoteSourceNode({ uid: 'out', transport }))
                .to(new CallbackSinkNode((f) => void received.push(f as DataFrame)))
                .build();
            model.on('completed', (e: any) => completed.push(e.frameUID));
            model.on('error', (e: any) => errors.push(e));
        });

        after(async () => {
            await model?.destroy();
            await transport?.close();
            await peer?.stop();
        });

        it('pushes a frame to the remote model: the push resolves after the remote end handled it, completed comes back', async () => {
            const frame = new DataFrame(new DataObject('phone-1', 'phone'));
            const done = waitFor(() => completed.includes(frame.uid), model, 'completed');
            await model.findNodeByUID('in')!.push(frame);
            await done;
            const objects = new RemoteService<DataObject>(transport, 'DataObjectService');
            const stored = await objects.findByUID('phone-1');
            expect(stored).to.be.instanceOf(DataObject);
            expect(stored!.displayName).to.equal('phone (fused)');
        });

        it('rejects the local push (and model.push) with the remote error', async () => {
            const frame = new DataFrame(new DataObject('bad-1', 'boom'));
            const err = await model.findNodeByUID('in')!.push(frame).then(() => undefined, (e) => e);
            expect(err).to.be.instanceOf(Error);
            expect(err.message).to.contain('boom at the remote end');
            await expect(model.push(new DataFrame(new DataObject('bad-2', 'boom')))).to.be.rejectedWith(/boom at the remote end/);
        });

        it('pulls from the remote model: its source answers, the frame arrives before the pull resolves', async () => {
            await model.pull();
            expect(received.map((f) => f.source!.uid)).to.include('b-pulled-1');
        });

        it('receives a push of the remote model; its push resolves after this model handled it, completed goes back', async () => {
            const reply = await peer.call('emit', { uid: 'b-pushed-1' });
            await waitFor(() => received.some((f) => f.uid === reply.frameUID), model, 'completed');
            expect(received.map((f) => f.source!.uid)).to.include('b-pushed-1');
            // completed of this model's sink travels to the remote model
            await peer.call('waitCompleted', { frameUID: reply.frameUID });
        });

        it('answers a pull of the remote model with this model\'s sources', async () => {
            const reply = await peer.call('pull', { uid: 'a-pulled-1' });
            expect(reply.stored).to.equal('from a (fused)');
        });

        it('calls the remote data service: findByUID, findAll(query), insert, count and insert events', async () => {
            const objects = new RemoteService<DataObject>(transport, 'DataObjectService');
            await objects.watch();
            const inserted: string[] = [];
            const events: [string, unknown][] = [];
            objects.on('insert', (uid: string, obj: DataObject) => {
                events.push([uid, obj]);
                inserted.push(uid);
            });
            const stored = await objects.insert('tag-7', new DataObject('tag-7', 'tag'));
            expect(stored.uid).to.equal('tag-7');
            await waitFor(() => inserted.includes('tag-7'), objects, 'insert');
            // asserted here, not in the listener, where a failure would only stop the event
            const event = events.find(([uid]) => uid === 'tag-7')!;
            expect(event[1]).to.be.instanceOf(DataObject);
            expect((event[1] as DataObject).displayName).to.equal('tag');
            const fused = await objects.findAll({ displayName: { $eq: 'phone (fused)' } });
            expect(fused.map((o) => o.uid)).to.deep.equal(['phone-1']);
            expect(await objects.findByUID('nope')).to.equal(undefined);
            expect(await objects.count()).to.be.greaterThan(2);
            await expect(objects.call('emit', 'insert')).to.be.rejectedWith(RemoteError, /cannot be called remotely/);
        });

        it('drops bad input with a counted reason and keeps the link up', async () => {
            const target = kind === 'mqtt' ? 'mqtt' : 'socket';
            let closeRaw = () => undefined as unknown;
            const good = { v: PROTOCOL_VERSION, kind: 'push', uid: 'in', from: 'rogue', id: 'r1', frameUID: 'f1', frame: { __type: 'NoSuchClass' } };
            const big = JSON.stringify({ ...good, id: 'r2', frame: { pad: 'x'.repeat(100 * 1024) } });
            if (target === 'mqtt') {
                const raw = await mqtt.connectAsync(broker);
                await raw.publishAsync(`${prefix}/in/push/rogue`, '{not json', { qos: 1 });
                await raw.publishAsync(`${prefix}/in/push/rogue`, JSON.stringify({ v: PROTOCOL_VERSION, kind: 'push' }), { qos: 1 });
                await raw.publishAsync(`${prefix}/in/push/rogue`, JSON.stringify({ ...good, uid: 'elsewhere' }), { qos: 1 });
                await raw.publishAsync(`${prefix}/in/push/rogue`, big, { qos: 1 });
                await raw.publishAsync(`${prefix}/in/push/rogue`, JSON.stringify(good), { qos: 1 });
                await raw.endAsync();
            } else {
                const raw = ioClient(`${url()}/openhps`, { auth: { token: TOKEN, endpoint: 'rogue' }, transports: ['websocket'] });
                await new Promise<void>((r) => raw.once("connect", () => r()));
                raw.emit('openhps', 42);
                raw.emit('openhps', '{not json');
                raw.emit('openhps', JSON.stringify({ v: PROTOCOL_VERSION, kind: 'push' }));
                raw.emit('openhps', JSON.stringify({ ...good, uid: 'elsewhere' }));
                raw.emit('openhps', big);
                raw.emit('openhps', JSON.stringify(good));
                raw.emit('openhps', JSON.stringify({ ...good, id: 'r3', uid: 'no-such-node' }));
                closeRaw = () => raw.disconnect();
            }
            // a frame that does not deserialise at the remote end rejects the sender's push
            await expect(transport.request('push', 'in', { frameUID: 'f2', frame: { __type: 'NoSuchClass' } })).to.be.rejectedWith(RemoteError, /did not deserialise/);
            const expected = target === 'mqtt' ? 6 : 8;
            let stats = (await peer.call('stats')).stats;
            const bad = (st: any) => st.dropped - st.droppedBy['forbidden-method'];
            for (let i = 0; i < 500 && bad(stats) < expected; i++) stats = (await peer.call('stats')).stats;
            closeRaw();
            expect(bad(stats)).to.equal(expected);
            expect(stats.droppedBy.malformed).to.equal(target === 'mqtt' ? 1 : 2);
            expect(stats.droppedBy.invalid).to.equal(target === 'mqtt' ? 2 : 1); // a uid that does not match its topic
            expect(stats.droppedBy.oversize).to.equal(1);
            expect(stats.droppedBy.deserialize).to.equal(2);
            expect(stats.droppedBy['unknown-node']).to.equal(target === 'mqtt' ? 0 : 2);
            const warnings: string[] = (await peer.call('stats')).warnings;
            expect(warnings.some((w) => w.includes('(malformed)'))).to.equal(true);
            // the link is still up
            const frame = new DataFrame(new DataObject('after-bad-input', 'phone'));
            await model.findNodeByUID('in')!.push(frame);
        });

        if (kind === 'socket') {
            it('refuses a client with a wrong token', async () => {
                const bad = new SocketClient({ url: url(), token: 'wrong', reconnection: false, logger: () => undefined });
                await expect(bad.connect()).to.be.rejectedWith(RemoteAuthError);
                await bad.close();
                const none = new SocketClient({ url: url(), reconnection: false, logger: () => undefined });
                await expect(none.connect()).to.be.rejectedWith(RemoteAuthError);
                await none.close();
                const stats = await peer.call('stats');
                expect(stats.refused).to.equal(2);
                expect(stats.warnings.join('\n')).not.to.contain('wrong');
            });
        }
    });
}

describe('MQTTClient credentials', () => {
    it('never shows the password in errors or logs', async () => {
        const logs: string[] = [];
        const client = new MQTTClient({ url: 'mqtt://alice:s3cret@127.0.0.1:1', password: 'hunter2', connectTimeout: 300, reconnectPeriod: 50, logger: (_l, m) => logs.push(m) });
        const err = await client.connect().then(() => undefined, (e) => e);
        expect(err).to.be.instanceOf(RemoteError);
        expect(err.message).to.contain('mqtt://127.0.0.1:1');
        expect(err.message + logs.join('\n')).not.to.match(/s3cret|hunter2|alice/);
        await client.close();
    });
});

import { expect } from 'chai';
import * as http from 'http';
import { AddressInfo } from 'net';
import * as mqtt from 'mqtt';
import {
    CallbackNode,
    CallbackSinkNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    DataObjectService,
    MemoryDataService,
    Model,
    ModelBuilder,
    Node,
    PullOptions,
    VirtualTimeService,
} from '@openhps/core';
import {
    MQTTClient,
    PROTOCOL_VERSION,
    RemoteEndpoint,
    RemoteError,
    RemoteNode,
    RemoteService,
    RemoteSinkNode,
    RemoteSourceNode,
    SocketClient,
    SocketServer,
} from '../src';
import { testServices } from '../../../test/services';
import { join, MemoryLink, turns } from './helpers';

// Both models of a link in this process, over a real broker or socket.io server: the remote nodes
// and services run on both ends here (remote.spec.ts runs the other end in a child process).

const quiet = () => undefined;
let seq = 0;

/**
 * Two linked endpoints `a` and `b` of one transport, and `star()`: an endpoint that reaches two
 * others with the ids `s1` and `s2` (MQTT: three clients; socket.io: the server and two clients).
 */
interface Link {
    a: RemoteEndpoint;
    b: RemoteEndpoint;
    star(): [RemoteEndpoint, RemoteEndpoint, RemoteEndpoint];
    close(): Promise<void>;
}

async function mqttLink(): Promise<Link> {
    const url = (await testServices.mqtt()).url;
    const prefix = `openhps-nodes-${process.pid}-${Date.now()}-${++seq}`;
    const made: MQTTClient[] = [];
    const make = (id: string) => {
        const c = new MQTTClient({ url, prefix, id, clientId: `${id}-${prefix}`, ackTimeout: 1000, logger: quiet });
        made.push(c);
        return c;
    };
    const a = make('a');
    return {
        a,
        b: make('b'),
        star: () => [a, make('s1'), make('s2')],
        close: async () => {
            for (const c of made) await c.close();
        },
    };
}

async function socketLink(): Promise<Link> {
    const server = http.createServer();
    await new Promise<void>((r) => server.listen(0, '127.0.0.1', () => r()));
    const url = `http://127.0.0.1:${(server.address() as AddressInfo).port}`;
    const b = new SocketServer({ server, id: 'b', ackTimeout: 1000, logger: quiet });
    await b.connect();
    const made: RemoteEndpoint[] = [];
    const make = (id: string) => {
        const c = new SocketClient({ url, id, ackTimeout: 1000, logger: quiet });
        made.push(c);
        return c;
    };
    return {
        a: make('a'),
        b,
        star: () => [b, make('s1'), make('s2')],
        close: async () => {
            for (const c of made) await c.close();
            await b.close();
            await new Promise((r) => server.close(r));
        },
    };
}

/** Resolve with the next `event` of `emitter` whose first argument passes `match`. */
function next<T>(emitter: { on: Function; off: Function }, event: string, match: (x: T) => boolean = () => true): Promise<T> {
    return new Promise((resolve) => {
        const listener = (x: T) => {
            if (!match(x)) return;
            emitter.off(event, listener);
            resolve(x);
        };
        emitter.on(event, listener);
    });
}

for (const [name, makeLink] of [
    ['an MQTT broker', mqttLink],
    ['socket.io', socketLink],
] as const) {
    describe(`remote nodes and services, both models in this process, over ${name}`, function () {
        let link: Link;
        const models: Model[] = [];
        const build = async (m: Promise<Model>) => {
            const model = await m;
            model.on('error', quiet); // asserted where a test expects one; not logged
            models.push(model);
            return model;
        };
        /**
         * Two models on the link: a, `from() -> sender`, and b, `receiver -> ...via -> a sink that
         * records the source uid of every frame` (in `seen`).
         */
        const sendTo = async (sender: Node<any, any>, receiver: Node<any, any>, ...via: Node<any, any>[]) => {
            const seen: string[] = [];
            const a = await build(ModelBuilder.create().from().to(sender).build());
            const chain = ModelBuilder.create().from(receiver);
            const b = await build(
                (via.length > 0 ? chain.via(...via) : chain).to(new CallbackSinkNode((f) => void seen.push(f.source!.uid))).build(),
            );
            return { a, b, seen };
        };

        beforeEach(async () => {
            link = await makeLink();
            models.length = 0;
        });

        afterEach(async () => {
            for (const m of models) await m.destroy();
            await link.close();
        });

        it("a push resolves after the remote model's sink handled the frame; its completed comes back; a remote error rejects the push", async () => {
            const { a, seen } = await sendTo(
                new RemoteSinkNode({ uid: 'out', transport: link.a }),
                new RemoteSourceNode({ uid: 'out', transport: link.b }),
                new CallbackNode((frame) => {
                    if (frame.source!.displayName === 'boom') throw new Error('boom at b');
                }),
            );
            const frame = new DataFrame(new DataObject('phone', 'phone'));
            const completed = next<{ frameUID: string }>(a, 'completed', (e) => e.frameUID === frame.uid);
            await a.push(frame);
            expect(seen).to.deep.equal(['phone']);
            await completed;
            const err = await a.push(new DataFrame(new DataObject('bad', 'boom'))).then(
                () => undefined,
                (e) => e,
            );
            expect(err).to.be.instanceOf(Error);
            expect(String(err.message)).to.contain('boom at b');
            expect(seen).to.deep.equal(['phone']);
            expect(link.a.stats.retries).to.equal(0);
        });

        it('a push of several frames sends each one; the remote model gets them all before the push resolves', async () => {
            const sink = new RemoteSinkNode({ uid: 'out', transport: link.a });
            const { seen } = await sendTo(sink, new RemoteSourceNode({ uid: 'out', transport: link.b }));
            await sink.push([new DataFrame(new DataObject('x1')), new DataFrame(new DataObject('x2'))]);
            expect(seen.sort()).to.deep.equal(['x1', 'x2']);
        });

        it("a pull of the remote source pulls the other model's sources with the count; the frame arrives before the pull resolves", async () => {
            const pulls: (PullOptions | undefined)[] = [];
            let n = 0;
            await build(
                ModelBuilder.create()
                    .from(
                        new CallbackSourceNode((options) => {
                            pulls.push(options);
                            return new DataFrame(new DataObject(`pulled-${++n}`));
                        }),
                    )
                    .to(new RemoteSinkNode({ uid: 'out', transport: link.a }))
                    .build(),
            );
            const seen: string[] = [];
            const b = await build(
                ModelBuilder.create()
                    .from(new RemoteSourceNode({ uid: 'out', transport: link.b }))
                    .to(new CallbackSinkNode((f) => void seen.push(f.source!.uid)))
                    .build(),
            );
            await b.pull();
            expect(seen).to.deep.equal(['pulled-1']);
            await b.findNodeByUID('out')!.pull({ count: 3 });
            // the count reaches the other model's source: three frames
            expect(seen).to.deep.equal(['pulled-1', 'pulled-2', 'pulled-3', 'pulled-4']);
            expect(pulls.map((p) => p?.count)).to.deep.equal([undefined, 3, 3, 3]);
        });

        it("a pull of a remote node goes to the remote end and to this model's own inlets", async () => {
            const local: string[] = [];
            let remotePulls = 0;
            // a: source -> RemoteNode "mid"; b: source -> RemoteNode "mid" (the pull of a reaches b's source)
            const a = await build(
                ModelBuilder.create()
                    .from(
                        new CallbackSourceNode(() => {
                            local.push('a pulled');
                            return undefined;
                        }),
                    )
                    .to(new RemoteNode({ uid: 'mid', transport: link.a }))
                    .build(),
            );
            await build(
                ModelBuilder.create()
                    .from(
                        new CallbackSourceNode(() => {
                            remotePulls++;
                            return undefined;
                        }),
                    )
                    .to(new RemoteNode({ uid: 'mid', transport: link.b }))
                    .build(),
            );
            await a.findNodeByUID('mid')!.pull();
            expect(local).to.deep.equal(['a pulled']);
            expect(remotePulls).to.equal(1);
        });

        it('frames pushed by the remote end come out of a RemoteNode; their completed goes back to the sender', async () => {
            const { a, seen } = await sendTo(
                new RemoteNode({ uid: 'mid', transport: link.a }),
                new RemoteNode({ uid: 'mid', transport: link.b }),
            );
            const frame = new DataFrame(new DataObject('through'));
            const completed = next<{ frameUID: string }>(a, 'completed', (e) => e.frameUID === frame.uid);
            await a.push(frame);
            expect(seen).to.deep.equal(['through']);
            await completed;
        });

        it("an error that reaches the remote source travels back as an error event of the sender's model", async () => {
            const source = new RemoteSourceNode({ uid: 'out', transport: link.b });
            const { a } = await sendTo(new RemoteSinkNode({ uid: 'out', transport: link.a }), source);
            const error = next<Error>(a, 'error');
            source.emitUpstream('error', new TypeError('broken sensor'));
            const got = await error;
            expect(got).to.be.instanceOf(RemoteError);
            expect((got as RemoteError).remoteName).to.equal('TypeError');
            expect(got.message).to.equal('broken sensor');
        });

        it('remoteUID is the key both ends agree on, whatever the node uids', async () => {
            const sink = new RemoteSinkNode({ uid: 'left', remoteUID: 'shared', transport: link.a });
            expect(sink.remoteUID).to.equal('shared');
            expect(sink.transport).to.equal(link.a);
            const source = new RemoteSourceNode({ uid: 'right', remoteUID: 'shared', transport: link.b });
            expect(source.remoteUID).to.equal('shared');
            expect(source.transport).to.equal(link.b);
            expect(new RemoteSourceNode({ uid: 'plain', transport: link.b }).remoteUID).to.equal('plain');
            const { seen } = await sendTo(sink, source);
            await sink.push(new DataFrame(new DataObject('keyed')));
            expect(seen).to.deep.equal(['keyed']);
        });

        it('forwardEvents false: completed stays at the receiving end; the push still resolves', async () => {
            const { a } = await sendTo(
                new RemoteSinkNode({ uid: 'out', transport: link.a }),
                new RemoteSourceNode({ uid: 'out', transport: link.b, forwardEvents: false }),
            );
            const events: string[] = [];
            a.on('completed', () => events.push('completed'));
            const sentBefore = link.b.stats.sent;
            await a.push(new DataFrame(new DataObject('quiet')));
            // a round trip after it: an event sent before would arrive before this answer
            await a.push(new DataFrame(new DataObject('quiet-2')));
            expect(events).to.deep.equal([]);
            expect(link.b.stats.sent - sentBefore).to.equal(2); // the two acknowledgements, no event
        });

        it('remoteEndpoint: pushes go to that endpoint only, and only its events are listened to', async () => {
            const [hub, s1, s2] = link.star();
            const at1: string[] = [];
            const at2: string[] = [];
            const sink = new RemoteSinkNode({ uid: 'out', transport: hub, remoteEndpoint: 's1' });
            const a = await build(ModelBuilder.create().from().to(sink).build());
            await build(
                ModelBuilder.create()
                    .from(new RemoteSourceNode({ uid: 'out', transport: s1 }))
                    .to(new CallbackSinkNode((f) => void at1.push(f.source!.uid)))
                    .build(),
            );
            const source2 = new RemoteSourceNode({ uid: 'out', transport: s2 });
            await build(
                ModelBuilder.create()
                    .from(source2)
                    .to(new CallbackSinkNode((f) => void at2.push(f.source!.uid)))
                    .build(),
            );
            for (let i = 0; i < 3; i++) await sink.push(new DataFrame(new DataObject(`for-s1-${i}`)));
            expect(at1).to.deep.equal(['for-s1-0', 'for-s1-1', 'for-s1-2']);
            expect(at2).to.deep.equal([]);
            // an event of s2's node "out" is dropped by the hub, which listens to s1 only
            const dropped = next<{ reason: string; detail: string }>(hub, 'drop');
            source2.emitUpstream('completed', { frameUID: 'from-s2' });
            const drop = await dropped;
            expect(drop.reason).to.equal('unexpected-sender');
            expect(drop.detail).to.equal('event completed of out from s2; only s1 is listened to');
            const completed: string[] = [];
            a.on('completed', (e: any) => completed.push(e.frameUID));
            const last = new DataFrame(new DataObject('for-s1-last'));
            const lastCompleted = next<{ frameUID: string }>(a, 'completed', (e) => e.frameUID === last.uid);
            await sink.push(last);
            await lastCompleted;
            expect(completed).to.deep.equal([last.uid]);
        });

        it('the model destroyed: the node stops receiving (unsubscribed), and a push to it is no longer answered there', async () => {
            const b = await build(
                ModelBuilder.create()
                    .from(new RemoteSourceNode({ uid: 'out', transport: link.b }))
                    .to(new CallbackSinkNode(() => undefined))
                    .build(),
            );
            const objects = new DataObjectService(new MemoryDataService(DataObject));
            await link.b.exposeService(objects, { name: 'objects' });
            const remote = new RemoteService<DataObject>(link.a, 'objects');
            expect(await remote.count()).to.equal(0);
            await b.destroy();
            models.splice(models.indexOf(b), 1);
            const receivedBefore = link.b.stats.received;
            link.a.request('push', 'out', { frameUID: 'f-late', frame: {} }).catch(() => undefined);
            expect(await remote.count()).to.equal(0); // a round trip after the push
            const unknown = link.b.stats.droppedBy['unknown-node'];
            if (link.b instanceof MQTTClient) {
                expect(unknown).to.equal(0); // not subscribed any more: the broker does not deliver it
                expect(link.b.stats.received - receivedBefore).to.equal(1); // the count call only
            } else {
                expect(unknown).to.equal(1); // socket.io delivers everything to the server
            }
        });

        it('RemoteService: every DataService method, arguments and results as real objects; watch() once for all listeners', async () => {
            const objects = new DataObjectService(new MemoryDataService(DataObject));
            await objects.insert('o1', new DataObject('o1', 'one'));
            await link.b.exposeService(objects, { name: 'objects', allowWrites: true });
            const remote = new RemoteService<DataObject>(link.a, 'objects');
            expect(remote.name).to.equal('objects');
            expect(remote.remoteName).to.equal('objects');
            expect(remote.transport).to.equal(link.a);
            expect(remote.endpoint).to.equal(undefined);
            const w1 = remote.watch();
            expect(remote.watch()).to.equal(w1);
            await w1;
            const inserted: [string, DataObject][] = [];
            const deleted: string[] = [];
            remote.on('insert', (uid: string, o: DataObject) => inserted.push([uid, o]));
            remote.on('delete', (uid: string) => deleted.push(uid));
            expect(remote.watch()).to.equal(w1);
            const stored = await remote.insert('o2', new DataObject('o2', 'two'));
            expect(stored).to.be.instanceOf(DataObject);
            expect(stored.displayName).to.equal('two');
            expect((await remote.findOne({ displayName: 'two' }))!.uid).to.equal('o2');
            expect((await remote.findOne())!.uid).to.be.oneOf(['o1', 'o2']);
            expect((await remote.findAll()).map((o) => o.uid).sort()).to.deep.equal(['o1', 'o2']);
            expect(await remote.count({ displayName: 'one' })).to.equal(1);
            await remote.delete('o1');
            expect(await remote.count()).to.equal(1);
            await remote.deleteAll({ displayName: 'nothing' });
            expect(await remote.count()).to.equal(1);
            await remote.deleteAll();
            expect(await remote.count()).to.equal(0);
            expect(await objects.count()).to.equal(0);
            expect(inserted.map(([uid, o]) => [uid, o.displayName])).to.deep.equal([['o2', 'two']]);
            expect(inserted[0][1]).to.be.instanceOf(DataObject);
            expect(deleted).to.include('o1');
        });

        it('RemoteService with an endpoint: calls go to it only, with `to`; a watch that failed is tried again', async () => {
            const objects = new DataObjectService(new MemoryDataService(DataObject));
            const [hub, s1, s2] = link.star();
            const other = new DataObjectService(new MemoryDataService(DataObject));
            await other.insert('x', new DataObject('x'));
            await s1.exposeService(objects, { name: 'objects' });
            await s2.exposeService(other, { name: 'objects' });
            const to1 = new RemoteService<DataObject>(hub, 'objects', { endpoint: 's1' });
            expect(to1.endpoint).to.equal('s1');
            for (let i = 0; i < 5; i++) expect(await to1.count()).to.equal(0);
            const to2 = new RemoteService<DataObject>(hub, 'objects', { endpoint: 's2' });
            for (let i = 0; i < 5; i++) expect(await to2.count()).to.equal(1);
            expect(hub.stats.droppedBy['unexpected-sender']).to.equal(0);
            const bad = new RemoteService(link.a, 'bad/name');
            const failed = bad.watch();
            await expect(failed).to.be.rejectedWith(/service name "bad\/name" contains "\/"/);
            const again = bad.watch();
            expect(again).to.not.equal(failed);
            await expect(again).to.be.rejected;
            // `build` and `destroy` listeners are the service's own: they do not watch the remote one
            const plain = new RemoteService(link.a, 'bad/name');
            plain.on('build', quiet);
            plain.on('destroy', quiet);
            expect(() => plain.on('insert', quiet)).to.not.throw();
        });
    });
}

describe('remote: an event of a node and a service with the same uid', function () {
    it('reaches both listeners; a payload that is not an array is one argument; throwing listeners are logged and isolated', async () => {
        const url = (await testServices.mqtt()).url;
        const prefix = `openhps-nodes-${process.pid}-${Date.now()}-${++seq}`;
        const logs: string[] = [];
        const a = new MQTTClient({ url, prefix, id: 'a', clientId: `a-${prefix}`, logger: (level, m) => logs.push(`${level}: ${m}`) });
        const raw = await mqtt.connectAsync(url, { clientId: `raw-${prefix}` });
        try {
            const got: unknown[] = [];
            const throwing = (event: string) => event === 'broken' || event === 'object';
            await a.registerNode('x', {
                onRemotePush: async () => undefined,
                onRemotePull: async () => undefined,
                onRemoteEvent: (event, payload, from) => {
                    got.push(['node', event, payload, from]);
                    if (throwing(event)) throw new Error('node listener broke');
                },
            });
            await a.watchService('x', (event, payload) => {
                got.push(['service', event, payload]);
                if (throwing(event)) throw new Error('service listener broke');
            });
            const event = (payload: unknown, id = 'e') =>
                raw.publishAsync(
                    `${prefix}/x/event/raw`,
                    JSON.stringify({ v: PROTOCOL_VERSION, kind: 'event', uid: 'x', from: 'raw', event: id, payload }),
                    {
                        qos: 1,
                    },
                );
            const dropped = next(a, 'drop'); // the last event is dropped: it arrives after the others
            await event(5, 'plain');
            await event([1, 2], 'list');
            await event('s', 'broken');
            await event({ k: 1 }, 'object');
            await raw.publishAsync(
                `${prefix}/x/event/raw`,
                JSON.stringify({
                    v: PROTOCOL_VERSION,
                    kind: 'event',
                    uid: 'x',
                    from: 'raw',
                    event: 'bad',
                    payload: { constructor: { prototype: 1 } },
                }),
                { qos: 1 },
            );
            const drop = (await dropped) as { reason: string; detail: string };
            expect(drop.reason).to.equal('deserialize');
            expect(drop.detail).to.match(/^the payload of event bad of x: /);
            expect(got).to.deep.equal([
                ['node', 'plain', 5, 'raw'],
                ['service', 'plain', [5]],
                ['node', 'list', [1, 2], 'raw'],
                ['service', 'list', [1, 2]],
                ['node', 'broken', 's', 'raw'],
                ['service', 'broken', ['s']],
                ['node', 'object', { k: 1 }, 'raw'],
                ['service', 'object', [{ k: 1 }]],
            ]);
            expect(logs.filter((l) => l.startsWith('error'))).to.deep.equal([
                'error: @openhps/remote a: a listener of broken on x failed: node listener broke',
                'error: @openhps/remote a: a listener of broken on service x failed: service listener broke',
                'error: @openhps/remote a: a listener of object on x failed: node listener broke',
                'error: @openhps/remote a: a listener of object on service x failed: service listener broke',
            ]);
        } finally {
            await raw.endAsync();
            await a.close();
        }
    });
});

describe('remote nodes on an in-memory link', () => {
    it('events from the remote end: completed and error are emitted upstream (an error that is not one becomes a RemoteError), others ignored, none sent back', async () => {
        const [a] = join(new VirtualTimeService());
        const model = await ModelBuilder.create()
            .from()
            .to(new RemoteSinkNode({ uid: 'out', transport: a }))
            .build();
        const seen: string[] = [];
        model.on('completed', (e: any) => seen.push(`completed ${e.frameUID}`));
        model.on('error', (e: any) => seen.push(`error ${e.constructor.name} ${e.message}`));
        const event = (name: string, payload: unknown) =>
            a.deliver({ v: PROTOCOL_VERSION, kind: 'event', uid: 'out', from: 'b', event: name, payload } as any);
        event('completed', { frameUID: 'f1' });
        event('error', 'plain text');
        event('error', { __error: { name: 'TypeError', message: 'typed' } });
        event('progress', { frameUID: 'f2' });
        model.on('progress', (e: any) => seen.push(`progress ${e.frameUID}`));
        model.findNodeByUID('out')!.on('progress', (e: any) => seen.push(`progress at the node ${e.frameUID}`));
        event('progress', { frameUID: 'f2' });
        expect(seen).to.deep.equal(['completed f1', 'error RemoteError plain text', 'error RemoteError typed']);
        expect(a.sentKinds).to.deep.equal([]); // nothing echoed back to the remote end
        // an event that starts here is forwarded
        model.findNodeByUID('out')!.emitUpstream('completed', { frameUID: 'f3' });
        expect(a.lastSent('event')).to.deep.include({ uid: 'out', event: 'completed', payload: { frameUID: 'f3' } });
        await model.destroy();
        await a.close();
    });

    it('a RemoteSourceNode prepares every frame of a local push (objects merged with the stored ones) and forwards them', async () => {
        const [, b] = join(new VirtualTimeService());
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        await objects.insert('o1', new DataObject('o1', 'stored one'));
        await objects.insert('o2', new DataObject('o2', 'stored two'));
        const seen: string[] = [];
        const source = new RemoteSourceNode({ uid: 'in', transport: b });
        const model = await ModelBuilder.create()
            .addService(objects)
            .from(source)
            .to(new CallbackSinkNode((f) => void seen.push(`${f.source!.uid}=${f.source!.displayName}`)))
            .build();
        await source.push([new DataFrame(new DataObject('o1')), new DataFrame(new DataObject('o2'))]);
        expect(seen).to.deep.equal(['o1=stored one', 'o2=stored two']);
        await source.push(new DataFrame(new DataObject('o2')));
        expect(seen[2]).to.equal('o2=stored two');
        // a pull from the remote end: a source has nothing upstream, it resolves at once
        expect(await source.onRemotePull()).to.equal(undefined);
        await model.destroy();
        await b.close();
    });

    it('a RemoteSourceNode: events from the remote end reach its model (not sent back); a frame of the remote end carries its sender in the push options', async () => {
        const [, b] = join(new VirtualTimeService());
        const source = new RemoteSourceNode({ uid: 'in', transport: b });
        const seen: string[] = [];
        const model = await ModelBuilder.create()
            .from(source)
            .to(new CallbackSinkNode((f, options) => void seen.push(`${f.uid} from ${(options as any).remote}`)))
            .build();
        model.on('completed', (e: any) => seen.push(`completed ${e.frameUID}`));
        model.on('error', (e: any) => seen.push(`error ${e.constructor.name} ${e.message}`));
        model.on('progress', (e: any) => seen.push(`progress ${e.frameUID}`));
        const event = (name: string, payload: unknown) =>
            b.deliver({ v: PROTOCOL_VERSION, kind: 'event', uid: 'in', from: 'a', event: name, payload } as any);
        event('completed', { frameUID: 'f1' });
        event('error', 'went wrong');
        event('progress', { frameUID: 'f2' });
        expect(seen).to.deep.equal(['completed f1', 'error RemoteError went wrong']);
        expect(b.sentKinds).to.deep.equal([]);
        const frame = new DataFrame();
        await source.onRemotePush(frame, 'a');
        expect(seen[2]).to.equal(`${frame.uid} from a`);
        await model.destroy();
        await b.close();
    });

    it('RemoteService: listening to a string event subscribes once (build, destroy and symbols do not); a failed watch is shared by the callers waiting and tried again later', async () => {
        const subscribed: string[] = [];
        let refuse: Error | undefined;
        class Subscribing extends MemoryLink {
            protected async subscribeUID(uid: string, kinds: string[]): Promise<void> {
                subscribed.push(`${uid} ${kinds.join(',')}`);
                if (refuse) throw refuse;
            }
        }
        const a = new Subscribing({ id: 'a', timeService: new VirtualTimeService() });
        const byDefault = new RemoteService(a);
        expect([byDefault.remoteName, byDefault.name]).to.deep.equal(['DataObjectService', 'DataObjectService']);
        const own = new RemoteService(a, 'own');
        own.on('build', quiet);
        own.on('destroy', quiet);
        own.on(Symbol('local'), quiet);
        await turns(5);
        expect(subscribed).to.deep.equal([]);
        expect([own.listenerCount('build'), own.listenerCount('destroy')]).to.deep.equal([1, 1]);
        for (const name of ['insert', 'delete', 'custom', '']) {
            const remote = new RemoteService(a, `s-${name}`);
            remote.on(name, quiet);
            remote.on(name, quiet);
            await turns(5);
            expect(remote.listenerCount(name)).to.equal(2);
        }
        expect(subscribed).to.deep.equal(['s-insert event', 's-delete event', 's-custom event', 's- event']);
        // an event of the watched service reaches its listeners
        const got: unknown[][] = [];
        const watched = new RemoteService(a, 'watched');
        watched.on('insert', (...args: unknown[]) => void got.push(args));
        await watched.watch();
        a.deliver({ v: PROTOCOL_VERSION, kind: 'event', uid: 'watched', from: 'b', event: 'insert', payload: ['o1', 2] } as any);
        expect(got).to.deep.equal([['o1', 2]]);
        subscribed.length = 0;
        refuse = new Error('the broker refused the subscription');
        const failing = new RemoteService(a, 'failing');
        const w1 = failing.watch();
        failing.on('insert', quiet); // waits for the same watch (its failure is not left unhandled)
        expect(failing.watch()).to.equal(w1);
        await expect(w1).to.be.rejectedWith('the broker refused the subscription');
        expect(subscribed).to.deep.equal(['failing event']);
        refuse = undefined;
        const w2 = failing.watch();
        expect(w2).to.not.equal(w1);
        await w2;
        expect(failing.watch()).to.equal(w2);
        expect(subscribed).to.deep.equal(['failing event', 'failing event']);
        await a.close();
    });

    it('a pull of a RemoteNode with remoteEndpoint is addressed to that endpoint, with its count', async () => {
        const [a, b] = join(new VirtualTimeService());
        const there = await ModelBuilder.create()
            .from(new RemoteSourceNode({ uid: 'out', transport: b }))
            .to(new CallbackSinkNode(() => undefined))
            .build();
        const addressed = new RemoteSinkNode({ uid: 'out', transport: a, remoteEndpoint: 'b' });
        const model = await ModelBuilder.create().from().to(addressed).build();
        await addressed.pull({ count: 2 });
        expect(a.lastSent('pull')).to.deep.include({ uid: 'out', to: 'b', count: 2 });
        expect(b.stats.received).to.equal(1);
        await model.destroy();
        await there.destroy();
        await a.close();
        await b.close();
    });

    it('a node adopts the time service of its model when it is built', async () => {
        const a = new MemoryLink({ id: 'a' });
        const time = new VirtualTimeService();
        const model = await ModelBuilder.create()
            .addService(time)
            .from()
            .to(new RemoteSinkNode({ uid: 'out', transport: a }))
            .build();
        expect(a.timeService).to.equal(time);
        await model.destroy();
        await a.close();
    });
});

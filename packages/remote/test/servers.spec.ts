import { expect } from 'chai';
import { DataFrame, DataObject, DataObjectService, DataSerializer, MemoryDataService, VirtualTimeService } from '@openhps/core';
import type { Logger } from '@openhps/core';
import { PROTOCOL_VERSION, RemoteMessage, RemoteNodeHandler } from '../src';
import { join, MemoryLink, turns } from './helpers';

// The request servers of an endpoint (NodeServer, ServiceServer) driven with hand-made requests on
// an in-memory link: what is answered, what is dropped (the texts logged and emitted), what is
// counted, and what is run once however often a request or frame is re-sent.

interface Logged {
    a: MemoryLink;
    b: MemoryLink;
    logs: string[];
    drops: string[];
}

/** `a` and `b` joined in memory; `b` logs into `logs` and its drop events go to `drops`. */
function link(): Logged {
    const logs: string[] = [];
    const logger: Logger = (level, message) => void logs.push(`${level}: ${message}`);
    const [a, b] = join(new VirtualTimeService(), {}, { b: { logger } });
    const drops: string[] = [];
    b.on('drop', (d: { reason: string; detail: string }) => drops.push(`${d.reason}: ${d.detail}`));
    return { a, b, logs, drops };
}

/** A request from `a` as it arrives at `b`. */
function request(kind: RemoteMessage['kind'], uid: string, id: string, fields: Partial<RemoteMessage> = {}): RemoteMessage {
    return { v: PROTOCOL_VERSION, kind, uid, from: 'a', id, ...fields } as RemoteMessage;
}

function push(uid: string, id: string, frame: DataFrame, frameUID = frame.uid): RemoteMessage {
    return request('push', uid, id, { frame: DataSerializer.serialize(frame), frameUID });
}

/** The responses `b` sent, without the envelope. */
function responses(b: MemoryLink): Array<Partial<RemoteMessage>> {
    return b.sent
        .filter((m) => m.kind === 'response')
        .map(({ id, uid, to, ok, error, result }) => ({
            id,
            uid,
            to,
            ok,
            ...(error !== undefined ? { error } : {}),
            ...(result !== undefined ? { result } : {}),
        }));
}

/** A promise with its resolve and reject. */
function deferred(): { promise: Promise<void>; resolve: () => void; reject: (e: Error) => void } {
    let resolve!: () => void;
    let reject!: (e: Error) => void;
    const promise = new Promise<void>((res, rej) => {
        resolve = res;
        reject = rej;
    });
    return { promise, resolve, reject };
}

/** A node handler that records what it is asked and answers with the promises the test gives. */
class RecordingNode implements RemoteNodeHandler {
    public seen: string[] = [];
    public next: Array<Promise<void>> = [];
    public async onRemotePush(frame: DataFrame, from: string): Promise<void> {
        this.seen.push(`push ${frame.constructor.name} ${frame.uid} from ${from}`);
        return this.next.shift();
    }
    public async onRemotePull(count: number | undefined, from: string): Promise<void> {
        this.seen.push(`pull ${count} from ${from}`);
        return this.next.shift();
    }
    public onRemoteEvent(): void {}
}

describe('NodeServer: pushes and pulls for registered nodes', () => {
    it('a push or pull for a node that is not registered is dropped (unknown-node, naming the request) and not answered', async () => {
        const { b, logs, drops } = link();
        b.deliver(push('ghost', 'r1', new DataFrame()));
        b.deliver(request('pull', 'ghost', 'r2', { count: 2 }));
        await turns(5);
        expect(drops).to.deep.equal(['unknown-node: push r1 for node ghost', 'unknown-node: pull r2 for node ghost']);
        expect(logs).to.deep.equal([
            'warn: @openhps/remote b: dropped a message (unknown-node): push r1 for node ghost',
            'warn: @openhps/remote b: dropped a message (unknown-node): pull r2 for node ghost',
        ]);
        expect(b.stats.droppedBy['unknown-node']).to.equal(2);
        expect(b.stats.dropped).to.equal(2);
        expect(responses(b)).to.deep.equal([]);
    });

    it('a push is handled once and answered; the same request again is answered from the window and counted as a duplicate', async () => {
        const { b, logs, drops } = link();
        const node = new RecordingNode();
        await b.registerNode('n', node);
        const handling = deferred();
        node.next.push(handling.promise);
        const frame = new DataFrame();
        b.deliver(push('n', 'r1', frame));
        await turns(5);
        expect(node.seen).to.deep.equal([`push DataFrame ${frame.uid} from a`]);
        expect(responses(b)).to.deep.equal([]); // answered when the node handled the frame
        expect(b.inFlightCount).to.equal(1);
        handling.resolve();
        await turns(5);
        expect(b.inFlightCount).to.equal(0);
        expect(responses(b)).to.deep.equal([{ id: 'r1', uid: 'n', to: 'a', ok: true }]);
        expect(b.stats.duplicates).to.equal(0);
        b.deliver(push('n', 'r1', frame));
        await turns(5);
        expect(node.seen).to.have.length(1);
        expect(responses(b)).to.deep.equal([
            { id: 'r1', uid: 'n', to: 'a', ok: true },
            { id: 'r1', uid: 'n', to: 'a', ok: true },
        ]);
        expect(b.stats.duplicates).to.equal(1);
        expect([logs, drops]).to.deep.equal([[], []]);
    });

    it('the same frame in another request waits for the first handling and shares its outcome, counted as a duplicate', async () => {
        const { b } = link();
        const node = new RecordingNode();
        await b.registerNode('n', node);
        const handling = deferred();
        node.next.push(handling.promise);
        const frame = new DataFrame();
        b.deliver(push('n', 'r1', frame));
        b.deliver(push('n', 'r2', frame));
        await turns(5);
        expect(b.stats.duplicates).to.equal(1);
        expect(responses(b)).to.deep.equal([]);
        handling.reject(new TypeError('the sink refused it'));
        await turns(5);
        const refused = { ok: false, error: { name: 'TypeError', message: 'the sink refused it' } };
        expect(responses(b)).to.deep.equal([
            { id: 'r1', uid: 'n', to: 'a', ...refused },
            { id: 'r2', uid: 'n', to: 'a', ...refused },
        ]);
        expect(node.seen).to.deep.equal([`push DataFrame ${frame.uid} from a`]);
        // another frame is handled on its own
        const other = new DataFrame();
        b.deliver(push('n', 'r3', other));
        await turns(5);
        expect(node.seen[1]).to.equal(`push DataFrame ${other.uid} from a`);
        expect(responses(b)[2]).to.deep.equal({ id: 'r3', uid: 'n', to: 'a', ok: true });
        expect(b.stats.duplicates).to.equal(1);
    });

    it('frames that are not DataFrames, do not deserialise or claim another uid are dropped and answered with a DeserializationError, every time', async () => {
        const { b, logs, drops } = link();
        const node = new RecordingNode();
        await b.registerNode('n', node);
        const frame = new DataFrame();
        b.deliver(request('push', 'n', 'r1', { frameUID: 'o1', frame: DataSerializer.serialize(new DataObject('o1')) }));
        b.deliver(push('n', 'r2', frame, 'someone-else'));
        b.deliver(request('push', 'n', 'r3', { frameUID: 'f3', frame: { __type: 'NoSuchFrame', uid: 'f3' } }));
        await turns(5);
        expect(node.seen).to.deep.equal([]);
        const r = responses(b);
        expect(r.map((m) => [m.id, m.ok, m.error!.name])).to.deep.equal([
            ['r1', false, 'DeserializationError'],
            ['r2', false, 'DeserializationError'],
            ['r3', false, 'DeserializationError'],
        ]);
        expect(r[0].error!.message).to.equal('frame o1 did not deserialise at the remote end: expected a DataFrame, got DataObject at $');
        expect(r[1].error!.message).to.equal(
            `frame someone-else did not deserialise at the remote end: frame uid ${frame.uid} does not match someone-else at $.uid`,
        );
        expect(r[2].error!.message).to.equal('frame f3 did not deserialise at the remote end: Unknown type "NoSuchFrame" at $.__type');
        expect(drops.slice(0, 2)).to.deep.equal([
            'deserialize: frame o1 for node n: expected a DataFrame, got DataObject at $',
            `deserialize: frame someone-else for node n: frame uid ${frame.uid} does not match someone-else at $.uid`,
        ]);
        expect(drops[2]).to.equal('deserialize: frame f3 for node n: Unknown type "NoSuchFrame" at $.__type');
        expect(logs[0]).to.equal(
            'warn: @openhps/remote b: dropped a message (deserialize): frame o1 for node n: expected a DataFrame, got DataObject at $',
        );
        expect(b.stats.droppedBy.deserialize).to.equal(3);
        // nothing was remembered: the same request again is checked (and dropped) again
        b.deliver(push('n', 'r2', frame, 'someone-else'));
        await turns(5);
        expect(b.stats.droppedBy.deserialize).to.equal(4);
        expect(b.stats.duplicates).to.equal(0);
        expect(responses(b)).to.have.length(4);
        // nor was the frame: with its own uid it is handled
        b.deliver(push('n', 'r4', frame));
        await turns(5);
        expect(node.seen).to.deep.equal([`push DataFrame ${frame.uid} from a`]);
        expect(responses(b)[4]).to.deep.equal({ id: 'r4', uid: 'n', to: 'a', ok: true });
    });

    it('a registered type whose deserializer gives nothing, or an object without a constructor, is no DataFrame either', async () => {
        class Nothing {}
        class Bare {}
        Object.defineProperty(Bare.prototype, 'constructor', { value: undefined });
        DataSerializer.registerType(Nothing, { name: 'ServersSpecNothing', deserializer: () => null });
        DataSerializer.registerType(Bare, { name: 'ServersSpecBare', deserializer: () => new Bare() });
        try {
            const { b, drops } = link();
            const node = new RecordingNode();
            await b.registerNode('n', node);
            b.deliver(request('push', 'n', 'r1', { frameUID: 'f1', frame: { __type: 'ServersSpecNothing' } }));
            b.deliver(request('push', 'n', 'r2', { frameUID: 'f2', frame: { __type: 'ServersSpecBare' } }));
            await turns(5);
            expect(drops).to.deep.equal([
                'deserialize: frame f1 for node n: expected a DataFrame, got undefined at $',
                'deserialize: frame f2 for node n: expected a DataFrame, got undefined at $',
            ]);
            expect(node.seen).to.deep.equal([]);
        } finally {
            DataSerializer.unregisterType(Nothing);
            DataSerializer.unregisterType(Bare);
        }
    });

    it('a pull is run with its count and sender, answered with its outcome; a duplicate is answered again without running nor counting', async () => {
        const { b } = link();
        const node = new RecordingNode();
        await b.registerNode('n', node);
        b.deliver(request('pull', 'n', 'p1', { count: 3 }));
        await turns(5);
        node.next.push(Promise.reject(new RangeError('nothing to pull')));
        b.deliver(request('pull', 'n', 'p2'));
        await turns(5);
        b.deliver(request('pull', 'n', 'p2'));
        await turns(5);
        expect(node.seen).to.deep.equal(['pull 3 from a', 'pull undefined from a']);
        const failed = { id: 'p2', uid: 'n', to: 'a', ok: false, error: { name: 'RangeError', message: 'nothing to pull' } };
        expect(responses(b)).to.deep.equal([{ id: 'p1', uid: 'n', to: 'a', ok: true }, failed, failed]);
        expect(b.stats.duplicates).to.equal(0);
        expect(b.inFlightCount).to.equal(0);
    });
});

describe('ServiceServer: exposed services and their calls', () => {
    function objects(): DataObjectService<DataObject> {
        const s = new DataObjectService(new MemoryDataService(DataObject));
        s.name = 'Objects';
        return s;
    }

    it('forwards insert and delete by default (other events with `events`), and stops when replaced or closed', async () => {
        const { b } = link();
        const first = objects();
        const before = first.listenerCount('insert');
        await b.exposeService(first);
        await first.insert('o1', new DataObject('o1'));
        await first.delete('o1');
        first.emit('custom', 1);
        const events = () => b.sent.filter((m) => m.kind === 'event').map((m) => `${m.uid} ${m.event}`);
        expect(events()).to.deep.equal(['Objects insert', 'Objects delete']);
        // replaced under the same name: the first one is no longer listened to
        const second = objects();
        await b.exposeService(second, { events: ['custom', 'insert'] });
        expect(first.listenerCount('insert')).to.equal(before);
        expect(first.listenerCount('delete')).to.equal(before);
        await first.insert('o2', new DataObject('o2'));
        await second.insert('o3', new DataObject('o3'));
        await second.delete('o3');
        second.emit('custom', 7);
        expect(events()).to.deep.equal(['Objects insert', 'Objects delete', 'Objects insert', 'Objects custom']);
        expect(b.sent.filter((m) => m.kind === 'event').pop()!.payload).to.deep.equal([7]);
        expect(second.listenerCount('custom')).to.equal(1);
        await b.close();
        expect(second.listenerCount('custom')).to.equal(0);
        expect(second.listenerCount('insert')).to.equal(before);
    });

    it('drops calls of unknown services and forbidden methods and arguments that do not decode, with their texts', async () => {
        const { b, logs, drops } = link();
        await b.exposeService(objects());
        b.deliver(request('service', 'Nothing', 's1', { method: 'findAll', args: [] }));
        b.deliver(request('service', 'Objects', 's2', { method: 'insert', args: ['o1', {}] }));
        b.deliver(request('service', 'Objects', 's3', { method: 'findByUID', args: ['o1', { constructor: 1 }] }));
        await turns(5);
        expect(drops).to.deep.equal([
            'unknown-service: call of findAll on service Nothing',
            'forbidden-method: insert of service Objects',
            'deserialize: arguments of findByUID on service Objects: Forbidden key "constructor" at $.args[1].constructor',
        ]);
        expect(logs).to.deep.equal(drops.map((d) => `warn: @openhps/remote b: dropped a message (${d.replace(': ', '): ')}`));
        expect(responses(b)).to.deep.equal([
            {
                id: 's2',
                uid: 'Objects',
                to: 'a',
                ok: false,
                error: {
                    name: 'RemoteForbiddenError',
                    message:
                        'Method insert of service Objects cannot be called remotely (the service is exposed read-only: expose it with allowWrites)',
                },
            },
            {
                id: 's3',
                uid: 'Objects',
                to: 'a',
                ok: false,
                error: { name: 'DeserializationError', message: 'Forbidden key "constructor" at $.args[1].constructor' },
            },
        ]);
        expect([b.stats.droppedBy['unknown-service'], b.stats.droppedBy['forbidden-method'], b.stats.droppedBy.deserialize]).to.deep.equal([
            1, 1, 1,
        ]);
    });

    it('a call runs once: the same request again is answered from the window; a method that fails is answered with its error', async () => {
        const { b } = link();
        const s = objects();
        await s.insert('o1', new DataObject('o1', 'one'));
        let calls = 0;
        const count = s.count.bind(s);
        s.count = (q?: any) => (calls++, count(q));
        await b.exposeService(s);
        b.deliver(request('service', 'Objects', 'c1', { method: 'count', args: [] }));
        await turns(5);
        b.deliver(request('service', 'Objects', 'c1', { method: 'count', args: [] }));
        await turns(5);
        expect(calls).to.equal(1);
        expect(responses(b)).to.deep.equal([
            { id: 'c1', uid: 'Objects', to: 'a', ok: true, result: 1 },
            { id: 'c1', uid: 'Objects', to: 'a', ok: true, result: 1 },
        ]);
        expect(b.stats.duplicates).to.equal(0);
        s.findOne = () => Promise.reject(new TypeError('no such query'));
        b.deliver(request('service', 'Objects', 'c2', { method: 'findOne', args: [{}] }));
        await turns(5);
        expect(responses(b)[2]).to.deep.equal({
            id: 'c2',
            uid: 'Objects',
            to: 'a',
            ok: false,
            error: { name: 'TypeError', message: 'no such query' },
        });
    });
});

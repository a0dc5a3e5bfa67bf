import { expect } from 'chai';
import { DataObject, DataObjectService, MemoryDataService, VirtualTimeService } from '@openhps/core';
import type { Logger } from '@openhps/core';
import {
    DEFAULT_SERVICE_METHODS,
    MessageKind,
    READ_SERVICE_METHODS,
    RemoteClosedError,
    RemoteEndpointOptions,
    RemoteIdentifierError,
    RemoteMessage,
    RemoteNodeHandler,
    RemoteService,
} from '../src';
import { MemoryLink, outcome, turns } from './helpers';

// What RemoteEndpoint does around the transport of its own: defaults, the identifier checks of
// every name it sends, subscriptions, connect and close, send failures and listener failures.
// Two endpoints joined in memory (test/helpers.ts's MemoryLink).

const node: RemoteNodeHandler = {
    onRemotePush: async () => undefined,
    onRemotePull: async () => undefined,
    onRemoteEvent: () => undefined,
};

/** A MemoryLink that records what the endpoint asks of its transport. */
class RecordingLink extends MemoryLink {
    public calls: string[] = [];
    public failOpen?: Error;
    public failSend?: Error;
    public logs: string[] = [];

    constructor(options: RemoteEndpointOptions = {}) {
        const logs: string[] = [];
        const logger: Logger = (level, message) => void logs.push(`${level}: ${message}`);
        super({ logger, ...options });
        this.logs = logs;
    }

    protected async openTransport(): Promise<void> {
        this.calls.push('open');
        if (this.failOpen) throw this.failOpen;
    }
    protected async closeTransport(): Promise<void> {
        this.calls.push('close');
    }
    protected async subscribeUID(uid: string, kinds: MessageKind[]): Promise<void> {
        this.calls.push(`subscribe ${uid} ${kinds.join(',')}`);
    }
    protected async unsubscribeUID(uid: string, kinds: MessageKind[]): Promise<void> {
        this.calls.push(`unsubscribe ${uid} ${kinds.join(',')}`);
    }
    protected sendMessage(msg: RemoteMessage, data: string): void {
        if (this.failSend) throw this.failSend;
        super.sendMessage(msg, data);
    }
}

function pair(options: RemoteEndpointOptions = {}): [RecordingLink, RecordingLink] {
    const time = new VirtualTimeService();
    const a = new RecordingLink({ id: 'a', timeService: time, ...options });
    const b = new RecordingLink({ id: 'b', timeService: time, ...options });
    a.other = b;
    b.other = a;
    return [a, b];
}

describe('RemoteEndpoint: defaults, names and subscriptions', () => {
    it('a random id of 16 hex digits, the documented defaults, and DEFAULT_SERVICE_METHODS the read-only methods', () => {
        const e = new RecordingLink();
        expect(e.id).to.match(/^openhps-[0-9a-f]{16}$/);
        expect(new RecordingLink().id).to.not.equal(e.id);
        const { logger, ...rest } = e.endpointOptions;
        expect(typeof logger).to.equal('function');
        expect(rest).to.deep.equal({
            maxMessageSize: 1024 * 1024,
            ackTimeout: 2000,
            requestTimeout: 60000,
            dedupWindow: 100000,
            dedupBytes: 8 * 1024 * 1024,
            maxPending: 10000,
            maxInFlight: 1000,
            authorize: undefined,
            peer: undefined,
        });
        expect(DEFAULT_SERVICE_METHODS).to.equal(READ_SERVICE_METHODS);
        expect([...DEFAULT_SERVICE_METHODS]).to.deep.equal(['findByUID', 'findOne', 'findAll', 'count']);
        expect(e.isClosed).to.equal(false);
        expect(e.pendingRequests).to.equal(0);
        expect(e.inFlightCount).to.equal(0);
        expect(e.cachedResultBytes).to.equal(0);
    });

    it('refuses every name with topic syntax, naming which one it is', async () => {
        expect(() => new RecordingLink({ peer: 'p/q' })).to.throw(RemoteIdentifierError, 'The peer endpoint id "p/q" contains "/"');
        const [a] = pair();
        await expect(a.registerNode('n', node, 'x+')).to.be.rejectedWith(RemoteIdentifierError, 'The peer endpoint id "x+" contains "+"');
        await expect(a.watchService('s', () => undefined, '#')).to.be.rejectedWith(
            RemoteIdentifierError,
            'The peer endpoint id "#" contains "#"',
        );
        await expect(a.watchService('s/t', () => undefined)).to.be.rejectedWith(
            RemoteIdentifierError,
            'The service name "s/t" contains "/"',
        );
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        await expect(a.exposeService(objects, { name: '$x' })).to.be.rejectedWith(
            RemoteIdentifierError,
            'The service name "$x" contains "$"',
        );
        await expect(a.request('service', 's+', {})).to.be.rejectedWith(RemoteIdentifierError, 'The service name "s+" contains "+"');
        await expect(a.request('push', 'n#', {})).to.be.rejectedWith(RemoteIdentifierError, 'The node uid "n#" contains "#"');
        await expect(a.request('pull', 'n', { to: 'b/c' })).to.be.rejectedWith(
            RemoteIdentifierError,
            'The addressed endpoint id "b/c" contains "/"',
        );
        const withPeer = new RecordingLink({ id: 'c', peer: 'b' });
        // a bad peer given per call is refused as well, whatever the endpoint's own peer
        await expect(withPeer.request('pull', 'n', { to: '' })).to.be.rejectedWith(
            RemoteIdentifierError,
            'The addressed endpoint id "" is empty',
        );
        expect(a.calls).to.deep.equal([]);
    });

    it('subscribes each uid for what it receives, once connected; unsubscribes a node, not after close', async () => {
        const [a] = pair();
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        objects.name = 'Objects';
        await a.registerNode('n', node);
        await a.exposeService(objects);
        await a.watchService('remote', () => undefined);
        await a.unregisterNode('n');
        await a.registerNode('m', node);
        await a.close();
        await a.unregisterNode('m');
        expect(a.calls).to.deep.equal([
            'open',
            'subscribe n push,pull,event',
            'subscribe Objects service',
            'subscribe remote event',
            'unsubscribe n push,pull,event',
            'subscribe m push,pull,event',
            'close',
        ]);
    });

    it('connect: one promise while it opens, the connect event once; a failed open is tried again; after close it rejects', async () => {
        const [a] = pair();
        let connects = 0;
        a.on('connect', () => connects++);
        a.failOpen = new Error('no route');
        await expect(a.connect()).to.be.rejectedWith('no route');
        expect(connects).to.equal(0);
        a.failOpen = undefined;
        const p = a.connect();
        expect(a.connect()).to.equal(p);
        await p;
        await a.connect();
        expect(connects).to.equal(1);
        expect(a.calls).to.deep.equal(['open', 'open']);
        let closes = 0;
        a.on('close', () => closes++);
        await a.close();
        await a.close();
        expect(closes).to.equal(1);
        expect(a.isClosed).to.equal(true);
        expect(a.calls).to.deep.equal(['open', 'open', 'close']);
        await expect(a.connect()).to.be.rejectedWith(RemoteClosedError, 'Endpoint a is closed');
    });

    it('the peer option: requests and pushes go to it, and events of a node or service are listened to from it only', async () => {
        const time = new VirtualTimeService();
        const b = new RecordingLink({ id: 'b', timeService: time });
        const c = new RecordingLink({ id: 'c', peer: 'b', timeService: time });
        expect(c.endpointOptions.peer).to.equal('b');
        c.other = b;
        b.other = c;
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        await b.exposeService(objects, { name: 'objects' });
        const calls = new RemoteService(c, 'objects');
        expect(calls.endpoint).to.equal('b');
        expect(await calls.count()).to.equal(0);
        expect(c.lastSent('service').to).to.equal('b');
        // a call addressed elsewhere explicitly
        const other = c.request('service', 'objects', { method: 'count', args: [], to: 'z' });
        other.catch(() => undefined);
        await turns(1);
        expect(c.lastSent('service').to).to.equal('z');
        const events: string[] = [];
        await c.registerNode('n', { ...node, onRemoteEvent: (event, _p, from) => void events.push(`${event} from ${from}`) });
        await c.watchService('objects', (event) => void events.push(`service ${event}`));
        const drops: string[] = [];
        c.on('drop', (d: { reason: string; detail: string }) => drops.push(d.detail));
        const event = (uid: string, from: string) =>
            c.deliver({ v: 1, kind: 'event', uid, from, event: 'completed', payload: {} } as RemoteMessage);
        event('n', 'b');
        event('n', 'a');
        event('objects', 'b');
        event('objects', 'a');
        expect(events).to.deep.equal(['completed from b', 'service completed']);
        expect(drops).to.deep.equal([
            'event completed of n from a; only b is listened to',
            'event completed of objects from a; only b is listened to',
        ]);
        await c.close();
        await b.close();
    });
});

describe('RemoteEndpoint: sending and receiving when something fails', () => {
    it('a message that cannot be encoded or sent is logged and counted, the endpoint goes on', async () => {
        const [a, b] = pair();
        a.sendEvent('n', 'e', { big: BigInt(1) });
        expect(a.stats.sent).to.equal(1);
        expect(a.logs).to.deep.equal([
            'warn: @openhps/remote a: could not send a event message to n: Do not know how to serialize a BigInt',
        ]);
        a.failSend = new Error('socket gone');
        a.sendEvent('m', 'e', 1);
        expect(a.stats.sent).to.equal(2);
        expect(a.logs[1]).to.equal('warn: @openhps/remote a: could not send a event message to m: socket gone');
        a.failSend = undefined;
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        await b.exposeService(objects, { name: 'objects' });
        expect(await new RemoteService(a, 'objects').count()).to.equal(0);
        // a closed endpoint sends no events
        await a.close();
        a.sendEvent('n', 'e', 1);
        expect(a.stats.sent).to.equal(3);
        await b.close();
    });

    it('a listener that throws while a message is handled is logged as an error; the next message is handled', async () => {
        const [a, b] = pair();
        a.on('drop', () => {
            throw new Error('listener broke');
        });
        a.deliver('{not json');
        expect(a.logs).to.have.length(2);
        expect(a.logs[0]).to.match(/^warn: @openhps\/remote a: dropped a message \(malformed\): /);
        expect(a.logs[1]).to.equal('error: @openhps/remote a: handling an incoming message failed: listener broke');
        a.removeAllListeners('drop');
        a.on('drop', () => {
            throw 'not an error';
        });
        a.deliver('{still not json');
        expect(a.logs[3]).to.equal('error: @openhps/remote a: handling an incoming message failed: not an error');
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        await a.exposeService(objects, { name: 'objects' });
        expect(await new RemoteService(b, 'objects').count()).to.equal(0);
        await a.close();
        await b.close();
    });

    it('what is logged and what is not: a lone malformed message, events nobody listens to, service events, undefined thrown by listeners', async () => {
        const [a, b] = pair();
        a.deliver('{not json');
        expect(a.logs).to.have.length(1); // the drop's warning only
        expect(a.logs[0]).to.match(/^warn: @openhps\/remote a: dropped a message \(malformed\): /);
        // an event for a uid nobody listens to here is ignored before its payload is read
        a.deliver({ v: 1, kind: 'event', uid: 'nobody', from: 'b', event: 'insert', payload: { constructor: 1 } } as RemoteMessage);
        expect([a.logs.length, a.stats.dropped]).to.deep.equal([1, 1]);
        // a service listener (no node with that uid) that throws undefined
        await a.watchService('objects', () => {
            throw undefined;
        });
        a.deliver({ v: 1, kind: 'event', uid: 'objects', from: 'b', event: 'insert', payload: ['o1'] } as RemoteMessage);
        expect(a.logs.slice(1)).to.deep.equal(['error: @openhps/remote a: a listener of insert on service objects failed: undefined']);
        // a drop listener that throws undefined
        a.on('drop', () => {
            throw undefined;
        });
        a.deliver('{still not json');
        expect(a.logs[3]).to.equal('error: @openhps/remote a: handling an incoming message failed: undefined');
        expect(a.logs).to.have.length(4);
        // a node event (no service with that uid) reaches the node and logs nothing
        const nodeEvents: string[] = [];
        await a.registerNode('n', {
            ...node,
            onRemoteEvent: (event, payload) => void nodeEvents.push(`${event} ${JSON.stringify(payload)}`),
        });
        a.deliver({ v: 1, kind: 'event', uid: 'n', from: 'b', event: 'completed', payload: { frameUID: 'f' } } as RemoteMessage);
        expect(nodeEvents).to.deep.equal(['completed {"frameUID":"f"}']);
        expect(a.logs).to.have.length(4);
        await a.close();
        await b.close();
    });

    it("a request without `to` is addressed to the endpoint's peer", async () => {
        const time = new VirtualTimeService();
        const c = new RecordingLink({ id: 'c', peer: 'b', timeService: time });
        const b = new RecordingLink({ id: 'b', timeService: time });
        c.other = b;
        b.other = c;
        await b.registerNode('n', node);
        expect(await outcome(c.request('pull', 'n', {}))).to.deep.equal({ value: undefined });
        expect(c.lastSent('pull')).to.deep.include({ uid: 'n', from: 'c', to: 'b' });
        await c.close();
        await b.close();
    });

    it('a message addressed to another endpoint is not counted; a response after close is not sent', async () => {
        const [a, b] = pair();
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        await b.exposeService(objects, { name: 'objects' });
        b.deliver({
            v: 1,
            kind: 'service',
            uid: 'objects',
            from: 'a',
            to: 'someone',
            id: 'x1',
            method: 'count',
            args: [],
        } as RemoteMessage);
        expect(b.stats.received).to.equal(0);
        await turns(5);
        expect(b.sentKinds).to.deep.equal([]);
        b.deliver({ v: 1, kind: 'service', uid: 'objects', from: 'a', to: 'b', id: 'x2', method: 'count', args: [] } as RemoteMessage);
        expect(b.stats.received).to.equal(1);
        await b.close();
        await turns(5);
        expect(b.sentKinds).to.deep.equal([]);
        await a.close();
    });

    it('results of service calls count against dedupBytes; acknowledgements without a result do not', async () => {
        const [a, b] = pair();
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        await objects.insert('o1', new DataObject('o1', 'one'));
        await b.exposeService(objects, { name: 'objects', allowWrites: true });
        const remote = new RemoteService(a, 'objects');
        await remote.delete('nothing');
        expect(b.cachedResultBytes).to.equal(0);
        await remote.count();
        const countBytes = JSON.stringify(b.lastSent('response')).length;
        expect(b.cachedResultBytes).to.equal(countBytes);
        await remote.findAll();
        expect(b.cachedResultBytes).to.equal(countBytes + JSON.stringify(b.lastSent('response')).length);
        // a pull's acknowledgement is remembered, but not as result bytes
        const kept = b.cachedResultBytes;
        await b.registerNode('n', node);
        expect(await outcome(a.request('pull', 'n', {}))).to.deep.equal({ value: undefined });
        expect(b.lastSent('response')).to.deep.include({ kind: 'response', ok: true });
        expect(b.cachedResultBytes).to.equal(kept);
        await a.close();
        await b.close();
    });
});

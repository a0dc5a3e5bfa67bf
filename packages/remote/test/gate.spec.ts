import { expect } from 'chai';
import { DataFrame, DataObject, DataObjectService, MemoryDataService, VirtualTimeService } from '@openhps/core';
import {
    ExposeServiceOptions,
    RemoteAuthorizer,
    RemoteBusyError,
    RemoteClosedError,
    RemoteContext,
    RemoteEndpointOptions,
    RemoteError,
    RemoteForbiddenError,
    RemoteMessage,
    RemoteNodeHandler,
    RemoteService,
} from '../src';
import { join, later, MemoryLink, outcome, turns } from './helpers';

// The door of an endpoint for incoming pushes, pulls and service calls (RequestGate): the hooks,
// what they are told, refusals, maxInFlight, and what bypasses it. Two endpoints in memory.

/** A node whose pushes finish when the test says so (`hold`), else at once. */
class HeldNode implements RemoteNodeHandler {
    public hold = false;
    public pushes: string[] = [];
    public pulls: Array<number | undefined> = [];
    private waiting: Array<{ resolve: () => void; reject: (e: Error) => void }> = [];

    public onRemotePush(frame: DataFrame): Promise<void> {
        this.pushes.push(frame.uid);
        if (!this.hold) return Promise.resolve();
        return new Promise((resolve, reject) => this.waiting.push({ resolve, reject }));
    }

    public async onRemotePull(count: number | undefined): Promise<void> {
        this.pulls.push(count);
    }

    public onRemoteEvent(): void {}

    /** Finish the oldest held push (with an error when given). */
    public finish(error?: Error): void {
        const w = this.waiting.shift()!;
        if (error) w.reject(error);
        else w.resolve();
    }
}

type Log = Array<[string, string]>;

/** `a` and `b` on one virtual clock; `b` logs into `logs` and takes `bOptions`. */
function link(bOptions: RemoteEndpointOptions = {}, options: RemoteEndpointOptions = {}): { a: MemoryLink; b: MemoryLink; logs: Log } {
    const logs: Log = [];
    const [a, b] = join(new VirtualTimeService(), options, {
        b: { logger: (level, message) => void logs.push([level, message]), ...bOptions },
    });
    return { a, b, logs };
}

/** b exposes a data service with one object as `objects`. */
async function expose(b: MemoryLink, options: ExposeServiceOptions = {}): Promise<void> {
    const objects = new DataObjectService(new MemoryDataService(DataObject));
    await objects.insert('tag', new DataObject('tag'));
    await b.exposeService(objects, { name: 'objects', ...options });
}

/** A node registered as `uid` on b. */
async function node(b: MemoryLink, uid = 'n1'): Promise<HeldNode> {
    const n = new HeldNode();
    await b.registerNode(uid, n);
    return n;
}

function frame(uid: string): DataFrame {
    const f = new DataFrame();
    f.uid = uid;
    return f;
}

/** The error a settled outcome holds (fails when it resolved or is still pending). */
function failure(o: unknown): RemoteError {
    expect(o).to.have.property('error');
    return (o as { error: RemoteError }).error;
}

/** The context without its endpoint, and its keys. */
function fields(ctx: RemoteContext): Record<string, unknown> {
    const { endpoint, ...rest } = ctx;
    return rest;
}

async function closeAll(...ends: MemoryLink[]): Promise<void> {
    for (const e of ends) await e.close();
}

describe('remote RequestGate: the authorize hooks', () => {
    it("the service's hook decides first, then the endpoint's; a refusal by the service's stops the endpoint's", async () => {
        const order: string[] = [];
        let serviceSays = true;
        let endpointSays = true;
        const { a, b, logs } = link({
            authorize: () => {
                order.push('endpoint');
                return endpointSays;
            },
        });
        await expose(b, {
            authorize: async () => {
                order.push('service');
                return serviceSays;
            },
        });
        const remote = new RemoteService(a, 'objects');
        expect(await outcome(remote.count())).to.deep.equal({ value: 1 });
        expect(order).to.deep.equal(['service', 'endpoint']);

        order.length = 0;
        serviceSays = false;
        const refused = failure(await outcome(remote.count()));
        expect(order).to.deep.equal(['service']);
        expect(refused).to.be.instanceOf(RemoteForbiddenError);
        expect(refused.remoteName).to.equal('RemoteForbiddenError');
        expect(refused.message).to.equal('Calling count of service objects is not authorised for a');

        order.length = 0;
        serviceSays = true;
        endpointSays = false;
        const byEndpoint = failure(await outcome(remote.call('findAll')));
        expect(order).to.deep.equal(['service', 'endpoint']);
        expect(byEndpoint).to.be.instanceOf(RemoteForbiddenError);
        expect(byEndpoint.message).to.equal('Calling findAll of service objects is not authorised for a');

        expect(b.stats.droppedBy.unauthorized).to.equal(2);
        expect(b.stats.dropped).to.equal(2);
        expect(logs).to.deep.equal([
            ['warn', '@openhps/remote b: dropped a message (unauthorized): Calling count of service objects is not authorised for a'],
            ['warn', '@openhps/remote b: dropped a message (unauthorized): Calling findAll of service objects is not authorised for a'],
        ]);
        expect(b.inFlightCount).to.equal(0);
        await closeAll(a, b);
    });

    it('the endpoint hook alone decides pushes and pulls, refused with the node named; the node does not run', async () => {
        let says = false;
        const kinds: string[] = [];
        const { a, b } = link({
            authorize: (ctx) => {
                kinds.push(ctx.kind);
                return says;
            },
        });
        const n = await node(b);
        const push = failure(await outcome(a.pushFrame('n1', frame('f1'))));
        expect(push).to.be.instanceOf(RemoteForbiddenError);
        expect(push.message).to.equal('A push of node n1 is not authorised for a');
        const pull = failure(await outcome(a.request('pull', 'n1', { count: 2 })));
        expect(pull).to.be.instanceOf(RemoteForbiddenError);
        expect(pull.message).to.equal('A pull of node n1 is not authorised for a');
        expect(n.pushes).to.deep.equal([]);
        expect(n.pulls).to.deep.equal([]);
        expect(b.stats.droppedBy.unauthorized).to.equal(2);

        says = true;
        expect(await outcome(a.pushFrame('n1', frame('f2')))).to.deep.equal({ value: undefined });
        expect(await outcome(a.request('pull', 'n1', { count: 2 }))).to.deep.equal({ value: undefined });
        expect(n.pushes).to.deep.equal(['f2']);
        expect(n.pulls).to.deep.equal([2]);
        expect(kinds).to.deep.equal(['push', 'pull', 'push', 'pull']);
        await closeAll(a, b);
    });

    it("a service's hook does not decide pushes to a node of the same name", async () => {
        let asked = 0;
        const { a, b } = link();
        await expose(b, {
            name: 'n1',
            authorize: () => {
                asked++;
                return false;
            },
        });
        const n = await node(b, 'n1');
        expect(await outcome(a.pushFrame('n1', frame('f1')))).to.deep.equal({ value: undefined });
        expect(await outcome(a.request('pull', 'n1', {}))).to.deep.equal({ value: undefined });
        expect(n.pushes).to.deep.equal(['f1']);
        expect(n.pulls).to.deep.equal([undefined]);
        expect(asked).to.equal(0);
        // its calls it decides
        failure(await outcome(new RemoteService(a, 'n1').count()));
        expect(asked).to.equal(1);
        await closeAll(a, b);
    });

    it('only true runs a request: a truthy value that is not true refuses, a promise of true runs', async () => {
        const answers: unknown[] = [1, 'yes', {}, [true], Promise.resolve(1), Promise.resolve(true), true];
        const { a, b } = link({ authorize: (() => answers.shift()) as unknown as RemoteAuthorizer });
        await expose(b);
        const remote = new RemoteService(a, 'objects');
        const results: unknown[] = [];
        for (let i = 0; i < 7; i++) {
            const o = await outcome(remote.count());
            results.push('value' in (o as object) ? (o as { value: unknown }).value : (o as { error: Error }).error.constructor.name);
        }
        expect(results).to.deep.equal([
            'RemoteForbiddenError',
            'RemoteForbiddenError',
            'RemoteForbiddenError',
            'RemoteForbiddenError',
            'RemoteForbiddenError',
            1,
            1,
        ]);
        expect(b.stats.droppedBy.unauthorized).to.equal(5);
        await closeAll(a, b);
    });

    it('a hook that throws or rejects: the error is logged and the request refused as "The authorisation of ... failed"', async () => {
        const failures: Array<() => unknown> = [
            () => {
                throw new Error('boom');
            },
            () => Promise.reject(new TypeError('no store')),
            () => Promise.reject('nope'),
            () => Promise.reject(undefined),
        ];
        const { a, b, logs } = link({ authorize: () => failures.shift()!() as boolean });
        await expose(b);
        const n = await node(b);
        const remote = new RemoteService(a, 'objects');
        const messages: string[] = [];
        const call = failure(await outcome(remote.count()));
        expect(call).to.be.instanceOf(RemoteForbiddenError);
        expect(call.remoteName).to.equal('RemoteForbiddenError');
        messages.push(call.message);
        expect(call.message).to.equal(`The authorisation of service ${a.lastSent('service').id} failed`);
        const push = failure(await outcome(a.pushFrame('n1', frame('f1'))));
        expect(push.message).to.equal(`The authorisation of push ${a.lastSent('push').id} failed`);
        messages.push(push.message);
        const pull = failure(await outcome(a.request('pull', 'n1', {})));
        expect(pull.message).to.equal(`The authorisation of pull ${a.lastSent('pull').id} failed`);
        messages.push(pull.message);
        const last = failure(await outcome(remote.count()));
        expect(last).to.be.instanceOf(RemoteForbiddenError);
        messages.push(last.message);
        expect(n.pushes).to.deep.equal([]);
        expect(n.pulls).to.deep.equal([]);
        expect(logs.filter(([level]) => level === 'error')).to.deep.equal([
            ['error', '@openhps/remote b: the authorize hook failed: boom'],
            ['error', '@openhps/remote b: the authorize hook failed: no store'],
            ['error', '@openhps/remote b: the authorize hook failed: nope'],
            ['error', '@openhps/remote b: the authorize hook failed: undefined'],
        ]);
        expect(logs.filter(([level]) => level === 'warn').map(([, m]) => m)).to.deep.equal(
            messages.map((m) => `@openhps/remote b: dropped a message (unauthorized): ${m}`),
        );
        expect(b.stats.droppedBy.unauthorized).to.equal(4);
        expect(b.inFlightCount).to.equal(0);
        await closeAll(a, b);
    });
});

describe('remote RequestGate: what the hooks are told', () => {
    it('a service call: the receiving endpoint, sender, proven false on a link that proves nothing, kind, uid, method; and the message', async () => {
        const seen: Array<[string, RemoteContext, RemoteMessage]> = [];
        const { a, b } = link({ authorize: (ctx, msg) => seen.push(['endpoint', ctx, msg]) > 0 });
        await expose(b, { authorize: (ctx, msg) => seen.push(['service', ctx, msg]) > 0 });
        expect(await outcome(new RemoteService(a, 'objects').call('findByUID', 'tag'))).to.have.property('value');
        expect(seen.map(([who]) => who)).to.deep.equal(['service', 'endpoint']);
        for (const [, ctx, msg] of seen) {
            expect(ctx.endpoint).to.equal(b);
            expect(fields(ctx)).to.deep.equal({ sender: 'a', proven: false, kind: 'service', uid: 'objects', method: 'findByUID' });
            expect(Object.keys(ctx)).to.deep.equal(['endpoint', 'sender', 'proven', 'kind', 'uid', 'method']);
            expect(msg.id).to.equal(a.lastSent('service').id);
            expect(msg.args).to.deep.equal(['tag']);
        }
        await closeAll(a, b);
    });

    it('a push and a pull: no method; a link that proves the sender: proven, and the identity only when it gave one', async () => {
        const seen: RemoteContext[] = [];
        const { a, b } = link({ authorize: (ctx) => seen.push(ctx) > 0 });
        await node(b);
        await outcome(a.pushFrame('n1', frame('f1')));
        b.origin = { sender: 'a' };
        await outcome(a.request('pull', 'n1', { count: 1 }));
        b.origin = { sender: 'a', identity: 'alice' };
        await outcome(a.pushFrame('n1', frame('f2')));
        expect(seen.map(fields)).to.deep.equal([
            { sender: 'a', proven: false, kind: 'push', uid: 'n1' },
            { sender: 'a', proven: true, kind: 'pull', uid: 'n1' },
            { sender: 'a', proven: true, identity: 'alice', kind: 'push', uid: 'n1' },
        ]);
        expect(seen.map((ctx) => Object.keys(ctx))).to.deep.equal([
            ['endpoint', 'sender', 'proven', 'kind', 'uid'],
            ['endpoint', 'sender', 'proven', 'kind', 'uid'],
            ['endpoint', 'sender', 'proven', 'identity', 'kind', 'uid'],
        ]);
        await closeAll(a, b);
    });

    it('a service call on a link that proves the sender and its identity', async () => {
        const seen: RemoteContext[] = [];
        const { a, b } = link();
        await expose(b, { authorize: (ctx) => seen.push(ctx) > 0 });
        b.origin = { sender: 'a', identity: 'editor' };
        expect(await outcome(new RemoteService(a, 'objects').count())).to.deep.equal({ value: 1 });
        expect(seen.map(fields)).to.deep.equal([{ sender: 'a', proven: true, identity: 'editor', kind: 'service', uid: 'objects', method: 'count' }]);
        await closeAll(a, b);
    });
});

describe('remote RequestGate: maxInFlight', () => {
    it('the (maxInFlight + 1)th concurrent request is answered with a RemoteBusyError and not run; finished ones free their place', async () => {
        const { a, b, logs } = link({ maxInFlight: 2 });
        const n = await node(b);
        n.hold = true;
        const p1 = later(a.pushFrame('n1', frame('f1')));
        const p2 = later(a.pushFrame('n1', frame('f2')));
        const p3 = later(a.pushFrame('n1', frame('f3')));
        const busy = failure(await outcome(p3));
        const id3 = a.sent[2].id;
        expect(busy).to.be.instanceOf(RemoteBusyError);
        expect(busy.remoteName).to.equal('RemoteBusyError');
        expect(busy.message).to.equal(`2 requests are running at b (maxInFlight 2): push ${id3} not run`);
        expect(logs).to.deep.equal([['warn', `@openhps/remote b: dropped a message (busy): ${busy.message}`]]);
        expect(n.pushes).to.deep.equal(['f1', 'f2']);
        expect(b.inFlightCount).to.equal(2);
        expect(b.stats.droppedBy.busy).to.equal(1);
        expect(b.stats.dropped).to.equal(1);

        n.finish(); // f1 succeeds
        expect(await outcome(p1)).to.deep.equal({ value: undefined });
        expect(b.inFlightCount).to.equal(1);
        n.finish(new Error('f2 failed')); // f2 fails
        expect(failure(await outcome(p2)).message).to.equal('f2 failed');
        expect(b.inFlightCount).to.equal(0);

        // both places are free again
        const p4 = later(a.pushFrame('n1', frame('f4')));
        const p5 = later(a.request('pull', 'n1', {}));
        expect(await outcome(p5)).to.deep.equal({ value: undefined });
        expect(b.inFlightCount).to.equal(1);
        n.finish();
        expect(await outcome(p4)).to.deep.equal({ value: undefined });
        expect(n.pushes).to.deep.equal(['f1', 'f2', 'f4']);
        expect(b.stats.droppedBy.busy).to.equal(1);
        expect(b.inFlightCount).to.equal(0);

        // a busy request was not remembered: the same message again runs
        b.deliver(a.sent[2]);
        await turns();
        expect(b.inFlightCount).to.equal(1);
        expect(n.pushes).to.deep.equal(['f1', 'f2', 'f4', 'f3']);
        n.finish();
        await turns();
        expect(b.inFlightCount).to.equal(0);
        expect(a.stats.lateResponses).to.equal(1); // p3 was answered already
        await closeAll(a, b);
    });

    it('a service call that is answered without running (a method not exposed) frees its place at once', async () => {
        const { a, b, logs } = link({ maxInFlight: 1 });
        await expose(b);
        const refused = failure(await outcome(new RemoteService(a, 'objects').call('insert', 'x', null)));
        expect(refused).to.be.instanceOf(RemoteForbiddenError);
        expect(b.stats.droppedBy['forbidden-method']).to.equal(1);
        expect(b.inFlightCount).to.equal(0);
        expect(await outcome(new RemoteService(a, 'objects').count())).to.deep.equal({ value: 1 });
        expect(logs.filter(([level]) => level === 'error')).to.deep.equal([]);
        await closeAll(a, b);
    });

    it('with a hook: a request counts while its hook decides and while it runs; a refusal, a hook failure, a success and a failure free it', async () => {
        let decide: (ok: boolean) => void = () => undefined;
        const { a, b, logs } = link({
            maxInFlight: 1,
            authorize: (ctx, msg) => {
                if (msg.frameUID === 'wait') return new Promise<boolean>((resolve) => (decide = resolve));
                if (msg.frameUID === 'refused') return false;
                if (msg.frameUID === 'broken') throw new Error('broken');
                return true;
            },
        });
        const n = await node(b);
        await expose(b);

        const waiting = later(a.pushFrame('n1', frame('wait')));
        expect(failure(await outcome(a.pushFrame('n1', frame('other'))))).to.be.instanceOf(RemoteBusyError);
        expect(b.inFlightCount).to.equal(1);
        decide(false);
        expect(failure(await outcome(waiting))).to.be.instanceOf(RemoteForbiddenError);
        expect(b.inFlightCount).to.equal(0);

        expect(failure(await outcome(a.pushFrame('n1', frame('refused'))))).to.be.instanceOf(RemoteForbiddenError);
        expect(b.inFlightCount).to.equal(0);
        expect(failure(await outcome(a.pushFrame('n1', frame('broken')))).message).to.match(/^The authorisation of push .* failed$/);
        expect(b.inFlightCount).to.equal(0);

        n.hold = true;
        const held = later(a.pushFrame('n1', frame('held')));
        await turns();
        expect(n.pushes).to.deep.equal(['held']);
        expect(b.inFlightCount).to.equal(1);
        expect(failure(await outcome(a.pushFrame('n1', frame('other'))))).to.be.instanceOf(RemoteBusyError);
        n.finish();
        expect(await outcome(held)).to.deep.equal({ value: undefined });
        expect(b.inFlightCount).to.equal(0);

        const failing = later(a.pushFrame('n1', frame('failing')));
        await turns();
        expect(b.inFlightCount).to.equal(1);
        n.finish(new Error('no'));
        expect(failure(await outcome(failing)).message).to.equal('no');
        expect(b.inFlightCount).to.equal(0);

        // approved, then answered without running (not exposed)
        expect(failure(await outcome(new RemoteService(a, 'objects').call('deleteAll')))).to.be.instanceOf(RemoteForbiddenError);
        expect(b.inFlightCount).to.equal(0);
        expect(await outcome(new RemoteService(a, 'objects').count())).to.deep.equal({ value: 1 });
        expect(n.pushes).to.deep.equal(['held', 'failing']);
        expect(b.stats.droppedBy.busy).to.equal(2);
        expect(logs.filter(([level]) => level === 'error')).to.deep.equal([['error', '@openhps/remote b: the authorize hook failed: broken']]);
        await closeAll(a, b);
    });
});

describe('remote RequestGate: what goes past it', () => {
    it('a re-sent request that is already running is answered with it: no hook, no busy answer, it runs once', async () => {
        let asked = 0;
        const time = new VirtualTimeService();
        const [a, b] = join(
            time,
            { ackTimeout: 500, requestTimeout: 10000 },
            {
                b: {
                    maxInFlight: 1,
                    authorize: () => {
                        asked++;
                        return true;
                    },
                },
            },
        );
        const n = await node(b);
        n.hold = true;
        const push = later(a.pushFrame('n1', frame('f1')));
        await turns();
        expect([asked, b.inFlightCount, n.pushes.length]).to.deep.equal([1, 1, 1]);
        await time.advance(500); // a sends it again
        await turns();
        expect(a.stats.retries).to.equal(1);
        expect(b.stats.received).to.equal(2);
        expect([asked, b.inFlightCount, n.pushes.length]).to.deep.equal([1, 1, 1]);
        expect(b.stats.droppedBy.busy).to.equal(0);
        n.finish();
        expect(await outcome(push)).to.deep.equal({ value: undefined });
        await turns();
        expect(a.stats.lateResponses).to.equal(1); // both were answered
        expect(b.inFlightCount).to.equal(0);
        await closeAll(a, b);
    });

    it('without hooks a request runs at once: a copy in the same turn is answered from the window, not as busy', async () => {
        const { a, b } = link({ maxInFlight: 1 });
        const n = await node(b);
        n.hold = true;
        a.lose = () => true;
        const push = later(a.pushFrame('n1', frame('f1')));
        await turns(1);
        const request = a.lastSent('push');
        b.deliver(request);
        b.deliver(request); // the transport passed on two copies at once
        expect(b.inFlightCount).to.equal(1);
        await turns();
        expect(n.pushes).to.deep.equal(['f1']);
        expect(b.stats.droppedBy.busy).to.equal(0);
        expect(b.stats.duplicates).to.equal(1);
        n.finish();
        await turns();
        expect(b.sent.map((m) => [m.kind, m.id, m.ok])).to.deep.equal([
            ['response', request.id, true],
            ['response', request.id, true],
        ]);
        expect(b.inFlightCount).to.equal(0);
        expect(await outcome(push)).to.deep.equal({ value: undefined });
        await turns();
        expect(a.stats.lateResponses).to.equal(1);
        await closeAll(a, b);
    });

    it('a re-send that arrives while the hook still decides is not answered on its own: never as busy, the decision answers it', async () => {
        let decide: (ok: boolean) => void = () => undefined;
        let fail: (e: Error) => void = () => undefined;
        let asked = 0;
        const time = new VirtualTimeService();
        const [a, b] = join(
            time,
            { ackTimeout: 500, requestTimeout: 10000 },
            {
                b: {
                    maxInFlight: 1,
                    authorize: () => {
                        asked++;
                        return new Promise<boolean>((resolve, reject) => {
                            decide = resolve;
                            fail = reject;
                        });
                    },
                },
            },
        );
        const n = await node(b);
        const push = later(a.pushFrame('n1', frame('f1')));
        await turns();
        expect([asked, b.inFlightCount]).to.deep.equal([1, 1]);
        await time.advance(500); // a sends it again while the hook decides
        await turns();
        expect(a.stats.retries).to.equal(1);
        expect(b.stats.received).to.equal(2);
        expect(b.stats.droppedBy.busy).to.equal(0);
        expect(await outcome(push, 1)).to.equal('pending');
        expect(b.sent).to.deep.equal([]);
        decide(true);
        expect(await outcome(push)).to.deep.equal({ value: undefined });
        expect(n.pushes).to.deep.equal(['f1']);
        expect(asked).to.equal(1);
        expect(b.sent.map((m) => [m.kind, m.ok])).to.deep.equal([['response', true]]);
        expect(b.inFlightCount).to.equal(0);

        // refused: the re-send is not run past the hook either
        const refused = later(a.pushFrame('n1', frame('f2')));
        await turns();
        await time.advance(500);
        await turns();
        expect(a.stats.retries).to.equal(2);
        decide(false);
        expect(failure(await outcome(refused))).to.be.instanceOf(RemoteForbiddenError);
        expect(n.pushes).to.deep.equal(['f1']);
        expect(asked).to.equal(2);
        expect(b.stats.droppedBy.unauthorized).to.equal(1);
        // once decided, a copy is decided again
        b.deliver(a.lastSent('push'));
        await turns();
        expect(asked).to.equal(3);
        decide(false);
        await turns();
        expect(b.stats.droppedBy.unauthorized).to.equal(2);

        // a hook that fails: the re-send is ignored while it decides, a copy after it is decided again
        const broken = later(a.pushFrame('n1', frame('f3')));
        await turns();
        await time.advance(500);
        await turns();
        expect([a.stats.retries, asked]).to.deep.equal([3, 4]);
        fail(new Error('store down'));
        expect(failure(await outcome(broken)).message).to.equal(`The authorisation of push ${a.lastSent('push').id} failed`);
        b.deliver(a.lastSent('push'));
        await turns();
        expect(asked).to.equal(5);
        decide(true);
        await turns();
        expect(n.pushes).to.deep.equal(['f1', 'f3']);
        expect(b.stats.droppedBy.busy).to.equal(0);
        expect(b.inFlightCount).to.equal(0);
        await closeAll(a, b);
    });

    it('a duplicate of an answered service call is answered from the window, without its hook', async () => {
        const asked: string[] = [];
        const { a, b } = link({ maxInFlight: 1 });
        await expose(b, { authorize: (ctx) => asked.push(ctx.method!) > 0 });
        expect(await outcome(new RemoteService(a, 'objects').count())).to.deep.equal({ value: 1 });
        const request = a.sent.find((m) => m.kind === 'service')!;
        const before = b.sent.length;
        b.deliver(request);
        await turns();
        expect(b.sent.slice(before).map((m) => [m.kind, m.id, m.ok, m.result])).to.deep.equal([['response', request.id, true, 1]]);
        expect(asked).to.deep.equal(['count']);
        expect(a.stats.lateResponses).to.equal(1);
        await closeAll(a, b);
    });

    it('requests for unknown nodes and services are dropped as such, without the hook, and take no place', async () => {
        let asked = 0;
        const { a, b } = link({
            maxInFlight: 1,
            authorize: () => {
                asked++;
                return true;
            },
        });
        const n = await node(b);
        n.hold = true;
        const held = later(a.pushFrame('n1', frame('held')));
        await turns();
        expect(b.inFlightCount).to.equal(1);
        expect(await outcome(a.pushFrame('ghost', frame('f1')), 10)).to.equal('pending');
        expect(await outcome(a.request('pull', 'ghost', {}), 10)).to.equal('pending');
        expect(await outcome(new RemoteService(a, 'nothing').count(), 10)).to.equal('pending');
        expect(b.stats.droppedBy['unknown-node']).to.equal(2);
        expect(b.stats.droppedBy['unknown-service']).to.equal(1);
        expect(b.stats.droppedBy.busy).to.equal(0);
        expect(b.stats.dropped).to.equal(3);
        expect(asked).to.equal(1);
        expect(b.inFlightCount).to.equal(1);
        n.finish();
        expect(await outcome(held)).to.deep.equal({ value: undefined });
        await closeAll(a, b);
    });
});

describe('remote RequestGate: closing while a hook decides', () => {
    it('nothing runs or is answered when the endpoint closed before the hook decided, whatever it decides', async () => {
        const decisions: Array<(ok: boolean) => void> = [];
        const { a, b, logs } = link({ authorize: () => new Promise<boolean>((resolve) => decisions.push(resolve)) });
        const n = await node(b);
        await expose(b);
        const push = later(a.pushFrame('n1', frame('f1')));
        const call = later(new RemoteService(a, 'objects').count());
        const refused = later(a.request('pull', 'n1', {}));
        await turns();
        expect(decisions).to.have.length(3);
        expect(b.inFlightCount).to.equal(3);
        await b.close();
        decisions[0](true);
        decisions[1](true);
        decisions[2](false);
        await turns();
        expect(n.pushes).to.deep.equal([]);
        expect(n.pulls).to.deep.equal([]);
        expect(b.sent).to.deep.equal([]);
        expect(b.stats.dropped).to.equal(0);
        expect(b.inFlightCount).to.equal(0);
        expect(logs).to.deep.equal([]);
        await a.close();
        for (const o of [await outcome(push), await outcome(call), await outcome(refused)]) expect(failure(o)).to.be.instanceOf(RemoteClosedError);
    });
});

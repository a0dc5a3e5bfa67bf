import { expect } from 'chai';
import { DataObject, DataObjectService, MemoryDataService, TimeService, TimeUnit, VirtualTimeService } from '@openhps/core';
import {
    PROTOCOL_VERSION,
    RemoteBusyError,
    RemoteClosedError,
    RemoteError,
    RemoteMessage,
    RemoteService,
    RemoteTimeoutError,
} from '../src';
import { join, later, MemoryLink, outcome, turns } from './helpers';

async function served(b: MemoryLink): Promise<DataObjectService<DataObject>> {
    const objects = new DataObjectService(new MemoryDataService(DataObject));
    await objects.insert('tag', new DataObject('tag'));
    await b.exposeService(objects, { name: 'objects' });
    return objects;
}

describe('remote acknowledgements, re-sends and timeouts on the TimeService (virtual time)', () => {
    it('a lost request is sent again after each ackTimeout and rejects at requestTimeout, at the virtual times', async () => {
        const time = new VirtualTimeService();
        const [a, b] = join(time, { ackTimeout: 2000, requestTimeout: 7000 });
        await served(b);
        await a.connect();
        a.lose = () => true; // every request is lost
        let rejectedAt = -1;
        const call = new RemoteService(a, 'objects').count().catch((e) => {
            rejectedAt = time.now();
            throw e;
        });
        call.catch(() => undefined); // asserted below
        await time.advance(1999);
        expect(a.stats.retries).to.equal(0);
        expect(a.pendingRequests).to.equal(1);
        await time.advance(1); // t = 2000: first re-send
        expect(a.stats.retries).to.equal(1);
        await time.advance(4000); // t = 4000, 6000
        expect(a.stats.retries).to.equal(3);
        expect(rejectedAt).to.equal(-1);
        await time.advance(1000); // t = 7000: the deadline
        await expect(call).to.be.rejectedWith(RemoteTimeoutError, /No acknowledgement of service .* within 7000 ms/);
        expect(rejectedAt).to.equal(7000);
        expect(a.pendingRequests).to.equal(0);
        expect(a.sentKinds.filter((k) => k === 'service')).to.have.length(4);
        await a.close();
        await b.close();
    });

    it('a lost acknowledgement: the re-send is answered from the de-duplication window, the method runs once', async () => {
        const time = new VirtualTimeService();
        const [a, b] = join(time, { ackTimeout: 500, requestTimeout: 10000 });
        const objects = await served(b);
        await b.exposeService(objects, { name: 'objects', allowWrites: true });
        await a.connect();
        let lost = 0;
        b.lose = (m) => m.kind === 'response' && lost++ === 0; // the first answer is lost
        let inserts = 0;
        const ran = new Promise((resolve) => objects.once('insert', resolve));
        objects.on('insert', () => inserts++);
        const remote = new RemoteService<DataObject>(a, 'objects');
        const insert = remote.call('insert', 'x', new DataObject('x'));
        await ran; // the request reached b and ran there; its answer is lost
        await time.advance(499);
        expect(b.stats.received).to.equal(1);
        expect(a.pendingRequests).to.equal(1);
        await time.advance(1); // t = 500: re-sent, answered from the cache
        await insert;
        expect(a.stats.retries).to.equal(1);
        expect(inserts).to.equal(1);
        expect(await objects.count()).to.equal(2);
        expect(time.now()).to.equal(500);
        await a.close();
        await b.close();
    });

    it('the options stay milliseconds when the clock counts in another unit', async () => {
        const time = new VirtualTimeService({ unit: TimeUnit.SECOND });
        const [a, b] = join(time, { ackTimeout: 2000, requestTimeout: 5000 });
        await served(b);
        await a.connect();
        a.lose = () => true;
        const call = new RemoteService(a, 'objects').count();
        call.catch(() => undefined);
        await time.advance(2); // 2 s
        expect(a.stats.retries).to.equal(1);
        await time.advance(3); // 5 s
        await expect(call).to.be.rejectedWith(RemoteTimeoutError);
        expect(a.stats.retries).to.equal(2);
        await a.close();
        await b.close();
    });

    it('an endpoint without a clock takes the TimeService of the first model whose remote node is built on it', () => {
        const own = new VirtualTimeService();
        const given = new MemoryLink({ id: 'g', timeService: own });
        given.adoptTimeService(new TimeService());
        expect(given.timeService).to.equal(own);
        const free = new MemoryLink({ id: 'f' });
        const model = new VirtualTimeService();
        free.adoptTimeService(model);
        free.adoptTimeService(new TimeService());
        expect(free.timeService).to.equal(model);
    });
});

/** The error a settled outcome holds (fails when it resolved or is still pending). */
function failure(o: unknown): RemoteError {
    expect(o).to.have.property('error');
    return (o as { error: RemoteError }).error;
}

/** A response to `req` as `from` would send it to `a`. */
function response(req: RemoteMessage, from: string, fields: Partial<RemoteMessage>): RemoteMessage {
    return { v: PROTOCOL_VERSION, kind: 'response', uid: req.uid, from, to: 'a', id: req.id, ...fields } as RemoteMessage;
}

describe('remote ReliableDelivery: bounds, reconnections, closing and the responses it takes (virtual time)', () => {
    it('maxPending: a request past it rejects at once with a RemoteBusyError and is not sent; settled ones free their place', async () => {
        const time = new VirtualTimeService();
        const [a, b] = join(time, { ackTimeout: 1000, requestTimeout: 60000 }, { a: { maxPending: 2 } });
        await served(b);
        a.lose = () => true;
        const remote = new RemoteService(a, 'objects');
        const c1 = later(remote.count());
        const c2 = later(remote.call('findAll'));
        const busy = failure(await outcome(remote.count(), 1));
        expect(busy).to.be.instanceOf(RemoteBusyError);
        expect(busy.message).to.equal('2 requests of a are waiting for their answers (maxPending 2): service to objects not sent');
        expect(a.sent.map((m) => m.method)).to.deep.equal(['count', 'findAll']);
        expect(a.pendingRequests).to.equal(2);
        a.lose = () => false;
        a.relink();
        expect(await outcome(c1)).to.deep.equal({ value: 1 });
        expect((await outcome(c2)) as { value: DataObject[] }).to.have.nested.property('value[0].uid', 'tag');
        expect(a.pendingRequests).to.equal(0);
        expect(await outcome(remote.count())).to.deep.equal({ value: 1 });
        await a.close();
        await b.close();
    });

    it('after a reconnection every waiting request is sent again once, and waits a whole ackTimeout from then, on one timer', async () => {
        const time = new VirtualTimeService();
        const [a, b] = join(time, { ackTimeout: 1000, requestTimeout: 10000 });
        await served(b);
        a.lose = () => true;
        const remote = new RemoteService(a, 'objects');
        const calls = [later(remote.count()), later(a.request('pull', 'n1', {}))];
        await turns(1);
        expect(time.pendingTimers).to.equal(2);
        await time.advance(400);
        a.relink();
        expect(a.stats.reconnects).to.equal(1);
        expect(a.stats.retries).to.equal(2);
        expect(a.sent.map((m) => m.kind)).to.deep.equal(['service', 'pull', 'service', 'pull']);
        expect(time.pendingTimers).to.equal(2);
        await time.advance(999); // t = 1399
        expect(a.stats.retries).to.equal(2);
        await time.advance(1); // t = 1400
        expect(a.stats.retries).to.equal(4);
        expect(time.pendingTimers).to.equal(2);
        await a.close();
        for (const c of calls) expect(failure(await outcome(c))).to.be.instanceOf(RemoteClosedError);
        await b.close();
    });

    it('closing rejects every waiting request with a RemoteClosedError naming it, and stops its timer', async () => {
        const time = new VirtualTimeService();
        const [a, b] = join(time, { ackTimeout: 1000, requestTimeout: 10000 });
        a.lose = () => true;
        const call = later(new RemoteService(a, 'objects').count());
        const pull = later(a.request('pull', 'n1', {}));
        await turns(1);
        expect([a.pendingRequests, time.pendingTimers]).to.deep.equal([2, 2]);
        await a.close();
        expect(failure(await outcome(call)).message).to.equal(`Endpoint a closed while waiting for service ${a.lastSent('service').id} to objects`);
        const closed = failure(await outcome(pull));
        expect(closed).to.be.instanceOf(RemoteClosedError);
        expect(closed.message).to.equal(`Endpoint a closed while waiting for pull ${a.lastSent('pull').id} to n1`);
        expect([a.pendingRequests, time.pendingTimers]).to.deep.equal([0, 0]);
        await time.advance(5000);
        expect(a.stats.retries).to.equal(0);
        expect(a.sent).to.have.length(2);
        await b.close();
    });

    it('a response settles its request with the decoded result, or rejects with the remote error, and stops its timer', async () => {
        const time = new VirtualTimeService();
        const [a, b] = join(time, { ackTimeout: 1000, requestTimeout: 10000 });
        await served(b);
        const remote = new RemoteService(a, 'objects');
        const found = (await outcome(remote.findByUID('tag'))) as { value: DataObject };
        expect(found.value).to.be.instanceOf(DataObject);
        expect(found.value.uid).to.equal('tag');
        expect(time.pendingTimers).to.equal(0);
        a.lose = () => true;
        const call = later(remote.count());
        await turns(1);
        expect(time.pendingTimers).to.equal(1);
        a.deliver(response(a.lastSent('service'), 'b', { ok: false, error: { name: 'KeyError', message: 'no key' } }));
        const e = failure(await outcome(call));
        expect(e.constructor).to.equal(RemoteError);
        expect([e.remoteName, e.message]).to.deep.equal(['KeyError', 'no key']);
        expect([a.pendingRequests, time.pendingTimers]).to.deep.equal([0, 0]);
        await a.close();
        await b.close();
    });

    it('a response to a request that is not waiting (answered already, or never sent) counts as late and changes nothing', async () => {
        const time = new VirtualTimeService();
        const logs: string[] = [];
        const [a, b] = join(time, { ackTimeout: 1000, requestTimeout: 10000 }, { a: { logger: (level, m) => void logs.push(`${level} ${m}`) } });
        await served(b);
        expect(await outcome(new RemoteService(a, 'objects').count())).to.deep.equal({ value: 1 });
        const answer = b.lastSent('response');
        a.deliver(answer);
        expect(a.stats.lateResponses).to.equal(1);
        a.deliver({ ...answer, id: 'never-sent' });
        expect(a.stats.lateResponses).to.equal(2);
        expect(a.stats.dropped).to.equal(0);
        expect(logs).to.deep.equal([]);
        await a.close();
        await b.close();
    });

    it("with peer set, a response from another endpoint is dropped (unexpected-sender) and the request waits for its peer's", async () => {
        const time = new VirtualTimeService();
        const logs: string[] = [];
        const [a, b] = join(
            time,
            { ackTimeout: 1000, requestTimeout: 10000 },
            { a: { peer: 'b', logger: (level, m) => void logs.push(`${level} ${m}`) } },
        );
        await served(b);
        a.lose = () => true;
        const call = later(new RemoteService(a, 'objects').count());
        await turns(1);
        const req = a.lastSent('service');
        expect(req.to).to.equal('b');
        a.deliver(response(req, 'c', { ok: true, result: 7 }));
        expect(a.stats.droppedBy['unexpected-sender']).to.equal(1);
        expect(logs).to.deep.equal([`warn @openhps/remote a: dropped a message (unexpected-sender): a response to service ${req.id} from c; the request went to b`]);
        expect([a.pendingRequests, time.pendingTimers]).to.deep.equal([1, 1]);
        a.lose = () => false;
        await time.advance(1000); // sent again, to b, which answers
        expect(await outcome(call)).to.deep.equal({ value: 1 });
        expect(a.stats.retries).to.equal(1);
        expect(a.stats.dropped).to.equal(1);
        await a.close();
        await b.close();
    });

    it('without peer, the first response settles the request, whoever sent it', async () => {
        const time = new VirtualTimeService();
        const [a, b] = join(time, { ackTimeout: 1000, requestTimeout: 10000 });
        a.lose = () => true;
        const call = later(new RemoteService(a, 'objects').count());
        await turns(1);
        expect(a.lastSent('service').to).to.equal(undefined);
        a.deliver(response(a.lastSent('service'), 'c', { ok: true, result: 7 }));
        expect(await outcome(call)).to.deep.equal({ value: 7 });
        expect(a.stats.dropped).to.equal(0);
        await a.close();
        await b.close();
    });

    it('a result that does not deserialise rejects naming the method (else the kind) and is dropped (deserialize)', async () => {
        const time = new VirtualTimeService();
        const logs: string[] = [];
        const [a, b] = join(time, { ackTimeout: 1000, requestTimeout: 10000 }, { a: { logger: (level, m) => void logs.push(`${level} ${m}`) } });
        a.lose = () => true;
        const call = later(new RemoteService(a, 'objects').count());
        const pull = later(a.request('pull', 'n1', {}));
        await turns(1);
        const [callId, pullId] = [a.lastSent('service').id, a.lastSent('pull').id];
        a.deliver(JSON.stringify(response(a.lastSent('service'), 'b', { ok: true, result: JSON.parse('{"constructor":1}') })));
        a.deliver(JSON.stringify(response(a.lastSent('pull'), 'b', { ok: true, result: JSON.parse('{"a":{"prototype":1}}') })));
        const e1 = failure(await outcome(call));
        expect(e1.constructor).to.equal(RemoteError);
        expect(e1.remoteName).to.equal('DeserializationError');
        expect(e1.message).to.equal('The result of count did not deserialise: Forbidden key "constructor" at $.constructor');
        const e2 = failure(await outcome(pull));
        expect(e2.message).to.equal('The result of pull did not deserialise: Forbidden key "prototype" at $.a.prototype');
        expect(a.stats.droppedBy.deserialize).to.equal(2);
        expect(logs).to.deep.equal([
            `warn @openhps/remote a: dropped a message (deserialize): the result of service ${callId}: Forbidden key "constructor" at $.constructor`,
            `warn @openhps/remote a: dropped a message (deserialize): the result of pull ${pullId}: Forbidden key "prototype" at $.a.prototype`,
        ]);
        expect([a.pendingRequests, time.pendingTimers]).to.deep.equal([0, 0]);
        await a.close();
        await b.close();
    });

    it('an endpoint without a clock keeps its own when given none, and while a request waits', async () => {
        const free = new MemoryLink({ id: 'f' });
        const own = free.timeService;
        expect(own).to.be.instanceOf(TimeService);
        free.adoptTimeService(undefined);
        expect(free.timeService).to.equal(own);
        free.lose = () => true;
        const pull = later(free.request('pull', 'n1', {}));
        await turns(1);
        expect(free.pendingRequests).to.equal(1);
        free.adoptTimeService(new VirtualTimeService());
        expect(free.timeService).to.equal(own);
        await free.close();
        expect(failure(await outcome(pull))).to.be.instanceOf(RemoteClosedError);
        const model = new VirtualTimeService();
        free.adoptTimeService(model);
        expect(free.timeService).to.equal(model);
    });
});

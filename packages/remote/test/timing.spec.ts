import { expect } from 'chai';
import { DataObject, DataObjectService, MemoryDataService, TimeService, TimeUnit, VirtualTimeService } from '@openhps/core';
import { RemoteService, RemoteTimeoutError } from '../src';
import { join, MemoryLink } from './helpers';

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

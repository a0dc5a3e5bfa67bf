import { expect } from 'chai';
import { spawn } from 'child_process';
import { DataSerializer, MemoryDataService, NodeData, QueryError } from '@openhps/core';
import { ClusterError, ClusterNodeDataService, FrameReceipt, frameContext, RedisDataServiceDriver } from '@openhps/cluster';
import { freePort, portAnswers } from '../../../test/services/processes';
import { serviceMode } from '../../../test/services';

/** Run `fn` as the processing of frame `uid` (what ClusterSourceNode does for every frame). */
const asFrame = <T>(uid: string, fn: () => Promise<T>) => frameContext.run({ frameUID: uid, states: new Map(), written: new Set() }, fn);

describe('cluster: ClusterNodeDataService', () => {
    it('a frame processed again reads the state from before its first run; the next frame reads the newest', async () => {
        const service = new ClusterNodeDataService(new MemoryDataService(NodeData));
        const step = (frame: string, add: number) =>
            asFrame(frame, async () => {
                const s = (await service.findData<{ sum: number }>('kf', 'o')) ?? { sum: 0 };
                s.sum += add;
                await service.insertData('kf', 'o', s);
                return s.sum;
            });
        expect(await step('f1', 1)).to.equal(1);
        expect(await step('f2', 10)).to.equal(11);
        // f2 again (its replica died before the frame was acknowledged): from the state before f2
        expect(await step('f2', 10)).to.equal(11);
        expect(service.replays).to.equal(1);
        expect(await step('f3', 100)).to.equal(111);
        // outside a frame: the newest state
        expect(await service.findData('kf', 'o')).to.deep.equal({ sum: 111 });
        // a state read and written twice in one run is that run's own
        const twice = await asFrame('f4', async () => {
            const a = (await service.findData<{ sum: number }>('kf', 'o'))!;
            await service.insertData('kf', 'o', { sum: a.sum + 1 });
            const b = (await service.findData<{ sum: number }>('kf', 'o'))!;
            await service.insertData('kf', 'o', { sum: b.sum + 1 });
            return b.sum + 1;
        });
        expect(twice).to.equal(113);
        expect(await step('f4', 0)).to.equal(111); // a replay of f4 starts from before f4 again
    });

    it('a state written by a plain NodeDataService (not versioned) is the state before the first frame that replaces it', async () => {
        const service = new ClusterNodeDataService(new MemoryDataService(NodeData));
        await service.insert('kf:o', new NodeData('kf', 'o', { n: 1 }));
        await service.insert('kf:p', new NodeData('kf', 'p', { n: 5 }));
        // read, then written: the replay reads the plain state again
        expect(await asFrame('f1', () => service.findData('kf', 'o'))).to.deep.equal({ n: 1 });
        await asFrame('f1', async () => {
            const s = await service.findData<{ n: number }>('kf', 'o');
            await service.insertData('kf', 'o', { n: s!.n + 1 });
        });
        expect(await asFrame('f1', () => service.findData('kf', 'o'))).to.deep.equal({ n: 1 });
        expect(await asFrame('f2', () => service.findData('kf', 'o'))).to.deep.equal({ n: 2 });
        // written without reading it first in the frame: the same
        await asFrame('g1', () => service.insertData('kf', 'p', { n: 6 }));
        expect(await asFrame('g1', () => service.findData('kf', 'p'))).to.deep.equal({ n: 5 });
        expect(service.replays).to.equal(2);
        // a versioned state written without reading it first: the replay reads the state before it
        await asFrame('g2', () => service.insertData('kf', 'p', { n: 7 }));
        expect(await asFrame('g2', () => service.findData('kf', 'p'))).to.deep.equal({ n: 6 });
        expect((await service.findByUID('kf:p'))!.data).to.deep.equal({
            $cluster: 1,
            frame: 'g2',
            data: { n: 7 },
            prev: { n: 6 },
            hasPrev: true,
        });
        // a plain null state is a state like any other
        await service.insert('kf:q', new NodeData('kf', 'q', null));
        expect(await asFrame('h1', () => service.findData('kf', 'q'))).to.equal(null);
        expect(await service.findData('kf', 'q')).to.equal(null);
    });

    it('outside a frame: plain reads and writes, the record without a frame or a previous state; reads are copies', async () => {
        const service = new ClusterNodeDataService(new MemoryDataService(NodeData));
        expect(await service.findData('kf', 'o')).to.equal(undefined);
        expect(await service.insertData('kf', 'o', { n: 1 })).to.deep.equal({ n: 1 });
        await service.insertData('kf', 'o', { n: 2 });
        expect((await service.findByUID('kf:o'))!.data).to.deep.equal({ $cluster: 1, frame: undefined, data: { n: 2 } });
        const read = await service.findData<{ n: number }>('kf', 'o');
        read!.n = 99;
        expect(await service.findData('kf', 'o')).to.deep.equal({ n: 2 });
        // the first frame after it: the state written outside a frame is the one before
        await asFrame('f1', () => service.insertData('kf', 'o', { n: 3 }));
        expect((await service.findByUID('kf:o'))!.data).to.deep.include({ frame: 'f1', prev: { n: 2 }, hasPrev: true });
        const replayed = await asFrame('f1', () => service.findData<{ n: number }>('kf', 'o'));
        replayed!.n = 99;
        expect(await asFrame('f1', () => service.findData('kf', 'o'))).to.deep.equal({ n: 2 });
        expect(service.replays).to.equal(2);
    });

    it("a frame's write keeps the state that frame read as the one before it, even when another write came in between", async () => {
        const service = new ClusterNodeDataService(new MemoryDataService(NodeData));
        await asFrame('f0', () => service.insertData('kf', 'o', { n: 1 }));
        expect((await service.findByUID('kf:o'))!.data).to.deep.equal({ $cluster: 1, frame: 'f0', data: { n: 1 } });
        await asFrame('f1', async () => {
            const s = await service.findData<{ n: number }>('kf', 'o');
            // a write outside this frame, between its read and its write
            await frameContext.exit(() => service.insertData('kf', 'o', { n: 50 }));
            await service.insertData('kf', 'o', { n: s!.n + 1 });
        });
        expect((await service.findByUID('kf:o'))!.data).to.deep.include({ frame: 'f1', data: { n: 2 }, prev: { n: 1 } });
        expect(await asFrame('f1', () => service.findData('kf', 'o'))).to.deep.equal({ n: 1 });
    });

    it('the first frame of an object replayed finds no state, as the first time', async () => {
        const service = new ClusterNodeDataService();
        await asFrame('f1', () => service.insertData('kf', 'o', { n: 1 }));
        expect(await asFrame('f1', () => service.findData('kf', 'o'))).to.equal(undefined);
        expect(await asFrame('f2', () => service.findData('kf', 'o'))).to.deep.equal({ n: 1 });
    });
});

describe('cluster: RedisDataServiceDriver', function () {
    let url: string | undefined;
    let stop: (() => void) | undefined;

    before(async function () {
        this.timeout(20000);
        // the machine's Redis, unless the run must own its services (OPENHPS_TEST_SERVICES=own)
        if (serviceMode() === 'auto' && (await portAnswers(6379))) {
            url = 'redis://127.0.0.1:6379';
            return;
        }
        // a private redis-server when one is installed, else pending
        const port = await freePort();
        const child = spawn('redis-server', ['--port', String(port), '--bind', '127.0.0.1', '--save', '', '--appendonly', 'no'], {
            stdio: 'ignore',
        });
        const started = await new Promise<boolean>((resolve) => {
            child.once('error', () => resolve(false));
            (async () => {
                for (let i = 0; i < 100 && child.exitCode === null; i++) {
                    if (await portAnswers(port)) return resolve(true);
                    await new Promise((r) => setTimeout(r, 50));
                }
                resolve(false);
            })();
        });
        if (!started) {
            child.kill();
            // .ci/run installs redis-server: there a missing Redis is a failure, not a pending test
            if (process.env.OPENHPS_REQUIRE_REDIS === '1')
                throw new Error('Redis: no redis-server could be started; OPENHPS_REQUIRE_REDIS=1 requires it');
            console.log(
                '      [test services] Redis: no server on 127.0.0.1:6379 and no redis-server installed; the Redis driver tests are pending',
            );
            this.skip();
        }
        url = `redis://127.0.0.1:${port}`;
        stop = () => child.kill();
    });

    after(() => stop?.());

    it('stores, finds, queries, counts and removes node data', async () => {
        const driver = new RedisDataServiceDriver<string, NodeData>(NodeData, { url, prefix: `test:${process.pid}:` });
        await driver.emitAsync('build');
        try {
            await driver.deleteAll();
            for (let i = 0; i < 5; i++) await driver.insert(`kf:o${i}`, new NodeData('kf', `o${i}`, { t: i }));
            await driver.insert('sma:o0', new NodeData('sma', 'o0', { t: 9 }));
            const found = await driver.findByUID('kf:o3');
            expect(found).to.be.instanceOf(NodeData);
            expect(found!.data).to.deep.equal({ t: 3 });
            expect(await driver.findByUID('nope')).to.equal(undefined);
            expect(await driver.count()).to.equal(6);
            expect(await driver.count({ nodeUID: 'kf' })).to.equal(5);
            expect((await driver.findAll({ nodeUID: 'kf' }, { sort: [['data.t', -1]], limit: 2 })).map((d) => d.objectUID)).to.deep.equal([
                'o4',
                'o3',
            ]);
            await driver.delete('kf:o4');
            await driver.deleteAll({ nodeUID: 'sma' });
            expect(await driver.count()).to.equal(4);
            await driver.deleteAll();
            expect(await driver.count()).to.equal(0);
        } finally {
            await driver.emitAsync('destroy');
        }
        await driver.findByUID('x').then(
            () => expect.fail('a closed driver answered'),
            (e) => expect(e).to.be.instanceOf(ClusterError).with.property('code', 'CLOSED'),
        );
    });

    it('scans and deletes more keys than one SCAN or MGET takes; sorts by several paths; limits; skips keys that are not strings', async () => {
        const prefix = `test:${process.pid}:many:`;
        const driver = new RedisDataServiceDriver<string, NodeData>(NodeData, { url, prefix });
        const raw = await driver.open();
        expect(await driver.open()).to.equal(raw);
        try {
            await driver.deleteAll();
            const pipeline = raw.pipeline();
            for (let i = 0; i < 1234; i++)
                pipeline.set(`${prefix}k${i}`, DataSerializer.stringify(new NodeData('kf', `o${i}`, { t: i % 7, u: i })));
            await pipeline.exec();
            await raw.hset(`${prefix}a-hash`, 'f', 'v'); // MGET answers nil for it
            expect(await driver.count()).to.equal(1235);
            expect(await driver.findAll()).to.have.length(1234);
            expect(await driver.count({ 'data.t': 3 } as any)).to.equal(176);
            const sorted = await driver.findAll({ 'data.u': { $lt: 10 } } as any, {
                sort: [
                    ['data.t', 1],
                    ['data.u', -1],
                ],
            });
            expect(sorted.map((d) => d.data.u)).to.deep.equal([7, 0, 8, 1, 9, 2, 3, 4, 5, 6]);
            expect((await driver.findAll(undefined, { limit: 0 })).length).to.equal(0);
            const first = await driver.findOne({ 'data.u': { $gte: 1230 } } as any, { sort: [['data.u', -1]] });
            expect(first!.data.u).to.equal(1233);
            expect(await driver.findOne({ 'data.u': -1 } as any)).to.equal(undefined);
            await driver.deleteAll({ 'data.t': { $ne: 0 } } as any);
            expect(await driver.count()).to.equal(177 + 1); // and the hash, which no query matches
            await driver.deleteAll();
            expect(await driver.count()).to.equal(1);
            expect(await raw.exists(`${prefix}a-hash`)).to.equal(1);
            await raw.del(`${prefix}a-hash`);
            expect(await driver.findAll()).to.deep.equal([]);
            expect(await driver.count()).to.equal(0);
        } finally {
            await raw.del(`${prefix}a-hash`);
            await driver.close();
        }
        // the connection ends (QUIT)
        if (raw.status !== 'end') await new Promise((resolve) => raw.once('end', resolve));
        expect((await driver.open().catch((e) => e)).message).to.equal(`the Redis driver of ${prefix} was closed`);
    });

    it('refuses a bad query with a QueryError naming it, as MemoryDataService does, and deletes nothing', async () => {
        const driver = new RedisDataServiceDriver<string, NodeData>(NodeData, { url, prefix: `test:${process.pid}:bad:` });
        try {
            await driver.deleteAll();
            const bad: [object, string][] = [
                [{ $nor: [{ nodeUID: 'kf' }] }, 'Unknown query operator "$nor"'],
                [{ $or: { nodeUID: 'kf' } }, '$or needs an array of queries'],
                [{ nodeUID: { $in: 'kf' } }, '$in on "nodeUID" needs an array'],
                [{ nodeUID: { $typo: 'kf' } }, 'Unknown query operator "$typo" on "nodeUID"'],
            ];
            // on an empty prefix too: the query is wrong whatever is stored
            for (const [query, message] of bad) {
                const e = await driver.findAll(query as any).catch((x) => x);
                expect(e, message).to.be.instanceOf(QueryError).with.property('message', message);
            }
            await driver.insert('kf:o', new NodeData('kf', 'o', 1));
            for (const [query, message] of bad) {
                for (const call of [
                    () => driver.deleteAll(query as any),
                    () => driver.count(query as any),
                    () => driver.findOne(query as any),
                ]) {
                    const e = await call().catch((x) => x);
                    expect(e, message).to.be.instanceOf(QueryError).with.property('message', message);
                }
            }
            expect(await driver.count()).to.equal(1);
        } finally {
            await driver.deleteAll();
            await driver.close();
        }
    });

    it('names its keys after the type: the serialised name, else the class name; the url defaults to 127.0.0.1:6379', async function () {
        class Plain {}
        expect(new RedisDataServiceDriver(NodeData).prefix).to.equal('openhps:NodeData:');
        expect(new RedisDataServiceDriver(Plain).prefix).to.equal('openhps:Plain:');
        expect(new RedisDataServiceDriver(FrameReceipt, { prefix: 'p:' }).prefix).to.equal('p:');
        if (url !== 'redis://127.0.0.1:6379') this.skip(); // a private redis-server: nothing on the default port
        const driver = new RedisDataServiceDriver(NodeData, { prefix: `test:${process.pid}:default:` });
        try {
            await driver.insert('a', new NodeData('kf', 'a', 1));
            expect((await driver.findByUID('a'))!.data).to.equal(1);
            expect(await driver.count()).to.equal(1);
            await driver.delete('a');
            expect(await driver.count()).to.equal(0);
        } finally {
            await driver.close();
        }
    });

    it('rejects with a typed error when Redis cannot be reached', async () => {
        const port = await freePort();
        // on the service's build, and closing one that never connected is fine
        const built = new RedisDataServiceDriver(NodeData, { url: `redis://127.0.0.1:${port}`, redis: { retryStrategy: () => null } });
        expect(await built.emitAsync('build').catch((x) => x.code)).to.equal('CONNECTION');
        await built.close();
        const driver = new RedisDataServiceDriver(NodeData, { url: `redis://127.0.0.1:${port}`, redis: { retryStrategy: () => null } });
        const e = await driver.open().catch((x) => x);
        expect(e).to.be.instanceOf(ClusterError).with.property('code', 'CONNECTION');
        expect(e.message).to.match(new RegExp(`^cannot connect to Redis at redis://127\\.0\\.0\\.1:${port}: .+`));
        // the first operation opens the connection too
        expect(await driver.findByUID('x').catch((x) => x.code)).to.equal('CONNECTION');
    });
});

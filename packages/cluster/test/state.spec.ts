import { expect } from 'chai';
import { spawn } from 'child_process';
import { MemoryDataService, NodeData } from '@openhps/core';
import { ClusterError, ClusterNodeDataService, frameContext, RedisDataServiceDriver } from '@openhps/cluster';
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

    it('rejects with a typed error when Redis cannot be reached', async () => {
        const port = await freePort();
        const driver = new RedisDataServiceDriver(NodeData, { url: `redis://127.0.0.1:${port}`, redis: { retryStrategy: () => null } });
        const e = await driver.open().catch((x) => x);
        expect(e).to.be.instanceOf(ClusterError).with.property('code', 'CONNECTION');
    });
});

/**
 * WorkerNode on Web Workers in real headless Chromium: the example page loads the core bundle;
 * the RF and worker add-ons are added with script tags, and models with WorkerNodes run in the
 * page. Every worker loads the page's bundles with importScripts.
 */
import { expect } from 'chai';
import type { Page } from 'playwright-core';
import { ExamplePage, openExample } from './chromium';

describe('WorkerNode on Web Workers in headless Chromium', function () {
    this.timeout(300_000);
    let example: ExamplePage;
    let page: Page;

    before(async function () {
        example = await openExample();
        page = example.page;
        await page.addScriptTag({ url: '/openhps-core-rf.min.js' });
        await page.addScriptTag({ url: '/openhps-core-worker.min.js' });
    });

    after(async function () {
        await example?.close();
    });

    it('replaces the stub: WorkerNode is supported, and the workers load the bundles of the page', async function () {
        const info = await page.evaluate(() => {
            const O = (window as any).OpenHPS;
            return { supported: O.WorkerNode.isSupported(), bundles: (globalThis as any)[Symbol.for('@openhps/core/bundles')] as string[] };
        });
        expect(info.supported).to.equal(true);
        expect(info.bundles.map((u) => new URL(u).pathname)).to.deep.equal([
            '/openhps-core.min.js',
            '/openhps-core-rf.min.js',
            '/openhps-core-worker.min.js',
        ]);
    });

    it('100 pushes through 2 Web Workers: 100 frames out, none twice, both workers used, trilaterated in the workers', async function () {
        const out = await page.evaluate(async () => {
            const O = (window as any).OpenHPS;
            const frames: any[] = [];
            const node = new O.WorkerNode(
                (builder: any) => {
                    const { TrilaterationNode, CallbackNode } = require('@openhps/core');
                    builder.via(new TrilaterationNode()).via(
                        new CallbackNode((frame: any) => {
                            frame.source.displayName = (self as any).name; // which worker computed it
                            return frame;
                        }),
                    );
                },
                { poolSize: 2, workerConcurrency: 2 },
            );
            const started = performance.now();
            const model = await O.ModelBuilder.create()
                .from()
                .via(node)
                .to(new O.CallbackSinkNode((f: any) => frames.push(f)))
                .build();
            const startupMs = performance.now() - started;
            const beacons = [
                ['a', 0, 0],
                ['b', 10, 0],
                ['c', 3, 8],
            ].map(([uid, x, y]) => new O.DataObject(uid).setPosition(new O.Absolute2DPosition(x, y)));
            const pushes = [];
            for (let i = 0; i < 100; i++) {
                const phone = new O.DataObject(`phone-${i}`);
                const tx = i / 10;
                const ty = 5 - i / 25;
                for (const b of beacons) {
                    const p = b.getPosition();
                    phone.addRelativePosition(new O.RelativeDistance(b.uid, Math.hypot(p.x - tx, p.y - ty), O.LengthUnit.METER));
                }
                const frame = new O.DataFrame(phone);
                beacons.forEach((b: any) => frame.addObject(b));
                pushes.push(model.push(frame));
            }
            await Promise.all(pushes);
            while (frames.length < 100) await new Promise((r) => setTimeout(r, 5));
            await new Promise((r) => setTimeout(r, 50)); // nothing more arrives
            const workers = node.workers.map((w: any) => w.state);
            await model.destroy();
            return {
                startupMs,
                workers,
                uids: frames.map((f) => f.source.uid),
                computedBy: frames.map((f) => f.source.displayName),
                errors: frames
                    .map((f) => {
                        const i = Number(f.source.uid.slice(6));
                        const p = f.source.getPosition();
                        return Math.hypot(p.x - i / 10, p.y - (5 - i / 25));
                    })
                    .reduce((a: number, b: number) => Math.max(a, b), 0),
            };
        });
        expect(out.uids).to.have.length(100);
        expect(new Set(out.uids).size).to.equal(100);
        expect(out.workers).to.deep.equal(['ready', 'ready']);
        // Web Worker names are `<node name>#<index>`
        expect([...new Set(out.computedBy)].map((n) => n.replace(/^.*#/, '#')).sort()).to.deep.equal(['#0', '#1']);
        expect(out.errors).to.be.below(1e-6);
        console.log(`      pool of 2 Web Workers ready in ${out.startupMs.toFixed(0)} ms`);
    });

    it("the workers use the page's data services through proxies: an object stored in a Web Worker is found in the page", async function () {
        const out = await page.evaluate(async () => {
            const O = (window as any).OpenHPS;
            const model = await O.ModelBuilder.create()
                .from()
                .via(
                    new O.WorkerNode(
                        (builder: any) => {
                            const { CallbackNode, DataObject } = require('@openhps/core');
                            builder.via(
                                new CallbackNode(async function (this: any, frame: any) {
                                    const service = this.model.findDataService(DataObject);
                                    const seen = await service.findByUID('seen-by-page');
                                    const made = new DataObject(
                                        `made-in-${(self as any).name.replace(/^.*#/, 'worker-')}`,
                                        `saw ${seen?.displayName}`,
                                    );
                                    await service.insert(made.uid, made);
                                    return frame;
                                }),
                            );
                        },
                        { poolSize: 1 },
                    ),
                )
                .to()
                .build();
            const service = model.findDataService(O.DataObject);
            await service.insert('seen-by-page', new O.DataObject('seen-by-page', 'stored by the page'));
            await model.push(new O.DataFrame(new O.DataObject('phone')));
            await model.whenIdle();
            const made = await service.findByUID('made-in-worker-0');
            await model.destroy();
            return { made: made && { uid: made.uid, name: made.displayName, isDataObject: made instanceof O.DataObject } };
        });
        expect(out.made).to.deep.equal({ uid: 'made-in-worker-0', name: 'saw stored by the page', isDataObject: true });
    });

    it('a worker that dies of an uncaught error is reported and replaced; the pool keeps going', async function () {
        const out = await page.evaluate(async () => {
            const O = (window as any).OpenHPS;
            const received: string[] = [];
            const errors: string[] = [];
            const node = new O.WorkerNode(
                (builder: any) => {
                    const { CallbackNode } = require('@openhps/core');
                    builder.via(
                        new CallbackNode((frame: any) => {
                            if (frame.source.uid === 'crash')
                                setTimeout(() => {
                                    throw new Error('boom in a Web Worker');
                                });
                            return frame;
                        }),
                    );
                },
                { poolSize: 1 },
            );
            const model = await O.ModelBuilder.create()
                .from()
                .via(node)
                .to(new O.CallbackSinkNode((f: any) => received.push(f.source.uid)))
                .build();
            model.on('error', (e: any) => errors.push(`${e.name}: ${e.message} | ${e.remoteName}: ${e.remoteStack ?? ''}`));
            // the worker dies before it acknowledged the frame: the frame is given to the
            // replacement (maxRetries 1), which dies too, then its push rejects
            const crash = await model.push(new O.DataFrame(new O.DataObject('crash'))).then(
                () => 'resolved',
                (e: any) => `${e.name}: ${e.message}`,
            );
            const t0 = performance.now();
            for (let i = 0; i < 5; i++) await model.push(new O.DataFrame(new O.DataObject(`after-${i}`)));
            while (received.length < 5 && performance.now() - t0 < 10000) await new Promise((r) => setTimeout(r, 10));
            const state = node.workers.map((w: any) => w.state);
            await model.destroy();
            return { crash, received, errors, restarts: node.restarts, state };
        });
        expect(out.crash).to.match(/^WorkerError: Worker 0 of .* crashed while holding frame .* \(given to a worker 2 times\)/);
        expect(out.restarts).to.equal(2);
        expect(out.state).to.deep.equal(['ready']);
        expect(out.received).to.deep.equal(['after-0', 'after-1', 'after-2', 'after-3', 'after-4']);
        expect(out.errors.join('\n')).to.match(/WorkerError: .*boom in a Web Worker/s);
    });

    it('a builder function that requires what a Web Worker does not have fails the build with a clear error', async function () {
        const message = await page.evaluate(async () => {
            const O = (window as any).OpenHPS;
            try {
                await O.ModelBuilder.create()
                    .from()
                    .via(new O.WorkerNode(() => require('fs'), { poolSize: 1 }))
                    .to()
                    .build();
                return 'built';
            } catch (e: any) {
                return `${e.name}: ${e.message}`;
            }
        });
        expect(message).to.match(/failed to build: Worker 0 of .* failed to start: require\("fs"\) is not available in a Web Worker/);
    });
});

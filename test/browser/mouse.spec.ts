/**
 * The browser example in real headless Chromium (Debian's /usr/bin/chromium, driven by
 * playwright-core): the page loads the UMD bundle, the mouse moves over the canvas, the filtered
 * positions come back through `window.demo`, and a screenshot is saved to
 * `$OPENHPS_SCREENSHOT_DIR` (default: os.tmpdir()/openhps-browser).
 *
 * Needs `apt-get install -y chromium`; CHROMIUM_PATH overrides the executable.
 */
import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import type { Page } from 'playwright-core';
import { TRILATERATION_SCRIPT } from '../packaging/bundle';
import { ExamplePage, openExample } from './chromium';

const SCREENSHOT_DIR = process.env.OPENHPS_SCREENSHOT_DIR ?? path.join(os.tmpdir(), 'openhps-browser');

interface Point {
    x: number;
    y: number;
}

describe('examples/browser in headless Chromium', function () {
    this.timeout(300_000);
    let example: ExamplePage;
    let page: Page;
    let url: string;
    let pageErrors: string[];

    before(async function () {
        example = await openExample();
        ({ page, url, errors: pageErrors } = example);
    });

    after(async function () {
        await example?.close();
    });

    it('loads the UMD bundle as the global OpenHPS', async function () {
        const info = await page.evaluate(() => {
            const O = (window as any).OpenHPS;
            let worker = '';
            try {
                new O.WorkerNode(() => undefined);
            } catch (e: any) {
                worker = `${e.name}: ${e.message}`;
            }
            return {
                type: typeof O,
                modelBuilder: typeof O.ModelBuilder,
                sma: typeof O.SMAFilterNode,
                propertyFilter: typeof O.PropertyFilterNode,
                supported: O.WorkerNode.isSupported(),
                worker,
            };
        });
        expect(info).to.include({ type: 'object', modelBuilder: 'function', sma: 'function', propertyFilter: 'function', supported: false });
        expect(info.worker).to.match(/^WorkerNotSupportedError: WorkerNode is not supported here: in browsers it runs on Web Workers/);
    });

    it('follows the mouse through the reference space and the SMA filter', async function () {
        const box = (await page.locator('#canvas').boundingBox())!;
        // A square path, 20 moves per side, in canvas pixels.
        const corners: Point[] = [
            { x: 100, y: 100 },
            { x: 500, y: 100 },
            { x: 500, y: 300 },
            { x: 100, y: 300 },
            { x: 100, y: 100 },
        ];
        await page.mouse.move(box.x + corners[0].x, box.y + corners[0].y);
        for (let i = 1; i < corners.length; i++) {
            await page.mouse.move(box.x + corners[i].x, box.y + corners[i].y, { steps: 20 });
        }
        await page.waitForFunction(
            () => {
                const d = (window as any).demo;
                return d.raw.length > 0 && d.filtered.length === d.raw.length;
            },
            undefined,
            { timeout: 20_000 },
        );
        const demo = await page.evaluate(() => {
            const d = (window as any).demo;
            return {
                raw: d.raw as Point[],
                filtered: d.filtered as Point[],
                filteredPixels: d.filteredPixels as Point[],
                errors: d.errors as string[],
            };
        });
        expect(demo.errors).to.deep.equal([]);
        expect(pageErrors).to.deep.equal([]);
        expect(demo.raw.length).to.be.at.least(80);

        // The reference space: px = 100 x, py = 400 - 100 y; global is metres with y up.
        const first = demo.filtered[0];
        expect(first.x).to.be.closeTo(demo.raw[0].x / 100, 1e-9);
        expect(first.y).to.be.closeTo((400 - demo.raw[0].y) / 100, 1e-9);
        // Transformed back into the screen space, the filtered track is in pixels again.
        expect(demo.filteredPixels[0].x).to.be.closeTo(demo.raw[0].x, 1e-6);
        expect(demo.filteredPixels[0].y).to.be.closeTo(demo.raw[0].y, 1e-6);

        // SMA with 10 taps: every filtered value is the mean of the last <= 10 raw ones (in metres).
        for (let i = 0; i < demo.raw.length; i++) {
            const window = demo.raw.slice(Math.max(0, i - 9), i + 1);
            const mx = window.reduce((a, p) => a + p.x / 100, 0) / window.length;
            const my = window.reduce((a, p) => a + (400 - p.y) / 100, 0) / window.length;
            expect(demo.filtered[i].x, `x at ${i}`).to.be.closeTo(mx, 1e-9);
            expect(demo.filtered[i].y, `y at ${i}`).to.be.closeTo(my, 1e-9);
        }
        // The filter lags behind at corners: at the first corner the filtered point has not reached it.
        const distance = (p: Point) => Math.hypot(p.x - 500, p.y - 100);
        const cornerIndex = demo.raw.reduce((best, p, i) => (distance(p) < distance(demo.raw[best]) ? i : best), 0);
        expect(distance(demo.raw[cornerIndex])).to.be.below(2);
        expect(demo.filteredPixels[cornerIndex].x).to.be.below(500 - 50);
        expect(Math.abs(demo.filteredPixels[cornerIndex].y - 100)).to.be.below(2);

        fs.mkdirSync(SCREENSHOT_DIR, { recursive: true });
        const shot = path.join(SCREENSHOT_DIR, 'browser-mouse.png');
        await page.screenshot({ path: shot, fullPage: true });
        expect(fs.statSync(shot).size).to.be.greaterThan(1000);
        console.log(`      screenshot: ${shot}`);
    });

    it('loads the RF add-on after the core bundle and trilaterates with both (UMD and ESM)', async function () {
        await page.addScriptTag({ url: '/openhps-core-rf.min.js' });
        const umd = (await page.evaluate(TRILATERATION_SCRIPT)) as { x: number; y: number; extendsCore: boolean };
        expect(umd.extendsCore).to.equal(true);
        expect(umd.x).to.be.closeTo(4.2, 1e-6);
        expect(umd.y).to.be.closeTo(3.1, 1e-6);
        // The ES modules, in a page of their own (one copy of core per page: the registry is global):
        // the add-on imports ./openhps-core.esm.js and uses its classes.
        const esmPage = await page.context().newPage();
        const esmErrors: string[] = [];
        esmPage.on('pageerror', (e) => esmErrors.push(String(e)));
        await esmPage.goto(`${url}openhps-core.esm.js`);
        const esm = await esmPage.evaluate(async () => {
            const load = (u: string) => new Function('u', 'return import(u)')(u) as Promise<any>;
            const core = await load('/openhps-core.esm.js');
            const rf = await load('/openhps-core-rf.esm.js');
            const node = new rf.MultilaterationNode();
            return { extendsCore: node instanceof core.ObjectProcessingNode, model: typeof core.ModelBuilder };
        });
        await esmPage.close();
        expect(esm).to.deep.equal({ extendsCore: true, model: 'function' });
        expect(esmErrors).to.deep.equal([]);
        expect(pageErrors).to.deep.equal([]);
    });

    it('loads the fusion add-on after the core bundle: .estimate() fuses two sources in the page', async function () {
        const before = await page.evaluate(() => typeof (window as any).OpenHPS.StateEstimationNode);
        expect(before).to.equal('undefined');
        await page.addScriptTag({ url: '/openhps-core-fusion.min.js' });
        expect(await page.evaluate(() => typeof (window as any).OpenHPS.RelativeVelocity)).to.equal('function');
        const result = await page.evaluate(async () => {
            const O = (window as any).OpenHPS;
            const time = new O.VirtualTimeService();
            const out: any[] = [];
            const model = await O.ModelBuilder.create()
                .addService(time)
                .from('a', 'b')
                .estimate({ inputs: [{ source: 'a', measure: ['x', 'y'] }, { source: 'b', measure: ['x', 'y'] }] })
                .to(new O.CallbackSinkNode((f: any) => out.push(f.source.position)))
                .build();
            const push = async (name: string, t: number, x: number, accuracy: number) => {
                const p = new O.Absolute2DPosition(x, 0);
                p.timestamp = t;
                p.accuracy = accuracy;
                await model.findNodeByName(name).push(new O.DataFrame(new O.DataObject('o').setPosition(p)));
            };
            await push('a', 0, 1, 0.1);
            await push('b', 0, 2, 0.1);
            await model.destroy();
            return { n: out.length, x: out[1].x, sd: out[1].accuracy.x, extendsCore: model instanceof O.Model };
        });
        // two equally precise measurements at the same time: their mean, with sigma / sqrt(2)
        expect(result.n).to.equal(2);
        expect(result.x).to.be.closeTo(1.5, 1e-12);
        expect(result.sd).to.be.closeTo(0.1 / Math.SQRT2, 1e-12);
        expect(pageErrors).to.deep.equal([]);
    });
});

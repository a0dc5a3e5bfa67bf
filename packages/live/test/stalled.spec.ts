import { expect } from 'chai';
import * as v8 from 'v8';
import * as vm from 'vm';
import { VirtualTimeService } from '@openhps/core';
import { LiveServer } from '../src';
import { FusionModel, TestPage, until } from './helpers';

v8.setFlagsFromString('--expose-gc');
const gc: () => void = vm.runInNewContext('gc');

/** Bytes the server has written to a page's WebSocket that the kernel has not taken yet. */
function buffered(live: LiveServer): number {
    return live.pages.reduce((sum, p) => sum + ((p.socket.conn as any).transport.socket.bufferedAmount ?? 0), 0);
}

/**
 * A page that never reads (its tab hangs: no acknowledgements, its TCP connection not read):
 * the server's memory stays bounded and the page is dropped after its stall timeout. How fast the
 * model runs beside such a page is a performance claim and lives in `benchmarks/live` (frames/s with
 * no page, a reading page and a stalled page, side by side in one run), not in a timed test.
 */
describe('LiveServer: a page that never reads', function () {
    this.timeout(180_000);

    it('keeps at most its window of updates for the stalled page, and its heap flat', async () => {
        const f = await FusionModel.build(new VirtualTimeService(), undefined, false);
        // the page must stay connected for the whole run: the default stall timeout (30 s of wall time) is
        // shorter than this loop on a loaded machine, and the next test is the one about the timeout
        const live = new LiveServer({ port: 0, logger: () => undefined, updateHz: 50, stallTimeout: 3_600_000 });
        await live.start();
        live.attach(f.model);
        const page = new TestPage(live.url, { ack: false });
        await page.connected();
        await until(() => page.models.length === 1, 'the model message');
        page.stopReading();
        const measure = () => {
            gc();
            return process.memoryUsage().heapUsed;
        };
        let base = 0;
        let maxBuffered = 0;
        let maxInFlight = 0;
        for (let i = 0; i < 40_000; i++) {
            await f.step(i % 500);
            if (i % 250 === 0) {
                await new Promise((r) => setTimeout(r, 1)); // the server's ticks happen while the model runs
                const channel = live.pages[0];
                expect(channel, `the stalled page is still connected at frame ${i}`).to.not.equal(undefined);
                maxInFlight = Math.max(maxInFlight, channel.bytesInFlight);
                maxBuffered = Math.max(maxBuffered, buffered(live));
            }
            if (i === 4000) base = measure();
        }
        const grown = measure() - base;
        const channel = live.pages[0];
        console.log(
            `      stalled page: ${channel.sent} updates sent, ${channel.skipped} skipped; at most ${maxInFlight} characters in flight, ` +
                `${maxBuffered} bytes in the WebSocket's buffer; heap grew ${(grown / 1024).toFixed(0)} KiB over 72 000 frames`,
        );
        expect(channel.sent).to.equal(2); // the window
        expect(channel.skipped).to.be.greaterThan(10);
        expect(maxInFlight).to.be.below(512 * 1024);
        expect(maxBuffered).to.be.below(512 * 1024);
        expect(grown).to.be.below(2 * 1024 * 1024);
        expect(f.sunk).to.equal(80_000);
        page.close();
        await live.stop();
        await f.model.destroy();
    });

    it('disconnects a page that acknowledges nothing for stallTimeout', async () => {
        const f = await FusionModel.build(new VirtualTimeService(), undefined, false);
        const live = new LiveServer({ port: 0, logger: () => undefined, updateHz: 50, stallTimeout: 300 });
        await live.start();
        live.attach(f.model);
        const page = new TestPage(live.url, { ack: false });
        await page.connected();
        expect(await page.closed()).to.equal('io server disconnect');
        expect(live.pages).to.deep.equal([]);
        await f.step(1);
        expect(f.sunk).to.equal(2);
        await live.stop();
        await f.model.destroy();
    });
});

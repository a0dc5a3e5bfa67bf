import { expect } from 'chai';
import WebSocket from 'ws';
import { VirtualTimeService } from '@openhps/core';
import { LiveServer } from '../src';
import { FusionModel, TestPage, until } from './helpers';

/**
 * Pages that send garbage: each gets a clear error (`live:error` naming what was wrong) and a
 * closed connection, or the transport closes on it; the model and the other pages go on.
 */
describe('LiveServer: pages that send garbage', function () {
    this.timeout(30_000);
    let live: LiveServer;
    let f: FusionModel;
    let time: VirtualTimeService;
    let good: TestPage;
    let step = 0;
    const pages: TestPage[] = [];
    const warnings: string[] = [];

    before(async () => {
        // a fresh start when the suite runs again in the same process (Stryker does, per mutant)
        step = 0;
        pages.length = 0;
        warnings.length = 0;
        time = new VirtualTimeService();
        f = await FusionModel.build(time);
        live = new LiveServer({ port: 0, updateHz: 50, logger: (_l, m) => warnings.push(m) });
        await live.start();
        live.attach(f.model);
        good = new TestPage(live.url);
        await good.connected();
    });

    after(async () => {
        for (const p of pages) p.close();
        good.close();
        await live.stop();
        await f.model.destroy();
    });

    /** A few steps of the model, then its counts must be exactly what was pushed. */
    async function modelRunsOn(): Promise<void> {
        for (let k = 0; k < 3; k++, step++) {
            await f.step(step);
            await time.advance(10);
        }
        expect(f.sunk).to.equal(2 * step);
        const sink = live.monitor!.statistics[live.monitor!.nodes.findIndex((n) => n.name === 'sink')];
        expect(sink.in).to.equal(2 * step);
        const before = good.updates.length;
        await until(() => good.updates.length > before, 'an update for the good page');
        expect(good.disconnected).to.equal(undefined);
    }

    async function refused(send: (p: TestPage) => void, error: string | RegExp): Promise<void> {
        const p = new TestPage(live.url);
        pages.push(p);
        await p.connected();
        send(p);
        await p.closed();
        expect(p.errors.length, 'a live:error before the close').to.equal(1);
        if (typeof error === 'string') expect(p.errors[0].error).to.equal(error);
        else expect(p.errors[0].error).to.match(error);
        await modelRunsOn();
    }

    it('an unknown message', async () => {
        await refused((p) => p.socket.emit('eval', 'process.exit(1)'), 'unknown message "eval" (a page may send "select" or "replay")');
    });

    it('a select of something that is not a node, or not an object', async () => {
        await refused((p) => p.socket.emit('select', { node: 'not-a-node' }), '"select".node "not-a-node" is not a node of the model');
        await refused((p) => p.socket.emit('select', { node: 42 }), '"select".node must be a node uid or null, not 42');
        await refused((p) => p.socket.emit('select', 'fusion'), '"select" takes an object, not "fusion"');
        await refused((p) => p.socket.emit('select', [1, 2]), '"select" takes an object, not an array');
        await refused((p) => p.socket.emit('select', { node: null }, 1, 2), '"select" takes one object, not 3 arguments');
    });

    it('extra fields, a __proto__ key, and non-finite or out-of-range numbers', async () => {
        await refused((p) => p.socket.emit('select', { node: null, admin: true }), '"select" has no field "admin" (fields: node)');
        await refused((p) => p.socket.emit('replay', JSON.parse('{"__proto__": {"polluted": 1}}'), () => undefined), '"replay" has no field "__proto__" (fields: from, to, points)');
        expect(({} as any).polluted).to.equal(undefined);
        await refused((p) => p.socket.emit('replay', { from: NaN }, () => undefined), '"replay".from must be a finite number, not null');
        await refused((p) => p.socket.emit('replay', { points: 1e9 }, () => undefined), '"replay".points must be a whole number from 1 to 20000, not 1000000000');
        await refused((p) => p.socket.emit('replay', { from: 10, to: 1 }, () => undefined), '"replay".from (10) is after "replay".to (1)');
        await refused((p) => p.socket.emit('replay', { from: 1 }), '"replay" needs an acknowledgement callback for its answer');
        await refused((p) => p.socket.emit('select', { node: 'x'.repeat(10000) }), /^"select".node "x{40}\.\.\." is not a node of the model$/);
    });

    it('a flood of messages', async () => {
        await refused((p) => {
            for (let i = 0; i < 100; i++) p.socket.emit('select', { node: null });
        }, 'more than 20 messages a second');
    });

    it('a message larger than 16 KB closes the transport', async () => {
        const p = new TestPage(live.url);
        pages.push(p);
        await p.connected();
        p.socket.emit('select', { node: 'y'.repeat(20_000) });
        expect(await p.closed()).to.equal('transport close');
        await modelRunsOn();
    });

    /** A raw engine.io WebSocket joined to the main namespace; resolves with its messages and its close. */
    async function rawSocket(): Promise<{ ws: WebSocket; messages: string[]; closed: Promise<void> }> {
        const ws = new WebSocket(`ws://127.0.0.1:${live.port}/socket.io/?EIO=4&transport=websocket`);
        const messages: string[] = [];
        const closed = new Promise<void>((resolve) => ws.once('close', () => resolve()));
        const joined = new Promise<void>((resolve) =>
            ws.on('message', (m) => {
                messages.push(String(m));
                if (String(m).startsWith('0{')) ws.send('40');
                if (String(m).startsWith('40{')) resolve();
            }),
        );
        await joined;
        return { ws, messages, closed };
    }

    it('raw garbage on the WebSocket (not engine.io, not socket.io, truncated JSON, binary) closes the connection', async () => {
        for (const payload of ['garbage', '4not-json', '42["select",{"node":', Buffer.from([0xde, 0xad, 0xbe, 0xef])]) {
            const { ws, closed } = await rawSocket();
            ws.send(payload);
            await closed;
            expect(ws.readyState, String(payload)).to.equal(WebSocket.CLOSED);
            await modelRunsOn();
        }
    });

    it('an unknown namespace is refused with "Invalid namespace"', async () => {
        const { ws, messages } = await rawSocket();
        ws.send('40/admin,');
        await until(() => messages.includes('44/admin,{"message":"Invalid namespace"}'), 'the namespace error');
        ws.terminate();
        await modelRunsOn();
    });

    it('the server stays up, and says why it closed each page', () => {
        expect(live.refused).to.be.at.least(14);
        expect(warnings.filter((w) => w.startsWith('@openhps/live: closed a page')).length).to.be.at.least(14);
        expect(good.errors).to.deep.equal([]);
    });
});

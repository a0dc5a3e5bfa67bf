import { expect } from 'chai';
import * as net from 'net';
import WebSocket from 'ws';
import { VirtualTimeService, ReferenceSpace } from '@openhps/core';
import { LiveServer, LiveConfigError, LiveError, PROTOCOL_VERSION, NODE_COUNTERS, SAMPLE_SIZE } from '../src';
import { FusionModel, TestPage, request, until } from './helpers';

/**
 * The LiveServer's own decisions, each at its boundary: the options it refuses, the URL it prints,
 * the errors of start, the page's defaults (window, budget, message rate), attach/detach, the
 * replay's one-at-a-time rule, flush's rows and stop. Real socket.io servers on loopback.
 */
describe('LiveServer: its options, defaults and life cycle', function () {
    this.timeout(30_000);
    const servers: LiveServer[] = [];
    const pages: TestPage[] = [];
    const models: FusionModel[] = [];
    let logs: string[] = [];
    const logger = (level: string, message: string) => logs.push(`${level}: ${message}`);
    const start = async (options: ConstructorParameters<typeof LiveServer>[0] = {}) => {
        const s = new LiveServer({ port: 0, logger, updateHz: 0, coreBundle: __filename, ...options });
        servers.push(s);
        await s.start();
        return s;
    };
    const page = async (url: string, options?: ConstructorParameters<typeof TestPage>[1]) => {
        const p = new TestPage(url, options);
        pages.push(p);
        await p.connected();
        return p;
    };
    /** A model attached to a new server, and a page that has its model message. */
    const watched = async () => {
        const f = await model();
        const live = await start();
        const monitor = live.attach(f.model);
        const p = await page(live.url);
        await until(() => p.models.length === 1, 'the model message');
        return { f, live, monitor, p };
    };
    /** Whether one more page is let in: 'connected' or 'refused'. */
    const connects = (url: string) => {
        const p = new TestPage(url);
        pages.push(p);
        return p.connected().then(
            () => 'connected',
            () => 'refused',
        );
    };
    const model = async (time = new VirtualTimeService()) => {
        const f = await FusionModel.build(time);
        models.push(f);
        return f;
    };
    beforeEach(() => (logs = []));
    afterEach(async () => {
        for (const p of pages.splice(0)) p.close();
        for (const s of servers.splice(0)) await s.stop();
        for (const f of models.splice(0)) await f.model.destroy();
    });

    it('the port and updateHz are checked at their bounds', () => {
        for (const bad of [-1, 65536, 1.5, NaN])
            expect(() => new LiveServer({ port: bad }), String(bad)).to.throw(
                LiveConfigError,
                `port must be a whole number from 0 to 65535, not ${bad}`,
            );
        for (const ok of [0, 65535]) expect(new LiveServer({ port: ok }).port).to.equal(0); // the bound port, before start
        for (const bad of [-1, 100.5, NaN])
            expect(() => new LiveServer({ updateHz: bad }), String(bad)).to.throw(
                LiveConfigError,
                `updateHz must be from 0 (updates only on flush()) to 100, not ${bad}`,
            );
        for (const ok of [0, 100]) expect(new LiveServer({ updateHz: ok }).options.updateHz).to.equal(ok);
        // a space without an image, or neither, is fine
        expect(new LiveServer({ floorPlan: {} }).options.floorPlan).to.deep.equal({});
    });

    it('the URL: every interface is shown as 127.0.0.1, an IPv6 address in brackets, the token encoded', () => {
        expect(new LiveServer({ port: 0 }).url).to.equal('http://127.0.0.1:0/');
        expect(new LiveServer({ host: 'localhost' }).url).to.equal('http://localhost:0/');
        expect(new LiveServer({ host: '0.0.0.0', token: 'a-secret-token' }).url).to.equal('http://127.0.0.1:0/?token=a-secret-token');
        expect(new LiveServer({ host: '::', token: 'a-secret-token' }).url).to.equal('http://127.0.0.1:0/?token=a-secret-token');
        expect(new LiveServer({ host: '::1', token: 'a+b/c=d&e' }).url).to.equal('http://[::1]:0/?token=a%2Bb%2Fc%3Dd%26e');
        expect(new LiveServer({ host: '10.0.0.1', token: 'a-secret-token' }).url).to.equal('http://10.0.0.1:0/?token=a-secret-token');
    });

    it('without a logger, warnings go to console.warn and the rest to console.log', async () => {
        const warned: unknown[] = [];
        const logged: unknown[] = [];
        const [warn, log] = [console.warn, console.log];
        console.warn = (m: unknown) => warned.push(m);
        console.log = (m: unknown) => logged.push(m);
        try {
            const s = new LiveServer({ port: 0, updateHz: 0, coreBundle: '/nonexistent/core.js' });
            await s.start();
            await s.stop();
            (s as any)._log('info', 'an info');
        } finally {
            console.warn = warn;
            console.log = log;
        }
        expect(warned).to.deep.equal(["@openhps/live: the core's browser bundle /nonexistent/core.js is missing: run `npm run build:web`"]);
        expect(logged).to.deep.equal(['an info']);
    });

    it('start twice is a LiveError; an address that is not this machine is a LiveError naming it; stop before start is fine', async () => {
        const never = new LiveServer({ port: 0 });
        await never.stop(); // nothing to close
        const live = await start();
        expect(logs).to.deep.equal([]); // the core bundle given exists: nothing missing
        const again = await live.start().then(
            () => undefined,
            (e) => e,
        );
        expect(again).to.be.instanceOf(LiveError);
        expect(again.message).to.equal('the live server is already started');
        const far = new LiveServer({ port: 0, host: '192.0.2.1', token: 'a-secret-token', logger }); // TEST-NET-1: on no interface here
        const err = await far.start().then(
            () => undefined,
            (e) => e,
        );
        expect(err).to.be.instanceOf(LiveError).and.not.instanceOf(LiveConfigError);
        expect(err.message).to.match(/^cannot listen on 192\.0\.2\.1:0: listen EADDRNOTAVAIL/);
        expect(err.cause.code).to.equal('EADDRNOTAVAIL');
        expect(far.http).to.equal(undefined);
        // a failed start leaves no listener behind: the same object can start again where it can bind
        expect(live.http!.listenerCount('error')).to.equal(1); // the logging one; start's own is gone
    });

    it('the timer: updateHz 0 has none; otherwise one that does not keep the process alive, cleared by stop', async () => {
        const none = await start({ updateHz: 0 });
        expect((none as any)._timer).to.equal(undefined);
        const ticking = await start({ updateHz: 100 });
        const timer = (ticking as any)._timer;
        expect(timer.hasRef()).to.equal(false);
        expect(timer._idleTimeout).to.equal(10); // 1000 / 100 ms
        const f = await model();
        ticking.attach(f.model);
        const p = await page(ticking.url);
        await until(() => p.updates.length >= 3, 'updates from the timer alone');
        await ticking.stop();
        expect(timer._destroyed).to.equal(true);
        expect((ticking as any)._timer).to.equal(undefined);
    });

    it('the model message: protocol, names, state, time, an empty floor, counters and the limits (defaults and given)', async () => {
        const time = new VirtualTimeService({ start: 700 });
        const f = await model(time);
        const live = await start();
        const p = await page(live.url);
        await until(() => p.waiting === 1, 'the waiting message');
        expect(live.pages.length).to.equal(1);
        live.attach(f.model);
        await until(() => p.models.length === 1, 'the model message');
        const m = p.models[0];
        expect([m.version, m.name, m.uid, m.state, m.timeUnit, m.start, m.now]).to.deep.equal([
            PROTOCOL_VERSION,
            'fusion-test',
            f.model.uid,
            'running',
            time.unit.name,
            700,
            700,
        ]);
        expect(m.floor).to.deep.equal({});
        expect(m.tracks).to.deep.equal([]);
        expect(m.counters).to.deep.equal(NODE_COUNTERS);
        expect(m.limits).to.deep.equal({ updateHz: 0, trailPoints: 300 });
        // a page that connects later gets the time of now, not of the attach
        await time.advance(50);
        await f.step(1);
        const late = await page(live.url);
        await until(() => late.models.length === 1, "the late page's model message");
        expect(late.models[0].now).to.equal(750);
        expect(late.models[0].tracks).to.deep.equal([]);
        const given = await start({ updateHz: 7, trailPoints: 12 });
        given.attach(f.model);
        const q = await page(given.url);
        await until(() => q.models.length === 1, 'the model message');
        expect(q.models[0].limits).to.deep.equal({ updateHz: 7, trailPoints: 12 });
    });

    it("a page's window is 2 by default, or the option; each flush sends at most that many unacknowledged updates", async () => {
        const f = await model();
        for (const [window, expected] of [
            [undefined, 2],
            [3, 3],
        ]) {
            const live = await start(window === undefined ? {} : { window });
            live.attach(f.model);
            const p = await page(live.url, { ack: false });
            await until(() => p.models.length === 1, 'the model message');
            for (let i = 0; i < 5; i++) live.flush(); // sent synchronously, as far as the window allows
            expect([live.pages[0].sent, live.pages[0].skipped], `window ${window}`).to.deep.equal([expected, 5 - expected!]);
            await until(() => p.updates.length === expected, 'the updates');
        }
    });

    it('pointsPerTrack is 256 by default; given limits are used', async () => {
        const time = new VirtualTimeService();
        const f = await model(time);
        const live = await start();
        const small = await start({ pointsPerTrack: 5, pointsPerUpdate: 12 });
        live.attach(f.model);
        small.attach(f.model);
        for (let i = 0; i < 300; i++) {
            await f.step(i);
            await time.advance(1);
        }
        // the samples of each track in the first update, as counts of samples
        const count = (p: TestPage) => p.updates[0].samples.map(([, , s]: [number, number, number[]]) => s.length / SAMPLE_SIZE);
        const p = await page(live.url);
        await until(() => p.models.length === 1, 'the model message');
        live.flush();
        await until(() => p.updates.length === 1, 'the update');
        // every track has 300 samples or more: each sends its newest 256
        expect(count(p).length).to.be.at.least(2);
        expect(count(p).every((n: number) => n === 256)).to.equal(true);
        const q = await page(small.url);
        await until(() => q.models.length === 1, 'the model message');
        small.flush();
        await until(() => q.updates.length === 1, 'the update');
        // 5 + 5 + 2: the budget of 12 shared by the tracks in order
        expect(count(q)).to.deep.equal([5, 5, 2]);
    });

    it('replay: without a model it says so; one at a time per page; a failed replay is answered and frees the page', async () => {
        const live = await start();
        const p = await page(live.url);
        expect(await p.request('replay', {})).to.deep.equal({ ok: false, error: 'no model is attached yet' });
        const f = await model();
        const monitor = live.attach(f.model);
        const real = monitor.replay.bind(monitor);
        let release!: () => void;
        const held = new Promise<void>((r) => (release = r));
        monitor.replay = async (...args: Parameters<typeof real>) => {
            await held;
            return real(...args);
        };
        const first = p.request('replay', {});
        const second = await p.request('replay', {});
        expect(second).to.deep.equal({ ok: false, error: 'a replay is already being prepared for this page' });
        // another page is not held up by this one's replay
        const other = await page(live.url);
        const answers: string[] = [];
        const third = other.request('replay', {}).then((a) => answers.push(`other ${a.ok}`));
        release();
        expect((await first).ok).to.equal(true);
        await third;
        expect(answers).to.deep.equal(['other true']);
        // done: the page may ask again
        expect((await p.request('replay', {})).ok).to.equal(true);
        monitor.replay = () => Promise.reject(new Error('the store is gone'));
        expect(await p.request('replay', {})).to.deep.equal({ ok: false, error: 'the replay failed: the store is gone' });
        monitor.replay = real;
        expect((await p.request('replay', {})).ok).to.equal(true);
        expect(p.disconnected).to.equal(undefined);
    });

    it('select: a node, then null, sets and clears the frame panel; without an acknowledgement too; after detach it selects nothing', async () => {
        const { f, live, monitor, p } = await watched();
        await f.step(1);
        const fusion = monitor.nodes.findIndex((n) => n.name === 'fusion');
        expect(await p.request('select', { node: monitor.nodes[fusion].uid })).to.deep.equal({ ok: true });
        expect(live.pages[0].selected).to.equal(fusion);
        expect(await p.request('select', { node: null })).to.deep.equal({ ok: true });
        expect(live.pages[0].selected).to.equal(-1);
        p.socket.emit('select', { node: monitor.nodes[fusion].uid }); // no callback: nothing to answer
        await until(() => live.pages[0].selected === fusion, 'the select without an acknowledgement');
        live.detach();
        expect(live.monitor).to.equal(undefined);
        // the page keeps the node list it has; a select now selects nothing
        expect(await p.request('select', { node: monitor.nodes[fusion].uid })).to.deep.equal({ ok: true });
        expect(live.pages[0].selected).to.equal(-1);
        // and flush sends nothing without a model
        const sent = live.pages[0].sent;
        live.flush();
        expect(live.pages[0].sent).to.equal(sent);
        expect(p.disconnected).to.equal(undefined);
    });

    it('select finds the node by its uid wherever it is in the list (the last node, not the first)', async () => {
        const { live, monitor, p } = await watched();
        const last = monitor.nodes.length - 1;
        expect(last).to.be.greaterThan(0);
        expect(await p.request('select', { node: monitor.nodes[last].uid })).to.deep.equal({ ok: true });
        expect(live.pages[0].selected).to.equal(last);
    });

    it("the monitor of attach takes the server's options, and attach's own options over them", async () => {
        const f = await model();
        const live = await start({ historySize: 7, maxTracks: 3 });
        expect([live.attach(f.model).tracks.capacity, live.monitor!.tracks.maxTracks]).to.deep.equal([7, 3]);
        expect(live.attach(f.model, { historySize: 5 }).tracks.capacity).to.equal(5);
        expect(live.monitor!.tracks.maxTracks).to.equal(3);
    });

    it("a core bundle that is not there is a warning at start, and the page's request for it a 503 that says what to run", async () => {
        const live = await start({ coreBundle: `${__filename}.missing.js` });
        expect(logs).to.deep.equal([
            `warn: @openhps/live: the core's browser bundle ${__filename}.missing.js is missing: run \`npm run build:web\``,
        ]);
        const answer = await request(live.port, '/openhps-core.min.js');
        expect([answer.status, answer.body]).to.deep.equal([
            503,
            `the core's browser bundle ${__filename}.missing.js is missing: run \`npm run build:web\``,
        ]);
    });

    it('attach replaces the model: the first one ending later does not end the second', async () => {
        const a = await model();
        const b = await model();
        const live = await start();
        const p = await page(live.url);
        const first = live.attach(a.model);
        const endedA = new Promise((r) => first.once('ended', r));
        await a.step(1); // a track of the sink: the monitor's end waits for its trajectory
        expect(first.tracks.tracks.some((t) => t.output)).to.equal(true);
        const destroyed = a.model.destroy(); // the monitor's end is under way, not done
        const second = live.attach(b.model);
        expect(live.monitor).to.equal(second);
        await destroyed;
        await endedA;
        const late = await page(live.url);
        await until(() => late.models.length === 1, "the late page's model message");
        expect(late.models[0].uid).to.equal(b.model.uid);
        expect(late.models[0].state).to.equal('running');
        expect(p.ended).to.deep.equal([]);
        await until(() => p.models.length === 2, 'the second model message');
    });

    it('flush: the rows of the nodes (rates to 0.1, time to 1 us), the state; an error while building is logged', async () => {
        const { live, monitor, p } = await watched();
        live.flush(); // no page yet would return before sampling: here one is connected
        await until(() => p.updates.length === 1, 'the first update');
        expect(p.updates[0].state).to.equal('running');
        const stats = monitor.statistics;
        stats[0].inRate = 1.25;
        stats[0].outRate = NaN;
        stats[0].lastMs = 0.12345;
        stats[0].drops = 3;
        stats[0].errors = 4;
        (monitor as any).sample = () => undefined; // keep the values set above
        monitor.queue = (i: number) => 10 + i;
        live.flush();
        await until(() => p.updates.length === 2, 'the second update');
        // round(1.25, 10) = 13 / 10 = 1.3; NaN -> 0; round(0.12345, 1000) = 0.123
        expect(p.updates[1].nodes[0]).to.deep.equal([stats[0].in, stats[0].out, 1.3, 0, 10, 3, 4, 0.123]);
        expect(p.updates[1].nodes[1][4]).to.equal(11);
        expect(p.updates[1].edges).to.deep.equal(monitor.edgeCounts);
        (monitor as any).sample = () => {
            throw new Error('broken');
        };
        live.flush();
        expect(logs.length).to.equal(1);
        expect(logs[0]).to.match(/^error: @openhps\/live: could not build an update: Error: broken\n {4}at /);
        expect(live.pages[0].sent).to.equal(2);
    });

    /** Run `body` with Date.now (the server's wall clock for stalls and the message rate) under the test's control. */
    async function withClock(body: (set: (ms: number) => void) => Promise<void>): Promise<void> {
        const real = Date.now;
        let clock = 1_000_000;
        Date.now = () => clock;
        try {
            await body((ms) => (clock = ms));
        } finally {
            Date.now = real;
        }
    }

    it('a stalled page is disconnected after exactly stallTimeout, with a warning naming it, and removed at once', async () => {
        const f = await model();
        const live = await start({ stallTimeout: 50 });
        live.attach(f.model);
        await withClock(async (set) => {
            const p = await page(live.url, { ack: false });
            await until(() => p.models.length === 1, 'the model message');
            set(1_000_100); // forward only, within the client's ping timeout (see the message rate below)
            live.flush();
            live.flush(); // the window of 2 is full
            live.flush(); // blocked since 1 000 100
            set(1_000_150);
            live.flush(); // 50 ms: not more than the timeout
            expect(live.pages.length).to.equal(1);
            expect(logs).to.deep.equal([]);
            set(1_000_151);
            live.flush();
            expect(live.pages).to.deep.equal([]);
            expect(logs).to.deep.equal(['warn: @openhps/live: disconnected a page that acknowledged nothing for 50 ms']);
            expect(await p.closed()).to.equal('io server disconnect');
        });
    });

    it('the default stall timeout is 30 000 ms', async () => {
        const f = await model();
        const live = await start();
        live.attach(f.model);
        await withClock(async (set) => {
            const p = await page(live.url, { ack: false });
            await until(() => p.models.length === 1, 'the model message');
            set(1_000_100); // forward only, within the client's ping timeout (see the message rate below)
            for (let i = 0; i < 3; i++) live.flush();
            set(1_030_100);
            live.flush();
            expect(live.pages.length).to.equal(1);
            set(1_030_101);
            live.flush();
            expect(live.pages.length).to.equal(0);
            expect(logs).to.deep.equal(['warn: @openhps/live: disconnected a page that acknowledged nothing for 30000 ms']);
        });
    });

    it('messageRate: a burst of twice the rate passes, refilled at the rate up to the burst; one more closes the page', async () => {
        const live = await start({ messageRate: 5 });
        await withClock(async (set) => {
            // the clock only moves forward, less than the client's ping timeout of 45 s (it reads Date.now too)
            const t0 = 1_000_000;
            set(t0);
            const p = await page(live.url); // its bucket: 2 * 5 = 10 tokens at t0
            const burst = async (n: number) =>
                (await Promise.all(Array.from({ length: n }, () => p.request('select', { node: null })))).filter((a) => a.ok).length;
            expect(await burst(10)).to.equal(10);
            set(t0 + 200);
            setTimeout(() => console.log('D', p.disconnected, p.errors, logs), 500); // 200 ms * 5 / s = 1 token
            expect(await burst(1)).to.equal(1);
            set(t0 + 20_000); // 100 tokens' worth: refilled to the burst of 10, not more
            expect(await burst(10)).to.equal(10);
            expect(p.disconnected).to.equal(undefined);
            p.socket.emit('select', { node: null });
            expect(await p.closed()).to.equal('io server disconnect');
            expect(p.errors).to.deep.equal([{ error: 'more than 5 messages a second' }]);
            expect(live.refused).to.equal(1);
            expect(logs).to.deep.equal(['warn: @openhps/live: closed a page (127.0.0.1): more than 5 messages a second']);
            await until(() => live.pages.length === 0, 'the channel removed');
        });
    });

    it('the default message rate is 20 a second: a burst of 40 passes, the 41st closes the page', async () => {
        const live = await start();
        await withClock(async () => {
            const p = await page(live.url);
            const answers = await Promise.all(Array.from({ length: 40 }, () => p.request('select', { node: null })));
            expect(answers.filter((a) => a.ok).length).to.equal(40);
            expect(p.disconnected).to.equal(undefined);
            p.socket.emit('select', { node: null });
            expect(await p.closed()).to.equal('io server disconnect');
            expect(p.errors).to.deep.equal([{ error: 'more than 20 messages a second' }]);
        });
    });

    it('a page that closes is removed; pages beyond maxPages are counted and logged', async () => {
        const live = await start({ maxPages: 2 });
        const a = await page(live.url);
        await page(live.url);
        expect(live.pages.length).to.equal(2);
        expect(await connects(live.url)).to.equal('refused');
        expect(live.refused).to.equal(1);
        expect(logs).to.deep.equal(['warn: @openhps/live: refused a connection from 127.0.0.1: more than 2 pages']);
        a.close();
        await until(() => live.pages.length === 1, 'the closed page removed');
        await page(live.url);
        expect(live.pages.length).to.equal(2);
    });

    it('HTTP: the headers of every answer, 400 for a URL that cannot be parsed, 404 with its text, the cookie only with a token', async () => {
        const live = await start();
        const missing = await request(live.port, '/nothing-here');
        expect([missing.status, missing.headers['content-type'], missing.body]).to.deep.equal([
            404,
            'text/plain; charset=utf-8',
            'not found',
        ]);
        expect([
            missing.headers['x-content-type-options'],
            missing.headers['referrer-policy'],
            missing.headers['cache-control'],
        ]).to.deep.equal(['nosniff', 'no-referrer', 'no-store']);
        const bad = await request(live.port, '//');
        expect([bad.status, bad.headers['content-type'], bad.body]).to.deep.equal([400, 'text/plain; charset=utf-8', 'bad request']);
        expect(bad.headers['cache-control']).to.equal('no-store');
        // no token on the server: a ?token= sets no cookie
        const page = await request(live.port, '/?token=whatever');
        expect([page.status, page.headers['set-cookie']]).to.deep.equal([200, undefined]);
        const guarded = await start({ token: 'a+secret/token' });
        const ok = await request(guarded.port, `/?token=${encodeURIComponent('a+secret/token')}`);
        expect(ok.headers['set-cookie']).to.deep.equal(['openhps-live=a%2Bsecret%2Ftoken; HttpOnly; SameSite=Strict; Path=/']);
        const refused = await request(guarded.port, '/');
        expect([refused.status, refused.headers['content-type'], refused.body]).to.deep.equal([
            403,
            'text/plain; charset=utf-8',
            'a token is required (open the URL the server printed, with its ?token=)',
        ]);
        expect(guarded.refused).to.equal(1);
        // the cookie set works for the page's other requests, and such a request sets no cookie again
        const byCookie = await request(guarded.port, '/live.js', { cookie: 'openhps-live=a%2Bsecret%2Ftoken' });
        expect([byCookie.status, byCookie.headers['set-cookie']]).to.deep.equal([200, undefined]);
    });

    it('stop: pages are disconnected, a connection that never finished its request is cut, and stop returns', async () => {
        const live = await start();
        const p = await page(live.url);
        const raw = net.connect(live.port, '127.0.0.1');
        raw.on('error', () => undefined); // the cut may read as a reset
        await new Promise((r) => raw.once('connect', r));
        raw.write('GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n'); // the headers never end
        const cut = new Promise((r) => raw.once('close', r));
        await until(() => (live as any)._connections.size === 2, 'both connections seen');
        await live.stop();
        await cut;
        expect(await p.closed()).to.be.oneOf(['io server disconnect', 'transport close']);
        expect([live.http, live.io, live.pages.length, (live as any)._connections.size]).to.deep.equal([undefined, undefined, 0, 0]);
        await live.stop(); // twice is fine
    });

    it('a refused socket: engine.io hears the refusal as its message; the client library is not served', async () => {
        const live = await start({ maxPages: 1 });
        const heard: unknown[] = [];
        live.io!.engine.on('connection_error', (e: any) => heard.push(e.context.message));
        await page(live.url);
        expect(await connects(live.url)).to.equal('refused');
        expect(heard).to.deep.equal(['more than 1 pages']);
        expect((await request(live.port, '/socket.io/socket.io.js')).status).to.not.equal(200);
    });

    it('a closed HTTP connection is forgotten; an error of the HTTP server after the start is logged', async () => {
        const live = await start();
        const connections = (live as any)._connections as Set<unknown>;
        expect((await request(live.port, '/', { connection: 'close' })).status).to.equal(200);
        await until(() => connections.size === 0, 'the closed connection forgotten');
        live.http!.emit('error', new Error('EMFILE: too many open files'));
        expect(logs).to.deep.equal(['error: @openhps/live: EMFILE: too many open files']);
    });

    it('a server that is not started: attach (with a floor space), the model ending and flush do not throw', async () => {
        const f = await model();
        const live = new LiveServer({ port: 0, logger, floorPlan: { space: new ReferenceSpace(undefined, 'plan') } });
        const monitor = live.attach(f.model);
        await f.step(1);
        live.flush();
        const ended = new Promise<number>((r) => monitor.once('ended', r));
        await f.model.destroy();
        expect(await ended).to.equal(0);
        expect(logs).to.deep.equal([]);
    });

    it('flush without pages samples nothing; without a model it logs nothing', async () => {
        const f = await model();
        const live = await start();
        const monitor = live.attach(f.model);
        let sampled = 0;
        const sample = monitor.sample.bind(monitor);
        monitor.sample = () => {
            sampled++;
            sample();
        };
        live.flush();
        expect(sampled).to.equal(0);
        await page(live.url);
        live.flush();
        expect(sampled).to.equal(1);
        live.detach();
        live.flush();
        expect(sampled).to.equal(1);
        expect(logs).to.deep.equal([]);
    });

    it('a model attached after it was destroyed is shown as ended (it was shown as running, forever)', async () => {
        const time = new VirtualTimeService({ start: 300 });
        const f = await model(time);
        await f.model.destroy();
        const live = await start();
        const monitor = live.attach(f.model);
        expect([monitor.running, monitor.end]).to.deep.equal([false, 300]);
        const p = await page(live.url);
        await until(() => p.models.length === 1, 'the model message');
        expect(p.models[0].state).to.equal('ended');
    });

    /** A raw engine.io WebSocket joined to the main namespace, which never acknowledges anything. */
    async function rawPage(live: LiveServer): Promise<{ ws: WebSocket; messages: string[]; closed: Promise<void> }> {
        const ws = new WebSocket(`ws://127.0.0.1:${live.port}/socket.io/?EIO=4&transport=websocket`);
        const messages: string[] = [];
        const closed = new Promise<void>((resolve) => ws.once('close', () => resolve()));
        await new Promise<void>((resolve) =>
            ws.on('message', (m) => {
                messages.push(String(m));
                if (String(m).startsWith('0{')) ws.send('40');
                if (String(m).startsWith('40{')) resolve();
            }),
        );
        return { ws, messages, closed };
    }

    it('a page closed for a bad message or a stall loses its connection, not only its namespace', async () => {
        const f = await model();
        const live = await start({ stallTimeout: 10 });
        live.attach(f.model);
        const bad = await rawPage(live);
        bad.ws.send('42["eval"]');
        await bad.closed; // a client that would stay: the server closes the WebSocket itself
        expect(bad.messages.some((m) => m.startsWith('42["live:error"'))).to.equal(true);
        await withClock(async (set) => {
            const stalled = await rawPage(live);
            await until(() => live.pages.length === 1, 'the raw page');
            set(1_000_100);
            for (let i = 0; i < 3; i++) live.flush();
            set(1_000_111);
            live.flush();
            await stalled.closed;
        });
        expect(live.pages).to.deep.equal([]);
    });
});

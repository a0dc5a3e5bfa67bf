import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { VirtualTimeService, DestroyedError, ReferenceSpace, DataSerializer, Absolute2DPosition } from '@openhps/core';
import { LiveServer, LiveConfigError, LivePortInUseError, SAMPLE_SIZE } from '../src';
import { FusionModel, TestPage, request, until } from './helpers';

const quiet = () => undefined;

describe('LiveServer: HTTP, access and the stream', function () {
    this.timeout(30_000);
    const servers: LiveServer[] = [];
    const pages: TestPage[] = [];
    const start = async (options: ConstructorParameters<typeof LiveServer>[0] = {}) => {
        const s = new LiveServer({ port: 0, logger: quiet, ...options });
        servers.push(s);
        await s.start();
        return s;
    };
    const page = (url: string, options?: ConstructorParameters<typeof TestPage>[1]) => {
        const p = new TestPage(url, options);
        pages.push(p);
        return p;
    };
    afterEach(async () => {
        for (const p of pages.splice(0)) p.close();
        for (const s of servers.splice(0)) await s.stop();
    });

    it('serves the page with a strict content security policy; unknown paths 404, other methods 405', async () => {
        const live = await start({ coreBundle: '/nonexistent/openhps-core.min.js' });
        const index = await request(live.port, '/');
        expect(index.status).to.equal(200);
        expect(index.headers['content-type']).to.equal('text/html; charset=utf-8');
        expect(index.headers['content-security-policy']).to.contain("script-src 'self'").and.contain("default-src 'none'");
        expect(index.headers['x-content-type-options']).to.equal('nosniff');
        expect(index.body).to.contain('<script src="live.js"></script>');
        for (const f of ['/live.js', '/floor.js', '/graph.js', '/live.css', '/socket.io.min.js']) expect((await request(live.port, f)).status, f).to.equal(200);
        const bundle = await request(live.port, '/openhps-core.min.js');
        expect([bundle.status, bundle.body]).to.deep.equal([503, "the core's browser bundle /nonexistent/openhps-core.min.js is missing: run `npm run build:web`"]);
        expect((await request(live.port, '/../package.json')).status).to.equal(404);
        expect((await request(live.port, '/etc/passwd')).status).to.equal(404);
        expect((await request(live.port, '/', {}, 'POST')).status).to.equal(405);
        expect((await request(live.port, '/live.js', {}, 'HEAD')).status).to.equal(200);
    });

    it('on loopback, refuses requests for another host (DNS rebinding) and sockets from another origin', async () => {
        const live = await start();
        const rebound = await request(live.port, '/', { host: `evil.example:${live.port}` });
        expect(rebound.status).to.equal(403);
        expect(rebound.body).to.contain('is not this server');
        const foreign = page(live.url, { extraHeaders: { origin: 'http://evil.example' } });
        const err = await foreign.connected().then(() => undefined, (e) => e);
        expect(err).to.be.instanceOf(Error);
        expect(live.refused).to.equal(2);
    });

    it('binding beyond loopback needs a token; with a token every request and socket must carry it', async () => {
        expect(() => new LiveServer({ host: '0.0.0.0' })).to.throw(LiveConfigError, 'give a token');
        expect(() => new LiveServer({ host: '127.0.0.1', token: 'short' })).to.throw(LiveConfigError, '8 to 256 printable');
        expect(() => new LiveServer({ port: 70000 })).to.throw(LiveConfigError, 'port must be');
        const live = await start({ token: 'a-secret-token' });
        expect(live.url).to.match(/\?token=a-secret-token$/);
        expect((await request(live.port, '/')).status).to.equal(403);
        expect((await request(live.port, '/?token=wrong-token')).status).to.equal(403);
        const ok = await request(live.port, '/?token=a-secret-token');
        expect(ok.status).to.equal(200);
        const cookie = String(ok.headers['set-cookie']);
        expect(cookie).to.contain('openhps-live=a-secret-token').and.contain('HttpOnly').and.contain('SameSite=Strict');
        expect((await request(live.port, '/live.js', { cookie: 'openhps-live=a-secret-token' })).status).to.equal(200);
        expect((await request(live.port, '/live.js', { authorization: 'Bearer a-secret-token' })).status).to.equal(200);
        const without = page(`http://127.0.0.1:${live.port}/`);
        expect(await without.connected().then(() => 'connected', () => 'refused')).to.equal('refused');
        const withToken = page(`http://127.0.0.1:${live.port}/`, { token: 'a-secret-token' });
        await withToken.connected();
        const generated = await start({ token: true });
        expect(generated.token).to.be.a('string').with.length.at.least(24);
    });

    it('a port in use is a LivePortInUseError naming it, and the model attached elsewhere runs on', async () => {
        const time = new VirtualTimeService();
        const f = await FusionModel.build(time);
        const first = await start();
        first.attach(f.model);
        const second = new LiveServer({ port: first.port, logger: quiet });
        const err = await second.start().then(() => undefined, (e) => e);
        expect(err).to.be.instanceOf(LivePortInUseError);
        expect(err.message).to.equal(`port ${first.port} on 127.0.0.1 is already in use: choose another port, or port 0 for a free one`);
        for (let i = 0; i < 5; i++) await f.step(i);
        expect(f.sunk).to.equal(10);
        expect(first.monitor!.statistics[first.monitor!.nodes.findIndex((n) => n.name === 'sink')].in).to.equal(10);
        await f.model.destroy();
    });

    it('streams the graph, the counters and the positions; answers select and replay', async () => {
        const time = new VirtualTimeService({ start: 5000 });
        const f = await FusionModel.build(time);
        const live = await start({ updateHz: 0, floorPlan: { bounds: { minX: 0, minY: 0, maxX: 2, maxY: 2 } } });
        const p = page(live.url);
        await p.connected();
        await until(() => p.waiting === 1, 'the waiting message');
        const monitor = live.attach(f.model);
        await until(() => p.models.length === 1, 'the model message');
        const m = p.models[0];
        expect(m.name).to.equal('fusion-test');
        expect(m.floor.bounds).to.deep.equal({ minX: 0, minY: 0, maxX: 2, maxY: 2 });
        expect(m.graph.nodes.map((n: any) => n.name)).to.have.members(['camera', 'odometry', 'fusion', 'sink']);
        const kinds = Object.fromEntries(m.graph.nodes.map((n: any) => [n.name, `${n.type}/${n.kind}`]));
        expect(kinds).to.deep.equal({ camera: 'PlaceholderNode/name', odometry: 'PlaceholderNode/name', fusion: 'CallbackNode/processing', sink: 'CallbackSinkNode/sink' });
        expect(m.graph.edges).to.have.length(3);
        for (const n of m.graph.nodes) expect(Number.isFinite(n.x) && Number.isFinite(n.y) && n.x > 0 && n.y > 0).to.equal(true);
        const sinkX = m.graph.nodes.find((n: any) => n.name === 'sink').x;
        expect(m.graph.nodes.every((n: any) => n.name === 'sink' || n.x < sinkX)).to.equal(true); // laid out left to right
        for (let i = 0; i < 30; i++) {
            await f.step(i);
            await time.advance(50);
        }
        live.flush();
        await until(() => p.updates.length === 1, 'the first update');
        const u = p.updates[0];
        const row = (name: string) => u.nodes[m.graph.nodes.findIndex((n: any) => n.name === name)];
        expect(row('fusion').slice(0, 2)).to.deep.equal([60, 60]);
        expect(row('sink')[0]).to.equal(60);
        expect(u.edges.reduce((a: number, b: number) => a + b, 0)).to.equal(30 + 30 + 60);
        const camera = u.newTracks.find((t: any) => t.source === 'camera');
        const s = p.samples(camera.id);
        expect(s.length).to.equal(30 * SAMPLE_SIZE);
        expect(s.slice(29 * SAMPLE_SIZE, 29 * SAMPLE_SIZE + 6)).to.deep.equal([5000 + 29 * 50, 0.29, 1, 0, 0.1, 0.2]);
        // the sink's output positions are what the model stored
        const sink = u.newTracks.find((t: any) => t.output);
        const out = p.samples(sink.id);
        expect(out.at(-SAMPLE_SIZE + 1)).to.be.closeTo(f.last!.x, 1e-5);
        // nothing new: the next update has no samples, and the page only gets what it acknowledged room for
        live.flush();
        await until(() => p.updates.length === 2, 'the second update');
        expect(p.updates[1].samples).to.deep.equal([]);
        expect(await p.request('select', { node: monitor.nodes.find((n) => n.name === 'fusion')!.uid })).to.deep.equal({ ok: true });
        live.flush();
        await until(() => p.updates.length === 3, 'the update with the frame');
        const frame = p.updates[2].frame;
        expect(frame.count).to.equal(60);
        expect(JSON.parse(frame.json).__type).to.equal('DataFrame');
        const replay = await p.request('replay', { from: 5000, to: 5500, points: 4 });
        expect(replay.ok).to.equal(true);
        expect(replay.fromTrajectoryService).to.equal(true);
        expect(replay.tracks.find((t: any) => t.id === sink.id).samples.filter((_: number, k: number) => k % SAMPLE_SIZE === 0)).to.deep.equal([5000, 5150, 5350, 5500]);
        await f.model.destroy();
    });

    it('a model destroyed while pages are connected: they get "ended" and can replay; the server serves on', async () => {
        const time = new VirtualTimeService();
        const f = await FusionModel.build(time);
        const live = await start({ updateHz: 0 });
        live.attach(f.model);
        const a = page(live.url);
        const b = page(live.url);
        await Promise.all([a.connected(), b.connected()]);
        for (let i = 0; i < 10; i++) {
            await f.step(i);
            await time.advance(100);
        }
        await f.model.destroy();
        await until(() => a.ended.length === 1 && b.ended.length === 1, 'the ended messages');
        expect(a.ended[0]).to.deep.equal({ end: 1000 });
        expect(a.updates.at(-1).state).to.equal('ended');
        expect(a.updates.at(-1).nodes.find((r: number[]) => r[0] === 20)).to.not.equal(undefined);
        expect(a.disconnected).to.equal(undefined);
        const replay = await a.request('replay', {});
        expect(replay.ok).to.equal(true);
        expect(replay.end).to.equal(1000);
        expect(replay.tracks.every((t: any) => t.samples.length > 0)).to.equal(true);
        const late = page(live.url);
        await until(() => late.models.length === 1, 'the late page');
        expect(late.models[0].state).to.equal('ended');
        live.flush();
        await until(() => late.updates.length === 1, "the late page's update");
        expect(late.updates[0].samples.length).to.equal(3);
        expect((await request(live.port, '/')).status).to.equal(200);
        // the destroyed model refuses frames as any destroyed model does; the server keeps no listener on it
        expect(await f.model.findNodeByName('camera')!.push(FusionModel.frame(1)).catch((e) => e)).to.be.instanceOf(DestroyedError);
        expect(f.model.nodes.every((n) => n.listenerCount('handled') === 0)).to.equal(true);
    });

    it('serves a floor image with its reference space; a floor image that cannot work is a LiveConfigError', async () => {
        const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-live-floor-'));
        try {
            const image = path.join(dir, 'plan.svg');
            fs.writeFileSync(image, '<svg xmlns="http://www.w3.org/2000/svg" width="100" height="50"><script>alert(1)</script></svg>');
            const space = new ReferenceSpace(undefined, 'plan').scale(10, -10, 1).translation(0, 50); // 10 px per metre, y down
            const live = await start({ floorPlan: { image, space } });
            const time = new VirtualTimeService();
            const f = await FusionModel.build(time);
            live.attach(f.model);
            const p = page(live.url);
            await until(() => p.models.length === 1, 'the model message');
            const floor = p.models[0].floor;
            expect(floor.image).to.equal('/floor-plan.svg');
            const back = DataSerializer.deserialize(floor.space) as ReferenceSpace;
            expect(back).to.be.instanceOf(ReferenceSpace);
            expect(back.transform(new Absolute2DPosition(2, 3)).toVector3().toArray()).to.deep.equal([20, 20, 0]);
            const served = await request(live.port, '/floor-plan.svg');
            expect([served.status, served.headers['content-type']]).to.deep.equal([200, 'image/svg+xml']);
            expect(served.headers['content-security-policy']).to.contain('sandbox'); // its script never runs in the page's origin
            await f.model.destroy();
            expect(() => new LiveServer({ floorPlan: { image } })).to.throw(LiveConfigError, 'needs its reference space');
            const txt = path.join(dir, 'plan.txt');
            fs.writeFileSync(txt, 'not an image');
            for (const [file, message] of [
                [txt, 'must be a .png, .jpg, .svg or .webp file'],
                [path.join(dir, 'missing.png'), 'cannot be read'],
            ]) {
                const s = new LiveServer({ port: 0, logger: quiet, floorPlan: { image: file, space } });
                expect(await s.start().then(() => 'started', (e) => `${e.name}: ${e.message}`)).to.contain('LiveConfigError').and.contain(message);
            }
        } finally {
            fs.rmSync(dir, { recursive: true, force: true });
        }
    });

    it('refuses pages beyond maxPages', async () => {
        const live = await start({ maxPages: 1 });
        await page(live.url).connected();
        const second = page(live.url);
        expect(await second.connected().then(() => 'connected', (e) => String(e.message))).to.not.equal('connected');
    });
});

import { expect } from 'chai';
import * as fs from 'fs';
import * as http from 'http';
import { AddressInfo } from 'net';
import * as os from 'os';
import * as path from 'path';
import { LiveConfigError } from '../src';
import { PageFiles } from '../src/PageFiles';

interface Answer {
    status: number;
    headers: http.IncomingHttpHeaders;
    body: Buffer;
}

/** The page files behind a real HTTP server on loopback (404 for what they do not serve). */
async function serve(files: PageFiles): Promise<{ ask: (method: string, route: string) => Promise<Answer>; close: () => Promise<void> }> {
    const server = http.createServer((req, res) => {
        if (!files.serve(req, res, new URL(req.url!, 'http://x').pathname)) {
            res.writeHead(404);
            res.end();
        }
    });
    await new Promise<void>((r) => server.listen(0, '127.0.0.1', () => r()));
    const port = (server.address() as AddressInfo).port;
    const ask = (method: string, route: string) =>
        new Promise<Answer>((resolve, reject) => {
            const req = http.request({ host: '127.0.0.1', port, path: route, method }, (res) => {
                const chunks: Buffer[] = [];
                res.on('data', (c: Buffer) => chunks.push(c));
                res.on('end', () => resolve({ status: res.statusCode!, headers: res.headers, body: Buffer.concat(chunks) }));
            });
            req.on('error', reject);
            req.end();
        });
    return { ask, close: () => new Promise<void>((r) => server.close(() => r())) };
}

describe('PageFiles (the live page, over a real HTTP server)', () => {
    let dir: string;
    beforeEach(() => (dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-live-files-'))));
    afterEach(() => fs.rmSync(dir, { recursive: true, force: true }));

    it("serves the page's own files from memory, GET and HEAD only, with the page's policy", async () => {
        const files = new PageFiles(undefined);
        const s = await serve(files);
        const index = await s.ask('GET', '/');
        expect(index.status).to.equal(200);
        expect(index.headers['content-type']).to.equal('text/html; charset=utf-8');
        expect(Number(index.headers['content-length'])).to.equal(index.body.length).and.to.equal(files.sizes()['/']);
        expect(index.headers['content-security-policy']).to.contain("script-src 'self'").and.contain("frame-ancestors 'none'");
        const head = await s.ask('HEAD', '/live.js');
        expect([head.status, head.headers['content-type'], head.body.length]).to.deep.equal([200, 'text/javascript; charset=utf-8', 0]);
        expect(Number(head.headers['content-length'])).to.equal(files.sizes()['/live.js']).and.to.be.greaterThan(0);
        const post = await s.ask('POST', '/live.css');
        expect([post.status, post.headers.allow, post.headers['content-type'], post.body.toString()]).to.deep.equal([
            405,
            'GET, HEAD',
            'text/plain; charset=utf-8',
            'only GET and HEAD',
        ]);
        // a route that is not the page's: the caller's 404
        expect((await s.ask('GET', '/../package.json')).status).to.equal(404);
        await s.close();
    });

    it('without the core bundle its route answers 503 with what to run; a bundle that is there is streamed', async () => {
        const missing = new PageFiles(path.join(dir, 'nope.js'));
        let s = await serve(missing);
        const a = await s.ask('GET', '/openhps-core.min.js');
        expect([a.status, a.headers['content-type']]).to.deep.equal([503, 'text/plain; charset=utf-8']);
        expect(a.body.toString()).to.equal(`the core's browser bundle ${path.join(dir, 'nope.js')} is missing: run \`npm run build:web\``);
        expect(new PageFiles(undefined).missing.get('/openhps-core.min.js')).to.equal(
            "the core's browser bundle @openhps/core/web is missing: run `npm run build:web`",
        );
        await s.close();

        const bundle = path.join(dir, 'core.js');
        fs.writeFileSync(bundle, 'var core = 1;\n');
        const present = new PageFiles(bundle);
        expect(present.missing.size).to.equal(0);
        expect(present.sizes()['/openhps-core.min.js']).to.equal(14);
        s = await serve(present);
        const got = await s.ask('GET', '/openhps-core.min.js');
        expect([got.status, got.headers['content-type'], got.headers['content-length'], got.body.toString()]).to.deep.equal([
            200,
            'text/javascript; charset=utf-8',
            '14',
            'var core = 1;\n',
        ]);
        const head = await s.ask('HEAD', '/openhps-core.min.js');
        expect([head.status, head.headers['content-length'], head.body.length]).to.deep.equal([200, '14', 0]);
        // removed after the start: not found, not a crash
        fs.rmSync(bundle);
        const gone = await s.ask('GET', '/openhps-core.min.js');
        expect([gone.status, gone.headers['content-type'], gone.body.toString()]).to.deep.equal([404, 'text/plain; charset=utf-8', 'not found']);
        await s.close();
    });

    it('a floor image: its type from the extension (any case), at most 20 MiB, an SVG sandboxed', async () => {
        const svg = path.join(dir, 'Plan.SVG');
        fs.writeFileSync(svg, '<svg xmlns="http://www.w3.org/2000/svg"/>');
        const files = new PageFiles(undefined, svg);
        expect(files.floorRoute).to.equal('/floor-plan.svg');
        const s = await serve(files);
        const got = await s.ask('GET', '/floor-plan.svg');
        expect([got.status, got.headers['content-type'], got.body.toString()]).to.deep.equal([200, 'image/svg+xml', '<svg xmlns="http://www.w3.org/2000/svg"/>']);
        expect(got.headers['content-security-policy']).to.equal("default-src 'none'; style-src 'unsafe-inline'; sandbox");
        await s.close();

        const exact = path.join(dir, 'exact.png');
        fs.writeFileSync(exact, Buffer.alloc(20 * 1024 * 1024));
        expect(new PageFiles(undefined, exact).floorRoute).to.equal('/floor-plan.png');
        const over = path.join(dir, 'over.webp');
        fs.writeFileSync(over, Buffer.alloc(20 * 1024 * 1024 + 1));
        expect(() => new PageFiles(undefined, over)).to.throw(LiveConfigError, `the floor image "${over}" has 20971521 bytes, more than 20971520`);
        expect(() => new PageFiles(undefined, path.join(dir, 'plan.gif'))).to.throw(
            LiveConfigError,
            `the floor image must be a .png, .jpg, .svg or .webp file, not "${path.join(dir, 'plan.gif')}"`,
        );
        expect(() => new PageFiles(undefined, path.join(dir, 'plan.html'))).to.throw(LiveConfigError, 'must be a .png, .jpg, .svg or .webp file');
        expect(() => new PageFiles(undefined, path.join(dir, 'absent.jpg'))).to.throw(LiveConfigError, `the floor image "${path.join(dir, 'absent.jpg')}" cannot be read: ENOENT`);
    });
});

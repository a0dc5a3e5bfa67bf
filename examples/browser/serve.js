#!/usr/bin/env node
// A static server for this example: the page, and the core's browser bundles (/openhps-core.min.js,
// the add-ons /openhps-core-rf.min.js, /openhps-core-worker.min.js and /openhps-core-fusion.min.js, their unminified and ESM variants).
//
//   npm run build:web && node examples/browser/serve.js [port]     then open http://127.0.0.1:8080/
'use strict';
const http = require('http');
const fs = require('fs');
const path = require('path');

const ROOT = __dirname;
const WEB = path.join(__dirname, '..', '..', 'packages', 'core', 'dist', 'web');
const TYPES = {
    '.html': 'text/html; charset=utf-8',
    '.js': 'text/javascript; charset=utf-8',
    '.map': 'application/json',
    '.png': 'image/png',
};

/** The file served for a URL path, or undefined. */
function fileFor(urlPath) {
    const name = decodeURIComponent(urlPath.split('?')[0]);
    if (name === '/' || name === '/index.html') return path.join(ROOT, 'index.html');
    if (name === '/app.js') return path.join(ROOT, 'app.js');
    const m = /^\/(openhps-core(?:-rf|-worker|-fusion)?(?:\.min|\.esm)?\.js(?:\.map)?)$/.exec(name);
    if (m) return path.join(WEB, m[1]);
    return undefined;
}

/** Create (not start) the server. */
function createServer() {
    return http.createServer((req, res) => {
        if ((req.url || '').startsWith('/favicon.ico')) {
            res.writeHead(204);
            res.end();
            return;
        }
        const file = fileFor(req.url || '/');
        if (!file || !fs.existsSync(file)) {
            res.writeHead(404, { 'content-type': 'text/plain' });
            res.end(file ? `missing ${path.relative(process.cwd(), file)} (run npm run build:web)` : 'not found');
            return;
        }
        res.writeHead(200, { 'content-type': TYPES[path.extname(file)] || 'application/octet-stream', 'cache-control': 'no-store' });
        fs.createReadStream(file).pipe(res);
    });
}

/** Start the server on 127.0.0.1; resolves to its base URL. */
function serve(port = 0) {
    const server = createServer();
    return new Promise((resolve, reject) => {
        server.once('error', reject);
        server.listen(port, '127.0.0.1', () => resolve({ server, url: `http://127.0.0.1:${server.address().port}/` }));
    });
}

module.exports = { createServer, serve, fileFor };

if (require.main === module) {
    serve(Number(process.argv[2] || 8080)).then(({ url }) => console.log(`OpenHPS browser example at ${url}`));
}

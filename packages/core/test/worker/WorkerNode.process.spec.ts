/**
 * WorkerNode in real Node processes on the built core (`dist`), as applications run it: with
 * source-mapped stack traces (`node --enable-source-maps`), and as a ts-node application whose
 * worker builder requires a `.ts` module. The built core is (re)built here when it is missing or
 * older than the sources (`tsc -b`, about 20 s).
 */
import { expect } from 'chai';
import { execFileSync, spawnSync } from 'child_process';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';

const CORE = path.resolve(__dirname, '..', '..');

function newest(dir: string): number {
    let t = 0;
    for (const entry of fs.readdirSync(dir, { withFileTypes: true })) {
        const p = path.join(dir, entry.name);
        t = Math.max(t, entry.isDirectory() ? newest(p) : fs.statSync(p).mtimeMs);
    }
    return t;
}

function ensureBuiltCore(): void {
    const index = path.join(CORE, 'dist', 'cjs', 'index.js');
    const built = fs.existsSync(index) ? newest(path.join(CORE, 'dist', 'cjs')) : 0;
    if (built >= newest(path.join(CORE, 'src'))) return;
    execFileSync(process.execPath, [require.resolve('typescript/bin/tsc'), '-b', 'tsconfig.build.json'], {
        cwd: CORE,
        stdio: ['ignore', 'ignore', 'pipe'],
        timeout: 300_000,
    });
}

const made: string[] = [];

/** A throw-away application directory whose node_modules has the core (and ts-node, typescript). */
function application(files: Record<string, string>): string {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-worker-app-'));
    made.push(dir);
    fs.mkdirSync(path.join(dir, 'node_modules', '@openhps'), { recursive: true });
    fs.symlinkSync(CORE, path.join(dir, 'node_modules', '@openhps', 'core'), 'dir');
    for (const dep of ['ts-node', 'typescript']) {
        fs.symlinkSync(path.dirname(require.resolve(`${dep}/package.json`)), path.join(dir, 'node_modules', dep), 'dir');
    }
    for (const [name, text] of Object.entries(files)) {
        fs.mkdirSync(path.dirname(path.join(dir, name)), { recursive: true });
        fs.writeFileSync(path.join(dir, name), text);
    }
    return dir;
}

/** Run node in the application directory with a clean environment (no test-run ts-node settings). */
function run(dir: string, args: string[]): { status: number | null; stdout: string; stderr: string } {
    const env: NodeJS.ProcessEnv = {};
    for (const [k, v] of Object.entries(process.env)) if (!/^(TS_NODE_|NODE_OPTIONS$|MOCHA)/.test(k)) env[k] = v;
    env.TS_NODE_TRANSPILE_ONLY = 'true';
    const r = spawnSync(process.execPath, args, { cwd: dir, env, encoding: 'utf8', timeout: 60_000 });
    return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

/** The application: a model with a WorkerNode whose builder requires ./mynode; prints what the sink got. */
const app = (directoryOption: string) => `
const { ModelBuilder, WorkerNode, DataFrame, DataObject, CallbackSinkNode } = require('@openhps/core');
(async () => {
    let got;
    const done = new Promise((resolve) => (got = resolve));
    const model = await ModelBuilder.create()
        .from()
        .via(new WorkerNode((builder) => {
            const { MarkNode } = require('./mynode');
            builder.via(new MarkNode());
        }, { poolSize: 1${directoryOption} }))
        .to(new CallbackSinkNode((frame) => got(frame.source.displayName)))
        .build();
    await model.push(new DataFrame(new DataObject('a')));
    console.log('RESULT ' + (await done));
    await model.destroy();
})().catch((e) => {
    console.error('FAILED ' + (e && e.message));
    process.exit(1);
});
`;

const MYNODE_JS = `
const { ProcessingNode } = require('@openhps/core');
class MarkNode extends ProcessingNode {
    process(frame) { frame.source.displayName = 'marked by mynode.js'; return frame; }
}
module.exports = { MarkNode };
`;

const MYNODE_TS = `
import { DataFrame, ProcessingNode } from '@openhps/core';
export class MarkNode extends ProcessingNode<DataFrame> {
    public process(frame: DataFrame): DataFrame {
        const label: string = 'marked by mynode.ts';
        frame.source!.displayName = label;
        return frame;
    }
}
`;

const TSCONFIG = JSON.stringify({
    compilerOptions: { module: 'commonjs', target: 'es2020', esModuleInterop: true, experimentalDecorators: true, strict: false },
});

describe('WorkerNode in a real process on the built core', function () {
    this.timeout(400_000);
    before(() => ensureBuiltCore());
    after(() => {
        for (const dir of made.splice(0)) fs.rmSync(dir, { recursive: true, force: true });
    });

    it('node --enable-source-maps: require("./mynode") in a builder resolves from the calling file', () => {
        const dir = application({ 'app.js': app(''), 'mynode.js': MYNODE_JS });
        const r = run(dir, ['--enable-source-maps', 'app.js']);
        expect(r.stderr + r.stdout).to.not.contain('Cannot find module');
        expect(r.stdout).to.contain('RESULT marked by mynode.js');
        expect(r.status).to.equal(0);
    });

    it('a ts-node application (-r ts-node/register) whose builder requires a .ts module, with and without directory', () => {
        const dir = application({ 'app.ts': app(''), 'mynode.ts': MYNODE_TS, 'tsconfig.json': TSCONFIG });
        const r = run(dir, ['-r', 'ts-node/register', 'app.ts']);
        expect(r.stderr + r.stdout).to.not.contain('Cannot find module');
        expect(r.stdout).to.contain('RESULT marked by mynode.ts');
        expect(r.status).to.equal(0);

        const withDirectory = application({
            'src/app.ts': app(', directory: __dirname + "/lib"'),
            'src/lib/mynode.ts': MYNODE_TS,
            'tsconfig.json': TSCONFIG,
        });
        const d = run(withDirectory, ['-r', 'ts-node/register', 'src/app.ts']);
        expect(d.stderr + d.stdout).to.not.contain('Cannot find module');
        expect(d.stdout).to.contain('RESULT marked by mynode.ts');
        expect(d.status).to.equal(0);
    });
});

describe("WorkerNode: the workers' command-line options", () => {
    const { workerExecArgv } = require('../../src/worker/environment') as typeof import('../../src/worker/environment');
    let saved: string[];
    beforeEach(() => (saved = process.execArgv));
    afterEach(() => (process.execArgv = saved));

    it("keeps the user's TypeScript preload when the bootstrap does not compile TypeScript, drops it when it does", () => {
        process.execArgv = ['-r', 'tsx/cjs', '--require=ts-node/register', '--max-old-space-size=256', '-r', './env.js'];
        expect(workerExecArgv(false, [], false)).to.deep.equal(process.execArgv);
        expect(workerExecArgv(false, ['--trace-warnings'], true)).to.deep.equal([
            '--max-old-space-size=256',
            '-r',
            './env.js',
            '--trace-warnings',
        ]);
        expect(workerExecArgv(true, [], true)).to.deep.equal(['--max-old-space-size=256', '-r', './env.js', '--conditions=openhps-src']);
    });
});

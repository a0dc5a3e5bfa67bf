import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import * as vm from 'vm';
import {
    callerFile,
    cpuCount,
    defaultTsCacheDir,
    loadWorkerThreads,
    rememberInvalidExecArgv,
    tsSetup,
    resolveWorkerFile,
    runnerPath,
    runsFromSources,
    workerExecArgv,
} from '../../src/worker/environment';

// What a WorkerNode reads from its environment on the main thread (environment.ts): the options
// its workers start with, where a graph file is, which file created it. No worker thread starts.

/** Run `fn` with `process.execArgv` set to `argv`. */
function withExecArgv<T>(argv: string[], fn: () => T): T {
    const saved = process.execArgv;
    process.execArgv = argv;
    try {
        return fn();
    } finally {
        process.execArgv = saved;
    }
}

describe('WorkerNode environment (environment.ts)', () => {
    let dir: string;

    before(() => {
        dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-env-'));
        for (const file of [
            'g.ts',
            'g.js',
            'only.cjs',
            'plain',
            'pkg/index.js',
            'tspkg/index.ts',
            'tspkg/index.js',
            'second/g.js',
            'second/x.js',
            'node_modules/openhps-env-fixture/index.js',
        ]) {
            fs.mkdirSync(path.dirname(path.join(dir, file)), { recursive: true });
            fs.writeFileSync(path.join(dir, file), '');
        }
    });

    after(() => fs.rmSync(dir, { recursive: true, force: true }));

    it('resolveWorkerFile: the file, then .ts, .js, .cjs, a folder index; from each base in turn; then as a module', () => {
        expect(resolveWorkerFile('g', [dir])).to.equal(path.join(dir, 'g.ts')); // .ts before .js
        expect(resolveWorkerFile('g.js', [dir])).to.equal(path.join(dir, 'g.js'));
        expect(resolveWorkerFile('plain', [dir])).to.equal(path.join(dir, 'plain')); // the file itself first
        expect(resolveWorkerFile('only', [dir])).to.equal(path.join(dir, 'only.cjs'));
        expect(resolveWorkerFile('pkg', [dir])).to.equal(path.join(dir, 'pkg', 'index.js')); // a folder is not a file
        expect(resolveWorkerFile('tspkg', [dir])).to.equal(path.join(dir, 'tspkg', 'index.ts'));
        expect(resolveWorkerFile(path.join(dir, 'g.js'), ['/nowhere'])).to.equal(path.join(dir, 'g.js')); // absolute
        expect(resolveWorkerFile(path.join(dir, 'g'), ['/nowhere'])).to.equal(path.join(dir, 'g.ts')); // absolute, with the variants
        expect(resolveWorkerFile(path.join(dir, 'only'), ['/nowhere'])).to.equal(path.join(dir, 'only.cjs'));
        // a module name is resolved from the bases (a package only they can reach)
        expect(resolveWorkerFile('openhps-env-fixture', [dir])).to.equal(path.join(dir, 'node_modules', 'openhps-env-fixture', 'index.js'));
        expect(resolveWorkerFile('openhps-env-fixture', [__dirname])).to.equal(undefined);
        expect(resolveWorkerFile('g', [path.join(dir, 'second'), dir])).to.equal(path.join(dir, 'second', 'g.js')); // first base wins
        expect(resolveWorkerFile('x', [dir, path.join(dir, 'second')])).to.equal(path.join(dir, 'second', 'x.js'));
        expect(resolveWorkerFile('chai', [__dirname])).to.equal(require.resolve('chai'));
        expect(resolveWorkerFile('missing', [dir])).to.equal(undefined);
        expect(resolveWorkerFile(path.join(dir, 'missing'), [dir])).to.equal(undefined);
    });

    it("workerExecArgv keeps the main thread's options but TypeScript preloads, adds the openhps-src condition and the extra options", () => {
        const argv = ['--require', 'ts-node/register', '-r', 'my-preload', '--import=tsx', '--loader=custom', '--max-old-space-size=100'];
        withExecArgv(argv, () => {
            expect(workerExecArgv(true, ['--extra'])).to.deep.equal([
                '-r',
                'my-preload',
                '--loader=custom',
                '--max-old-space-size=100',
                '--conditions=openhps-src',
                '--extra',
            ]);
            // when the bootstrap does not compile TypeScript, the user's TypeScript preloads are kept
            expect(workerExecArgv(false, [], false)).to.deep.equal(argv);
            expect(workerExecArgv(false)).to.deep.equal(['-r', 'my-preload', '--loader=custom', '--max-old-space-size=100']);
        });
        const hooks = [
            '--loader',
            'esbuild-register',
            '--experimental-loader=@swc/register',
            '--require=ts-node/register',
            '--import',
            'tsx',
        ];
        withExecArgv(hooks, () => expect(workerExecArgv(false)).to.deep.equal([]));
        withExecArgv(['--experimental-loader', 'x'], () => expect(workerExecArgv(false)).to.deep.equal(['--experimental-loader', 'x']));
        // a preload option at the end has no value
        withExecArgv(['--require'], () => expect(workerExecArgv(false)).to.deep.equal(['--require', '']));
        // the condition is added once
        withExecArgv(['--conditions=openhps-src'], () => expect(workerExecArgv(true)).to.deep.equal(['--conditions=openhps-src']));
        withExecArgv(['-C', 'openhps-src'], () => expect(workerExecArgv(true)).to.deep.equal(['-C', 'openhps-src']));
    });

    it('rememberInvalidExecArgv: the flags a worker refused are left out from then on', () => {
        // the flags are remembered for the process: new names in every run of this test
        const t = `--openhps-test-${process.hrtime.bigint()}`;
        const refused = { code: 'ERR_WORKER_INVALID_EXEC_ARGV', message: `Initiated Worker with invalid execArgv flags: ${t}-a, ${t}-b` };
        withExecArgv([`${t}-a`, '--keep', `${t}-b`], () => {
            expect(workerExecArgv(false)).to.deep.equal([`${t}-a`, '--keep', `${t}-b`]);
            expect(rememberInvalidExecArgv(refused)).to.equal(true);
            expect(workerExecArgv(false)).to.deep.equal(['--keep']);
        });
        expect(rememberInvalidExecArgv(refused)).to.equal(false); // nothing new: the worker cannot start
        expect(rememberInvalidExecArgv({ code: 'ERR_OTHER', message: refused.message.replace('-a', '-c') })).to.equal(false);
        expect(rememberInvalidExecArgv({ code: refused.code, message: 'no list here' })).to.equal(false);
        expect(rememberInvalidExecArgv({ code: refused.code })).to.equal(false);
        expect(rememberInvalidExecArgv(undefined)).to.equal(false);
        expect(rememberInvalidExecArgv({ code: refused.code, message: `invalid execArgv flags: ${t}-c,${t}-d` })).to.equal(true);
        withExecArgv([`${t}-c`, `${t}-d`, `${t}-e`], () => expect(workerExecArgv(false)).to.deep.equal([`${t}-e`]));
    });

    it('workerExecArgv takes only whole option names as preloads', () => {
        // "-r" and "--import=" inside a longer option are not the preload options
        withExecArgv(['--title-r', 'ts-node', '--no--import=tsx'], () =>
            expect(workerExecArgv(false)).to.deep.equal(['--title-r', 'ts-node', '--no--import=tsx']),
        );
    });

    it('rememberInvalidExecArgv reads the list with or without a space after "flags:", and around the commas', () => {
        const t = `--openhps-test-${process.hrtime.bigint()}`;
        expect(
            rememberInvalidExecArgv({ code: 'ERR_WORKER_INVALID_EXEC_ARGV', message: `invalid execArgv flags:${t}-a , ${t}-b` }),
        ).to.equal(true);
        withExecArgv([`${t}-a`, `${t}-b`, `${t}-c`], () => expect(workerExecArgv(false)).to.deep.equal([`${t}-c`]));
    });

    it('callerFile skips frames without an absolute file (Function code, relative names) and reads file:// URLs and Windows paths; the stack API is left as it was', () => {
        /** Call callerFile from a function compiled as if it were in the file `filename`. */
        const from = (filename: string): string | undefined =>
            vm.runInThisContext('(function (f) { return f(); })', { filename })(callerFile);
        expect(new Function('f', 'return f()')(callerFile)).to.equal(__filename); // no file name: skipped
        expect(from('relative/graph.js')).to.equal(__filename); // not absolute: skipped
        expect(from('/abs/graph.js')).to.equal('/abs/graph.js');
        expect(from('C:/graphs/graph.js')).to.equal('C:/graphs/graph.js');
        expect(from('D:\\graphs\\graph.js')).to.equal('D:\\graphs\\graph.js');
        if (process.platform !== 'win32') expect(from('file:///tmp/openhps-caller.js')).to.equal('/tmp/openhps-caller.js');
        const limit = Error.stackTraceLimit;
        const prepare = Error.prepareStackTrace; // source-map-support's, under ts-node
        Error.stackTraceLimit = 7;
        try {
            expect(callerFile()).to.equal(__filename);
            expect(Error.stackTraceLimit).to.equal(7);
            expect(Error.prepareStackTrace).to.equal(prepare);
            expect(new Error('after').stack)
                .to.be.a('string')
                .that.matches(/^Error: after\n/);
        } finally {
            Error.stackTraceLimit = limit;
        }
    });

    it("tsSetup with the main thread's ts-node: its tsconfig, a fingerprint key, and the cache folder (none for false)", () => {
        const main = (process as any)[Symbol.for('ts-node.register.instance')];
        expect(main, 'the specs run under ts-node').to.not.equal(undefined);
        const setup = tsSetup(__dirname, '/tmp/openhps-cache')!;
        expect(setup.tsNode).to.equal(require.resolve('ts-node'));
        expect(setup.project).to.equal(main.configFilePath);
        expect(setup.searchDir).to.equal(undefined);
        expect(setup.compilerOptions).to.equal(undefined);
        expect(setup.cacheDir).to.equal('/tmp/openhps-cache');
        expect(setup.key).to.match(/^[0-9a-f]{40}$/);
        expect(tsSetup(dir, false)!.cacheDir).to.equal(undefined);
        expect(tsSetup(dir, false)!.key).to.equal(setup.key); // the same compiler and options wherever the file is
    });

    it('the caller is the first file on the stack outside src/worker; the runner, cache folder and CPUs are where they should be', () => {
        expect(callerFile()).to.equal(__filename);
        expect(runsFromSources()).to.equal(true);
        expect(runnerPath()).to.equal(path.join(__dirname, '..', '..', 'src', 'worker', 'WorkerRunner.ts'));
        expect(defaultTsCacheDir()).to.equal(path.join(os.tmpdir(), 'openhps-worker-ts-cache'));
        const cpus = typeof os.availableParallelism === 'function' ? os.availableParallelism() : os.cpus().length;
        expect(cpuCount()).to.equal(cpus);
        expect(loadWorkerThreads()).to.equal(require('worker_threads'));
    });
});

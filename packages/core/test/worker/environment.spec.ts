import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import * as vm from 'vm';
import * as crypto from 'crypto';
import {
    callerFile,
    cpuCount,
    defaultTsCacheDir,
    loadWorkerThreads,
    mainRunsTsNode,
    prewarmTsCache,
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
        if (process.platform !== 'win32') {
            expect(from('file:///tmp/openhps-caller.js')).to.equal('/tmp/openhps-caller.js');
            expect(from('file://another-host/graph.js')).to.equal(__filename); // a URL fileURLToPath refuses: skipped
        }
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

    it('callerFile without V8 call sites reads the text of the stack, with the same rules', () => {
        const from = (filename: string): string | undefined =>
            vm.runInThisContext('(function (f) { return f(); })', { filename })(callerFile);
        const capture = Error.captureStackTrace;
        const limit = Error.stackTraceLimit;
        // an engine without the V8 stack API: captureStackTrace leaves a text, as `new Error().stack` is
        Error.captureStackTrace = (holder: { stack?: unknown }) => void (holder.stack = 'Error\n    at somewhere');
        Error.stackTraceLimit = 3; // fewer frames than the parser needs: it asks for 30, then restores the limit
        try {
            expect(callerFile()).to.equal(__filename);
            expect(new Function('f', 'return f()')(callerFile)).to.equal(__filename);
            expect(from('relative/graph.js')).to.equal(__filename);
            expect(from('/abs/graph.js')).to.equal('/abs/graph.js');
            expect(from('C:/graphs/graph.js')).to.equal('C:/graphs/graph.js');
            expect(from('D:\\graphs\\graph.js')).to.equal('D:\\graphs\\graph.js');
            if (process.platform !== 'win32') {
                expect(from('file:///tmp/openhps-caller.js')).to.equal('/tmp/openhps-caller.js');
            }
            expect(Error.stackTraceLimit).to.equal(3);
        } finally {
            Error.captureStackTrace = capture;
            Error.stackTraceLimit = limit;
        }
    });

    it('mainRunsTsNode: whether the main thread has a ts-node instance', () => {
        const INSTANCE = Symbol.for('ts-node.register.instance');
        const saved = (process as any)[INSTANCE];
        try {
            expect(mainRunsTsNode()).to.equal(true); // the specs run under ts-node
            (process as any)[INSTANCE] = undefined;
            expect(mainRunsTsNode()).to.equal(false);
        } finally {
            (process as any)[INSTANCE] = saved;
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
        const tsNodeVersion = fs.readFileSync(path.join(path.dirname(require.resolve('ts-node')), '..', 'package.json'), 'utf8');
        const parts = ['main', main.ts.version, tsNodeVersion, JSON.stringify(main.config.options)];
        expect(setup.key).to.equal(
            crypto
                .createHash('sha1')
                .update(parts.map((p) => `${p}\0`).join(''))
                .digest('hex'),
        );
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
    describe('prewarmTsCache: the core sources compiled into the cache folder by the main thread', () => {
        const INSTANCE = Symbol.for('ts-node.register.instance');
        const src = path.join(__dirname, '..', '..', 'src');
        let cache: string;
        let compiled: string[];

        /** Every .ts file under packages/core/src, as the cache should hold them. */
        function sources(dir = src): string[] {
            return fs
                .readdirSync(dir, { withFileTypes: true })
                .flatMap((e) => (e.isDirectory() ? sources(path.join(dir, e.name)) : [path.join(dir, e.name)]));
        }
        /** The name the workers' bootstrap looks for: sha1(key \0 filename \0 code).js. */
        function cached(key: string, file: string): string {
            const code = fs.readFileSync(file, 'utf8');
            return path.join(cache, `${crypto.createHash('sha1').update(`${key}\0${file}\0${code}`).digest('hex')}.js`);
        }
        /** Run prewarmTsCache with a fake ts-node service of the main thread (restored after). */
        function prewarm(
            key: string,
            service: object | null = { options: { transpileOnly: true }, compile },
            cacheDir: string | null = cache,
        ): void {
            const saved = (process as any)[INSTANCE];
            (process as any)[INSTANCE] = service;
            try {
                prewarmTsCache({ tsNode: 'ts-node', key, cacheDir: cacheDir ?? undefined });
            } finally {
                (process as any)[INSTANCE] = saved;
            }
        }
        function compile(code: string, file: string): string {
            compiled.push(file);
            return `// ${path.basename(file)}: ${typeof code}, ${code.length} characters`; // the text, not a Buffer
        }

        beforeEach(() => {
            cache = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-prewarm-')), 'cache');
            compiled = [];
        });
        afterEach(() => fs.rmSync(path.dirname(cache), { recursive: true, force: true }));

        it('compiles every source once, under the name the bootstrap reads, with no temporary file left', () => {
            const files = sources();
            expect(files.length).to.be.greaterThan(200);
            prewarm('key-1');
            expect(compiled.slice().sort()).to.deep.equal(files.slice().sort());
            const expected = files.map((f) => path.basename(cached('key-1', f))).sort();
            expect(fs.readdirSync(cache).sort()).to.deep.equal(expected);
            const one = path.join(src, 'worker', 'environment.ts');
            expect(fs.readFileSync(cached('key-1', one), 'utf8')).to.equal(
                `// environment.ts: string, ${fs.readFileSync(one, 'utf8').length} characters`,
            );
        });

        it('runs once per folder and key; a new key compiles again, but not the files already there', () => {
            prewarm('key-2');
            const count = compiled.length;
            fs.rmSync(cache, { recursive: true });
            prewarm('key-2'); // the same folder and key: done already, even though the folder is gone
            expect(compiled.length).to.equal(count);
            expect(fs.existsSync(cache)).to.equal(false);
            const kept = path.join(src, 'index.ts');
            fs.mkdirSync(cache);
            fs.writeFileSync(cached('key-3', kept), 'kept');
            compiled = [];
            prewarm('key-3');
            expect(compiled.length).to.equal(count - 1);
            expect(compiled).to.not.include(kept);
            expect(fs.readFileSync(cached('key-3', kept), 'utf8')).to.equal('kept');
        });

        it('does nothing without a transpile-only ts-node in the main thread, or without a cache folder', () => {
            prewarm('key-4', null); // no ts-node instance
            prewarm('key-4', { options: { transpileOnly: false }, compile });
            prewarm('key-4', { options: {}, compile });
            prewarm('key-4', { options: { transpileOnly: true }, compile }, null); // no cache folder
            expect(compiled).to.deep.equal([]);
            expect(fs.existsSync(cache)).to.equal(false);
        });

        it('a file that does not compile ends the prewarming quietly: the files compiled before it stay, the workers compile the rest', () => {
            let left = 3;
            const failing = (code: string, file: string) => {
                if (left-- === 0) throw new Error(`cannot compile ${file}`);
                return compile(code, file);
            };
            expect(() => prewarm('key-5', { options: { transpileOnly: true }, compile: failing })).to.not.throw();
            expect(compiled.length).to.equal(3);
            expect(fs.readdirSync(cache).sort()).to.deep.equal(compiled.map((f) => path.basename(cached('key-5', f))).sort());
        });
    });
    describe('tsSetup when the main thread does not run ts-node: the tsconfig found from the folder', () => {
        const INSTANCE = Symbol.for('ts-node.register.instance');
        let root: string;
        const tsNode = require.resolve('ts-node');
        const text = (file: string) => fs.readFileSync(file, 'utf8');
        /** The key the workers' cache uses: sha1 of the parts, each followed by \0. */
        const key = (...parts: string[]) => {
            const h = crypto.createHash('sha1');
            for (const p of parts) h.update(p).update('\0');
            return h.digest('hex');
        };
        const versions = () => [
            text(require.resolve('typescript/package.json', { paths: [path.dirname(tsNode)] })),
            text(path.join(path.dirname(tsNode), '..', 'package.json')),
        ];
        function withoutTsNode<T>(fn: () => T): T {
            const saved = (process as any)[INSTANCE];
            (process as any)[INSTANCE] = undefined;
            try {
                return fn();
            } finally {
                (process as any)[INSTANCE] = saved;
            }
        }
        beforeEach(() => (root = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-tssetup-'))));
        afterEach(() => fs.rmSync(root, { recursive: true, force: true }));

        it('the nearest tsconfig above the folder and the relative configs it extends (with or without .json) make the key', () => {
            const graphs = path.join(root, 'app', 'graphs');
            fs.mkdirSync(graphs, { recursive: true });
            const config = path.join(root, 'app', 'tsconfig.json');
            const base = path.join(root, 'base.json');
            const common = path.join(root, 'common.json');
            fs.writeFileSync(config, '{ "extends": "../base", "compilerOptions": { "strict": true } }');
            fs.writeFileSync(base, '{"extends" : "./common.json"}');
            fs.writeFileSync(common, '{ "extends": "@tsconfig/node20/tsconfig.json" }');
            const setup = withoutTsNode(() => tsSetup(graphs, '/tmp/openhps-cache'))!;
            const fingerprint = [config, text(config), base, text(base), common, text(common)].join('\0');
            expect(setup).to.deep.equal({
                tsNode,
                searchDir: graphs,
                compilerOptions: undefined,
                key: key('search', ...versions(), fingerprint, 'null'),
                cacheDir: '/tmp/openhps-cache',
            });
            // a change in an extended config changes the key; none for false
            fs.writeFileSync(common, '{ "compilerOptions": { "strict": false } }');
            const changed = withoutTsNode(() => tsSetup(graphs, false))!;
            expect(changed.cacheDir).to.equal(undefined);
            expect(changed.key).to.not.equal(setup.key);
            // the main thread's ts-node makes its own key
            expect(tsSetup(graphs, false)!.key).to.not.equal(changed.key);
        });

        it('a chain of extended configs is read at most 8 deep', () => {
            for (let i = 0; i < 10; i++)
                fs.writeFileSync(path.join(root, i === 0 ? 'tsconfig.json' : `c${i}.json`), `{"extends":"./c${i + 1}"}`);
            const first = withoutTsNode(() => tsSetup(root, false))!.key;
            fs.writeFileSync(path.join(root, 'c8.json'), '{}'); // the 9th: not read
            expect(withoutTsNode(() => tsSetup(root, false))!.key).to.equal(first);
            fs.writeFileSync(path.join(root, 'c7.json'), '{}'); // the 8th
            expect(withoutTsNode(() => tsSetup(root, false))!.key).to.not.equal(first);
        });

        it('an extended config that is not there counts as empty', () => {
            const config = path.join(root, 'tsconfig.json');
            fs.writeFileSync(config, '{ "extends": "./missing" }');
            const fingerprint = [config, text(config), path.join(root, 'missing.json'), ''].join('\0');
            expect(withoutTsNode(() => tsSetup(root, false))!.key).to.equal(key('search', ...versions(), fingerprint, 'null'));
        });

        it('without a tsconfig: CommonJS with decorator metadata, as the core needs, in the key too', () => {
            expect(
                fs.existsSync(path.join(os.tmpdir(), 'tsconfig.json')) || fs.existsSync('/tsconfig.json'),
                'no tsconfig above the temporary folder',
            ).to.equal(false);
            const setup = withoutTsNode(() => tsSetup(root, false))!;
            const options = {
                module: 'commonjs',
                moduleResolution: 'node',
                target: 'es2020',
                experimentalDecorators: true,
                emitDecoratorMetadata: true,
                useDefineForClassFields: false,
                esModuleInterop: true,
            };
            expect(setup).to.deep.equal({
                tsNode,
                searchDir: root,
                compilerOptions: options,
                key: key('search', ...versions(), '', JSON.stringify(options)),
                cacheDir: undefined,
            });
        });
    });
});

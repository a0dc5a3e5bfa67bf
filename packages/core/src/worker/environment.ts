/**
 * What a WorkerNode needs from its environment: worker threads, where the caller's file is,
 * how to start workers from sources (ts-node, the `openhps-src` export condition) or from the
 * built `dist`. Node's modules are required lazily, so importing the core in a browser bundle
 * does not pull them in.
 * @internal
 * @module
 */
import type * as WorkerThreads from 'worker_threads';
import type { TsSetup } from './protocol';

/** `require`, when there is one (not in browsers). */
const nodeRequire: NodeRequire | undefined = typeof require === 'function' ? require : undefined;

/** Load a Node built-in module. @internal */
export function builtin<T>(name: string): T {
    return nodeRequire!(name) as T;
}

/** Node's `worker_threads`, or undefined where there are no worker threads. @internal */
export function loadWorkerThreads(): typeof WorkerThreads | undefined {
    if (typeof process === 'undefined' || !process.versions || !process.versions.node || !nodeRequire) return undefined;
    try {
        const threads = nodeRequire('worker_threads') as typeof WorkerThreads;
        return typeof threads.Worker === 'function' ? threads : undefined;
    } catch {
        return undefined;
    }
}

/** Whether this module runs from the TypeScript sources (tests, development) rather than from `dist`. @internal */
export function runsFromSources(): boolean {
    return __filename.endsWith('.ts');
}

/** The absolute path of the worker-side runner module next to this file. @internal */
export function runnerPath(): string {
    const path = builtin<typeof import('path')>('path');
    return path.join(__dirname, `WorkerRunner${path.extname(__filename)}`);
}

/**
 * The file that called `new WorkerNode(...)`: the first stack frame outside this folder.
 * Used to resolve a relative graph file and as the base of `require` in a builder function.
 *
 * The frames are read as V8 call sites, whose file names are the files Node actually loaded
 * (what `require` resolves against), not the text of `error.stack`: with source-mapped stack
 * traces (`node --enable-source-maps`, ts-node's source-map-support) that text names the
 * original `.ts` sources, so the core's own frames in `dist` would read as `src/...` files
 * outside this folder and be taken for the caller.
 * @internal
 */
export function callerFile(): string | undefined {
    const path = builtin<typeof import('path')>('path');
    const here = __dirname + path.sep;
    for (const file of stackFiles()) {
        if (file.startsWith(here)) continue;
        return file;
    }
    return undefined;
}

/** The absolute file names of the current stack's frames, innermost first. */
function stackFiles(): string[] {
    const original = Error.prepareStackTrace;
    const limit = Error.stackTraceLimit;
    let sites: unknown;
    try {
        Error.stackTraceLimit = 30;
        Error.prepareStackTrace = (_error, callSites) => callSites;
        const holder: { stack?: unknown } = {};
        Error.captureStackTrace(holder, stackFiles);
        sites = holder.stack;
    } finally {
        Error.prepareStackTrace = original;
        Error.stackTraceLimit = limit;
    }
    const files: string[] = [];
    if (Array.isArray(sites)) {
        for (const site of sites as NodeJS.CallSite[]) {
            const name = typeof site?.getFileName === 'function' ? site.getFileName() : undefined;
            const file = name ? absoluteFile(name) : undefined;
            if (file) files.push(file);
        }
        return files;
    }
    // no call sites (an engine without the V8 stack API): parse the text
    const limit2 = Error.stackTraceLimit;
    Error.stackTraceLimit = 30;
    const stack = new Error().stack ?? '';
    Error.stackTraceLimit = limit2;
    for (const line of stack.split('\n').slice(1)) {
        // the location starts a frame's text, after "at ", "(" or "@": not inside a relative name
        const m = /(?:^|[\s(@])((?:file:\/\/)?(?:\/|[A-Za-z]:[\\/])[^():]*?):\d+:\d+\)?\s*$/.exec(line);
        const file = m ? absoluteFile(m[1]) : undefined;
        if (file) files.push(file);
    }
    return files;
}

/** An absolute path for a stack frame's file name (a `file://` URL too), or undefined for `node:` and eval frames. */
function absoluteFile(name: string): string | undefined {
    let file = name;
    if (file.startsWith('file://')) {
        try {
            file = builtin<typeof import('url')>('url').fileURLToPath(file);
        } catch {
            return undefined;
        }
    }
    return /^(?:\/|[A-Za-z]:[\\/])/.test(file) ? file : undefined;
}

/** Whether the main thread runs ts-node (`-r ts-node/register`, the `ts-node` command). @internal */
export function mainRunsTsNode(): boolean {
    return typeof process !== 'undefined' && (process as any)[TS_NODE_INSTANCE] !== undefined;
}

/**
 * Resolve a worker graph file: an absolute path; else relative to `directory` (default the
 * caller's directory), then to the current working directory; with or without its `.ts`/`.js`
 * extension; finally as a module name (`@scope/package/graph`).
 * @internal
 */
export function resolveWorkerFile(file: string, bases: string[]): string | undefined {
    const path = builtin<typeof import('path')>('path');
    const fs = builtin<typeof import('fs')>('fs');
    const isFile = (p: string) => {
        try {
            return fs.statSync(p).isFile();
        } catch {
            return false;
        }
    };
    const variants = (p: string) => [p, `${p}.ts`, `${p}.js`, `${p}.cjs`, path.join(p, 'index.ts'), path.join(p, 'index.js')];
    const roots = path.isAbsolute(file) ? [file] : bases.map((b) => path.resolve(b, file));
    for (const root of roots) for (const candidate of variants(root)) if (isFile(candidate)) return candidate;
    try {
        return nodeRequire!.resolve(file, { paths: bases });
    } catch {
        return undefined;
    }
}

const TS_NODE_INSTANCE = Symbol.for('ts-node.register.instance');

interface TsNodeService {
    ts: { version: string };
    config: { options: unknown };
    options: { transpileOnly?: boolean };
    configFilePath?: string;
    compile(code: string, fileName: string): string;
}

function sha1(...parts: string[]): string {
    const crypto = builtin<typeof import('crypto')>('crypto');
    const h = crypto.createHash('sha1');
    for (const p of parts) h.update(p).update('\0');
    return h.digest('hex');
}

function readOr(file: string, fallback = ''): string {
    try {
        return builtin<typeof import('fs')>('fs').readFileSync(file, 'utf8');
    } catch {
        return fallback;
    }
}

/** The texts of the tsconfig that ts-node would find from `dir`, and of the configs it extends ('' for none). */
function tsconfigFingerprint(dir: string): string {
    const path = builtin<typeof import('path')>('path');
    const fs = builtin<typeof import('fs')>('fs');
    let current = dir;
    let found: string | undefined;
    for (;;) {
        const candidate = path.join(current, 'tsconfig.json');
        if (fs.existsSync(candidate)) {
            found = candidate;
            break;
        }
        const parent = path.dirname(current);
        if (parent === current) break;
        current = parent;
    }
    const texts: string[] = [];
    for (let i = 0; found && i < 8; i++) {
        const text = readOr(found);
        texts.push(found, text);
        const ext = /"extends"\s*:\s*"([^"]+)"/.exec(text)?.[1];
        if (!ext || !ext.startsWith('.')) break;
        const next = path.resolve(path.dirname(found), ext);
        found = next.endsWith('.json') ? next : `${next}.json`;
    }
    return texts.join('\0');
}

/** The default directory of compiled TypeScript files for workers. @internal */
export function defaultTsCacheDir(): string {
    const path = builtin<typeof import('path')>('path');
    const os = builtin<typeof import('os')>('os');
    return path.join(os.tmpdir(), 'openhps-worker-ts-cache');
}

/**
 * How a worker compiles TypeScript: with the main thread's ts-node configuration when the main
 * thread runs ts-node, else with the tsconfig found from `searchDir`. Undefined when ts-node
 * cannot be found (the caller reports it).
 * @internal
 */
export function tsSetup(searchDir: string, cacheDir: string | false): TsSetup | undefined {
    const path = builtin<typeof import('path')>('path');
    const main = (process as any)[TS_NODE_INSTANCE] as TsNodeService | undefined;
    let tsNode: string | undefined;
    for (const paths of [[__dirname], [searchDir], [process.cwd()]]) {
        try {
            tsNode = nodeRequire!.resolve('ts-node', { paths });
            break;
        } catch {
            /* try the next place */
        }
    }
    if (!tsNode) return undefined;
    const tsNodeVersion = readOr(path.join(path.dirname(tsNode), '..', 'package.json'));
    if (main) {
        return {
            tsNode,
            project: main.configFilePath,
            key: sha1('main', main.ts.version, tsNodeVersion, JSON.stringify(main.config.options)),
            cacheDir: cacheDir || undefined,
        };
    }
    let tsVersion = '';
    try {
        tsVersion = readOr(nodeRequire!.resolve('typescript/package.json', { paths: [path.dirname(tsNode), searchDir] }));
    } catch {
        /* ts-node reports a missing compiler itself */
    }
    const fingerprint = tsconfigFingerprint(searchDir);
    // without a tsconfig, ts-node's defaults (module NodeNext) do not compile CommonJS graph files
    const compilerOptions = fingerprint ? undefined : NO_TSCONFIG_OPTIONS;
    return {
        tsNode,
        searchDir,
        compilerOptions,
        key: sha1('search', tsVersion, tsNodeVersion, fingerprint, JSON.stringify(compilerOptions ?? null)),
        cacheDir: cacheDir || undefined,
    };
}

/** Compiler options for worker files that no tsconfig covers: CommonJS, decorators with metadata (as the core needs). */
const NO_TSCONFIG_OPTIONS = {
    module: 'commonjs',
    moduleResolution: 'node',
    target: 'es2020',
    experimentalDecorators: true,
    emitDecoratorMetadata: true,
    useDefineForClassFields: false,
    esModuleInterop: true,
};

const prewarmed = new Set<string>();

/**
 * Fill the compiled-file cache with the core's sources, compiled by the main thread's ts-node
 * (which has TypeScript loaded already), so that workers find every core file compiled and
 * start in a fraction of a second. Does nothing unless the main thread runs transpile-only
 * ts-node. Runs once per process and cache.
 * @internal
 */
export function prewarmTsCache(setup: TsSetup): void {
    const main = (process as any)[TS_NODE_INSTANCE] as TsNodeService | undefined;
    if (!main || !main.options.transpileOnly || !setup.cacheDir || !runsFromSources()) return;
    const marker = `${setup.cacheDir}\0${setup.key}`;
    if (prewarmed.has(marker)) return;
    prewarmed.add(marker);
    const path = builtin<typeof import('path')>('path');
    const fs = builtin<typeof import('fs')>('fs');
    const files: string[] = [];
    const walk = (dir: string) => {
        for (const entry of fs.readdirSync(dir, { withFileTypes: true })) {
            const p = path.join(dir, entry.name);
            if (entry.isDirectory()) walk(p);
            else if (entry.name.endsWith('.ts') && !entry.name.endsWith('.d.ts')) files.push(p);
        }
    };
    try {
        walk(path.join(__dirname, '..'));
        fs.mkdirSync(setup.cacheDir, { recursive: true });
        for (const file of files) {
            const code = fs.readFileSync(file, 'utf8');
            const target = path.join(setup.cacheDir, `${sha1Raw(setup.key, file, code)}.js`);
            if (fs.existsSync(target)) continue;
            const out = main.compile(code, file);
            const tmp = `${target}.${process.pid}.main.tmp`;
            fs.writeFileSync(tmp, out);
            fs.renameSync(tmp, target);
        }
    } catch {
        /* the cache is an optimisation: workers compile what is missing */
    }
}

/** The cache key the bootstrap computes: sha1(key \0 filename \0 code). */
function sha1Raw(key: string, filename: string, code: string): string {
    const crypto = builtin<typeof import('crypto')>('crypto');
    return crypto.createHash('sha1').update(key).update('\0').update(filename).update('\0').update(code).digest('hex');
}

let invalidFlags: Set<string> | undefined;

/**
 * The command-line options of a worker: the main thread's, without options worker threads
 * refuse, plus the `openhps-src` export condition when running from sources, plus `extra`.
 * Preloaded TypeScript hooks (ts-node, tsx, ...) are left out only when the bootstrap compiles
 * TypeScript itself (`bootstrapCompilesTs`); otherwise the user's preload is kept, so a worker
 * can load the same `.ts` modules as the main thread.
 * @internal
 */
export function workerExecArgv(fromSources: boolean, extra: string[] = [], bootstrapCompilesTs = true): string[] {
    const out: string[] = [];
    const argv = process.execArgv;
    const preload = /^(-r|--require|--loader|--experimental-loader|--import)$/;
    const tsHook = /ts-node|tsx|esbuild-register|@swc\/register/;
    for (let i = 0; i < argv.length; i++) {
        const a = argv[i];
        if (preload.test(a)) {
            const value = argv[++i] ?? '';
            if (!bootstrapCompilesTs || !tsHook.test(value)) out.push(a, value);
            continue;
        }
        if (bootstrapCompilesTs && /^(--require|--loader|--experimental-loader|--import)=/.test(a) && tsHook.test(a)) continue;
        if (invalidFlags?.has(a)) continue;
        out.push(a);
    }
    if (fromSources && !out.some((a) => a.includes('openhps-src'))) out.push('--conditions=openhps-src');
    return out.concat(extra);
}

/** Remember options a worker refused (ERR_WORKER_INVALID_EXEC_ARGV), so the next try leaves them out. @internal */
export function rememberInvalidExecArgv(error: unknown): boolean {
    const e = error as { code?: string; message?: string };
    if (e?.code !== 'ERR_WORKER_INVALID_EXEC_ARGV') return false;
    const list = /flags:\s*(.*)$/.exec(e.message ?? '')?.[1];
    if (!list) return false;
    invalidFlags ??= new Set();
    const before = invalidFlags.size;
    for (const flag of list.split(/,\s*/)) if (flag) invalidFlags.add(flag.trim());
    return invalidFlags.size > before;
}

/** The number of logical CPUs. @internal */
export function cpuCount(): number {
    const os = builtin<typeof import('os')>('os');
    return typeof os.availableParallelism === 'function' ? os.availableParallelism() : os.cpus().length;
}

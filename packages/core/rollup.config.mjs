// Browser bundles of @openhps/core, and the Node ESM wrapper.
//
//   npm run build:web -w @openhps/core     (tsc -b first: the RF add-on check and the ESM wrapper read dist/)
//
// Outputs
//   dist/web/openhps-core.js        UMD, global `OpenHPS`, with source map (entry src/web/core.ts:
//                                   the package index without the RF positioning algorithms)
//   dist/web/openhps-core.min.js    UMD, minified (the size budget of test/packaging applies)
//   dist/web/openhps-core.esm.js    ES module for browsers (`<script type="module">`), minified
//   dist/web/openhps-core-rf.js     the add-on with the RF positioning algorithms and their linear
//   dist/web/openhps-core-rf.min.js algebra (entry src/web/rf.ts): UMD that adds its classes to the
//   dist/web/openhps-core-rf.esm.js `OpenHPS` global and takes everything else from the core bundle
//                                   (ESM: imports ./openhps-core.esm.js)
//   dist/web/openhps-core-fusion.*  the add-on with the state estimator (entry src/web/fusion.ts)
//   dist/esm/index.mjs              Node ESM: a thin wrapper over dist/cjs, so the CJS and ESM
//                                   entry points share one registry, unit table and clock
//   dist/web/stats.json, stats-rf.json  the bytes each module contributes to the minified bundles
//
// The sources are compiled by TypeScript itself (@rollup/plugin-typescript), so decorator
// metadata (emitDecoratorMetadata) is emitted as in the CJS build. Dependencies (three, uuid,
// reflect-metadata) are bundled. Node-only parts are kept out: `WorkerNode` is replaced by a
// stub whose constructor throws WorkerNotSupportedError, and the build fails if anything else
// imports a Node built-in (worker_threads, fs, path, ...) or microtime.
import { createRequire, builtinModules } from 'node:module';
import { fileURLToPath } from 'node:url';
import { dirname, join, relative, sep } from 'node:path';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import typescript from '@rollup/plugin-typescript';
import resolve from '@rollup/plugin-node-resolve';
import commonjs from '@rollup/plugin-commonjs';
import terser from '@rollup/plugin-terser';

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(import.meta.url);
const pkg = require('./package.json');
const banner = `/*! @openhps/core ${pkg.version} | ${pkg.license} | https://openhps.org */`;

/** The browser replacement of src/worker/WorkerNode.ts. */
const WORKER_NODE_STUB = `
import { Node } from '../graph/Node';
import { WorkerNotSupportedError } from './WorkerNotSupportedError';
export const WORKER_NOT_SUPPORTED = 'WorkerNode is not supported here: in browsers it runs on Web Workers with the worker add-on (load openhps-core-worker.min.js after openhps-core.min.js)';
/** Browser build without the worker add-on: the constructor throws. */
export class WorkerNode extends Node {
    constructor() {
        super({});
        throw new WorkerNotSupportedError(WORKER_NOT_SUPPORTED);
    }
    static isSupported() {
        return false;
    }
}
`;

/**
 * The browser replacement of `reflect-metadata`: the part of the Metadata API that decorators and
 * core use (TypeScript's `__metadata` helper and `Reflect.getMetadata('design:type', ...)`), in
 * under 1 KB instead of 12 KB. A page that loaded the full `reflect-metadata` first keeps it.
 */
const REFLECT_LITE = `
const R = Reflect;
if (typeof R.getMetadata !== 'function') {
    const store = new WeakMap();
    const table = (t, p, create) => {
        let byProp = store.get(t);
        if (!byProp) { if (!create) return undefined; store.set(t, (byProp = new Map())); }
        let byKey = byProp.get(p);
        if (!byKey) { if (!create) return undefined; byProp.set(p, (byKey = new Map())); }
        return byKey;
    };
    const chain = (t) => { const out = []; for (let o = t; o; o = Object.getPrototypeOf(o)) out.push(o); return out; };
    const find = (k, t, p) => chain(t).map((o) => table(o, p)).find((m) => m && m.has(k));
    const define = (k, v, t, p) => void table(t, p, true).set(k, v);
    Object.assign(R, {
        metadata: (k, v) => (t, p) => define(k, v, t, p),
        defineMetadata: define,
        hasOwnMetadata: (k, t, p) => !!table(t, p)?.has(k),
        hasMetadata: (k, t, p) => !!find(k, t, p),
        getOwnMetadata: (k, t, p) => table(t, p)?.get(k),
        getMetadata: (k, t, p) => find(k, t, p)?.get(k),
        getOwnMetadataKeys: (t, p) => [...(table(t, p)?.keys() ?? [])],
        getMetadataKeys: (t, p) => [...new Set(chain(t).flatMap((o) => [...(table(o, p)?.keys() ?? [])]))],
        deleteMetadata: (k, t, p) => !!table(t, p)?.delete(k),
    });
}
`;

const NODE_ONLY = new Set([...builtinModules, ...builtinModules.map((m) => `node:${m}`), 'microtime']);

/** Replace Node-only modules of core for the browser, and refuse any Node built-in. */
function browserOnly() {
    const STUB = '\0openhps:WorkerNode.browser.js';
    const REFLECT = '\0openhps:reflect-metadata.browser.js';
    const workerNode = join(here, 'src', 'worker', 'WorkerNode');
    return {
        name: 'openhps-browser-only',
        resolveId(source, importer) {
            if (NODE_ONLY.has(source)) {
                this.error(
                    `${source} is Node-only and must not be in the browser bundle (imported by ${importer && relative(here, importer)})`,
                );
            }
            if (source === 'reflect-metadata') return REFLECT;
            if (importer && !importer.startsWith('\0') && join(dirname(importer), source).replace(/\.ts$/, '') === workerNode) return STUB;
            return null;
        },
        load(id) {
            if (id === REFLECT) return { code: REFLECT_LITE, moduleSideEffects: true };
            if (id !== STUB) return null;
            const src = (p) => JSON.stringify(join(here, 'src', p));
            return WORKER_NODE_STUB.replace("'../graph/Node'", src('graph/Node.ts')).replace(
                "'./WorkerNotSupportedError'",
                src('worker/WorkerNotSupportedError.ts'),
            );
        },
    };
}

/** Write dist/web/<name>: minified and gzip bytes per package / core folder. */
function sizeReport(name = 'stats.json') {
    return {
        name: 'openhps-size-report',
        generateBundle(_options, bundle) {
            for (const chunk of Object.values(bundle)) {
                if (chunk.type !== 'chunk') continue;
                const groups = {};
                for (const [id, m] of Object.entries(chunk.modules)) {
                    const key = groupOf(id);
                    groups[key] = (groups[key] ?? 0) + m.renderedLength;
                }
                const total = Buffer.byteLength(chunk.code);
                const stats = {
                    file: chunk.fileName,
                    bytes: total,
                    gzip: gzipSync(chunk.code, { level: 9 }).length,
                    note: 'renderedLength per module group, after tree-shaking; minification applies to the whole file, so groups are shares of the unminified output',
                    groups: Object.fromEntries(Object.entries(groups).sort((a, b) => b[1] - a[1])),
                };
                mkdirSync(join(here, 'dist', 'web'), { recursive: true });
                writeFileSync(join(here, 'dist', 'web', name), JSON.stringify(stats, null, 2) + '\n');
            }
        },
    };
}

function groupOf(id) {
    const clean = id.replace(/^\0/, '').split('?')[0];
    const nm = clean.lastIndexOf(`node_modules${sep}`);
    if (nm >= 0) {
        const parts = clean.slice(nm + 13).split(sep);
        return parts[0].startsWith('@') ? `${parts[0]}/${parts[1]}` : parts[0];
    }
    const rel = relative(join(here, 'src'), clean);
    if (rel.startsWith('..')) return clean.includes('commonjs') ? '(rollup helpers)' : rel;
    const parts = rel.split(sep);
    return `core/${parts.length > 1 ? parts[0] : rel}`;
}

const CORE_ID = '@openhps/core';

/**
 * An add-on bundle (the RF algorithms, the Web Worker support): a module that the core bundle
 * has (per its source map) is taken from the core bundle — the external `@openhps/core`, the
 * `OpenHPS` global in UMD — so classes, the serialiser's registry and the unit table are the core
 * bundle's; every other module is bundled. The build fails if the add-on imports a name that the
 * core bundle does not export, or any package but tslib.
 */
function addOn(label) {
    let inCore;
    let coreNames;
    // a module's key is its path relative to this package (`src/graph/Node.ts`), whatever the
    // checkout's path is (it may contain a `src/` of its own, as in ~/src/openhps)
    const srcKey = (file) => relative(here, file).split(sep).join('/');
    const candidates = (file) => [file, `${file}.ts`, join(file, 'index.ts')].map(srcKey);
    return {
        name: `openhps-add-on`,
        buildStart() {
            const map = JSON.parse(readFileSync(join(here, 'dist', 'web', 'openhps-core.js.map'), 'utf8'));
            // source paths are relative to where TypeScript's output was (`../../../src/graph/Node.ts`,
            // not relative to dist/web): their path in the package is what follows the leading `../`s
            inCore = new Set(
                map.sources.filter((s) => !s.includes('node_modules')).map((s) => s.replace(/\\/g, '/').replace(/^(\.\.\/)+/, '')),
            );
            coreNames = new Set(Object.keys(require('./dist/cjs/web/core.js')));
        },
        resolveId(source, importer) {
            if (!importer || importer.startsWith('\0')) return null;
            if (source === 'tslib') return null;
            if (!source.startsWith('.')) this.error(`the ${label} must not bundle "${source}" (imported by ${relative(here, importer)})`);
            const file = join(dirname(importer), source);
            return candidates(file).some((f) => inCore.has(f)) ? { id: CORE_ID, external: true } : null;
        },
        generateBundle(_options, bundle) {
            for (const chunk of Object.values(bundle)) {
                if (chunk.type !== 'chunk') continue;
                const missing = (chunk.importedBindings[CORE_ID] ?? []).filter((n) => !coreNames.has(n));
                if (missing.length) this.error(`the ${label} imports ${missing.join(', ')}, which the core bundle does not export`);
            }
        },
    };
}

const plugins = (extra = []) => [
    ...extra,
    browserOnly(),
    resolve({ browser: true, preferBuiltins: false, extensions: ['.ts', '.mjs', '.js', '.json'] }),
    commonjs(),
    typescript({
        tsconfig: join(here, 'tsconfig.build.json'),
        // ES modules for rollup; declarations come from `tsc -b` (dist/types).
        compilerOptions: {
            module: 'esnext',
            moduleResolution: 'bundler',
            target: 'ES2020',
            declaration: false,
            declarationMap: false,
            composite: false,
            incremental: false,
            sourceMap: true,
            importHelpers: true,
            outDir: 'dist/web',
            rootDir: 'src',
            declarationDir: undefined,
            types: ['node'],
            // Type checking is `tsc -b`'s job; here TypeScript only emits (with decorator metadata).
            noCheck: true,
        },
        include: [join(here, 'src/**/*.ts')],
        exclude: [join(here, 'test/**')],
        noEmitOnError: false,
        outputToFilesystem: false,
    }),
];

const minify = () =>
    terser({
        ecma: 2020,
        // Class names that code reads: error names (`new.target.name`), `findService('TimeService')`
        // (a service's default name is its class name), position kinds in fingerprint keys.
        keep_classnames: /(Error|Service|Position)$/,
        format: { comments: /^!/ },
        compress: { passes: 3 },
    });

const onwarn = (warning, warn) => {
    // Dependencies' UMD wrappers use `this` at module level.
    if (warning.code === 'THIS_IS_UNDEFINED') return;
    if (warning.code === 'CIRCULAR_DEPENDENCY') return;
    warn(warning);
};

/**
 * Runs first in every UMD bundle: records the bundle's URL (`document.currentScript.src`), so
 * that a WorkerNode in the page can load the same bundles into its Web Workers.
 */
const RECORD_SCRIPT = `(function () {
    try {
        var d = typeof document !== 'undefined' ? document : undefined;
        var src = d && d.currentScript && d.currentScript.src;
        if (!src) return;
        var g = typeof globalThis !== 'undefined' ? globalThis : self;
        var key = Symbol.for('@openhps/core/bundles');
        var list = g[key] || (g[key] = []);
        if (list.indexOf(src) < 0) list.push(src);
    } catch (e) {
        /* not loaded by a <script> tag */
    }
})();`;

/** An add-on bundle `openhps-core-<name>` (entry src/web/<name>.ts): UMD, minified UMD and ESM. */
function addOnBuild(name, title) {
    const addOnBanner = `/*! @openhps/core ${pkg.version} ${title} (load after openhps-core) | ${pkg.license} | https://openhps.org */`;
    const umd = { format: 'umd', name: 'OpenHPS', extend: true, globals: { [CORE_ID]: 'OpenHPS' }, exports: 'named', sourcemap: true };
    const file = (suffix) => join(here, `dist/web/openhps-core-${name}${suffix}`);
    return {
        input: join(here, 'src', 'web', `${name}.ts`),
        onwarn,
        external: [CORE_ID],
        plugins: plugins([addOn(title)]),
        output: [
            { ...umd, file: file('.js'), banner: addOnBanner, intro: RECORD_SCRIPT },
            {
                ...umd,
                file: file('.min.js'),
                banner: addOnBanner,
                intro: RECORD_SCRIPT,
                plugins: [minify(), sizeReport(`stats-${name}.json`)],
            },
            {
                file: file('.esm.js'),
                format: 'es',
                banner: addOnBanner,
                sourcemap: true,
                paths: { [CORE_ID]: './openhps-core.esm.js' },
                plugins: [minify()],
            },
        ],
    };
}

export default () => {
    // dist/esm/index.mjs: the Node ESM entry, a thin wrapper over dist/cjs (shared with the other packages).
    require('../../scripts/esm-wrappers.js').writeEsmWrappers([here]);
    const coreUmd = { format: 'umd', name: 'OpenHPS', banner, intro: RECORD_SCRIPT, sourcemap: true, exports: 'named' };
    return [
        {
            input: join(here, 'src', 'web', 'core.ts'),
            onwarn,
            treeshake: { moduleSideEffects: (id) => !/node_modules[\\/]three[\\/]/.test(id) },
            plugins: plugins(),
            output: [
                { ...coreUmd, file: join(here, 'dist/web/openhps-core.js') },
                { ...coreUmd, file: join(here, 'dist/web/openhps-core.min.js'), plugins: [minify(), sizeReport()] },
                { file: join(here, 'dist/web/openhps-core.esm.js'), format: 'es', banner, sourcemap: true, plugins: [minify()] },
            ],
        },
        addOnBuild('rf', 'RF positioning add-on'),
        addOnBuild('worker', 'Web Worker add-on'),
        addOnBuild('fusion', 'state estimation add-on'),
        addOnBuild('upstream', 'upstream 1.x add-on'),
    ];
};

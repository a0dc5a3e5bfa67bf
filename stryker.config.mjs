// Mutation testing with StrykerJS: `npm run mutate` (packages/core), `npm run mutate -- csv`,
// `npm run mutate -- all`; see scripts/mutate.js and the README's contributing section.
// One configuration for every package: scripts/mutate.js sets STRYKER_PACKAGE, a package name or
// "core:worker" (the main-thread side of packages/core/src/worker, see `parts` below).
import { existsSync } from 'node:fs';
import { resolve } from 'node:path';

const target = process.env.STRYKER_PACKAGE || 'core';
const pkg = target.split(':')[0];
if (!existsSync(`packages/${pkg}/src`)) throw new Error(`stryker.config.mjs: no package "packages/${pkg}"`);

// Code that runs only inside worker threads or browsers. Stryker switches mutants and counts
// coverage through a global of the test runner's own thread, so it can neither activate a
// mutant there nor see which test reached it: those mutants could only ever be reported as
// "no coverage". The worker and browser tests (packages/core/test/worker, test/browser) cover them.
const outOfReach = {
    core: [
        'worker/WorkerRunner.ts',
        'worker/WorkerRunnerCore.ts',
        'worker/WorkerInletNode.ts',
        'worker/WorkerOutletNode.ts',
        'worker/WorkerTimeService.ts',
        'worker/WorkerDataServiceDriver.ts',
        'worker/ServiceProxy.ts',
        'worker/proxyDataService.ts',
        'worker/bootstrap.ts',
        'worker/web/**',
    ],
};

// The worker specs start worker threads that load the whole core (about 1 s each, two thirds of the
// core suite's time) and reach most of its main-thread code, so with them every mutant in a data
// class or the model would cost half a minute. packages/core is therefore two runs: "core" (all
// but src/worker, without test/worker) and "core:worker" (src/worker against test/worker).
const parts = {
    core: { exclude: ['!packages/core/src/worker/**'], ignore: ['packages/core/test/worker/**'] },
    'core:worker': { sources: 'packages/core/src/worker/**/*.ts', spec: ['packages/core/test/worker/*.spec.ts'] },
    // remote: two broker specs are left out of Stryker runs (the regular suite runs them).
    // remote.spec.ts runs its remote model in a child process (test/peer.ts, where no mutant is
    // active) that compiles the sources at every start (about 50 s); its local side is covered by
    // the in-process specs (nodes.spec.ts joins both models in one process over a real broker and
    // socket.io). fault.spec.ts streams 10 000 frames through three brokers it starts and restarts
    // (30 s in the regular run), for every mutant of RemoteEndpoint and MQTTClient it reaches.
    remote: { ignore: ['packages/remote/test/remote.spec.ts', 'packages/remote/test/fault.spec.ts'] },
};
const scope = parts[target] ?? {};
const report = `reports/stryker/${target.replace(':', '-')}`;

/** @type {import('@stryker-mutator/api/core').PartialStrykerOptions} */
export default {
    packageManager: 'npm',
    testRunner: 'mocha',
    checkers: ['typescript'],
    tsconfigFile: `scripts/stryker/tsconfig.${pkg}.json`,
    typescriptChecker: { prioritizePerformanceOverAccuracy: true },
    mutate: [
        scope.sources ?? `packages/${pkg}/src/**/*.ts`,
        `!packages/${pkg}/src/**/index.ts`,
        `!packages/${pkg}/src/**/*.d.ts`,
        ...(outOfReach[pkg] ?? []).map((f) => `!packages/${pkg}/src/${f}`),
        ...(scope.exclude ?? []),
    ],
    mochaOptions: {
        // .mocharc.js decides the spec files from the command line, which is Stryker's here
        // (STRYKER_SPEC narrows the specs while iterating on one file: `--spec <glob>` of scripts/mutate.js)
        spec: process.env.STRYKER_SPEC ? process.env.STRYKER_SPEC.split(',') : (scope.spec ?? [`packages/${pkg}/test/**/*.spec.ts`]),
        // specs that compile the package with tsc and test the built dist: in the sandbox the
        // sources are instrumented (they do not build), and a dist never carries the active mutant
        ignore: ['packages/core/test/worker/WorkerNode.process.spec.ts', ...(scope.ignore ?? [])],
        // tests left out of the initial run (mocha's grep takes "/re/" as a RegExp; the regular suite runs them):
        // - the listing specs that run a real tsc on a package's sources ("compile(s) with a real tsc",
        //   packages/csv/test/demo.spec.ts, packages/opencv/test/listings): the sandbox's sources are
        //   instrumented and do not type-check, so they fail;
        // - CSV's 200 MB line (packages/csv/test/untrusted.spec.ts): the instrumented parser counts
        //   coverage at every character and does not finish in the test's 60 s;
        // - SQLite's unwritable file (packages/storage/test/sqlite-errors.spec.ts): its fixture runs as
        //   an unprivileged user, who cannot read the sandbox (a 0700 temporary directory); the driver
        //   runs in that child, where no mutant is active anyway;
        // - remote's heap bound over 10 000 findAll calls (packages/remote/test/trust.spec.ts): 80 s
        //   of broker traffic for every mutant it reaches (most of RemoteEndpoint and MQTTClient),
        //   and the instrumented code's coverage counters are part of the heap it measures;
        // - cluster's 10 000 frames through 3 replica processes (packages/cluster/test/cluster.spec.ts):
        //   the replicas are child processes (no mutant is active there) loading the instrumented
        //   sandbox, and the test passed its own 180 s limit in Stryker's initial run;
        // - cluster's broker restart (packages/cluster/test/cluster.spec.ts, "a broker that goes away"):
        //   it SIGKILLs and starts the runner's RabbitMQ node again in every mutant run it reaches (15 s),
        //   and waits up to 60 s for a reconnection a mutant breaks; broker.spec.ts cuts the
        //   connection through a loopback proxy instead
        grep: '/^(?!.*(compiles? with a real tsc|a 200 MB line|a file and folder the process may not write|grow the heap by less than|10 000 frames, 200 objects, 3 replica processes|a broker that goes away: the replica keeps))/',
        // .mocharc.js's hooks with SWC as ts-node's transpiler (TypeScript's when SWC does not load):
        // a test runner restarts after every timed-out mutant and compiles the sandbox again,
        // about 3 s with SWC against 10 s
        // (by its absolute path: examples/ is not copied into the sandbox, and the hook only registers the transpiler)
        // a limit for tests without one of their own (1.5 times their initial time plus 2 s), so that a
        // mutant that makes a test hang is killed by mocha instead of restarting the test runner
        // (scripts/stryker/test-timeout.ts);
        // cluster: its private RabbitMQ node starts while the test runner initialises (scripts/stryker/cluster-services.ts);
        // remote: its MQTT broker likewise (scripts/stryker/remote-services.ts)
        require: [
            resolve('examples/ts-node-swc.js'),
            'reflect-metadata',
            'test/setup.ts',
            'test/services/index.ts',
            'scripts/stryker/test-timeout.ts',
            ...(pkg === 'cluster' ? ['scripts/stryker/cluster-services.ts'] : []),
            ...(pkg === 'remote' ? ['scripts/stryker/remote-services.ts'] : []),
        ],
    },
    // mocha runs inside Stryker's test runner process, so .mocharc.js's `node-option` does not
    // apply: give the runner the export condition that loads sources (packages/*/src) and the
    // hook that keeps `@openhps/*` inside the sandbox.
    testRunnerNodeArgs: ['--conditions=openhps-src', '--require', './scripts/stryker/sandbox-resolve.js'],
    coverageAnalysis: 'perTest',
    // mutants in code that runs when a module loads (unit tables, registries) would need the
    // whole suite per mutant; they are reported as ignored
    ignoreStatic: true,
    // the machine has 2 cores shared with other engineers
    concurrency: 2,
    timeoutMS: 10000,
    // the first run of the whole suite, with coverage, on a busy machine
    dryRunTimeoutMinutes: 30,
    incremental: true,
    // a run narrowed to some specs keeps its own incremental file, so it never looks like a test removal to the full run
    incrementalFile: `${report}/${process.env.STRYKER_SPEC ? 'incremental-narrow' : 'incremental'}.json`,
    reporters: ['html', 'json', 'clear-text', 'progress-append-only'],
    htmlReporter: { fileName: `${report}/index.html` },
    jsonReporter: { fileName: `${report}/mutation.json` },
    clearTextReporter: { reportTests: false, reportMutants: false, logTests: false },
    thresholds: { high: 90, low: 85, break: null },
    tempDirName: '.stryker-tmp',
    ignorePatterns: ['reports', 'docs', 'benchmarks', 'examples', '**/dist', '.stryker-tmp'],
    disableTypeChecks: false,
};

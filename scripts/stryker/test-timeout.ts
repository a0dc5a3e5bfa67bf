// Stryker only (stryker.config.mjs): in the mutant runs, a time limit for every test that sets
// none of its own, from its time in Stryker's initial run.
//
// Stryker's mocha runner creates mocha with `timeout: 0` (no limit; .mocharc.js's 20 s does not
// apply). A mutant that makes a test wait forever (a driver awaiting a response that its mutated
// decoder never delivers, a stream that never ends) then runs into Stryker's own limit (3 s plus
// 1.5 times the tests' time with `--timeoutMS 3000`): "timed out", and the test runner process is
// killed and a new one started, 15 to 40 s on the shared machine. Most of the time of the Sphero
// protocol run went into those restarts. With this limit mocha fails such a test itself, just
// before Stryker's limit: the mutant is killed by that test, as the regular run (20 s per test)
// would kill it, and the runner lives on.
//
// The initial run (the first mocha run of the first test runner; no durations file in the
// sandbox yet) has no limits and writes every test's time to the sandbox. A mutant run then gives
// a test 1.5 times that plus 2 s, which is below Stryker's limit for any set of tests that
// includes it. A test that sets its own limit (`this.timeout(...)` in its suite or in itself)
// keeps it, except in the packages of `capOwnLimits`: there a test's own limit is lowered to the
// same 1.5 times plus 2 s.
//
// cluster: its broker specs set limits of 60 and 120 s and wait up to 40 s for frames to be stored;
// a mutant that stops the processing made them wait into Stryker's limit, and every such runner was
// replaced and started its RabbitMQ node again (20 to 35 s): 4 of the first 5 covered mutants of
// ClusterSourceNode timed out, and the whole run was estimated at three hours.
import * as fs from 'fs';
import * as path from 'path';

const FILE = path.join(process.cwd(), '.stryker-test-durations.json');
let initialRun = !fs.existsSync(FILE);
const durations: Record<string, number> = initialRun ? {} : JSON.parse(fs.readFileSync(FILE, 'utf8'));
const capOwnLimits = ['cluster'].includes((process.env.STRYKER_PACKAGE ?? '').split(':')[0]);
const capped = new WeakSet<Mocha.Runnable>();

const runs = new WeakMap<Mocha.Runnable, number>();

/**
 * From now on, every limit `test` gets (its own `this.timeout(ms)` included) is at most `cap` ms.
 * A test failed by that limit still runs on (it waited up to 40 s), and Stryker runs the same test
 * objects again for the next mutant: when the old run's promise settled during a later run, mocha
 * reported "done() called multiple times" there, a failure that mutant did not cause. The test's
 * promise is therefore passed on only while its own run is the test's latest and has not timed out.
 */
function capLimits(test: Mocha.Runnable, cap: number): void {
    if (capped.has(test)) return;
    capped.add(test);
    const fn = test.fn;
    if (fn && !test.async) {
        test.fn = function (this: Mocha.Context) {
            const run = (runs.get(test) ?? 0) + 1;
            runs.set(test, run);
            const result = (fn as () => unknown).call(this) as PromiseLike<unknown> | undefined;
            if (!result || typeof result.then !== 'function') return result;
            const stale = () => runs.get(test) !== run || test.timedOut;
            const never = new Promise<never>(() => undefined);
            return Promise.resolve(result).then(
                (v) => (stale() ? never : v),
                (e) => (stale() ? never : Promise.reject(e)),
            );
        } as Mocha.Func;
    }
    const set = test.timeout.bind(test) as (ms?: number | string) => unknown;
    test.timeout = ((ms?: number | string) => {
        if (typeof ms === 'number' && (ms === 0 || ms > cap)) return set(cap);
        return ms === undefined ? set() : set(ms);
    }) as typeof test.timeout;
}

export const mochaHooks = {
    beforeEach(this: Mocha.Context): void {
        const test = this.currentTest;
        if (initialRun || !test) return;
        const ms = durations[test.fullTitle()];
        if (ms === undefined) return;
        const cap = Math.ceil(1.5 * ms + 2000);
        if (capOwnLimits) {
            capLimits(test, cap);
            test.timeout(test.timeout());
        } else if (test.timeout() === 0) test.timeout(cap);
    },
    afterEach(this: Mocha.Context): void {
        const test = this.currentTest;
        if (initialRun && test?.duration !== undefined) durations[test.fullTitle()] = test.duration;
    },
    afterAll(): void {
        if (!initialRun) return;
        fs.writeFileSync(FILE, JSON.stringify(durations));
        initialRun = false;
    },
};

// Stryker only (stryker.config.mjs): a time limit for every test that sets none of its own.
//
// Stryker's mocha runner creates mocha with `timeout: 0` (no limit; .mocharc.js's 20 s does not
// apply). A mutant that makes a test wait forever (a driver awaiting a response that its mutated
// decoder never delivers, a stream that never ends) then runs into Stryker's own limit (3 s plus
// 1.5 times the tests' time with `--timeoutMS 3000`): "timed out", and the test runner process is
// killed and a new one started, 15 to 40 s on the shared machine. Most of the time of the Sphero
// protocol run went into those restarts. With this limit mocha fails such a test itself, before
// Stryker's limit: the mutant is killed by that test, as the regular run (20 s) would kill it,
// and the runner lives on. A test that sets its own limit (`this.timeout(...)` in its suite or
// in itself) keeps it. A test that needs more than this without saying so fails the initial run.
const LIMIT_MS = Number(process.env.STRYKER_TEST_TIMEOUT_MS ?? 2500);

export const mochaHooks = {
    beforeEach(this: Mocha.Context): void {
        const test = this.currentTest;
        if (test && test.timeout() === 0) test.timeout(LIMIT_MS);
    },
};

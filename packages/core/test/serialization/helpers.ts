const COUNTER = Symbol.for('@openhps/core/test/serialization.freshName');

/**
 * A `__type` name that is not registered yet, for a class declared inside a test. The registry is
 * process-wide (kept on globalThis), so under a fixed name a test run again in the same process
 * (Stryker's test runner runs the loaded specs again for every mutant, as `mocha --watch` does)
 * would leave that name with the class of its first run, and read documents as that class.
 */
export function freshName(base: string): string {
    const g = globalThis as any;
    g[COUNTER] = (g[COUNTER] ?? 0) + 1;
    return `${base}#${g[COUNTER]}`;
}

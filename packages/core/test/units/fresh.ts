/**
 * Unit names for tests that create and register units: the unit table is process-wide and keeps
 * what a test registers, so a test that runs again in the same process (watch mode, mutation
 * testing) would find its units registered and no longer exercise the registration or the lazy
 * prefix lookup. Each call gives a name that was not used before in this process.
 */
let count = 0;

export function fresh(label: string): string {
    count += 1;
    return `test ${label} ${count}`;
}

/** A short symbol (up to three characters, so that it takes prefix symbols) not used before in this process. */
export function freshSymbol(): string {
    count += 1;
    return `q${count.toString(36)}`;
}

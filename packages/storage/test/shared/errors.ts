import { expect } from 'chai';
import { StorageError } from '../../src';

/**
 * Asserts that `e` is a StorageError with the given code (the message is shown when the code
 * differs) and returns it typed, for further checks.
 *
 * @example
 *     const e = expectStorageError(await d.open().catch((x) => x), 'SCHEMA');
 *     expect(e.table).to.equal('s.t');
 */
export function expectStorageError(e: unknown, code: string): StorageError {
    expect(e).to.be.instanceOf(StorageError);
    const s = e as StorageError;
    expect(s.code, s.message).to.equal(code);
    return s;
}

/** Expects `p` to reject with a StorageError of this code, and returns it. */
export async function storageError(p: Promise<unknown>, code: string): Promise<StorageError> {
    const e = await p.then(
        () => undefined,
        (x) => x,
    );
    return expectStorageError(e, code);
}

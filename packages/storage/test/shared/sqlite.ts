import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { SQLiteDataServiceDriver, StorageError } from '../../src';

type SQLiteOptions = Partial<ConstructorParameters<typeof SQLiteDataServiceDriver>[1]>;

/**
 * SQLite drivers on files of a temporary folder made before the suite's tests and removed after
 * them (made again on every run, so the specs pass when mocha runs them twice in one process, as
 * Stryker does). Call it inside a `describe`: it registers the hooks; every driver is closed after
 * each test.
 *
 * @example
 * ```ts
 * const sqlite = sqliteFiles('openhps-sqlite-x-');
 * it('...', async () => { const d = sqlite.driver(DataObject); ... });
 * ```
 */
export function sqliteFiles(prefix: string) {
    let dir = '';
    let n = 0;
    const drivers: SQLiteDataServiceDriver<any, any>[] = [];
    before(() => {
        dir = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
    });
    afterEach(async () => {
        for (const d of drivers.splice(0)) await d.close();
    });
    after(() => fs.rmSync(dir, { recursive: true, force: true }));
    const file = () => path.join(dir, `db-${++n}.db`);
    return {
        /** A new file name in the folder. */
        file,
        /** A driver of `type` on a new file (closed after the test). */
        driver<K, T>(type: new (...args: any[]) => T, options: SQLiteOptions = {}): SQLiteDataServiceDriver<K, T> {
            const d = new SQLiteDataServiceDriver<K, T>(type, { file: file(), ...options });
            drivers.push(d);
            return d;
        },
    };
}

/** Expect `p` to reject with a StorageError of this code, and return it. */
export async function storageError(p: Promise<unknown>, code: string): Promise<StorageError> {
    const e = await p.then(
        () => undefined,
        (x) => x,
    );
    expect(e).to.be.instanceOf(StorageError);
    expect((e as StorageError).code, (e as StorageError).message).to.equal(code);
    return e as StorageError;
}

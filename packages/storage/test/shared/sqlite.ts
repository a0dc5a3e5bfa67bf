import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { SQLiteDataServiceDriver } from '../../src';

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
    const file = (name = 'db') => path.join(dir, `${name}-${++n}.db`);
    const track = <D extends SQLiteDataServiceDriver<any, any>>(d: D): D => {
        drivers.push(d);
        return d;
    };
    return {
        /** The folder (made in the `before` hook). */
        get dir(): string {
            return dir;
        },
        /** A new file name in the folder. */
        file,
        /** Closes `d` after the test, and returns it. */
        track,
        /** A driver of `type` on a new file (closed after the test). */
        driver<K, T>(type: new (...args: any[]) => T, options: SQLiteOptions = {}): SQLiteDataServiceDriver<K, T> {
            return track(new SQLiteDataServiceDriver<K, T>(type, { file: file(), ...options }));
        },
    };
}

/** Expect `p` to reject with a StorageError of this code, and return it (shared with the PostgreSQL specs). */
export { storageError } from './errors';

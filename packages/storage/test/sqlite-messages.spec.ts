import { expect } from 'chai';
import Database from 'better-sqlite3';
import { DataObject } from '@openhps/core';
import { SQLiteDataServiceDriver, StorageError } from '../src';
import { sqliteFiles, storageError } from './shared/sqlite';

describe('SQLiteDataServiceDriver: what its errors say (code, message, table, uid)', () => {
    const sqlite = sqliteFiles('openhps-sqlite-messages-');
    const file = sqlite.file;
    const driver = (options: Partial<ConstructorParameters<typeof SQLiteDataServiceDriver>[1]> = {}) =>
        sqlite.driver<any, DataObject>(DataObject, options);

    it('without a file the constructor throws CONNECTION', () => {
        for (const options of [{ file: '' }, {}, undefined]) {
            expect(() => new SQLiteDataServiceDriver(DataObject, options as any))
                .to.throw(StorageError, 'SQLiteDataServiceDriver needs a file (or ":memory:")')
                .with.property('code', 'CONNECTION');
        }
    });

    it('an unknown synchronous mode is SCHEMA naming it, and a database given in the options is left open', async () => {
        const own = new Database(file());
        try {
            const d = driver({ file: own.name, database: own, synchronous: 'FAST' as any });
            const e = await storageError(d.open(), 'SCHEMA');
            expect(e.message).to.equal('Invalid synchronous mode "FAST"');
            expect(own.open).to.equal(true);
        } finally {
            own.close();
        }
    });

    it('a table without a uid or a doc column is SCHEMA naming the table', async () => {
        for (const columns of ['a TEXT', 'uid TEXT', 'doc TEXT']) {
            const f = file();
            const db = new Database(f);
            db.exec(`CREATE TABLE data_object (${columns})`);
            db.close();
            const e = await storageError(driver({ file: f }).open(), 'SCHEMA');
            expect(e.message, columns).to.equal('Table data_object exists without uid and doc columns');
            expect(e.table).to.equal('data_object');
        }
    });

    it('read-only on a file without the table: SCHEMA naming the table and the file', async () => {
        const f = file();
        new Database(f).close();
        const e = await storageError(driver({ file: f, readonly: true }).open(), 'SCHEMA');
        expect(e.message).to.equal(`Table data_object does not exist in ${f}`);
        expect(e.table).to.equal('data_object');
    });

    it('an index on a path that is not stored: SCHEMA naming the path and the class', async () => {
        const e = await storageError(driver({ indexes: ['relativeObjectUIDs'] }).open(), 'SCHEMA');
        expect(e.message).to.equal('Cannot index "relativeObjectUIDs": it is not a stored member of DataObject');
        expect(e.table).to.equal('data_object');
    });

    it('after close: CLOSED naming the driver class and the table', async () => {
        const d = driver();
        await d.open();
        await d.close();
        const e = await storageError(d.findAll(), 'CLOSED');
        expect(e.message).to.equal('The SQLiteDataServiceDriver for data_object was closed');
        expect(e.table).to.equal('data_object');
    });

    it('a finite number as uid is stored as its decimal text; NaN or an object is INVALID_UID naming its type', async () => {
        const d = driver();
        await d.insert(5, new DataObject('five'));
        expect(d.database!.prepare('SELECT uid FROM data_object').all()).to.deep.equal([{ uid: '5' }]);
        expect((await d.findByUID('5'))!.uid).to.equal('five');
        expect((await d.findByUID(5))!.uid).to.equal('five');
        for (const [uid, type] of [
            [NaN, 'number'],
            [Infinity, 'number'],
            [{}, 'object'],
        ] as const) {
            const e = await storageError(d.insert(uid, new DataObject('x')), 'INVALID_UID');
            expect(e.message).to.equal(`A uid must be a string or a finite number, got ${type}`);
            expect(e.table).to.equal('data_object');
        }
        expect(await d.count()).to.equal(1);
    });

    it('a stored document that is not an object: MALFORMED_DOCUMENT saying what it is', async () => {
        const d = driver({ indexes: [] }); // no expression index to refuse a document that is not JSON
        await d.insert('b', new DataObject('b'));
        const syntax = (() => {
            try {
                JSON.parse('{"uid": ');
            } catch (e) {
                return (e as Error).message;
            }
        })();
        expect(syntax).to.be.a('string');
        for (const [doc, what] of [
            ['[1,2,3]', 'expected a JSON object, got an array'],
            ['null', 'expected a JSON object, got null'],
            ['42', 'expected a JSON object, got number'],
            ['{"uid": ', syntax],
        ]) {
            d.database!.prepare(`UPDATE data_object SET doc = ? WHERE uid = 'b'`).run(doc);
            const e = await storageError(d.findByUID('b'), 'MALFORMED_DOCUMENT');
            expect(e.message, doc).to.equal(`Stored document "b" in data_object is malformed: ${what}`);
            expect([e.table, e.uid]).to.deep.equal(['data_object', 'b']);
        }
    });

    it('busyTimeout is set on the connection', async () => {
        const d = driver({ busyTimeout: 250 });
        await d.open();
        expect(d.database!.pragma('busy_timeout', { simple: true })).to.equal(250);
    });

    it('a busyTimeout that is not a whole number of milliseconds from 0 to 2^31 - 1 is refused by name', async () => {
        for (const [t, shown] of [
            [-5, '-5'],
            [1.5, '1.5'],
            [NaN, 'NaN'],
            [Infinity, 'Infinity'],
            [2 ** 31, '2147483648'],
            ['100' as any, '"100"'],
        ] as [number, string][]) {
            const e = await storageError(driver({ busyTimeout: t }).open(), 'SCHEMA');
            expect(e.message).to.equal(`Invalid busyTimeout ${shown}: a whole number of milliseconds from 0 to 2147483647`);
        }
        const d = driver({ busyTimeout: 0 });
        await d.open();
        expect(d.database!.pragma('busy_timeout', { simple: true })).to.equal(0);
    });

    describe('the error codes of better-sqlite3 (as its SqliteError carries them)', () => {
        // most of these cannot be provoked from a test (a moved database, a virtual table, an
        // authoriser), so the mapping is given errors of the shape better-sqlite3 throws
        let d: SQLiteDataServiceDriver<any, DataObject>;
        const mapped = (e: unknown, uid?: string): StorageError => (d as any).toStorageError(e, uid);
        const sqliteError = (code: string, message: string) => Object.assign(new Error(message), { code });
        beforeEach(() => {
            d = driver();
        });

        it('maps every extended code by its prefix, and keeps the code', () => {
            const cases: [string, string][] = [
                ['SQLITE_BUSY_SNAPSHOT', 'LOCKED'],
                ['SQLITE_LOCKED_SHAREDCACHE', 'LOCKED'],
                ['SQLITE_READONLY_DBMOVED', 'READ_ONLY'],
                ['SQLITE_CANTOPEN_ISDIR', 'CONNECTION'],
                ['SQLITE_PERM', 'CONNECTION'],
                ['SQLITE_AUTH', 'CONNECTION'],
                ['SQLITE_NOTADB', 'CORRUPT_DATABASE'],
                ['SQLITE_CORRUPT_VTAB', 'CORRUPT_DATABASE'],
                ['SQLITE_ERROR', 'QUERY'],
            ];
            expect(cases.map(([c]) => mapped(sqliteError(c, 'x')).code)).to.deep.equal(cases.map(([, code]) => code));
            expect(cases.map(([c]) => mapped(sqliteError(c, 'x')).dbCode)).to.deep.equal(cases.map(([c]) => c));
        });

        it('the message names the file and the table, with the cause and the uid', () => {
            const cause = sqliteError('SQLITE_BUSY', 'database is locked');
            const e = mapped(cause, 'u1');
            expect(e.message).to.equal(`SQLite (${d.options.file}, table data_object): database is locked`);
            expect([e.cause, e.uid, e.table]).to.deep.equal([cause, 'u1', 'data_object']);
        });

        it('a missing folder is CONNECTION only as the TypeError better-sqlite3 throws for it', () => {
            const text = 'Cannot open database because the directory does not exist';
            expect(mapped(new TypeError(text)).code).to.equal('CONNECTION');
            expect(mapped(new Error(text)).code).to.equal('QUERY');
        });

        it('something thrown that is not an error with a string code is QUERY without a dbCode', () => {
            const numbered = mapped({ code: 5, message: 'five' });
            expect([numbered.code, numbered.dbCode, numbered.message]).to.deep.equal([
                'QUERY',
                undefined,
                `SQLite (${d.options.file}, table data_object): five`,
            ]);
            const nothing = mapped(null);
            expect([nothing.code, nothing.dbCode, nothing.message]).to.deep.equal([
                'QUERY',
                undefined,
                `SQLite (${d.options.file}, table data_object): null`,
            ]);
        });
    });
});

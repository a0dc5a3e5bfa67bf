import { expect } from 'chai';
import * as fs from 'fs';
import * as path from 'path';
import Database from 'better-sqlite3';
import { DataObject, NodeData, SerializableMember, SerializableObject } from '@openhps/core';
import type { FilterQuery } from '@openhps/core';
import { SQLiteDataServiceDriver, StorageError } from '../src';
import { TestRecord } from './shared/TestRecord';
import { sqliteFiles, storageError } from './shared/sqlite';

/** A class whose member deserialiser throws `undefined` (something thrown that is not an Error). */
@SerializableObject({ name: 'StorageDriverThrowsUndefined' })
class ThrowsUndefined {
    @SerializableMember({
        type: Number,
        deserializer: () => {
            throw undefined;
        },
    })
    public x?: number;
}

/** The driver's protected decoding, as a subclass (the PostgreSQL driver) uses it. */
class Probe<T> extends SQLiteDataServiceDriver<string, T> {
    public decodeRow(uid: string, doc: string | object): T {
        return this.decode({ uid, doc });
    }
}

/** Matches every record, and only in process (a numeric path segment). */
const EVERYTHING: FilterQuery = { 'data.0': { $exists: false } };

describe('SQLiteDataServiceDriver: opening, reading in process, and the file', () => {
    const sqlite = sqliteFiles('openhps-sqlite-driver-');
    const file = sqlite.file;
    const driver = <T>(type: new (...args: any[]) => T, options: Partial<ConstructorParameters<typeof SQLiteDataServiceDriver>[1]> = {}) =>
        sqlite.driver<string, T>(type, options);

    /** four records a, b, c, d (tags c, a, d, b) */
    async function records(options: Partial<ConstructorParameters<typeof SQLiteDataServiceDriver>[1]> = {}) {
        const d = driver(TestRecord, options);
        for (const [uid, tag] of [
            ['a', 'c'],
            ['b', 'a'],
            ['c', 'd'],
            ['d', 'b'],
        ]) {
            await d.insert(uid, new TestRecord(uid, { tags: [tag] }));
        }
        return d;
    }

    /** replace a stored document by a JSON array (which does not decode) */
    function damage(d: SQLiteDataServiceDriver<any, any>, uid: string): void {
        d.database!.prepare(`UPDATE ${d.table} SET doc = '[]' WHERE uid = ?`).run(uid);
    }

    describe('open and close', () => {
        it('open is idempotent: one promise, one connection', async () => {
            const d = driver(DataObject);
            const p = d.open();
            expect(d.open()).to.equal(p);
            await p;
            const db = d.database;
            expect(d.open()).to.equal(p);
            await d.open();
            expect(d.database).to.equal(db);
        });

        it('closed is false until close, then true', async () => {
            const d = driver(DataObject);
            expect(d.closed).to.equal(false);
            await d.open();
            expect(d.closed).to.equal(false);
            await d.close();
            expect(d.closed).to.equal(true);
            expect(d.database).to.equal(undefined);
        });

        it('a call that was waiting for the database when it closed rejects with CLOSED', async () => {
            const d = driver(DataObject);
            await d.open();
            const pending = d.findAll();
            await d.close();
            const e = await storageError(pending, 'CLOSED');
            expect(e.message).to.equal('The SQLite database of data_object is not open');
            expect(e.table).to.equal('data_object');
        });

        it('a failed open closes the connection it opened (no -wal or -shm file is left)', async () => {
            const f = file();
            const db = new Database(f);
            db.exec('CREATE TABLE data_object (a TEXT)');
            db.close();
            await storageError(driver(DataObject, { file: f }).open(), 'SCHEMA');
            expect(fs.readdirSync(path.dirname(f)).filter((x) => x.startsWith(path.basename(f)))).to.deep.equal([path.basename(f)]);
        });

        it('reopening a file whose table and indexes exist writes nothing: it opens while another connection writes', async () => {
            const first = driver(DataObject);
            await first.insert('a', new DataObject('a', 'Alice'));
            await first.close();
            const other = new Database(first.options.file);
            other.exec('BEGIN IMMEDIATE');
            try {
                const again = driver(DataObject, { file: first.options.file, busyTimeout: 0 });
                await again.open();
                expect((await again.findByUID('a'))!.displayName).to.equal('Alice');
                expect((await again.findAll({ displayName: 'Alice' })).map((o) => o.uid)).to.deep.equal(['a']);
            } finally {
                other.exec('ROLLBACK');
                other.close();
            }
        });

        it('read-only opens a table without its default indexes as it is', async () => {
            const plain = driver(DataObject, { indexes: [] });
            await plain.insert('a', new DataObject('a', 'Alice'));
            await plain.close();
            const ro = driver(DataObject, { file: plain.options.file, readonly: true });
            expect((await ro.findAll({ displayName: 'Alice' })).map((o) => o.uid)).to.deep.equal(['a']);
            const raw = new Database(plain.options.file, { readonly: true });
            try {
                expect(
                    raw
                        .prepare(
                            `SELECT count(*) AS n FROM sqlite_master WHERE type = 'index' AND tbl_name = 'data_object' AND sql IS NOT NULL`,
                        )
                        .get(),
                ).to.deep.equal({ n: 0 });
            } finally {
                raw.close();
            }
        });

        it('every synchronous mode is set on the connection, and the largest busyTimeout is taken', async () => {
            const modes = { OFF: 0, NORMAL: 1, FULL: 2, EXTRA: 3 } as const;
            for (const [mode, value] of Object.entries(modes)) {
                const d = driver(DataObject, { synchronous: mode as keyof typeof modes });
                await d.open();
                expect(d.database!.pragma('synchronous', { simple: true }), mode).to.equal(value);
            }
            const slow = driver(DataObject, { busyTimeout: 2147483647 });
            await slow.open();
            expect(slow.database!.pragma('busy_timeout', { simple: true })).to.equal(2147483647);
        });

        it('findByUID when the database cannot answer: QUERY naming the uid, with the cause', async () => {
            const d = driver(DataObject);
            await d.insert('a', new DataObject('a'));
            expect((await d.findByUID('a'))!.uid).to.equal('a');
            d.database!.exec('DROP TABLE data_object');
            const e = await storageError(d.findByUID('a'), 'QUERY');
            expect(e.uid).to.equal('a');
            expect(e.message).to.match(/no such table: (main\.)?data_object/);
        });
    });

    describe('the part of a query that runs in process', () => {
        it('stops reading rows at the limit: a damaged row after it is never decoded', async () => {
            const d = await records();
            damage(d, 'c');
            expect((await d.findAll(EVERYTHING, { limit: 2 })).map((r) => r.uid)).to.deep.equal(['a', 'b']);
            expect((await d.findAll(EVERYTHING, { limit: 1 })).map((r) => r.uid)).to.deep.equal(['a']);
            expect((await d.findOne(EVERYTHING))!.uid).to.equal('a');
            expect((await storageError(d.findAll(EVERYTHING, { limit: 3 }), 'MALFORMED_DOCUMENT')).uid).to.equal('c');
            damage(d, 'a');
            expect(await d.findAll(EVERYTHING, { limit: 0 })).to.deep.equal([]);
        });

        it('the same query stopped early can run again, and writes go on (the row iterator is closed)', async () => {
            const d = await records();
            for (let i = 0; i < 3; i++) expect((await d.findAll(EVERYTHING, { limit: 1 })).map((r) => r.uid)).to.deep.equal(['a']);
            await d.insert('e', new TestRecord('e'));
            expect(await d.count()).to.equal(5);
        });

        it('limits that are not a whole number from 0 are applied as slice does (like the memory driver)', async () => {
            const d = await records();
            expect((await d.findAll({}, { limit: -1 })).map((r) => r.uid)).to.deep.equal(['a', 'b', 'c']);
            expect((await d.findAll(EVERYTHING, { limit: -1 })).map((r) => r.uid)).to.deep.equal(['a', 'b', 'c']);
            expect((await d.findAll(EVERYTHING, { limit: 1.5 })).map((r) => r.uid)).to.deep.equal(['a']);
            expect(await d.findAll(EVERYTHING, { limit: 0 })).to.deep.equal([]);
        });

        it('a sort in process, then the limit', async () => {
            const d = await records();
            expect((await d.findAll({}, { sort: [['tags.0', 1]], limit: 2 })).map((r) => r.uid)).to.deep.equal(['b', 'd']);
            expect((await d.findAll(EVERYTHING, { sort: [['tags.0', -1]], limit: 3 })).map((r) => r.uid)).to.deep.equal(['c', 'a', 'd']);
            expect((await d.findAll({}, { sort: [['tags.0', -1]] })).map((r) => r.uid)).to.deep.equal(['c', 'a', 'd', 'b']);
        });

        it('count and deleteAll without a condition in process never decode a document', async () => {
            const d = await records();
            damage(d, 'b');
            expect(await d.count()).to.equal(4);
            expect(await d.count({ name: { $exists: false } })).to.equal(4);
            await d.deleteAll({ uid: { $in: ['a', 'c'] } });
            expect(await d.count()).to.equal(2);
            damage(d, 'd');
            await d.deleteAll();
            expect(await d.count()).to.equal(0);
        });

        it('deleteAll with a condition in process deletes only what it matches', async () => {
            const d = await records();
            await d.deleteAll({ 'tags.0': { $in: ['a', 'd'] } });
            expect((await d.findAll()).map((r) => r.uid)).to.deep.equal(['a', 'd']);
            await d.deleteAll({ uid: 'a', 'tags.0': 'x' });
            expect((await d.findAll()).map((r) => r.uid)).to.deep.equal(['a', 'd']);
        });

        it('insertMany answers the values given, in order', async () => {
            const d = driver(TestRecord);
            const a = new TestRecord('a');
            const b = new TestRecord('b');
            const out = await d.insertMany([
                ['a', a],
                ['b', b],
            ]);
            expect(out).to.have.length(2);
            expect(out[0]).to.equal(a);
            expect(out[1]).to.equal(b);
            expect(await d.insertMany([])).to.deep.equal([]);
        });
    });

    describe('numbers and strings that look like large integers', () => {
        it('a string of digits beyond 2^53 is compared as a string', async () => {
            const d = driver(TestRecord);
            const big = String(2 ** 54);
            await d.insert('s', new TestRecord('s', { name: big }));
            await d.insert('n', new TestRecord('n', { n: 2 ** 54 }));
            expect((await d.findAll({ name: big })).map((r) => r.uid)).to.deep.equal(['s']);
            expect((await d.findAll({ name: { $in: [big] } })).map((r) => r.uid)).to.deep.equal(['s']);
            expect((await d.findAll({ n: 2 ** 54 })).map((r) => r.uid)).to.deep.equal(['n']);
        });

        it('2^63, past the 64-bit integers, is bound as the double it is', async () => {
            const d = driver(NodeData);
            await d.insert('n:a', new NodeData('n', 'a', { v: 2 ** 63 }));
            await d.insert('n:b', new NodeData('n', 'b', { v: 2 ** 62 }));
            expect((await d.findAll({ 'data.v': 2 ** 63 })).map((r) => r.objectUID)).to.deep.equal(['a']);
            expect((await d.findAll({ 'data.v': { $gte: 2 ** 63 } })).map((r) => r.objectUID)).to.deep.equal(['a']);
            expect((await d.findAll({ 'data.v': { $lt: 2 ** 63 } })).map((r) => r.objectUID)).to.deep.equal(['b']);
        });
    });

    describe('decoding (as subclasses use it)', () => {
        it('a parsed document (an object, as PostgreSQL returns it) is deserialised as it is', async () => {
            const d = new Probe<DataObject>(DataObject, { file: ':memory:' });
            const o = d.decodeRow('u', { __type: 'DataObject', uid: 'u', displayName: 'x' });
            expect(o).to.be.instanceOf(DataObject);
            expect(o.displayName).to.equal('x');
            expect(d.decodeRow('v', '{"__type":"DataObject","uid":"v"}').uid).to.equal('v');
        });

        it('a deserialiser that throws something that is not an Error: MALFORMED_DOCUMENT saying what was thrown', async () => {
            const d = new Probe<ThrowsUndefined>(ThrowsUndefined, { file: ':memory:' });
            const e = (() => {
                try {
                    d.decodeRow('u', '{"__type":"StorageDriverThrowsUndefined","x":2}');
                } catch (x) {
                    return x;
                }
            })() as StorageError;
            expect(e).to.be.instanceOf(StorageError);
            expect(e.code).to.equal('MALFORMED_DOCUMENT');
            expect(e.message).to.equal('Stored document "u" in storage_driver_throws_undefined is malformed: undefined');
            expect(e.uid).to.equal('u');
        });
    });
});

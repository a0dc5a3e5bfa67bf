import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import Database from 'better-sqlite3';
import { DataObject, DataObjectService, DataFrame, DataSerializer, ModelBuilder, QueryError, SerializationError } from '@openhps/core';
import { SQLiteDataServiceDriver } from '../src';
import { runFixture } from './fixtures/run';
import { expectStorageError } from './shared/errors';
import { sqliteFiles } from './shared/sqlite';

describe('SQLiteDataServiceDriver: bad input gives typed errors, never an empty answer', () => {
    const sqlite = sqliteFiles('openhps-sqlite-errors-');

    async function open(
        options: Partial<ConstructorParameters<typeof SQLiteDataServiceDriver>[1]> = {},
    ): Promise<SQLiteDataServiceDriver<string, DataObject>> {
        const d = sqlite.driver<string, DataObject>(DataObject, options);
        await d.open();
        return d;
    }

    async function filled(
        options: Partial<ConstructorParameters<typeof SQLiteDataServiceDriver>[1]> = {},
    ): Promise<SQLiteDataServiceDriver<string, DataObject>> {
        const d = await open(options);
        for (const uid of ['a', 'b', 'c']) await d.insert(uid, new DataObject(uid, uid.toUpperCase()));
        return d;
    }

    describe('a locked database', () => {
        it('rejects writes with LOCKED (and the SQLITE_BUSY cause) while another connection writes, then works again', async () => {
            const d = await filled({ busyTimeout: 0 });
            const other = new Database(d.options.file);
            other.exec('BEGIN IMMEDIATE');
            try {
                const e = await d.insert('x', new DataObject('x')).catch((x) => x);
                const s = expectStorageError(e, 'LOCKED');
                expect(s.dbCode).to.equal('SQLITE_BUSY');
                expect((s.cause as any).code).to.equal('SQLITE_BUSY');
                expect(s.uid).to.equal('x');
                const batch = await d.insertMany([['y', new DataObject('y')]]).catch((x) => x);
                expectStorageError(batch, 'LOCKED');
                // WAL: readers are not blocked by a writer
                expect(await d.count()).to.equal(3);
            } finally {
                other.exec('ROLLBACK');
                other.close();
            }
            await d.insert('x', new DataObject('x'));
            expect(await d.count()).to.equal(4);
        });

        it('rejects reads with LOCKED when another connection holds the file exclusively', async () => {
            const d = await filled({ busyTimeout: 0 });
            await d.close();
            const other = new Database(d.options.file);
            other.pragma('locking_mode = EXCLUSIVE');
            other.exec('BEGIN EXCLUSIVE');
            try {
                const reader = new SQLiteDataServiceDriver(DataObject, { file: d.options.file, busyTimeout: 0 });
                sqlite.track(reader);
                expectStorageError(await reader.open().catch((x) => x), 'LOCKED');
                expectStorageError(await reader.findAll().catch((x) => x), 'LOCKED');
                expectStorageError(await reader.count().catch((x) => x), 'LOCKED');
            } finally {
                other.exec('COMMIT');
                other.close();
            }
        });
    });

    describe('a read-only database', () => {
        it('opened read-only: reads work, writes reject with READ_ONLY', async () => {
            const d = await filled();
            await d.close();
            const ro = await open({ file: d.options.file, readonly: true });
            expect((await ro.findAll()).map((o) => o.uid)).to.deep.equal(['a', 'b', 'c']);
            expectStorageError(await ro.insert('x', new DataObject('x')).catch((x) => x), 'READ_ONLY');
            expectStorageError(await ro.delete('a').catch((x) => x), 'READ_ONLY');
            expectStorageError(await ro.deleteAll().catch((x) => x), 'READ_ONLY');
            expect(await ro.count()).to.equal(3);
        });

        it('a file and folder the process may not write: build rejects with READ_ONLY', async function () {
            this.timeout(60000); // a child process that loads the TypeScript sources
            const sub = fs.mkdtempSync(path.join(sqlite.dir, 'ro-'));
            const f = path.join(sub, 'objects.db');
            const d = new SQLiteDataServiceDriver(DataObject, { file: f });
            await d.insert('a', new DataObject('a'));
            await d.close();
            fs.chmodSync(f, 0o444);
            fs.chmodSync(sub, 0o555);
            fs.chmodSync(sqlite.dir, 0o755);
            try {
                // root ignores file modes: run the driver as an unprivileged user then
                const asUser = process.getuid?.() === 0 ? { uid: 65534, gid: 65534, env: { HOME: os.tmpdir() } } : {};
                const r = await runFixture('openAndInsert.ts', [f], asUser);
                expect(r.code, r.stderr).to.equal(0);
                const out = JSON.parse(r.stdout.trim().split('\n').pop()!);
                expect(out.inserted).to.equal(undefined);
                expect(out.error.name).to.equal('StorageError');
                expect(out.error.code).to.equal('READ_ONLY');
                expect(out.error.dbCode).to.match(/^SQLITE_READONLY/);
            } finally {
                fs.chmodSync(sub, 0o755);
                fs.chmodSync(f, 0o644);
            }
        });

        it('read-only on a file without the table: SCHEMA, not an empty store', async () => {
            const f = sqlite.file();
            new Database(f).close();
            const d = new SQLiteDataServiceDriver(DataObject, { file: f, readonly: true });
            sqlite.track(d);
            expectStorageError(await d.open().catch((x) => x), 'SCHEMA');
            expectStorageError(await d.findAll().catch((x) => x), 'SCHEMA');
        });

        it('read-only on a missing file, or a file in a missing folder: CONNECTION', async () => {
            for (const f of [path.join(sqlite.dir, 'missing.db'), path.join(sqlite.dir, 'no', 'such', 'dir', 'x.db')]) {
                const d = new SQLiteDataServiceDriver(DataObject, { file: f, readonly: f.endsWith('missing.db') });
                sqlite.track(d);
                const e = expectStorageError(await d.findByUID('a').catch((x) => x), 'CONNECTION');
                expect(e.cause).to.be.instanceOf(Error);
            }
        });
    });

    describe('a damaged database or document', () => {
        it('a file that is not a database: CORRUPT_DATABASE from build, and from every call', async () => {
            const f = sqlite.file();
            fs.writeFileSync(f, Buffer.alloc(8192, 0x42));
            const d = new SQLiteDataServiceDriver(DataObject, { file: f });
            sqlite.track(d);
            const service = new DataObjectService(d);
            const built = await ModelBuilder.create()
                .addService(service)
                .from()
                .to()
                .build()
                .catch((x) => x);
            const e = expectStorageError(built, 'CORRUPT_DATABASE');
            expect(e.dbCode).to.equal('SQLITE_NOTADB');
            expectStorageError(await service.findAll().catch((x) => x), 'CORRUPT_DATABASE');
        });

        it('the expression indexes refuse to store a document that is not JSON', async () => {
            const d = await filled();
            expect(() => d.database!.prepare(`UPDATE data_object SET doc = ? WHERE uid = 'b'`).run('{"uid": ')).to.throw(/malformed JSON/);
        });

        it('a document that is not JSON: MALFORMED_DOCUMENT naming the uid, from findByUID, findAll and queries', async () => {
            const d = await filled({ indexes: [] }); // no expression index to refuse the damage
            d.database!.prepare(`UPDATE data_object SET doc = ? WHERE uid = 'b'`).run('{"uid": "b", "displayName": ');
            const one = expectStorageError(await d.findByUID('b').catch((x) => x), 'MALFORMED_DOCUMENT');
            expect(one.uid).to.equal('b');
            expect(one.table).to.equal('data_object');
            expect(one.cause).to.be.instanceOf(SyntaxError);
            expect((await d.findByUID('a'))!.uid).to.equal('a');
            expect(expectStorageError(await d.findAll().catch((x) => x), 'MALFORMED_DOCUMENT').uid).to.equal('b');
            // a query SQLite evaluates itself trips over the same document
            expectStorageError(await d.findAll({ displayName: 'A' }).catch((x) => x), 'MALFORMED_DOCUMENT');
            expectStorageError(await d.count({ displayName: 'A' }).catch((x) => x), 'MALFORMED_DOCUMENT');
        });

        it('a JSON document of the wrong shape or type: MALFORMED_DOCUMENT with the DeserializationError', async () => {
            const d = await filled();
            const cases = [
                '{"__type":"NoSuchType","uid":"b"}',
                JSON.stringify(DataSerializer.serialize(new DataFrame())),
                '{"__type":"DataObject","uid":5}',
                '[1,2,3]',
                'null',
            ];
            for (const doc of cases) {
                d.database!.prepare(`UPDATE data_object SET doc = ? WHERE uid = 'b'`).run(doc);
                const e = expectStorageError(await d.findByUID('b').catch((x) => x), 'MALFORMED_DOCUMENT');
                expect(e.uid, doc).to.equal('b');
                expectStorageError(await d.findAll({}, { limit: 5 }).catch((x) => x), 'MALFORMED_DOCUMENT');
            }
        });
    });

    describe('misuse', () => {
        it('an unknown operator is a QueryError before the database is touched', async () => {
            const d = new SQLiteDataServiceDriver(DataObject, { file: path.join(sqlite.dir, 'never-created.db') });
            sqlite.track(d);
            await expect(d.findAll({ uid: { $regex: '^a' } } as any)).to.be.rejectedWith(QueryError, '$regex');
            expect(fs.existsSync(path.join(sqlite.dir, 'never-created.db'))).to.equal(false);
        });

        it('after destroy every call rejects with CLOSED', async () => {
            const d = await filled();
            await d.emitAsync('destroy');
            for (const call of [
                () => d.findAll(),
                () => d.findByUID('a'),
                () => d.insert('z', new DataObject('z')),
                () => d.count(),
                () => d.open(),
            ]) {
                expectStorageError(await call().catch((x) => x), 'CLOSED');
            }
        });

        it('a uid that is not a string or number: INVALID_UID', async () => {
            const d = await open();
            expectStorageError(await (d as any).insert({ id: 1 }, new DataObject('x')).catch((x: unknown) => x), 'INVALID_UID');
            expectStorageError(await (d as any).findByUID(undefined).catch((x: unknown) => x), 'INVALID_UID');
        });

        it('insertMany is all or nothing: a value that cannot be serialised, or a row the database refuses', async () => {
            const d = await filled();
            const cyclic: any = new DataObject('cyclic');
            cyclic.parentUID = 'p';
            const bad = new DataObject('bad');
            (bad as any)._relativePositions = [cyclic];
            cyclic._relativePositions = [bad];
            await expect(
                d.insertMany([
                    ['ok1', new DataObject('ok1')],
                    ['bad', bad],
                ]),
            ).to.be.rejectedWith(SerializationError);
            expect(await d.count()).to.equal(3);
            d.database!.exec(
                `CREATE TRIGGER refuse BEFORE INSERT ON data_object WHEN NEW.uid = 'refused' BEGIN SELECT RAISE(ABORT, 'refused by trigger'); END`,
            );
            const e = await d
                .insertMany(['ok1', 'ok2', 'refused', 'ok3'].map((u) => [u, new DataObject(u)] as [string, DataObject]))
                .catch((x) => x);
            expectStorageError(e, 'QUERY');
            expect(await d.count()).to.equal(3);
            expect(await d.findByUID('ok1')).to.equal(undefined);
        });

        it('an index on a path that is not stored is refused with SCHEMA', async () => {
            const d = new SQLiteDataServiceDriver(DataObject, { file: sqlite.file(), indexes: ['relativeObjectUIDs'] });
            sqlite.track(d);
            expectStorageError(await d.open().catch((x) => x), 'SCHEMA');
        });
    });
});

import { expect } from 'chai';
import { Pool } from 'pg';
import { DataObject, DataObjectService, ModelBuilder, QueryError, SerializationError } from '@openhps/core';
import { PostgresDataServiceDriver, PostgresDriverOptions } from '../src';
import { expectStorageError } from './shared/errors';
import { PG, postgresHarness, usePostgres } from './shared/postgres';

usePostgres();

describe('PostgresDataServiceDriver: bad input gives typed errors, never an empty answer', () => {
    const pg = postgresHarness('e');
    const { schema, driver } = pg;

    async function filled(options: PostgresDriverOptions = {}): Promise<PostgresDataServiceDriver<string, DataObject>> {
        const d = driver(options);
        await d.insertMany(['a', 'b', 'c'].map((u) => [u, new DataObject(u, u.toUpperCase())] as [string, DataObject]));
        return d;
    }

    describe('no server', () => {
        it('a refused connection (127.0.0.1 port 1): build rejects with CONNECTION and the ECONNREFUSED cause', async () => {
            const d = driver({ connection: { ...PG, host: '127.0.0.1', port: 1 } });
            const service = new DataObjectService(d);
            const e = expectStorageError(
                await ModelBuilder.create()
                    .addService(service)
                    .from()
                    .to()
                    .build()
                    .catch((x) => x),
                'CONNECTION',
            );
            expect(e.dbCode).to.equal('ECONNREFUSED');
            expect((e.cause as any).code).to.equal('ECONNREFUSED');
            // and every call after it: never an empty result
            expectStorageError(await service.findAll().catch((x) => x), 'CONNECTION');
            expectStorageError(await service.count().catch((x) => x), 'CONNECTION');
            expectStorageError(await service.findByUID('a').catch((x) => x), 'CONNECTION');
        });

        it('a database that does not exist: CONNECTION (3D000)', async () => {
            const d = driver({ connection: { ...PG, database: `no_such_db_${process.pid}` } });
            const e = expectStorageError(await d.open().catch((x) => x), 'CONNECTION');
            expect(e.dbCode).to.equal('3D000');
        });
    });

    describe('locks and read-only sessions', () => {
        it('a table locked by another session: LOCKED (55P03) after lockTimeout, for reads and writes', async () => {
            const d = await filled({ lockTimeout: 20 });
            await pg.admin.query('BEGIN');
            try {
                await pg.admin.query(`LOCK TABLE "${schema}"."${d.tableName}" IN ACCESS EXCLUSIVE MODE`);
                const read = expectStorageError(await d.findAll().catch((x) => x), 'LOCKED');
                expect(read.dbCode).to.equal('55P03');
                expectStorageError(await d.insert('x', new DataObject('x')).catch((x) => x), 'LOCKED');
                expectStorageError(await d.count({ displayName: 'A' }).catch((x) => x), 'LOCKED');
            } finally {
                await pg.admin.query('ROLLBACK');
            }
            expect(await d.count()).to.equal(3);
        });

        it('a read-only session: reads work, writes reject with READ_ONLY (25006)', async () => {
            const w = await filled();
            const ro = driver({ table: w.tableName, readonly: true });
            expect((await ro.findAll()).map((o) => o.uid)).to.deep.equal(['a', 'b', 'c']);
            const e = expectStorageError(await ro.insert('x', new DataObject('x')).catch((x) => x), 'READ_ONLY');
            expect(e.dbCode).to.equal('25006');
            expectStorageError(await ro.insertMany([['y', new DataObject('y')]]).catch((x) => x), 'READ_ONLY');
            expectStorageError(await ro.deleteAll().catch((x) => x), 'READ_ONLY');
            expect(await ro.count()).to.equal(3);
        });

        it('read-only on a table that does not exist: SCHEMA, not an empty store', async () => {
            const ro = driver({ readonly: true });
            expectStorageError(await ro.findAll().catch((x) => x), 'SCHEMA');
        });
    });

    describe('damaged documents', () => {
        it('a document of the wrong shape or an unknown type: MALFORMED_DOCUMENT naming the uid', async () => {
            const d = await filled();
            for (const doc of ['{"__type":"NoSuchType"}', '{"__type":"DataObject","uid":5}', '[1,2]', '"text"']) {
                await pg.admin.query(`UPDATE "${schema}"."${d.tableName}" SET doc = $1::jsonb WHERE uid = 'b'`, [doc]);
                const e = expectStorageError(await d.findByUID('b').catch((x) => x), 'MALFORMED_DOCUMENT');
                expect(e.uid).to.equal('b');
                expect(e.table).to.equal(`${schema}.${d.tableName}`);
                expect(e.cause).to.be.instanceOf(Error);
                expectStorageError(await d.findAll().catch((x) => x), 'MALFORMED_DOCUMENT');
                expectStorageError(await d.findAll({ displayName: { $exists: false } }).catch((x) => x), 'MALFORMED_DOCUMENT');
            }
            expect((await d.findByUID('a'))!.uid).to.equal('a');
        });

        it('a table of another shape: SCHEMA', async () => {
            await pg.admin.query(`CREATE SCHEMA IF NOT EXISTS "${schema}"`);
            await pg.admin.query(`CREATE TABLE "${schema}"."odd" (id int)`);
            const d = driver({ table: 'odd' });
            expectStorageError(await d.open().catch((x) => x), 'SCHEMA');
        });
    });

    describe('misuse', () => {
        it('an unknown operator is a QueryError before the server is contacted', async () => {
            const d = driver({ connection: { ...PG, port: 1 } });
            await expect(d.findAll({ uid: { $regex: '^a' } } as any)).to.be.rejectedWith(QueryError, '$regex');
            await expect(d.count({ $where: '1' } as any)).to.be.rejectedWith(QueryError);
        });

        it('after destroy every call rejects with CLOSED', async () => {
            const d = await filled();
            await d.emitAsync('destroy');
            expectStorageError(await d.findAll().catch((x) => x), 'CLOSED');
            expectStorageError(await d.insert('z', new DataObject('z')).catch((x) => x), 'CLOSED');
        });

        it('insertMany is all or nothing: an unserialisable value, or a row the server refuses', async () => {
            const d = await filled({ batchSize: 2 });
            const bad: any = new DataObject('bad');
            bad._relativePositions = [bad];
            await expect(
                d.insertMany([
                    ['ok', new DataObject('ok')],
                    ['bad', bad],
                ]),
            ).to.be.rejectedWith(SerializationError);
            await pg.admin.query(`ALTER TABLE "${schema}"."${d.tableName}" ADD CONSTRAINT refuse CHECK (uid <> 'refused')`);
            const rows = ['ok1', 'ok2', 'ok3', 'refused', 'ok4'].map((u) => [u, new DataObject(u)] as [string, DataObject]);
            const e = expectStorageError(await d.insertMany(rows).catch((x) => x), 'QUERY');
            expect(e.dbCode).to.equal('23514');
            expect(await d.count()).to.equal(3);
        });

        it('a shared pool is left open for its other users', async () => {
            const pool = new Pool(PG);
            try {
                const one = driver({ pool });
                const two = driver({ pool, table: one.tableName });
                await one.insert('a', new DataObject('a'));
                await one.close();
                expect((await two.findByUID('a'))!.uid).to.equal('a');
            } finally {
                await pool.end();
            }
        });
    });
});

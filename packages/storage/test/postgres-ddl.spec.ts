import { expect } from 'chai';
import { Pool } from 'pg';
import { Absolute2DPosition, Absolute3DPosition, DataObject, LengthUnit, TrajectoryEntry } from '@openhps/core';
import { PostgresDataServiceDriver, PostgresTrajectoryDriver } from '../src';
import { expectStorageError } from './shared/errors';
import { PG, postgresHarness, usePostgres } from './shared/postgres';

usePostgres();

/** The pool settings, the tables and indexes the drivers make, and the typed columns of the dialect, read back from the server. */
describe('PostgresDataServiceDriver: what the server holds after open', () => {
    const pg = postgresHarness('d');
    const { schema, driver } = pg;

    async function show(d: PostgresDataServiceDriver<string, any>, setting: string): Promise<string> {
        const r = await d.pool!.query(`SHOW ${setting}`);
        return r.rows[0][setting];
    }

    /** The definitions of a table's indexes, the table's own name replaced by `T`, sorted. */
    async function indexes(table: string): Promise<string[]> {
        const r = await pg.admin.query('SELECT indexdef FROM pg_indexes WHERE schemaname = $1 AND tablename = $2', [schema, table]);
        return r.rows.map((x) => (x.indexdef as string).replace(/INDEX \S+ ON \S+/, 'INDEX ON T')).sort();
    }

    async function reloptions(table: string): Promise<string[]> {
        const r = await pg.admin.query(
            `SELECT c.reloptions FROM pg_index i JOIN pg_class c ON c.oid = i.indexrelid JOIN pg_am a ON a.oid = c.relam
             WHERE i.indrelid = to_regclass($1) AND a.amname = 'gin'`,
            [`"${schema}"."${table}"`],
        );
        return r.rows.map((x) => x.reloptions).flat();
    }

    describe('pool settings', () => {
        it('without readonly or lockTimeout the sessions keep the server defaults', async () => {
            const d = driver();
            await d.open();
            expect(await show(d, 'default_transaction_read_only')).to.equal('off');
            expect(await show(d, 'lock_timeout')).to.equal('0');
        });

        it('lockTimeout is applied to every session, in whole milliseconds, at least 1', async () => {
            const d = driver({ lockTimeout: 250.9 });
            await d.open();
            expect(await show(d, 'lock_timeout')).to.equal('250ms');
            expect(await show(d, 'default_transaction_read_only')).to.equal('off');
            const small = driver({ lockTimeout: 0.4 });
            await small.open();
            expect(await show(small, 'lock_timeout')).to.equal('1ms');
        });

        it('readonly sets default_transaction_read_only, and a write is refused with READ_ONLY', async () => {
            const w = driver();
            await w.insert('a', new DataObject('a'));
            const ro = driver({ table: w.tableName, readonly: true });
            await ro.open();
            expect(await show(ro, 'default_transaction_read_only')).to.equal('on');
            expect(await show(ro, 'lock_timeout')).to.equal('0');
            const e = expectStorageError(await ro.insert('b', new DataObject('b')).catch((x) => x), 'READ_ONLY');
            expect(e.dbCode).to.equal('25006');
            expect(await w.count()).to.equal(1);
        });

        it("both, added to the connection's own options, from a config object or a connection string", async () => {
            const d = driver({ connection: { ...PG, options: '-c statement_timeout=4321' } as any, readonly: true, lockTimeout: 75 });
            // readonly needs the table
            await driver({ table: d.tableName }).open();
            await d.open();
            expect(await show(d, 'statement_timeout')).to.equal('4321ms');
            expect(await show(d, 'default_transaction_read_only')).to.equal('on');
            expect(await show(d, 'lock_timeout')).to.equal('75ms');
            const c = PG as { connectionString?: string; host?: string; port?: number; user?: string; database?: string };
            const url =
                c.connectionString ??
                `postgres://${c.user ?? 'postgres'}@${c.host ?? '127.0.0.1'}:${c.port ?? 5432}/${c.database ?? 'test'}`;
            const s = driver({ connection: url, lockTimeout: 40 });
            await s.open();
            expect(await show(s, 'lock_timeout')).to.equal('40ms');
        });
    });

    describe('the own pool', () => {
        const app = (tag: string) => `openhps_${process.pid}_${pg.table(tag)}`;
        /**
         * The server's sessions of this application name, once those whose client has gone have ended:
         * a server process ends a moment after its client closes the socket, so the count is read
         * again until it is 0 or 5 s have passed (a session whose client is still there never ends).
         */
        async function backendsLeft(name: string): Promise<number> {
            const deadline = Date.now() + 5000;
            for (;;) {
                const r = await pg.admin.query('SELECT count(*)::int AS n FROM pg_stat_activity WHERE application_name = $1', [name]);
                if (r.rows[0].n === 0 || Date.now() > deadline) return r.rows[0].n;
                await new Promise((resolve) => setTimeout(resolve, 10));
            }
        }

        it('the client that made the schema goes back to the pool', async () => {
            const d = driver({ connection: { ...PG, max: 1 } as any });
            await d.open();
            expect(d.pool!.totalCount).to.equal(1);
            expect(d.pool!.idleCount).to.equal(1);
            expect(await d.count()).to.equal(0);
        });

        it('an open that fails ends its own pool (no connection is left), but not a shared one', async () => {
            const name = app('fail');
            const d = driver({ connection: { ...PG, application_name: name } as any, readonly: true });
            const e = expectStorageError(await d.open().catch((x) => x), 'SCHEMA');
            expect(e.message).to.equal(`Table ${schema}.${d.tableName} does not exist`);
            expect(e.table).to.equal(`${schema}.${d.tableName}`);
            expect(d.pool).to.equal(undefined);
            expect(await backendsLeft(name)).to.equal(0);
            const shared = new Pool({ ...PG, application_name: app('shared') } as any);
            try {
                const used = driver({ pool: shared });
                await used.open();
                expect(used.pool).to.equal(shared);
                await used.close();
                expect((await shared.query('SELECT 1 AS one')).rows).to.deep.equal([{ one: 1 }]);
                const s = driver({ pool: shared, readonly: true });
                expectStorageError(await s.open().catch((x) => x), 'SCHEMA');
                expect((await shared.query('SELECT 1 AS one')).rows).to.deep.equal([{ one: 1 }]);
            } finally {
                await shared.end();
            }
        });

        it('an idle connection killed by the server is reported as an error event (CONNECTION, 57P01), and the pool goes on', async () => {
            const d = driver({ connection: { ...PG, max: 1 } as any });
            await d.open();
            const pid = (await d.pool!.query('SELECT pg_backend_pid() AS pid')).rows[0].pid;
            const reported = new Promise<unknown>((resolve) => d.once('error', resolve));
            await pg.admin.query('SELECT pg_terminate_backend($1)', [pid]);
            const e = expectStorageError(await reported, 'CONNECTION');
            expect(e.dbCode).to.equal('57P01');
            expect(await d.count()).to.equal(0);
        });

        it('drivers opening one new table at once all succeed (the schema is made under a lock)', async () => {
            const table = pg.table('race');
            const all = Array.from({ length: 4 }, () => driver({ table }));
            await Promise.all(all.map((d) => d.open()));
            await all[0].insert('a', new DataObject('a'));
            expect(await Promise.all(all.map((d) => d.count()))).to.deep.equal([1, 1, 1, 1]);
        });
    });

    describe('schema and indexes', () => {
        it('a table of seq, uid and doc with the seq, GIN (fastupdate off) and default numeric indexes', async () => {
            const d = driver();
            await d.open();
            const cols = await pg.admin.query(
                `SELECT column_name, data_type, is_nullable FROM information_schema.columns
                 WHERE table_schema = $1 AND table_name = $2 ORDER BY ordinal_position`,
                [schema, d.tableName],
            );
            expect(cols.rows).to.deep.equal([
                { column_name: 'seq', data_type: 'bigint', is_nullable: 'NO' },
                { column_name: 'uid', data_type: 'text', is_nullable: 'NO' },
                { column_name: 'doc', data_type: 'jsonb', is_nullable: 'NO' },
            ]);
            expect(await indexes(d.tableName)).to.deep.equal([
                "CREATE INDEX ON T USING btree ((\nCASE\n    WHEN (jsonb_typeof((doc #> '{position,timestamp}'::text[])) = 'number'::text) THEN ((doc #> '{position,timestamp}'::text[]))::numeric\n    ELSE NULL::numeric\nEND))",
                'CREATE INDEX ON T USING btree (seq)',
                'CREATE INDEX ON T USING gin (doc jsonb_path_ops) WITH (fastupdate=off)',
                'CREATE UNIQUE INDEX ON T USING btree (uid)',
            ]);
            expect(await reloptions(d.tableName)).to.deep.equal(['fastupdate=off']);
        });

        it('ginFastUpdate turns fastupdate on; given indexes replace the defaults, a list is one composite index', async () => {
            const d = driver({ ginFastUpdate: true, indexes: [['position.x', 'createdTimestamp']] });
            await d.open();
            expect(await reloptions(d.tableName)).to.deep.equal(['fastupdate=on']);
            const defs = await indexes(d.tableName);
            expect(defs).to.have.length(4);
            const composite = defs.filter((x) => x.includes('position,x'));
            expect(composite).to.have.length(1);
            expect(composite[0]).to.include("'{createdTimestamp}'");
            expect(defs.some((x) => x.includes('position,timestamp'))).to.equal(false);
            const none = driver({ indexes: [] });
            await none.open();
            expect(await indexes(none.tableName)).to.have.length(3);
        });

        it('the numeric index serves a range query (the planner uses it when sequential scans are off)', async () => {
            const d = driver();
            await d.insertMany(
                Array.from({ length: 50 }, (_, i) => {
                    const o = new DataObject(`o${i}`);
                    const p = new Absolute2DPosition(i, 0);
                    p.timestamp = 1000 + i;
                    o.setPosition(p);
                    return [o.uid, o] as [string, DataObject];
                }),
            );
            const found = await d.findAll({ 'position.timestamp': { $gte: 1045 } } as any);
            expect(found.map((o) => o.uid).sort()).to.deep.equal(['o45', 'o46', 'o47', 'o48', 'o49']);
            const c = await d.pool!.connect();
            try {
                await c.query('SET enable_seqscan = off');
                const plan = await c.query(
                    `EXPLAIN SELECT uid FROM "${schema}"."${d.tableName}" WHERE ${d['dialect'].numeric(['position', 'timestamp'])} >= 1045`,
                );
                expect(plan.rows.map((r) => r['QUERY PLAN']).join('\n')).to.match(/Index|Bitmap/);
            } finally {
                await c.query('RESET enable_seqscan');
                c.release();
            }
        });

        it('an index on a path that is not stored: SCHEMA naming it, and nothing is created', async () => {
            const d = driver({ indexes: ['position.timestamp', 'noSuchMember'] });
            const e = expectStorageError(await d.open().catch((x) => x), 'SCHEMA');
            expect(e.message).to.equal('Cannot index "noSuchMember": it is not a stored member of DataObject');
            expect(e.table).to.equal(`${schema}.${d.tableName}`);
            const t = await pg.admin.query('SELECT to_regclass($1) AS t', [`"${schema}"."${d.tableName}"`]);
            expect(t.rows[0].t).to.equal(null);
        });

        it('a table that lacks one of seq, uid, doc: SCHEMA naming the column', async () => {
            await pg.admin.query(`CREATE SCHEMA IF NOT EXISTS "${schema}"`);
            for (const [table, cols, missing] of [
                ['noseq', 'uid text PRIMARY KEY, doc jsonb NOT NULL', 'seq'],
                ['nodoc', 'seq bigserial, uid text PRIMARY KEY', 'doc'],
            ]) {
                await pg.admin.query(`CREATE TABLE "${schema}"."${table}" (${cols})`);
                const e = expectStorageError(
                    await driver({ table })
                        .open()
                        .catch((x) => x),
                    'SCHEMA',
                );
                expect(e.message).to.equal(`Table ${schema}.${table} exists without a ${missing} column`);
                expect(e.table).to.equal(`${schema}.${table}`);
            }
        });

        it('a failed schema transaction is rolled back before its client goes back to a shared pool', async () => {
            const shared = new Pool({ ...PG, max: 1 } as any);
            try {
                const d = driver({ pool: shared, indexes: ['noSuchMember'] });
                expectStorageError(await d.open().catch((x) => x), 'SCHEMA');
                // the pool's one client is usable (not left in an aborted transaction)
                expect((await shared.query('SELECT 1 AS one')).rows).to.deep.equal([{ one: 1 }]);
                expect((await shared.query('SELECT to_regclass($1) AS t', [d['q']])).rows).to.deep.equal([{ t: null }]);
            } finally {
                await shared.end();
            }
        });

        it('a subclass column with an invalid name: SCHEMA naming the column', async () => {
            class Odd extends PostgresDataServiceDriver<string, DataObject> {
                protected columns() {
                    return [{ name: 'Bad-Name', type: 'text', value: () => null }];
                }
            }
            const d = new Odd(DataObject, { connection: PG, schema, table: pg.table('odd') });
            pg.track(d);
            const e = expectStorageError(await d.open().catch((x) => x), 'SCHEMA');
            expect(e.message).to.equal('Invalid column name "Bad-Name": use letters, digits and _ (at most 63)');
        });

        it('equality with an infinite number matches nothing, not the documents holding null', async () => {
            const d = driver();
            const o = new DataObject('n');
            (o as any).displayName = null;
            await d.insert('n', o);
            const raw = await pg.admin.query(`SELECT jsonb_typeof(doc->'displayName') AS t FROM ${d['q']}`);
            expect(raw.rows).to.deep.equal([{ t: 'null' }]);
            expect(await d.findAll({ displayName: Infinity } as any)).to.deep.equal([]);
            expect(await d.count({ displayName: { $in: [-Infinity, 'x'] } } as any)).to.equal(0);
        });

        it("opening again keeps the table's rows and indexes", async () => {
            const d = driver();
            await d.insert('a', new DataObject('a', 'A'));
            const before = await indexes(d.tableName);
            await d.close();
            const again = driver({ table: d.tableName });
            expect((await again.findByUID('a'))!.displayName).to.equal('A');
            expect(await indexes(d.tableName)).to.deep.equal(before);
        });
    });

    describe('the trajectory driver', () => {
        function trajectory(): PostgresTrajectoryDriver {
            const d = new PostgresTrajectoryDriver({ connection: PG, schema, table: pg.table('t'), postgis: false });
            pg.track(d);
            return d;
        }

        async function filled(): Promise<PostgresTrajectoryDriver> {
            const d = trajectory();
            const entries: [string, string, number][] = [
                ['a', 'a', 1000],
                ['a', 'a', 1100],
                ['5', '5', 1000],
                ['B', 'B', 1200],
                ['b', 'b', 1300],
            ];
            let i = 0;
            for (const [uid, obj, ts] of entries) {
                const e = new TrajectoryEntry();
                e.objectUID = obj;
                e.timestamp = ts;
                e.position = new Absolute2DPosition(i++, 0);
                await d.insert(`${uid}-${ts}`, e);
            }
            return d;
        }
        const keys = (es: TrajectoryEntry[]) => es.map((e) => `${e.objectUID}@${e.timestamp}`).sort();

        it('has the (object, time), time and (x, y) indexes and no geometry without PostGIS', async () => {
            const d = await filled();
            expect(d.usesPostGIS).to.equal(false);
            const defs = await indexes(d.tableName);
            expect(defs).to.include.members([
                'CREATE INDEX ON T USING btree (object_uid, ts)',
                'CREATE INDEX ON T USING btree (ts)',
                'CREATE INDEX ON T USING btree (x, y)',
            ]);
            expect(defs).to.have.length(6);
        });

        it('$in over the typed columns: only values of the column type match, as in memory', async () => {
            const d = await filled();
            expect(keys(await d.findAll({ objectUID: { $in: ['a', 'b'] } }))).to.deep.equal(['a@1000', 'a@1100', 'b@1300']);
            expect(keys(await d.findAll({ timestamp: { $in: [1000, 1300] } }))).to.deep.equal(['5@1000', 'a@1000', 'b@1300']);
            // a number is not the string '5', a string is not a timestamp
            expect(keys(await d.findAll({ objectUID: { $in: ['b', 5] } } as any))).to.deep.equal(['b@1300']);
            expect(keys(await d.findAll({ objectUID: 5 } as any))).to.deep.equal([]);
            expect(keys(await d.findAll({ timestamp: { $in: [1200, '1000'] } } as any))).to.deep.equal(['B@1200']);
            expect(keys(await d.findAll({ objectUID: { $in: ['5'] } }))).to.deep.equal(['5@1000']);
            expect(await d.count({ objectUID: 'a', timestamp: 1100 })).to.equal(1);
        });

        it('the typed columns answer comparisons and sorts in code point order', async () => {
            const d = await filled();
            expect(keys(await d.findAll({ objectUID: { $gt: 'B' } }))).to.deep.equal(['a@1000', 'a@1100', 'b@1300']);
            expect(keys(await d.findAll({ timestamp: { $gt: 1000, $lt: 1300 } }))).to.deep.equal(['B@1200', 'a@1100']);
            const sorted = await d.findAll({}, {
                sort: [
                    ['timestamp', -1],
                    ['objectUID', 1],
                ],
            } as any);
            expect(sorted.map((e) => `${e.objectUID}@${e.timestamp}`)).to.deep.equal(['b@1300', 'B@1200', 'a@1100', '5@1000', 'a@1000']);
        });

        it('x, y, z are the position in metres, NULL without a finite position; a replaced entry updates them', async () => {
            const d = trajectory();
            const at = (obj: string, ts: number, p?: Absolute2DPosition | Absolute3DPosition) => {
                const e = new TrajectoryEntry();
                e.objectUID = obj;
                e.timestamp = ts;
                if (p) e.position = p;
                return e;
            };
            await d.insert('cm', at('a', 1, new Absolute3DPosition(150, 250, 50, LengthUnit.CENTIMETER)));
            await d.insert('none', at('a', 2));
            await d.insert('nan', at('a', 3, new Absolute2DPosition(NaN, 1)));
            await d.insert('m', at('b', 4, new Absolute2DPosition(1, 2)));
            await d.insert('m', at('b', 5, new Absolute2DPosition(7, 8)));
            const r = await pg.admin.query(`SELECT uid, object_uid, ts, x, y, z FROM ${d['q']} ORDER BY seq`);
            expect(r.rows).to.deep.equal([
                { uid: 'cm', object_uid: 'a', ts: 1, x: 1.5, y: 2.5, z: 0.5 },
                { uid: 'none', object_uid: 'a', ts: 2, x: null, y: null, z: null },
                { uid: 'nan', object_uid: 'a', ts: 3, x: null, y: null, z: null },
                { uid: 'm', object_uid: 'b', ts: 5, x: 7, y: 8, z: 0 },
            ]);
            // a box never finds the entries without a position
            const inBox = await d.findInBoundingBox({ min: { x: -1e9, y: -1e9 }, max: { x: 1e9, y: 1e9 } });
            expect(inBox.map((e) => e.timestamp)).to.deep.equal([1, 5]);
        });

        it('a bounding box limit of 0 finds nothing; a negative or fractional limit is no limit', async () => {
            const d = await filled();
            const box = { min: { x: 0, y: 0 }, max: { x: 10, y: 0 } };
            expect(await d.findInBoundingBox(box, { limit: 0 })).to.deep.equal([]);
            expect(await d.findInBoundingBox(box, { limit: 1 })).to.have.length(1);
            expect(await d.findInBoundingBox(box, { limit: -1 })).to.have.length(5);
            expect(await d.findInBoundingBox(box, { limit: 2.5 })).to.have.length(5);
            expect(keys(await d.findInBoundingBox(box, { start: 1100, end: 1200 }))).to.deep.equal(['B@1200', 'a@1100']);
        });

        it('equality, comparisons and numeric sorts on a typed column read the column, and the plan its index', async () => {
            const d = await filled();
            const dialect = d['dialect'];
            const uidField = { keys: ['objectUID'], column: { sql: 'object_uid', type: 'string' as const } };
            const tsField = { keys: ['timestamp'], column: { sql: 'ts', type: 'number' as const } };
            const params: unknown[] = [];
            const bind = (v: unknown) => `$${params.push(v)}`;
            const eq = dialect.eq(uidField, 'a', bind);
            const gt = dialect.cmp(tsField, '>', 1000, bind);
            const sgt = dialect.cmp(uidField, '>', 'B', bind);
            expect([eq, gt, sgt]).to.deep.equal(['object_uid = $1', 'ts > $2', '(object_uid COLLATE "C") > $3']);
            expect(params).to.deep.equal(['a', 1000, 'B']);
            expect(dialect.orderBy(tsField, -1, true)).to.deep.equal(['ts DESC']);
            // an operand of the other type reads the document
            expect(dialect.eq(tsField, 'x', () => '$9')).to.equal('doc @> $9::jsonb');
            expect(dialect.cmp(tsField, '<', 'x', () => '$9')).to.equal(`${dialect.text(['timestamp'])} < $9`);
            expect(dialect.cmp(uidField, '<', 3, () => '$9')).to.equal(`${dialect.numeric(['objectUID'])} < $9::numeric`);
            const c = await d.pool!.connect();
            try {
                await c.query('SET enable_seqscan = off');
                await c.query('SET enable_bitmapscan = off');
                for (const [where, p] of [
                    [eq, ['a']],
                    [gt.replace('$2', '$1'), [1000]],
                ] as [string, unknown[]][]) {
                    const plan = await c.query(`EXPLAIN SELECT uid FROM ${d['q']} WHERE ${where}`, p);
                    expect(plan.rows.map((r) => r['QUERY PLAN']).join('\n')).to.match(/Index (Only )?Scan using \S*(object_uid|ts)/);
                }
            } finally {
                await c.query('RESET ALL');
                c.release();
            }
        });

        it('$in over a typed column is answered with = ANY on the column (the plan reads its index)', async () => {
            const d = await filled();
            const dialect = d['dialect'];
            const params: unknown[] = [];
            const bind = (v: unknown) => `$${params.push(v)}`;
            const sql = dialect.in({ keys: ['objectUID'], column: { sql: 'object_uid', type: 'string' } }, ['a', 'b'], bind);
            expect(sql).to.equal('object_uid = ANY($1::text[])');
            expect(params).to.deep.equal([['a', 'b']]);
            const num = dialect.in({ keys: ['timestamp'], column: { sql: 'ts', type: 'number' } }, [1000], bind);
            expect(num).to.equal('ts = ANY($2::float8[])');
            const c = await d.pool!.connect();
            try {
                await c.query('SET enable_seqscan = off');
                const plan = await c.query(`EXPLAIN SELECT uid FROM ${d['q']} WHERE ${sql}`, [['a', 'b']]);
                expect(plan.rows.map((r) => r['QUERY PLAN']).join('\n')).to.match(/object_uid = ANY/);
            } finally {
                await c.query('RESET enable_seqscan');
                c.release();
            }
        });
    });
});

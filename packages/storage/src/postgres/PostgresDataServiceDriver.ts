import { Pool } from 'pg';
import type { PoolClient, PoolConfig, QueryResultRow } from 'pg';
import { matchesQuery, OpenHPSError } from '@openhps/core';
import type { Constructor, FilterQuery, FindOptions } from '@openhps/core';
import { SQLDataServiceDriver, StoredRow } from '../SQLDataServiceDriver';
import { PostgresDialect } from './PostgresDialect';
import type { SQLField } from '../query/SQLDialect';
import { StorageError, StorageErrorCode } from '../StorageError';
import { defaultTableName, indexName, quoteIdentifier } from '../internal/naming';
import { defaultIndexes } from '../internal/defaultIndexes';

/** Options of a {@link PostgresDataServiceDriver}. */
export interface PostgresDriverOptions {
    /**
     * A pool to share between drivers (it is not ended on destroy). Without one the driver
     * creates its own from {@link connection}.
     */
    pool?: Pool;
    /**
     * A connection string (`postgres://user@host:5432/db`) or pg pool settings (host, port,
     * user, password, database, max, connectionTimeoutMillis...). Default: pg's defaults and the
     * usual `PG*` environment variables.
     */
    connection?: string | PoolConfig;
    /** The schema (created if missing). Default `public`. */
    schema?: string;
    /** The table; default the data type's serialised name in snake case (`data_object`). */
    table?: string;
    /**
     * Query paths to index with a numeric B-tree expression index (range queries and sorts);
     * a list is a composite index. Equality on any path is served by the GIN index on the
     * whole document. Default: the numeric paths core's services query for the data type.
     */
    indexes?: (string | string[])[];
    /** Open the sessions read-only (`default_transaction_read_only`): writes reject with `READ_ONLY`. Own pool only. */
    readonly?: boolean;
    /** How long (ms) a statement waits for a lock before rejecting with `LOCKED` (`lock_timeout`). Own pool only. Default: wait. */
    lockTimeout?: number;
    /**
     * GIN `fastupdate` for the document index. Off (the default) updates the index on every
     * insert: about 45% fewer batch inserts per second, but equality queries stay fast straight
     * after a bulk load (on, new rows wait in a pending list that every query scans until a vacuum).
     */
    ginFastUpdate?: boolean;
    /** Rows per INSERT statement in {@link PostgresDataServiceDriver.insertMany}. Default 500. */
    batchSize?: number;
}

/** An extra column a subclass stores next to the document. */
export interface PostgresColumn<T> {
    /** Column name (unquoted, `[a-z_]+`). */
    name: string;
    /** SQL type, e.g. `double precision`. */
    type: string;
    /** The column's value for a stored value. */
    value(value: T): unknown;
}

const NUMERIC_DEFAULT_PATHS = new Set(['position.timestamp', 'createdTimestamp', 'timestamp']);

/**
 * The server data service driver: one PostgreSQL table per data type, the uid as primary key,
 * the serialised document as JSONB with a GIN index (`jsonb_path_ops`) for equality and
 * numeric B-tree expression indexes for ranges and sorts. Filters become parameterised SQL
 * (containment for equality, type-checked casts for comparisons); what SQL cannot express is
 * evaluated in process on the deserialised objects, so answers match the memory driver's.
 * {@link insertMany} runs in one transaction.
 *
 * @example
 * ```ts
 * const driver = new PostgresDataServiceDriver(DataObject, {
 *     connection: { host: '127.0.0.1', database: 'openhps', max: 4 },
 *     schema: 'building_a',
 * });
 * ModelBuilder.create().addService(new DataObjectService(driver))...
 * ```
 */
export class PostgresDataServiceDriver<I = string, T = any> extends SQLDataServiceDriver<I, T> {
    /** The options given. */
    public readonly options: Readonly<PostgresDriverOptions>;
    /** The PostgreSQL dialect. */
    protected readonly dialect: PostgresDialect;
    /** The schema name. */
    public readonly schema: string;
    /** The table name (without schema). */
    public readonly tableName: string;
    /** `"schema"."table"`. */
    protected readonly q: string;
    private _pool?: Pool;

    /**
     * @param dataType the class of the stored values (subclasses are stored too)
     * @param options connection, schema and table options
     * @param columns for subclasses: document paths mirrored in typed columns
     */
    constructor(dataType: Constructor<T>, options: PostgresDriverOptions = {}, columns?: Record<string, SQLField['column']>) {
        const dialect = new PostgresDialect();
        super(dataType, dialect, columns);
        this.dialect = dialect;
        this.options = { ...options };
        this.schema = options.schema ?? 'public';
        this.tableName = options.table ?? defaultTableName(dataType);
        this.q = `${quoteIdentifier(this.schema, 'schema')}.${quoteIdentifier(this.tableName)}`;
    }

    /** The table the values are stored in. */
    public get table(): string {
        return `${this.schema}.${this.tableName}`;
    }

    /** The connection pool (undefined before open and after close). */
    public get pool(): Pool | undefined {
        return this._pool;
    }

    /** Extra columns stored next to uid and doc (none here; see the trajectory driver). */
    protected columns(): PostgresColumn<T>[] {
        return [];
    }

    /** Extra DDL run once when the table is created or opened (inside the schema transaction). */
    protected async createExtras(_client: PoolClient): Promise<void> {
        // nothing by default
    }

    /** Create the pool (unless one was given), connect, and create the schema, table and indexes. */
    protected async _open(): Promise<void> {
        const o = this.options;
        let pool = o.pool;
        if (!pool) {
            const base: PoolConfig = typeof o.connection === 'string' ? { connectionString: o.connection } : { ...(o.connection ?? {}) };
            const settings: string[] = [];
            if (o.readonly) settings.push('-c default_transaction_read_only=on');
            if (o.lockTimeout !== undefined) settings.push(`-c lock_timeout=${Math.max(1, Math.floor(o.lockTimeout))}`);
            if (settings.length) base.options = [base.options, ...settings].filter(Boolean).join(' ');
            pool = new Pool(base);
            // an idle client that loses its connection must not crash the process
            pool.on('error', (e) => this.emit('error', this.toStorageError(e)));
        }
        try {
            const client = await pool.connect();
            try {
                await this._createSchema(client);
            } finally {
                client.release();
            }
        } catch (e) {
            if (!o.pool) await pool.end().catch(() => undefined);
            throw e;
        }
        this._pool = pool;
    }

    private async _createSchema(client: PoolClient): Promise<void> {
        const exists = await client.query('SELECT to_regclass($1) AS t', [this.q]);
        if (this.options.readonly) {
            if (!exists.rows[0].t) throw new StorageError('SCHEMA', `Table ${this.table} does not exist`, undefined, { table: this.table });
            return;
        }
        const cols = this.columns();
        await client.query('BEGIN');
        try {
            // two drivers creating one table at once would race on CREATE ... IF NOT EXISTS
            await client.query('SELECT pg_advisory_xact_lock(hashtext($1))', [this.q]);
            await client.query(`CREATE SCHEMA IF NOT EXISTS ${quoteIdentifier(this.schema, 'schema')}`);
            const extra = cols.map((c) => `, ${quoteIdentifier(c.name, 'column')} ${c.type}`).join('');
            await client.query(
                `CREATE TABLE IF NOT EXISTS ${this.q} (seq bigserial NOT NULL, uid text PRIMARY KEY, doc jsonb NOT NULL${extra})`,
            );
            const have = await client.query(
                'SELECT column_name FROM information_schema.columns WHERE table_schema = $1 AND table_name = $2',
                [this.schema, this.tableName],
            );
            const names = new Set(have.rows.map((r) => r.column_name));
            for (const c of ['seq', 'uid', 'doc', ...cols.map((x) => x.name)]) {
                if (!names.has(c))
                    throw new StorageError('SCHEMA', `Table ${this.table} exists without a ${c} column`, undefined, { table: this.table });
            }
            await client.query(
                `CREATE INDEX IF NOT EXISTS ${quoteIdentifier(indexName(this.tableName, [['seq']]), 'index')} ON ${this.q} (seq)`,
            );
            await client.query(
                `CREATE INDEX IF NOT EXISTS ${quoteIdentifier(indexName(this.tableName, [['doc', 'gin']]), 'index')} ON ${this.q} USING gin (doc jsonb_path_ops) WITH (fastupdate = ${this.options.ginFastUpdate ? 'on' : 'off'})`,
            );
            const indexes =
                this.options.indexes ?? defaultIndexes(this.dataType).filter((i) => typeof i === 'string' && NUMERIC_DEFAULT_PATHS.has(i));
            for (const index of indexes) {
                const paths = Array.isArray(index) ? index : [index];
                const keys = paths.map((p) => {
                    const k = this.translator.paths.resolve(p);
                    if (!k)
                        throw new StorageError(
                            'SCHEMA',
                            `Cannot index "${p}": it is not a stored member of ${this.dataType.name}`,
                            undefined,
                            { table: this.table },
                        );
                    return k;
                });
                const name = quoteIdentifier(indexName(this.tableName, keys), 'index');
                await client.query(
                    `CREATE INDEX IF NOT EXISTS ${name} ON ${this.q} (${keys.map((k) => this.dialect.numeric(k)).join(', ')})`,
                );
            }
            await this.createExtras(client);
            await client.query('COMMIT');
        } catch (e) {
            await client.query('ROLLBACK').catch(() => undefined);
            throw e;
        }
    }

    /** End the pool (unless it was given in the options). */
    protected async _close(): Promise<void> {
        const pool = this._pool;
        this._pool = undefined;
        if (pool && !this.options.pool) await pool.end();
    }

    /** Run a statement on the pool. */
    protected async query<R extends QueryResultRow = any>(sql: string, params: unknown[] = []): Promise<R[]> {
        if (!this._pool)
            throw new StorageError('CLOSED', `The PostgreSQL pool of ${this.table} is not open`, undefined, { table: this.table });
        const r = await this._pool.query<R>(sql, params as any[]);
        return r.rows;
    }

    /** Run `fn` in a transaction on one client (rolled back on error). */
    protected async transaction<R>(fn: (client: PoolClient) => Promise<R>): Promise<R> {
        if (!this._pool)
            throw new StorageError('CLOSED', `The PostgreSQL pool of ${this.table} is not open`, undefined, { table: this.table });
        const client = await this._pool.connect();
        try {
            await client.query('BEGIN');
            const out = await fn(client);
            await client.query('COMMIT');
            return out;
        } catch (e) {
            await client.query('ROLLBACK').catch(() => undefined);
            throw e;
        } finally {
            client.release();
        }
    }

    /**
     * The value stored under a uid, as a fresh instance of its class, or undefined.
     * @param uid the uid it was inserted with
     * @throws StorageError `MALFORMED_DOCUMENT` (naming the uid) when the stored document does not deserialise;
     *   `CONNECTION`, `LOCKED`, `CLOSED` when the database cannot answer
     */
    public async findByUID(uid: I): Promise<T | undefined> {
        const key = this.key(uid);
        await this.ready();
        let rows: StoredRow[];
        try {
            rows = await this.query<StoredRow>(`SELECT uid, doc FROM ${this.q} WHERE uid = $1`, [key]);
        } catch (e) {
            this.fail(e, key);
        }
        return rows.length ? this.decode(rows[0]) : undefined;
    }

    /**
     * Every value matching a query (all without one): in insertion order, or in the order of
     * `options.sort`, at most `options.limit`.
     * @param query core's MongoDB-like filter (see `FilterQuery`)
     * @param options limit and sort
     * @throws QueryError for an unknown operator or a bad shape, before the database is asked;
     *   StorageError when the database cannot answer or a matching document is malformed
     */
    public async findAll(query?: FilterQuery<T>, options: FindOptions = {}): Promise<T[]> {
        const plan = this.plan(query, options);
        await this.ready();
        let rows: StoredRow[];
        try {
            const limit = plan.limit !== undefined ? ` LIMIT ${plan.limit}` : '';
            rows = await this.query<StoredRow>(
                `SELECT uid, doc FROM ${this.q} WHERE ${plan.where} ORDER BY ${plan.orderBy}${limit}`,
                plan.params,
            );
        } catch (e) {
            this.fail(e);
        }
        return this.finish(rows, plan);
    }

    private _insertSQL(rows: number): string {
        const cols = this.columns();
        const names = ['uid', 'doc', ...cols.map((c) => quoteIdentifier(c.name, 'column'))];
        const width = names.length;
        const tuples: string[] = [];
        for (let r = 0; r < rows; r++) {
            const p = names.map((_, i) => `$${r * width + i + 1}${i === 1 ? '::jsonb' : ''}`);
            tuples.push(`(${p.join(', ')})`);
        }
        const updates = names
            .slice(1)
            .map((n) => `${n} = EXCLUDED.${n}`)
            .join(', ');
        return `INSERT INTO ${this.q} (${names.join(', ')}) VALUES ${tuples.join(', ')} ON CONFLICT (uid) DO UPDATE SET ${updates}`;
    }

    private _rowParams(uid: string, json: string, value: T): unknown[] {
        return [uid, json, ...this.columns().map((c) => c.value(value))];
    }

    /**
     * Store a value under a uid (its own transaction), replacing any stored value, which keeps
     * its place in insertion order.
     * @param uid the uid (a string, or a finite number stored as its text)
     * @param value the value, serialised with core's DataSerializer
     * @returns the value given
     * @throws SerializationError when the value cannot be serialised (nothing is written);
     *   StorageError `READ_ONLY`, `LOCKED`, `CONNECTION`, `INVALID_UID`...
     */
    public async insert(uid: I, value: T): Promise<T> {
        const key = this.key(uid);
        const json = this.encode(value);
        const params = this._rowParams(key, json, value);
        await this.ready();
        try {
            await this.query(this._insertSQL(1), params);
        } catch (e) {
            this.fail(e, key);
        }
        return value;
    }

    protected async _insertRows(rows: Map<string, { json: string; value: T }>): Promise<void> {
        const all = Array.from(rows, ([uid, r]) => this._rowParams(uid, r.json, r.value));
        const size = Math.max(1, Math.floor(this.options.batchSize ?? 500));
        await this.transaction(async (client) => {
            for (let i = 0; i < all.length; i += size) {
                const chunk = all.slice(i, i + size);
                await client.query(this._insertSQL(chunk.length), chunk.flat() as any[]);
            }
        });
    }

    protected async _deleteKey(key: string): Promise<void> {
        await this.query(`DELETE FROM ${this.q} WHERE uid = $1`, [key]);
    }

    /**
     * Delete every value matching a query (everything without one), in one transaction.
     * @param query core's MongoDB-like filter
     * @throws QueryError for an unknown operator (nothing is deleted); StorageError
     */
    public async deleteAll(query?: FilterQuery<T>): Promise<void> {
        const plan = this.plan(query);
        await this.ready();
        try {
            if (!plan.residual) {
                await this.query(`DELETE FROM ${this.q} WHERE ${plan.where}`, plan.params);
                return;
            }
            const residual = plan.residual;
            await this.transaction(async (client) => {
                const r = await client.query<StoredRow>(
                    `SELECT uid, doc FROM ${this.q} WHERE ${plan.where} FOR UPDATE`,
                    plan.params as any[],
                );
                const uids = r.rows.filter((row) => matchesQuery(this.decode(row), residual)).map((row) => row.uid);
                if (uids.length) await client.query(`DELETE FROM ${this.q} WHERE uid = ANY($1::text[])`, [uids]);
            });
        } catch (e) {
            this.fail(e);
        }
    }

    /**
     * The number of values matching a query (all without one).
     * @param query core's MongoDB-like filter
     * @throws QueryError for an unknown operator; StorageError
     */
    public async count(query?: FilterQuery<T>): Promise<number> {
        const plan = this.plan(query);
        await this.ready();
        let rows: StoredRow[];
        try {
            if (!plan.residual) {
                const r = await this.query<{ n: string }>(`SELECT count(*) AS n FROM ${this.q} WHERE ${plan.where}`, plan.params);
                return Number(r[0].n);
            }
            rows = await this.query<StoredRow>(`SELECT uid, doc FROM ${this.q} WHERE ${plan.where}`, plan.params);
        } catch (e) {
            this.fail(e);
        }
        return this.finish(rows, { ...plan, limitInProcess: undefined, sortInProcess: undefined }).length;
    }

    /**
     * A pg error as a StorageError: socket and DNS errors (`ECONNREFUSED`, `EAI_AGAIN`...),
     * SQLSTATE classes 08 and 28, `3D000` and `57P0x` are `CONNECTION`; `55P03`, `40P01`, `40001` `LOCKED`; `25006`
     * `READ_ONLY`; `42P01`, `3F000` `SCHEMA`; `XX001`, `XX002` `CORRUPT_DATABASE`; anything else
     * `QUERY`. OpenHPS errors pass through.
     */
    protected toStorageError(e: unknown, uid?: string): Error {
        if (e instanceof OpenHPSError) return e;
        const err = e as { code?: string; message?: string; errors?: { code?: string }[] };
        // node reports a refused dual-stack connect as an AggregateError of per-address errors
        const dbCode = typeof err?.code === 'string' ? err.code : err?.errors?.find((x) => typeof x?.code === 'string')?.code;
        const message = String(err?.message || dbCode || e);
        let code: StorageErrorCode = 'QUERY';
        if (
            dbCode &&
            (/^E[A-Z_]+$/.test(dbCode) ||
                dbCode.startsWith('08') ||
                dbCode.startsWith('28') ||
                dbCode === '3D000' ||
                dbCode.startsWith('57P'))
        ) {
            code = 'CONNECTION';
        } else if (!dbCode && /Connection terminated|timeout exceeded when trying to connect|connect/i.test(message)) {
            code = 'CONNECTION';
        } else if (dbCode === '55P03' || dbCode === '40P01' || dbCode === '40001') {
            code = 'LOCKED';
        } else if (dbCode === '25006') {
            code = 'READ_ONLY';
        } else if (dbCode === '42P01' || dbCode === '3F000') {
            code = 'SCHEMA';
        } else if (dbCode === 'XX001' || dbCode === 'XX002') {
            code = 'CORRUPT_DATABASE';
        }
        return new StorageError(code, `PostgreSQL (${this.table}): ${message}`, e, { table: this.table, uid, dbCode });
    }
}

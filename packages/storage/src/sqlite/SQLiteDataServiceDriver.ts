import Database from 'better-sqlite3';
import { matchesQuery, OpenHPSError } from '@openhps/core';
import type { Constructor, FilterQuery, FindOptions } from '@openhps/core';
import { SQLDataServiceDriver, StoredRow } from '../SQLDataServiceDriver';
import { SQLiteDialect } from './SQLiteDialect';
import { StorageError, StorageErrorCode } from '../StorageError';
import { defaultTableName, indexName, quoteIdentifier } from '../internal/naming';
import { defaultIndexes } from '../internal/defaultIndexes';

/** Options of a {@link SQLiteDataServiceDriver}. */
export interface SQLiteDriverOptions {
    /** The database file (created if missing), or `:memory:`. */
    file: string;
    /** The table; default the data type's serialised name in snake case (`data_object`). */
    table?: string;
    /**
     * Query paths to index (expression indexes on `json_extract`); a list is a composite index.
     * Default: the paths core's services query for the data type (`displayName`, `parentUID`,
     * `position.timestamp` for data objects; `createdTimestamp` for frames; `objectUID` +
     * `timestamp` for trajectories; `nodeUID` for node data).
     */
    indexes?: (string | string[])[];
    /** Open read-only: writes reject with `READ_ONLY`, a missing table with `SCHEMA`. Default false. */
    readonly?: boolean;
    /** How long (ms) to wait for another connection's lock before rejecting with `LOCKED`. Default 5000. */
    busyTimeout?: number;
    /**
     * `PRAGMA synchronous`. Default `NORMAL`: with WAL, a committed insert survives the process
     * being killed; `FULL` also survives power loss, at an fsync per commit.
     */
    synchronous?: 'OFF' | 'NORMAL' | 'FULL' | 'EXTRA';
    /** Use this open connection instead of opening `file` (it is not closed on destroy). */
    database?: Database.Database;
}

const CACHE_LIMIT = 256;

/**
 * The embedded data service driver: one SQLite file (WAL journal), one table per data type
 * with the uid as primary key and the serialised document as JSON text, expression indexes on
 * the fields queries use. Filters are translated to SQL (`json_extract` with type checks, every
 * value bound as a parameter); what SQL cannot express runs in process, so answers match the
 * memory driver's. Each insert is its own transaction; {@link insertMany} is one transaction.
 *
 * better-sqlite3 is synchronous: calls are short, and a transaction never spans an `await`.
 *
 * @example
 * ```ts
 * const model = await ModelBuilder.create()
 *     .addService(new DataObjectService(new SQLiteDataServiceDriver(DataObject, { file: 'objects.db' })))
 *     .from().to().build();
 * ```
 */
export class SQLiteDataServiceDriver<I = string, T = any> extends SQLDataServiceDriver<I, T> {
    /** The options given. */
    public readonly options: Readonly<SQLiteDriverOptions>;
    private readonly _table: string;
    private readonly _q: string;
    private readonly _dialect: SQLiteDialect;
    private _db?: Database.Database;
    private readonly _statements = new Map<string, Database.Statement>();

    /**
     * @param dataType the class of the stored values (subclasses are stored too)
     * @param options the file and table options
     */
    constructor(dataType: Constructor<T>, options: SQLiteDriverOptions) {
        const dialect = new SQLiteDialect();
        super(dataType, dialect);
        if (!options || typeof options.file !== 'string' || options.file === '') {
            throw new StorageError('CONNECTION', 'SQLiteDataServiceDriver needs a file (or ":memory:")');
        }
        this._dialect = dialect;
        this.options = { ...options };
        this._table = options.table ?? defaultTableName(dataType);
        this._q = quoteIdentifier(this._table);
    }

    /** The table the values are stored in. */
    public get table(): string {
        return this._table;
    }

    /** The open better-sqlite3 connection (undefined before open and after close). */
    public get database(): Database.Database | undefined {
        return this._db;
    }

    /** Open the file (WAL journal, the synchronous mode) and create the table and indexes. */
    protected async _open(): Promise<void> {
        const o = this.options;
        const readonly = o.readonly ?? false;
        const busy = o.busyTimeout ?? 5000;
        // better-sqlite3 checks `timeout` too, but its message names its own option, not this one
        if (!Number.isInteger(busy) || busy < 0 || busy > 2147483647)
            throw new StorageError(
                'SCHEMA',
                `Invalid busyTimeout ${typeof busy === 'string' ? JSON.stringify(busy) : busy}: a whole number of milliseconds from 0 to 2147483647`,
            );
        let db: Database.Database | undefined;
        try {
            db = o.database ?? new Database(o.file, { readonly, fileMustExist: readonly, timeout: busy });
            const sync = o.synchronous ?? 'NORMAL';
            if (!['OFF', 'NORMAL', 'FULL', 'EXTRA'].includes(sync))
                throw new StorageError('SCHEMA', `Invalid synchronous mode ${JSON.stringify(sync)}`);
            if (!readonly && o.file !== ':memory:') {
                const mode = db.pragma('journal_mode', { simple: true });
                if (String(mode).toLowerCase() !== 'wal') db.pragma('journal_mode = WAL');
            }
            db.pragma(`synchronous = ${sync}`);
            this._createSchema(db, readonly);
        } catch (e) {
            if (db && !o.database) db.close();
            throw e;
        }
        this._db = db;
    }

    private _createSchema(db: Database.Database, readonly: boolean): void {
        const info = db.prepare(`SELECT name FROM pragma_table_info(?)`).all(this._table) as { name: string }[];
        if (info.length === 0) {
            if (readonly)
                throw new StorageError('SCHEMA', `Table ${this._table} does not exist in ${this.options.file}`, undefined, {
                    table: this._table,
                });
        } else if (!info.some((c) => c.name === 'uid') || !info.some((c) => c.name === 'doc')) {
            throw new StorageError('SCHEMA', `Table ${this._table} exists without uid and doc columns`, undefined, { table: this._table });
        }
        if (readonly) return;
        const ddl: string[] = [];
        if (info.length === 0) ddl.push(`CREATE TABLE IF NOT EXISTS ${this._q} (uid TEXT PRIMARY KEY NOT NULL, doc TEXT NOT NULL)`);
        const existing = new Set(
            (db.prepare(`SELECT name FROM sqlite_master WHERE type = 'index' AND tbl_name = ?`).all(this._table) as { name: string }[]).map(
                (r) => r.name,
            ),
        );
        for (const index of this.options.indexes ?? defaultIndexes(this.dataType)) {
            const paths = Array.isArray(index) ? index : [index];
            const keys = paths.map((p) => {
                const k = this.translator.paths.resolve(p);
                if (!k)
                    throw new StorageError('SCHEMA', `Cannot index "${p}": it is not a stored member of ${this.dataType.name}`, undefined, {
                        table: this._table,
                    });
                return k;
            });
            const name = indexName(this._table, keys);
            if (existing.has(name)) continue;
            // the value and its JSON type: the type checks of a query are answered from the index too
            const terms = keys.flatMap((k) => [this._dialect.value(k), this._dialect.type(k)]);
            ddl.push(`CREATE INDEX IF NOT EXISTS ${quoteIdentifier(name, 'index')} ON ${this._q} (${terms.join(', ')})`);
        }
        if (ddl.length) db.transaction(() => ddl.forEach((s) => db.exec(s))).immediate();
    }

    /** Close the connection (unless it was given in the options). */
    protected async _close(): Promise<void> {
        this._statements.clear();
        const db = this._db;
        this._db = undefined;
        if (db && !this.options.database && db.open) db.close();
    }

    private _stmt(sql: string): Database.Statement {
        let s = this._statements.get(sql);
        if (!s) {
            if (!this._db)
                throw new StorageError('CLOSED', `The SQLite database of ${this._table} is not open`, undefined, { table: this._table });
            s = this._db.prepare(sql);
            if (this._statements.size >= CACHE_LIMIT) this._statements.delete(this._statements.keys().next().value as string);
            this._statements.set(sql, s);
        }
        return s;
    }

    private static _bind(params: unknown[]): Record<string, unknown> {
        const out: Record<string, unknown> = {};
        for (let i = 0; i < params.length; i++) out[`p${i + 1}`] = SQLiteDataServiceDriver._exact(params[i]);
        return out;
    }

    /**
     * A number as SQLite reads it from the stored JSON text. JSON.stringify writes an integer of
     * 2^53 and more in its shortest decimal form (2^60 as `1152921504606847000`), which SQLite
     * parses as that exact 64-bit integer, not as the double: bound as a double it would compare
     * unequal to itself. Such integers are bound as the same exact integer (a BigInt of that
     * text), so comparisons agree with the memory driver's. Other values are bound as they are.
     */
    private static _exact(v: unknown): unknown {
        if (typeof v !== 'number' || !Number.isInteger(v)) return v;
        const abs = Math.abs(v);
        return abs >= 2 ** 53 && abs < 2 ** 63 ? BigInt(String(v)) : v;
    }

    /**
     * The value stored under a uid, as a fresh instance of its class, or undefined.
     * @param uid the uid it was inserted with
     * @throws StorageError `MALFORMED_DOCUMENT` (naming the uid) when the stored document does not deserialise;
     *   `CONNECTION`, `LOCKED`, `CLOSED` when the database cannot answer
     */
    public async findByUID(uid: I): Promise<T | undefined> {
        await this.ready();
        const key = this.key(uid);
        let row: StoredRow | undefined;
        try {
            row = this._stmt(`SELECT uid, doc FROM ${this._q} WHERE uid = @p1`).get({ p1: key }) as StoredRow | undefined;
        } catch (e) {
            this.fail(e, key);
        }
        return row === undefined ? undefined : this.decode(row);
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
        try {
            const limit = plan.limit !== undefined ? ` LIMIT ${plan.limit}` : '';
            const sql = `SELECT uid, doc FROM ${this._q} WHERE ${plan.where} ORDER BY ${plan.orderBy}${limit}`;
            const rows = this._stmt(sql).iterate(SQLiteDataServiceDriver._bind(plan.params)) as IterableIterator<StoredRow>;
            try {
                return this.finish(rows, plan);
            } finally {
                rows.return?.();
            }
        } catch (e) {
            this.fail(e);
        }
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
        await this.ready();
        try {
            this._stmt(this._upsertSQL()).run({ p1: key, p2: json });
        } catch (e) {
            this.fail(e, key);
        }
        return value;
    }

    private _upsertSQL(): string {
        return `INSERT INTO ${this._q} (uid, doc) VALUES (@p1, @p2) ON CONFLICT(uid) DO UPDATE SET doc = excluded.doc`;
    }

    protected _insertRows(rows: Map<string, { json: string; value: T }>): void {
        const stmt = this._stmt(this._upsertSQL());
        this._db!.transaction(() => {
            for (const [uid, { json }] of rows) stmt.run({ p1: uid, p2: json });
        }).immediate();
    }

    protected _deleteKey(key: string): void {
        this._stmt(`DELETE FROM ${this._q} WHERE uid = @p1`).run({ p1: key });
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
                this._stmt(`DELETE FROM ${this._q} WHERE ${plan.where}`).run(SQLiteDataServiceDriver._bind(plan.params));
                return;
            }
            const select = this._stmt(`SELECT uid, doc FROM ${this._q} WHERE ${plan.where} ORDER BY rowid`);
            const del = this._stmt(`DELETE FROM ${this._q} WHERE uid = @p1`);
            const residual = plan.residual;
            this._db!.transaction(() => {
                for (const row of select.all(SQLiteDataServiceDriver._bind(plan.params)) as StoredRow[]) {
                    if (matchesQuery(this.decode(row), residual)) del.run({ p1: row.uid });
                }
            }).immediate();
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
        try {
            if (!plan.residual) {
                const r = this._stmt(`SELECT count(*) AS n FROM ${this._q} WHERE ${plan.where}`).get(
                    SQLiteDataServiceDriver._bind(plan.params),
                ) as { n: number };
                return r.n;
            }
            const rows = this._stmt(`SELECT uid, doc FROM ${this._q} WHERE ${plan.where}`).iterate(
                SQLiteDataServiceDriver._bind(plan.params),
            ) as IterableIterator<StoredRow>;
            return this.finish(rows, { ...plan, limitInProcess: undefined, sortInProcess: undefined }).length;
        } catch (e) {
            this.fail(e);
        }
    }

    /**
     * A better-sqlite3 error as a StorageError: `SQLITE_BUSY`/`SQLITE_LOCKED` are `LOCKED`,
     * `SQLITE_READONLY*` `READ_ONLY`, `SQLITE_CANTOPEN` and a missing folder `CONNECTION`,
     * `SQLITE_NOTADB`/`SQLITE_CORRUPT` `CORRUPT_DATABASE`, a JSON function failing on a stored
     * document `MALFORMED_DOCUMENT`; anything else `QUERY`. OpenHPS errors pass through.
     */
    protected toStorageError(e: unknown, uid?: string): Error {
        if (e instanceof OpenHPSError) return e;
        const err = e as { code?: string; message?: string };
        const dbCode = typeof err?.code === 'string' ? err.code : undefined;
        const message = String(err?.message ?? e);
        let code: StorageErrorCode = 'QUERY';
        if (dbCode?.startsWith('SQLITE_BUSY') || dbCode?.startsWith('SQLITE_LOCKED')) code = 'LOCKED';
        else if (dbCode?.startsWith('SQLITE_READONLY')) code = 'READ_ONLY';
        else if (dbCode?.startsWith('SQLITE_CANTOPEN') || dbCode === 'SQLITE_PERM' || dbCode === 'SQLITE_AUTH') code = 'CONNECTION';
        else if (dbCode === 'SQLITE_NOTADB' || dbCode?.startsWith('SQLITE_CORRUPT')) code = 'CORRUPT_DATABASE';
        else if (/malformed JSON/i.test(message)) code = 'MALFORMED_DOCUMENT';
        else if (e instanceof TypeError && /directory does not exist|Cannot open database/i.test(message)) code = 'CONNECTION';
        return new StorageError(code, `SQLite (${this.options.file}, table ${this._table}): ${message}`, e, {
            table: this._table,
            uid,
            dbCode,
        });
    }
}

import { DataSerializer, DataServiceDriver, matchesQuery, OpenHPSError } from '@openhps/core';
import type { Constructor, FilterQuery, FindOptions } from '@openhps/core';
import { QueryTranslator, SQLQueryPlan } from './query/QueryTranslator';
import type { SQLDialect, SQLField } from './query/SQLDialect';
import { StorageError } from './StorageError';
import { sortInProcess } from './internal/sortInProcess';

/** A stored row: the uid and the document (JSON text, or an already parsed object). */
export interface StoredRow {
    /** The uid column. */
    uid: string;
    /** The document column: JSON text (SQLite) or parsed JSONB (PostgreSQL). */
    doc: string | object;
}

/**
 * What the SQL drivers share: opening on the service's `build` and closing on `destroy`,
 * query translation ({@link QueryTranslator}), (de)serialisation with core's `DataSerializer`,
 * typed errors, and the in-process part of a query that SQL cannot express.
 *
 * Values are stored as their serialised JSON, so a stored object comes back as a fresh instance
 * of its registered class (with only its serialisable members). Without a query or sort, rows
 * come back in insertion order (replacing a value keeps its place), as in the memory driver.
 */
export abstract class SQLDataServiceDriver<I = string, T = any> extends DataServiceDriver<I, T> {
    /** Translates filters into this driver's SQL. */
    protected readonly translator: QueryTranslator;
    private _opening?: Promise<void>;
    private _closed = false;
    private readonly _plain: boolean;

    /**
     * @param dataType the class of the stored values
     * @param dialect the SQL dialect of the database
     * @param columns document paths (joined keys) mirrored in typed columns
     */
    constructor(dataType: Constructor<T>, dialect: SQLDialect, columns?: Record<string, SQLField['column']>) {
        super(dataType);
        this.translator = new QueryTranslator(dialect, dataType, columns);
        this._plain = !DataSerializer.isRegistered(dataType);
        this.on('build', () => this.open());
        this.on('destroy', () => this.close());
    }

    /** The table the values are stored in (qualified with its schema where there is one). */
    public abstract get table(): string;

    /**
     * Open the database (create the table and its indexes if needed). Called on the service's
     * `build`; also called by the first operation if nobody built the service. Idempotent.
     * @throws StorageError (`CONNECTION`, `LOCKED`, `READ_ONLY`, `CORRUPT_DATABASE`, `SCHEMA`)
     */
    public open(): Promise<void> {
        if (this._closed) return Promise.reject(this._closedError());
        if (!this._opening) {
            this._opening = this._open().catch((e) => {
                this._opening = undefined;
                throw this.toStorageError(e);
            });
        }
        return this._opening;
    }

    /** Close the database (on the service's `destroy`). Later operations reject with `CLOSED`. */
    public async close(): Promise<void> {
        if (this._closed) return;
        this._closed = true;
        if (!this._opening) return;
        try {
            await this._opening;
        } catch {
            return;
        }
        await this._close();
    }

    /** Whether {@link close} was called. */
    public get closed(): boolean {
        return this._closed;
    }

    /** Connect, create the schema. */
    protected abstract _open(): Promise<void>;
    /** Disconnect. */
    protected abstract _close(): Promise<void>;
    /** Turn a database error into a {@link StorageError} (OpenHPS errors pass through). */
    protected abstract toStorageError(e: unknown, uid?: string): Error;

    /** Wait until the database is open. */
    protected async ready(): Promise<void> {
        if (this._closed) throw this._closedError();
        if (this._opening) await this._opening;
        else await this.open();
    }

    private _closedError(): StorageError {
        return new StorageError('CLOSED', `The ${this.constructor.name} for ${this.table} was closed`, undefined, { table: this.table });
    }

    /** Validate and translate a query. @throws QueryError */
    protected plan(query?: FilterQuery<T>, options?: FindOptions): SQLQueryPlan {
        return this.translator.translate(query, options);
    }

    /** The uid as stored (strings; finite numbers are stored as their decimal text). */
    protected key(uid: I): string {
        if (typeof uid === 'string') return uid;
        if (typeof uid === 'number' && Number.isFinite(uid)) return String(uid);
        throw new StorageError('INVALID_UID', `A uid must be a string or a finite number, got ${typeof uid}`, undefined, {
            table: this.table,
        });
    }

    /** The document of a value (JSON text). SerializationErrors propagate unchanged. */
    protected encode(value: T): string {
        return this._plain ? JSON.stringify(value) : DataSerializer.stringify(value);
    }

    /**
     * The value of a stored document.
     * @throws StorageError `MALFORMED_DOCUMENT` naming the uid, with the parse or deserialisation error as cause
     */
    protected decode(row: StoredRow): T {
        try {
            const json = typeof row.doc === 'string' ? JSON.parse(row.doc) : row.doc;
            if (json === null || typeof json !== 'object' || Array.isArray(json))
                throw new TypeError(
                    `expected a JSON object, got ${json === null ? 'null' : Array.isArray(json) ? 'an array' : typeof json}`,
                );
            return this._plain ? json : DataSerializer.deserialize<T>(json, this.dataType);
        } catch (e) {
            throw new StorageError(
                'MALFORMED_DOCUMENT',
                `Stored document "${row.uid}" in ${this.table} is malformed: ${(e as Error)?.message ?? e}`,
                e,
                { table: this.table, uid: row.uid },
            );
        }
    }

    /**
     * Decode rows (in SQL order) and apply the parts of a plan that run in process: the residual
     * filter, the sort and the limit. Stops reading rows as soon as the limit is reached.
     */
    protected finish(rows: Iterable<StoredRow>, plan: SQLQueryPlan): T[] {
        let out: T[] = [];
        const early = plan.sortInProcess ? undefined : plan.limitInProcess;
        const stopAt = early !== undefined && Number.isInteger(early) && early >= 0 ? early : undefined;
        if (stopAt === 0) return [];
        for (const row of rows) {
            const value = this.decode(row);
            if (plan.residual && !matchesQuery(value, plan.residual)) continue;
            out.push(value);
            if (stopAt !== undefined && out.length >= stopAt) break;
        }
        if (plan.sortInProcess) out = sortInProcess(out, plan.sortInProcess);
        if (plan.limitInProcess !== undefined) out = out.slice(0, plan.limitInProcess);
        return out;
    }

    /** Rethrow anything as a typed error. */
    protected fail(e: unknown, uid?: string): never {
        if (e instanceof OpenHPSError) throw e;
        throw this.toStorageError(e, uid);
    }

    /**
     * The first value matching a query (in insertion order, or in the order of `options.sort`).
     * @param query core's MongoDB-like filter
     * @param options the sort (a limit is replaced by 1)
     * @throws QueryError, StorageError as {@link findAll}
     */
    public async findOne(query?: FilterQuery<T>, options: FindOptions = {}): Promise<T | undefined> {
        const all = await this.findAll(query, { ...options, limit: 1 });
        return all[0];
    }

    /**
     * Store many values in one transaction: either all of them are stored, or (on any error)
     * none. A uid given twice keeps its first place and its last value, as sequential inserts would.
     * Every value is serialised before the database is touched (a bad value aborts the batch).
     * @param entries uid and value pairs
     * @returns the values, in the order given
     * @throws SerializationError (before anything is written), StorageError (the transaction is rolled back)
     */
    public async insertMany(entries: Iterable<[I, T]>): Promise<T[]> {
        const rows = new Map<string, { json: string; value: T }>();
        const values: T[] = [];
        for (const [uid, value] of entries) {
            rows.set(this.key(uid), { json: this.encode(value), value });
            values.push(value);
        }
        await this.ready();
        try {
            await this._insertRows(rows);
        } catch (e) {
            this.fail(e);
        }
        return values;
    }

    /** Upsert serialised rows (key -> JSON document and value) in one transaction. */
    protected abstract _insertRows(rows: Map<string, { json: string; value: T }>): Promise<void> | void;

    /**
     * Delete the value stored under a uid (an unknown uid is not an error).
     * @param uid the uid it was inserted with
     * @throws StorageError when the database cannot delete it
     */
    public async delete(uid: I): Promise<void> {
        const key = this.key(uid);
        await this.ready();
        try {
            await this._deleteKey(key);
        } catch (e) {
            this.fail(e, key);
        }
    }

    /** Delete the row of a key. */
    protected abstract _deleteKey(key: string): Promise<void> | void;
}

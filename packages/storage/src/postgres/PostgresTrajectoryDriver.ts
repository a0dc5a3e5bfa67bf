import type { PoolClient } from 'pg';
import { InvalidValueError, LengthUnit, TrajectoryEntry } from '@openhps/core';
import type { FilterQuery } from '@openhps/core';
import { PostgresColumn, PostgresDataServiceDriver, PostgresDriverOptions } from './PostgresDataServiceDriver';
import { StorageError } from '../StorageError';
import { indexName, quoteIdentifier } from '../internal/naming';
import type { StoredRow } from '../SQLDataServiceDriver';

/** Options of a {@link PostgresTrajectoryDriver}. */
export interface PostgresTrajectoryDriverOptions extends Omit<PostgresDriverOptions, 'indexes'> {
    /**
     * Store a PostGIS `geometry(PointZ)` column with a GiST index: `'auto'` (the default) when
     * the `postgis` extension is available on the server, `true` to require it, `false` for
     * plain x/y/z columns only.
     */
    postgis?: boolean | 'auto';
}

/** An axis-aligned box; `z` bounds are optional (a 2D box ignores height). */
export interface BoundingBox {
    /** The lowest corner. */
    min: { x: number; y: number; z?: number };
    /** The highest corner. */
    max: { x: number; y: number; z?: number };
    /** The unit of the coordinates. Default metres. */
    unit?: LengthUnit;
}

/** Narrows a trajectory query. */
export interface TrajectoryQueryOptions {
    /** Only this object's positions. */
    objectUID?: string;
    /** Only positions at or after this timestamp (TimeService unit). */
    start?: number;
    /** Only positions at or before this timestamp. */
    end?: number;
    /** At most this many entries. */
    limit?: number;
}

/**
 * A `TrajectoryService` driver on PostgreSQL: one row per object and time, with the
 * object uid and timestamp in their own columns (indexed together), the position in metres in
 * the global space as x/y/z columns (ECEF for geographical positions) and, when PostGIS is
 * available, a `geometry(PointZ)` generated from them with a GiST index. Besides the generic
 * queries of every driver (which use these columns for `objectUID` and `timestamp`), it answers
 * time-range and bounding-box queries.
 *
 * @example
 * ```ts
 * const trajectories = new PostgresTrajectoryDriver({ connection: { host: '127.0.0.1', database: 'openhps' } });
 * const model = await ModelBuilder.create().addService(new TrajectoryService(trajectories)).from().to().build();
 * const inRoom = await trajectories.findInBoundingBox({ min: { x: 0, y: 0 }, max: { x: 4, y: 3 } }, { start: t0 });
 * ```
 */
export class PostgresTrajectoryDriver extends PostgresDataServiceDriver<string, TrajectoryEntry> {
    private _postgis = false;
    private readonly _postgisOption: boolean | 'auto';

    /**
     * @param options connection, schema and table (default `trajectory`) options
     */
    constructor(options: PostgresTrajectoryDriverOptions = {}) {
        super(
            TrajectoryEntry,
            { table: 'trajectory', ...options, indexes: [] },
            {
                objectUID: { sql: 'object_uid', type: 'string' },
                timestamp: { sql: 'ts', type: 'number' },
            },
        );
        this._postgisOption = options.postgis ?? 'auto';
    }

    /** Whether positions are also stored as PostGIS geometry (known once open). */
    public get usesPostGIS(): boolean {
        return this._postgis;
    }

    /** The object uid, timestamp and x/y/z (metres) columns. */
    protected columns(): PostgresColumn<TrajectoryEntry>[] {
        const xyz = (e: TrajectoryEntry) => {
            try {
                const v = e.position?.toVector3(LengthUnit.METER);
                return v && v.isFinite() ? v : undefined;
            } catch {
                return undefined;
            }
        };
        return [
            { name: 'object_uid', type: 'text', value: (e) => (typeof e.objectUID === 'string' ? e.objectUID : null) },
            { name: 'ts', type: 'double precision', value: (e) => (Number.isFinite(e.timestamp) ? e.timestamp : null) },
            { name: 'x', type: 'double precision', value: (e) => xyz(e)?.x ?? null },
            { name: 'y', type: 'double precision', value: (e) => xyz(e)?.y ?? null },
            { name: 'z', type: 'double precision', value: (e) => xyz(e)?.z ?? null },
        ];
    }

    /** Indexes on (object, time), time and (x, y); the PostGIS column and its GiST index when available. */
    protected async createExtras(client: PoolClient): Promise<void> {
        const t = this.tableName;
        await client.query(
            `CREATE INDEX IF NOT EXISTS ${quoteIdentifier(indexName(t, [['object_uid'], ['ts']]), 'index')} ON ${this.q} (object_uid, ts)`,
        );
        await client.query(`CREATE INDEX IF NOT EXISTS ${quoteIdentifier(indexName(t, [['ts']]), 'index')} ON ${this.q} (ts)`);
        await client.query(`CREATE INDEX IF NOT EXISTS ${quoteIdentifier(indexName(t, [['x'], ['y']]), 'index')} ON ${this.q} (x, y)`);
        const geom = await client.query(
            `SELECT 1 FROM information_schema.columns WHERE table_schema = $1 AND table_name = $2 AND column_name = 'geom'`,
            [this.schema, t],
        );
        if (geom.rows.length) {
            this._postgis = true;
            return;
        }
        if (this._postgisOption === false) return;
        const available = await client.query(`SELECT 1 FROM pg_available_extensions WHERE name = 'postgis'`);
        if (!available.rows.length) {
            if (this._postgisOption === true)
                throw new StorageError(
                    'SCHEMA',
                    'PostGIS was required but the postgis extension is not available on this server',
                    undefined,
                    { table: this.table },
                );
            return;
        }
        await client.query('SAVEPOINT openhps_postgis');
        try {
            await client.query('CREATE EXTENSION IF NOT EXISTS postgis');
            await client.query(
                `ALTER TABLE ${this.q} ADD COLUMN IF NOT EXISTS geom geometry(PointZ) ` +
                    `GENERATED ALWAYS AS (CASE WHEN x IS NULL OR y IS NULL OR z IS NULL THEN NULL ELSE ST_MakePoint(x, y, z) END) STORED`,
            );
            await client.query(
                `CREATE INDEX IF NOT EXISTS ${quoteIdentifier(indexName(t, [['geom']]), 'index')} ON ${this.q} USING gist (geom gist_geometry_ops_nd)`,
            );
            await client.query('RELEASE SAVEPOINT openhps_postgis');
            this._postgis = true;
        } catch (e) {
            await client.query('ROLLBACK TO SAVEPOINT openhps_postgis');
            if (this._postgisOption === true) throw e;
        }
    }

    /**
     * Entries in a time range, oldest first (then in insertion order).
     * @param start first timestamp (inclusive), or undefined
     * @param end last timestamp (inclusive), or undefined
     * @param options only one object, at most `limit` entries
     */
    public findInTimeRange(
        start?: number,
        end?: number,
        options: Omit<TrajectoryQueryOptions, 'start' | 'end'> = {},
    ): Promise<TrajectoryEntry[]> {
        const query: FilterQuery<TrajectoryEntry> = {};
        if (options.objectUID !== undefined) query.objectUID = options.objectUID;
        const ts: Record<string, number> = {};
        if (start !== undefined) ts.$gte = start;
        if (end !== undefined) ts.$lte = end;
        query.timestamp = start !== undefined || end !== undefined ? ts : { $gte: -Infinity };
        return this.findAll(query, { sort: [['timestamp', 1]], limit: options.limit });
    }

    /**
     * Entries whose position lies in a box (bounds inclusive), ordered by object, then time.
     * Coordinates are compared in metres in the global space; with PostGIS the GiST index
     * narrows the search and the columns decide exactly.
     * @param box the bounds (z optional)
     * @param options only one object, a time range, a limit
     * @throws InvalidValueError for non-finite bounds or a min above its max
     */
    public async findInBoundingBox(box: BoundingBox, options: TrajectoryQueryOptions = {}): Promise<TrajectoryEntry[]> {
        const unit = box.unit ?? LengthUnit.METER;
        const m = (v: number) => (unit === LengthUnit.METER ? v : unit.convert(v, LengthUnit.METER));
        const axes: ('x' | 'y' | 'z')[] = box.min.z !== undefined && box.max.z !== undefined ? ['x', 'y', 'z'] : ['x', 'y'];
        const params: unknown[] = [];
        const bind = (v: unknown) => `$${params.push(v)}`;
        const where: string[] = [];
        const lo: number[] = [];
        const hi: number[] = [];
        for (const a of axes) {
            const min = box.min[a] as number;
            const max = box.max[a] as number;
            if (!Number.isFinite(min) || !Number.isFinite(max))
                throw new InvalidValueError(`Bounding box ${a} bounds must be finite numbers`);
            if (min > max) throw new InvalidValueError(`Bounding box min.${a} (${min}) is above max.${a} (${max})`);
            lo.push(m(min));
            hi.push(m(max));
        }
        await this.ready();
        if (this._postgis) {
            if (axes.length === 3) {
                where.push(
                    `geom &&& ST_3DMakeBox(ST_MakePoint(${bind(lo[0])}, ${bind(lo[1])}, ${bind(lo[2])}), ST_MakePoint(${bind(hi[0])}, ${bind(hi[1])}, ${bind(hi[2])}))`,
                );
            } else {
                where.push(`geom && ST_MakeEnvelope(${bind(lo[0])}, ${bind(lo[1])}, ${bind(hi[0])}, ${bind(hi[1])})`);
            }
        }
        axes.forEach((a, i) => where.push(`${a} BETWEEN ${bind(lo[i])}::float8 AND ${bind(hi[i])}::float8`));
        if (options.objectUID !== undefined) where.push(`object_uid = ${bind(options.objectUID)}`);
        if (options.start !== undefined) where.push(`ts >= ${bind(options.start)}::float8`);
        if (options.end !== undefined) where.push(`ts <= ${bind(options.end)}::float8`);
        const limit = options.limit !== undefined && Number.isInteger(options.limit) && options.limit >= 0 ? ` LIMIT ${options.limit}` : '';
        let rows: StoredRow[];
        try {
            rows = await this.query<StoredRow>(
                `SELECT uid, doc FROM ${this.q} WHERE ${where.join(' AND ')} ORDER BY object_uid, ts, seq${limit}`,
                params,
            );
        } catch (e) {
            this.fail(e);
        }
        return rows.map((r) => this.decode(r));
    }
}

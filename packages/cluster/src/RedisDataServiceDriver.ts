import type { Redis, RedisOptions } from 'ioredis';
import { DataSerializer, DataServiceDriver, FilterQuery, FindOptions, getPath, matchesQuery, validateQuery } from '@openhps/core';
import type { Constructor } from '@openhps/core';
import { ClusterError } from './ClusterError';

/** Options of a {@link RedisDataServiceDriver}. */
export interface RedisDriverOptions {
    /** `redis://host:6379/0`. Default `redis://127.0.0.1:6379`. */
    url?: string;
    /** ioredis options (password, TLS, db), merged over the url. */
    redis?: RedisOptions;
    /** Key prefix of this data type's values. Default `openhps:<serialised type name>:`. */
    prefix?: string;
}

/**
 * A data service driver on Redis (ioredis): one key per value (`prefix + uid`, the serialised
 * JSON), for state that many processes read and write per frame, such as the node data of a
 * clustered model. Lookups by uid are one round trip; queries (`findAll`, `count` with a filter)
 * scan the prefix and filter in process, so keep them for small sets.
 *
 * @example
 * ```ts
 * new ClusterNodeDataService(new RedisDataServiceDriver(NodeData, { url: 'redis://127.0.0.1:6379' }))
 * ```
 */
export class RedisDataServiceDriver<I = string, T = any> extends DataServiceDriver<I, T> {
    /** The key prefix. */
    public readonly prefix: string;
    private _client?: Redis;
    private _closed = false;

    constructor(
        dataType: Constructor<T>,
        public readonly options: RedisDriverOptions = {},
    ) {
        super(dataType);
        this.prefix = options.prefix ?? `openhps:${DataSerializer.typeName(dataType) ?? dataType.name}:`;
        this.on('build', () => this.open());
        this.on('destroy', () => this.close());
    }

    /** Connect (on the service's `build`; also on the first operation). @throws ClusterError `CONNECTION` */
    public async open(): Promise<Redis> {
        if (this._closed) throw new ClusterError('CLOSED', `the Redis driver of ${this.prefix} was closed`);
        if (this._client) return this._client;
        const { default: IORedis } = await import('ioredis');
        const client = new IORedis(this.options.url ?? 'redis://127.0.0.1:6379', {
            lazyConnect: true,
            maxRetriesPerRequest: 3,
            ...this.options.redis,
        });
        client.on('error', () => undefined);
        try {
            await client.connect();
        } catch (e) {
            client.disconnect();
            throw new ClusterError(
                'CONNECTION',
                `cannot connect to Redis at ${this.options.url ?? 'redis://127.0.0.1:6379'}: ${(e as Error).message}`,
                e,
            );
        }
        this._client = client;
        return client;
    }

    /** Disconnect. Later operations reject with `CLOSED`. */
    public async close(): Promise<void> {
        this._closed = true;
        const c = this._client;
        this._client = undefined;
        if (c) await c.quit().catch(() => c.disconnect());
    }

    private client(): Promise<Redis> {
        return this._client ? Promise.resolve(this._client) : this.open();
    }

    private decode(text: string | null): T | undefined {
        return text === null ? undefined : (DataSerializer.parse(text) as T);
    }

    /** The value with a uid, or undefined. */
    public async findByUID(uid: I): Promise<T | undefined> {
        return this.decode(await (await this.client()).get(this.prefix + String(uid)));
    }

    /** Every key of this prefix with its value. */
    private async entries(): Promise<[string, T][]> {
        const c = await this.client();
        const keys: string[] = [];
        let cursor = '0';
        do {
            const [next, found] = await c.scan(cursor, 'MATCH', `${this.prefix}*`, 'COUNT', 1000);
            cursor = next;
            keys.push(...found);
        } while (cursor !== '0');
        const out: [string, T][] = [];
        for (let i = 0; i < keys.length; i += 500) {
            const chunk = keys.slice(i, i + 500);
            const values = await c.mget(...chunk);
            values.forEach((v, k) => {
                const value = this.decode(v);
                if (value !== undefined) out.push([chunk[k], value]);
            });
        }
        return out;
    }

    private async all(): Promise<T[]> {
        return (await this.entries()).map(([, v]) => v);
    }

    /** The first value that matches (in process). */
    public async findOne(query?: FilterQuery<T>, options?: FindOptions): Promise<T | undefined> {
        return (await this.findAll(query, { ...options, limit: 1 }))[0];
    }

    /** The values that match (scan and filter in process). @throws QueryError for a bad query (before Redis is asked) */
    public async findAll(query?: FilterQuery<T>, options?: FindOptions): Promise<T[]> {
        if (query) validateQuery(query);
        let values = await this.all();
        if (query) values = values.filter((v) => matchesQuery(v, query));
        for (const [path, dir] of [...(options?.sort ?? [])].reverse()) {
            values.sort((a, b) => {
                const x = getPath(a, path) as any;
                const y = getPath(b, path) as any;
                return x === y ? 0 : (x < y ? -1 : 1) * dir;
            });
        }
        return options?.limit !== undefined ? values.slice(0, options.limit) : values;
    }

    /** Store a value (one SET). */
    public async insert(uid: I, value: T): Promise<T> {
        await (await this.client()).set(this.prefix + String(uid), DataSerializer.stringify(value));
        return value;
    }

    /** Remove a value. */
    public async delete(uid: I): Promise<void> {
        await (await this.client()).del(this.prefix + String(uid));
    }

    /** Remove the values that match (all without a query). @throws QueryError for a bad query (nothing is removed) */
    public async deleteAll(query?: FilterQuery<T>): Promise<void> {
        if (query) validateQuery(query);
        const c = await this.client();
        const keys = (await this.entries()).filter(([, v]) => !query || matchesQuery(v, query)).map(([k]) => k);
        for (let i = 0; i < keys.length; i += 500) await c.del(...keys.slice(i, i + 500));
    }

    /** How many values match. */
    public async count(query?: FilterQuery<T>): Promise<number> {
        if (!query) {
            let n = 0;
            const c = await this.client();
            let cursor = '0';
            do {
                const [next, found] = await c.scan(cursor, 'MATCH', `${this.prefix}*`, 'COUNT', 1000);
                cursor = next;
                n += found.length;
            } while (cursor !== '0');
            return n;
        }
        return (await this.findAll(query)).length;
    }
}

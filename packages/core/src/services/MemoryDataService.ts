import { DataServiceDriver, DataServiceOptions, FindOptions } from './DataServiceDriver';
import { FilterQuery, getPath, matchesQuery, validateQuery } from './Query';
import { deepClone } from '../utils/deepClone';
import type { Constructor } from '../serialization/metadata';

/**
 * The in-memory data service driver (the default). Values are copied on insert and on read,
 * so nobody can change stored data behind the service's back.
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .addService(new DataObjectService(new MemoryDataService(DataObject)))
 * ```
 */
export class MemoryDataService<I = string, T = any> extends DataServiceDriver<I, T> {
    protected _data: Map<I, T> = new Map();

    constructor(dataType: Constructor<T>, options?: DataServiceOptions) {
        super(dataType, options);
    }

    public async findByUID(uid: I): Promise<T | undefined> {
        const v = this._data.get(uid);
        return v === undefined ? undefined : deepClone(v);
    }

    public async findOne(query?: FilterQuery<T>, options: FindOptions = {}): Promise<T | undefined> {
        const all = await this.findAll(query, { ...options, limit: 1 });
        return all[0];
    }

    public async findAll(query?: FilterQuery<T>, options: FindOptions = {}): Promise<T[]> {
        if (query) validateQuery(query);
        let out: T[] = [];
        for (const v of this._data.values()) if (!query || matchesQuery(v, query)) out.push(v);
        if (options.sort) {
            const sort = options.sort;
            out = out.slice().sort((a, b) => {
                for (const [path, dir] of sort) {
                    const x = getPath(a, path) as any,
                        y = getPath(b, path) as any;
                    if (x < y) return -dir;
                    if (x > y) return dir;
                }
                return 0;
            });
        }
        if (options.limit !== undefined) out = out.slice(0, options.limit);
        return out.map((v) => deepClone(v));
    }

    public async insert(uid: I, value: T): Promise<T> {
        this._data.set(uid, deepClone(value));
        return value;
    }

    public async delete(uid: I): Promise<void> {
        this._data.delete(uid);
    }

    public async deleteAll(query?: FilterQuery<T>): Promise<void> {
        if (!query) {
            this._data.clear();
            return;
        }
        validateQuery(query);
        for (const [k, v] of this._data) if (matchesQuery(v, query)) this._data.delete(k);
    }

    public async count(query?: FilterQuery<T>): Promise<number> {
        if (!query) return this._data.size;
        validateQuery(query);
        let n = 0;
        for (const v of this._data.values()) if (matchesQuery(v, query)) n++;
        return n;
    }
}

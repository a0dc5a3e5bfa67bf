import { Service } from './Service';
import type { FilterQuery } from './Query';
import type { Constructor } from '../serialization/metadata';

/** Options of a find query. */
export interface FindOptions {
    /** Maximum number of results. */
    limit?: number;
    /** Sort by a dotted path: 1 ascending, -1 descending. */
    sort?: [string, 1 | -1][];
}

/** Settings of a {@link DataServiceDriver}, read by the driver that defines them. */
export interface DataServiceOptions {
    [key: string]: any;
}

/**
 * The storage behind a {@link DataService}: in memory ({@link MemoryDataService}), SQLite,
 * PostgreSQL... A driver stores values of one data type by identifier. Implement every method
 * to add a database.
 */
export abstract class DataServiceDriver<I = string, T = any> extends Service {
    /** The class of the values stored. */
    public readonly dataType: Constructor<T>;
    /** The driver's settings (connection details and the like; each driver documents its own). */
    protected options: DataServiceOptions;

    constructor(dataType: Constructor<T>, options: DataServiceOptions = {}) {
        super();
        this.dataType = dataType;
        this.options = options;
    }

    public abstract findByUID(uid: I): Promise<T | undefined>;
    public abstract findOne(query?: FilterQuery<T>, options?: FindOptions): Promise<T | undefined>;
    public abstract findAll(query?: FilterQuery<T>, options?: FindOptions): Promise<T[]>;
    public abstract insert(uid: I, value: T): Promise<T>;
    public abstract delete(uid: I): Promise<void>;
    public abstract deleteAll(query?: FilterQuery<T>): Promise<void>;
    public abstract count(query?: FilterQuery<T>): Promise<number>;
}

import { Service } from './Service';
import { DataServiceDriver, FindOptions } from './DataServiceDriver';
import type { FilterQuery } from './Query';
import type { Constructor } from '../serialization/metadata';

/**
 * A service that stores values of one data type (data objects, frames, node state,
 * trajectories) through a driver. Emits `insert` (uid, value), `delete` (uid) and `deleteAll` (query).
 *
 * @example
 * ```ts
 * const service = model.findDataService(DataObject);
 * service.on('insert', (uid, object) => console.log(uid, object.getPosition()));
 * await service.findAll({ 'position.x': { $gt: 1 } });
 * ```
 */
export class DataService<I = string, T = any> extends Service {
    /** The storage driver. */
    public readonly driver: DataServiceDriver<I, T>;

    constructor(driver: DataServiceDriver<I, T>) {
        super();
        this.driver = driver;
        this.on('build', () => {
            this.driver.model ??= this.model; // a driver reads the model's clock and logger as its service does
            return this.driver.emitAsync('build');
        });
        this.on('destroy', () => this.driver.emitAsync('destroy'));
    }

    /** The class of the stored values. */
    public get dataType(): Constructor<T> {
        return this.driver.dataType;
    }

    /** The value with a uid, or undefined. */
    public findByUID(uid: I): Promise<T | undefined> {
        return this.driver.findByUID(uid);
    }

    /** The first value matching a query. */
    public findOne(query?: FilterQuery<T>, options?: FindOptions): Promise<T | undefined> {
        return this.driver.findOne(query, options);
    }

    /** Every value matching a query (all without one). */
    public findAll(query?: FilterQuery<T>, options?: FindOptions): Promise<T[]> {
        return this.driver.findAll(query, options);
    }

    /** Store a value under a uid (replacing any), then emit `insert`. */
    public async insert(uid: I, value: T): Promise<T> {
        const stored = await this.driver.insert(uid, value);
        if (this.listenerCount('insert')) this.emit('insert', uid, stored);
        return stored;
    }

    /** Delete a value, then emit `delete`. */
    public async delete(uid: I): Promise<void> {
        await this.driver.delete(uid);
        this.emit('delete', uid);
    }

    /** Delete every value (matching a query), then emit `deleteAll` (query). */
    public async deleteAll(query?: FilterQuery<T>): Promise<void> {
        await this.driver.deleteAll(query);
        this.emit('deleteAll', query);
    }

    /** Number of values (matching a query). */
    public count(query?: FilterQuery<T>): Promise<number> {
        return this.driver.count(query);
    }
}

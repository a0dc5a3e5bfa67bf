import { DataService } from './DataService';
import { MemoryDataService } from './MemoryDataService';
import type { DataServiceDriver } from './DataServiceDriver';
import { InvalidValueError } from '../utils/errors';

/**
 * A data service of key -> value (upstream 1.x's KeyValueDataService): settings, labels and
 * other values a model (its nodes, its workers) shares by name. It is found by its uid
 * (`model.findDataService('settings')`) and stores through a driver, in memory by default, so
 * values are copied in and out as every data service's are.
 *
 * @example
 * ```ts
 * const model = await ModelBuilder.create().addService(new KeyValueDataService('settings')).from().to().build();
 * const settings = model.findDataService<KeyValueDataService>('settings');
 * await settings.setValue('displayName', 'Maxim');
 * await settings.getValue('displayName'); // 'Maxim'
 * ```
 */
export class KeyValueDataService<T = any> extends DataService<string, T> {
    /**
     * @param uid the service's uid, the name `findDataService` finds it by (default a random uid)
     * @param driver the storage driver (default an in-memory driver)
     */
    constructor(uid?: string, driver: DataServiceDriver<string, T> = new MemoryDataService<string, T>(Object as any)) {
        super(driver);
        if (uid !== undefined) this.uid = uid;
    }

    /**
     * Store a value under a key (replacing any); resolves with the value.
     * Rejects with an InvalidValueError for a key that is not a non-empty string.
     */
    public async setValue(key: string, value: T): Promise<T> {
        return this.insert(checkKey(key), value);
    }

    /**
     * The value under a key, or undefined when none is stored.
     * Rejects with an InvalidValueError for a key that is not a non-empty string.
     */
    public async getValue(key: string): Promise<T | undefined> {
        return this.findByUID(checkKey(key));
    }
}

function checkKey(key: unknown): string {
    if (typeof key !== 'string' || key === '')
        throw new InvalidValueError(`KeyValueDataService: the key must be a non-empty string (got ${String(key)})`);
    return key;
}

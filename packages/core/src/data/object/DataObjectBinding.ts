import { EventEmitter } from '../../utils/EventEmitter';
import { InvalidValueError } from '../../utils/errors';
import type { DataService } from '../../services/DataService';
import { DataObject } from './DataObject';

/**
 * A data object bound to the data service that stores it (`object.bind(service)`): `save()`
 * stores the object as it is now and emits `update` (stored object, previously stored version or
 * undefined); `delete()` removes it. A uid changed since the last save moves the stored object.
 *
 * @example
 * ```ts
 * const phone = object.bind(model.findDataService(object)!);
 * phone.on('update', (stored, previous) => console.log(previous?.displayName, '->', stored.displayName));
 * object.displayName = 'Maxim';
 * await phone.save();
 * ```
 */
export class DataObjectBinding<T extends DataObject = DataObject> extends EventEmitter {
    private _savedUID?: string;

    constructor(
        /** The bound object. */
        public readonly target: T,
        /** The service that stores it. */
        public readonly service: DataService<string, T>,
    ) {
        super();
        if (!service || typeof (service as any).insert !== 'function' || typeof (service as any).findByUID !== 'function') {
            throw new InvalidValueError(`DataObject.bind needs a data service (model.findDataService(object)), got ${String(service)}`);
        }
    }

    /** Store the object; resolves with the stored object after emitting `update`. */
    public async save(): Promise<T> {
        const uid = this.target.uid;
        const previous = await this.service.findByUID(uid);
        if (this._savedUID !== undefined && this._savedUID !== uid) await this.service.delete(this._savedUID);
        const stored = await this.service.insert(uid, this.target);
        this._savedUID = uid;
        this.emit('update', stored, previous);
        return stored;
    }

    /** Remove the stored object (under the uid it was last saved with, else its uid). */
    public async delete(): Promise<void> {
        await this.service.delete(this._savedUID ?? this.target.uid);
        this._savedUID = undefined;
        this.emit('delete', this.target);
    }
}

declare module './DataObject' {
    interface DataObject {
        /**
         * Bind this object to the data service that stores it: `object.bind(service).save()`.
         * (In the browser, part of the upstream add-on.)
         *
         * @throws {InvalidValueError} When `service` is not a data service
         */
        bind(service: DataService<string, this>): DataObjectBinding<this>;
    }
}

DataObject.prototype.bind = function <T extends DataObject>(this: T, service: DataService<string, T>): DataObjectBinding<T> {
    return new DataObjectBinding(this, service);
};

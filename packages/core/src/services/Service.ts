import { EventEmitter } from '../utils/EventEmitter';
import { generateUUID } from '../utils/uuid';
import type { Model } from '../model/Model';

/**
 * A service is shared by every node of a model: data storage, time, workers, remote links.
 * Services are added with `ModelBuilder.addService()` and built before the nodes. A subclass
 * can listen to `build` (async listeners are awaited) and `destroy`. A `new Service()` of its
 * own (as upstream 1.x allows) is a named event emitter the model's nodes can find by uid or name.
 *
 * @example
 * ```ts
 * class MyService extends Service {
 *   constructor() { super(); this.on('build', async () => { /* connect *\/ }); }
 * }
 * ```
 */
export class Service extends EventEmitter {
    /** Unique identifier of the service. */
    public uid: string = generateUUID();
    /** The model this service belongs to (set when the model is built). */
    public model?: Model<any, any>;
    private _name?: string;

    /** A human-readable name, by default the class name. */
    public get name(): string {
        return this._name ?? this.constructor.name;
    }

    public set name(value: string) {
        this._name = value;
    }

    /**
     * Priority among services of the same kind (higher first, default 0): `findAllDataServices`
     * lists the services of one data type by it.
     */
    public priority = 0;

    /** Set the {@link priority}; returns this for chaining. */
    public setPriority(priority: number): this {
        this.priority = priority;
        return this;
    }

    /** Set the uid; returns this for chaining. */
    public setUID(uid: string): this {
        this.uid = uid;
        return this;
    }
}

import { Service } from '@openhps/core';
import type { RemoteEndpoint } from './RemoteEndpoint';
import { encodeValue } from './values';

/**
 * A proxy of a data service of a remote model (exposed there with
 * `transport.exposeService(service)`). Every call is a request with an id and an
 * acknowledgement; arguments and results cross as DataSerializer documents, so a `findByUID`
 * resolves with a real `DataObject`. Listening to an event (`insert`, `delete`) subscribes to
 * the remote service's events. Add it to a model with `addService` to let nodes find it by name.
 *
 * @example
 * ```ts
 * const objects = new RemoteService<DataObject>(mqtt, 'DataObjectService');
 * const phone = await objects.findByUID('phone');
 * const near = await objects.findAll({ 'position.x': { $lt: 2 } });
 * objects.on('insert', (uid, object) => console.log(uid, object.getPosition()));
 * ```
 */
/** Options of a {@link RemoteService}. */
export interface RemoteServiceOptions {
    /**
     * The endpoint id of the model that exposes the service (default the transport's `peer`).
     * With it, calls go to that endpoint only, only its responses are accepted, and only its
     * events are listened to.
     */
    endpoint?: string;
}

export class RemoteService<T = any, I = string> extends Service {
    /** The transport to the remote model. */
    public readonly transport: RemoteEndpoint;
    /** The name the remote service was exposed under. */
    public readonly remoteName: string;
    /** The endpoint id of the exposing model, if named (see {@link RemoteServiceOptions.endpoint}). */
    public readonly endpoint?: string;
    private _watching?: Promise<void>;

    /**
     * @param transport the link to the remote model
     * @param remoteName the name the service was exposed under (default `DataObjectService`)
     * @param options the exposing endpoint
     */
    constructor(transport: RemoteEndpoint, remoteName = 'DataObjectService', options: RemoteServiceOptions = {}) {
        super();
        this.transport = transport;
        this.remoteName = remoteName;
        this.name = remoteName;
        this.endpoint = options.endpoint ?? transport.endpointOptions.peer;
    }

    /** Call a method of the remote service by name and resolve with its (deserialised) result. */
    public call<R = unknown>(method: string, ...args: unknown[]): Promise<R> {
        return this.transport.request('service', this.remoteName, {
            method,
            args: args.map(encodeValue),
            ...(this.endpoint !== undefined ? { to: this.endpoint } : {}),
        }) as Promise<R>;
    }

    /** The value with a uid, or undefined. */
    public findByUID(uid: I): Promise<T | undefined> {
        return this.call('findByUID', uid);
    }

    /** The first value matching a (MongoDB-like) query. */
    public findOne(query?: Record<string, unknown>): Promise<T | undefined> {
        return this.call('findOne', query);
    }

    /** Every value matching a (MongoDB-like) query; all without one. */
    public findAll(query?: Record<string, unknown>): Promise<T[]> {
        return this.call('findAll', query);
    }

    /** Store a value under a uid in the remote service; resolves with the stored value. */
    public insert(uid: I, value: T): Promise<T> {
        return this.call('insert', uid, value);
    }

    /** Delete a value of the remote service. */
    public delete(uid: I): Promise<void> {
        return this.call('delete', uid);
    }

    /** Delete every value (matching a query). */
    public deleteAll(query?: Record<string, unknown>): Promise<void> {
        return this.call('deleteAll', query);
    }

    /** Number of values (matching a query). */
    public count(query?: Record<string, unknown>): Promise<number> {
        return this.call('count', query);
    }

    /**
     * Subscribe to the remote service's events now (listening with `on` does it too); resolves
     * once the subscription is in place, so no event after it is missed.
     */
    public watch(): Promise<void> {
        // every caller waits for the same subscription (a listener added with `on` starts it)
        if (!this._watching) {
            const watching = this.transport.watchService(
                this.remoteName,
                (event, payload) => {
                    super.emit(event, ...payload);
                },
                this.endpoint,
            );
            this._watching = watching;
            watching.catch(() => {
                if (this._watching === watching) this._watching = undefined; // a later call tries again
            });
        }
        return this._watching;
    }

    /** Listen to an event of the remote service (`insert`: (uid, value), `delete`: (uid)). */
    public on(event: string | symbol, listener: (...args: any[]) => unknown): this {
        if (typeof event === 'string' && event !== 'build' && event !== 'destroy') this.watch().catch(() => undefined);
        return super.on(event, listener);
    }
}

import { Service } from '../services/Service';
import { InvalidValueError } from '../utils/errors';
import type { WorkerLink, ServiceDescriptor } from './protocol';

/**
 * A main-thread service as seen from inside a worker. Every method of the main service (found
 * on its class when the WorkerNode was built) is a method of the proxy that sends the call to
 * the main thread and resolves with the result, so it always returns a promise. Arguments and
 * results cross as `DataSerializer` documents when they are registered classes, else by
 * structured clone. Events of the main service are forwarded when a worker listens to them.
 *
 * Find it in a worker by the service's name (`findService('GeoService')`): the worker cannot
 * know the main thread's class, so `findService(GeoService)` does not find a proxy.
 *
 * @example
 * ```ts
 * // main thread
 * class GeoService extends Service { async lookup(address: string) { ... } }
 * ModelBuilder.create().addService(new GeoService()).from().via(new WorkerNode((builder) => {
 *   const { CallbackNode } = require('@openhps/core');
 *   builder.via(new CallbackNode(async function (frame) {
 *     const geo = this.model.findService('GeoService');   // a ServiceProxy
 *     frame.source.displayName = await geo.lookup('...');
 *   }));
 * })).to().build();
 * ```
 */
export class ServiceProxy extends Service {
    /** Methods can be called by any name; each returns a promise of the main service's result. */
    [method: string]: any;

    /** The names of the proxied methods. */
    public readonly methods!: string[];
    private _link!: WorkerLink;
    private _subscribed = new Set<string>();

    /**
     * @param link the connection to the main thread
     * @param descriptor the main-thread service: uid, name and methods
     */
    constructor(link: WorkerLink, descriptor: ServiceDescriptor);
    /**
     * Upstream OpenHPS 1.x's form: a Proxy handler that forwards to the service
     * (`new Proxy(service, new ServiceProxy())`); what it returns is that handler, not a ServiceProxy.
     * @deprecated use the service itself: a WorkerNode gives its workers the model's services.
     */
    constructor();
    constructor(link?: WorkerLink, descriptor?: ServiceDescriptor) {
        super();
        if (link === undefined && descriptor === undefined) {
            return forwardingHandler() as unknown as ServiceProxy;
        }
        if (link === undefined || descriptor === undefined || typeof descriptor.uid !== 'string') {
            throw new InvalidValueError(
                'ServiceProxy(link, descriptor) needs the worker link and the descriptor { uid, name, methods } of a service',
            );
        }
        this._link = link;
        this.uid = descriptor.uid;
        this.name = descriptor.name;
        this.methods = (descriptor.methods ?? []).slice();
        for (const method of this.methods) {
            if (method in this) continue; // never shadow the proxy's own members
            Object.defineProperty(this, method, {
                value: (...args: unknown[]) => this.call(method, ...args),
                enumerable: false,
            });
        }
    }

    /** Call a method of the main-thread service by name. */
    public call<R = any>(method: string, ...args: unknown[]): Promise<R> {
        return this._link.call(this.uid, method, args);
    }

    /** Listen to an event; the first listener of an event subscribes to it on the main thread. */
    public on(event: string | symbol, listener: (...args: any[]) => unknown): this {
        if (typeof event === 'string' && event !== 'build' && event !== 'destroy' && !this._subscribed.has(event)) {
            this._subscribed.add(event);
            this._link.subscribe(this.uid, event);
        }
        return super.on(event, listener);
    }
}

/** A Proxy handler whose reads go to the target, with the target's methods bound to it. */
function forwardingHandler(): ProxyHandler<object> {
    return {
        get(target: object, property: string | symbol): unknown {
            const value = Reflect.get(target, property, target);
            return typeof value === 'function' && value.prototype === undefined ? value.bind(target) : value;
        },
    };
}

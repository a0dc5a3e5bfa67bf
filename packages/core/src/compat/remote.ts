/**
 * Upstream OpenHPS 1.x's remote transport layer: an abstract {@link RemoteService} that a
 * transport module (upstream's `@openhps/mqtt`, `@openhps/socket`) extends with the four
 * `remote*` methods that send, and calls the four `local*` methods for what it receives; the
 * {@link RemoteServiceProxy} that forwards a service's method calls to a remote model. The
 * {@link RemoteNode}, {@link RemoteSourceNode} and {@link RemoteSinkNode} that use such a service
 * are in remoteNodes.ts.
 *
 * What arrives through `local*` is untrusted: node uids must name a registered remote node
 * (a {@link RemoteNodeNotFoundError} otherwise), frames must be DataFrames (or documents
 * `DataSerializer` turns into one), events are `completed` or `error` only, and service calls
 * reach only the public methods of a service of the model (never `constructor`, `__proto__`,
 * `emit`, `on` or a `_` name: a ServiceCallForbiddenError).
 *
 * This project's own remoting is `@openhps/remote` (MQTT and WebSocket endpoints with
 * authorisation and acknowledged delivery); its classes of the same names take a transport
 * instance, not a service class.
 *
 * @module compat/remote
 */
import { DataFrame } from '../data/DataFrame';
import { CompletedEvent, PullOptions, PushOptions } from '../graph/options';
import { ModelBuilder } from '../model/ModelBuilder';
import { DataSerializer } from '../serialization/DataSerializer';
import { Service } from '../services/Service';
import { ServiceCallForbiddenError, ServiceExposure, deserializeError, errorFields, publicServiceMethods } from '../services/ServiceCall';
import { InvalidFrameError, InvalidValueError, ServiceNotFoundError } from '../utils/errors';
import { OpenHPSError } from '../utils/OpenHPSError';
import { generateUUID } from '../utils/uuid';
import type { RemoteNode } from './remoteNodes';

/** A uid received from a transport names no remote node of the model (or is not a uid at all). */
export class RemoteNodeNotFoundError extends OpenHPSError {}

/** Longest node or service uid, and method name, accepted from a transport. */
const MAX_IDENTIFIER = 512;

/** A class of remote service, as nodes and proxies name the service they use. */
export type RemoteServiceClass<S extends RemoteService = RemoteService> = abstract new (...args: any[]) => S;

/** Push options as upstream transports pass them along (only for the transport's own use). */
export interface RemotePushOptions extends PushOptions {
    /** The client that pushed (set by a server transport). */
    clientId?: string;
    /** Send the frame to every client (a server transport's choice). Default true. */
    broadcast?: boolean;
}

/** Pull options as upstream transports pass them along. */
export interface RemotePullOptions extends PullOptions {
    /** The client that pulled (set by a server transport). */
    clientId?: string;
}

/** The services proxied by a {@link RemoteServiceProxy} (the JS Proxy objects a model holds). */
const proxiedServices = new WeakSet<object>();

/** A string identifier of bounded length, or the reason it is not one. */
function identifierProblem(value: unknown, what: string): string | undefined {
    if (typeof value !== 'string' || value === '')
        return `${what} must be a non-empty string, got ${typeof value === 'string' ? '""' : typeof value}`;
    if (value.length > MAX_IDENTIFIER) return `${what} is longer than ${MAX_IDENTIFIER} characters`;
    return undefined;
}

/**
 * The abstract base of a remote transport (upstream's `RemoteService`): a service of a model
 * that links its remote nodes to the nodes of the same uid in another model. A subclass sends
 * with {@link remotePush}, {@link remotePull}, {@link remoteEvent} and {@link remoteServiceCall},
 * and hands what it receives to {@link localPush}, {@link localPull}, {@link localEvent} and
 * {@link localServiceCall}. A service call waits for its answer through
 * {@link registerPromise} / {@link getPromise}.
 *
 * @example
 * ```ts
 * // both ends in one process, over an EventEmitter (a real transport sends JSON)
 * class BusService extends RemoteService {
 *   constructor(private bus: EventEmitter, private side: string) {
 *     super();
 *     bus.on('push', (from, uid, json) => from !== side && this.localPush(uid, json));
 *     bus.on('event', (from, uid, event, arg) => from !== side && this.localEvent(uid, event, arg));
 *   }
 *   remotePush(uid, frame) { this.bus.emit('push', this.side, uid, DataSerializer.serialize(frame)); return Promise.resolve(); }
 *   remoteEvent(uid, event, arg) { this.bus.emit('event', this.side, uid, event, arg); return Promise.resolve(); }
 *   ...
 * }
 * ModelBuilder.create().addService(new BusService(bus, 'a')).from().to(new RemoteSinkNode({ uid: 'x', service: BusService })).build();
 * ```
 */
export abstract class RemoteService extends Service {
    /** The remote nodes of the model, by uid (registered when they build). */
    protected nodes: Map<string, RemoteNode<any, any, any>> = new Map();
    /** The service calls waiting for an answer, by request id. */
    protected promises: Map<string, { resolve: (data?: any) => void; reject: (ex?: any) => void }> = new Map();

    /**
     * Make a node reachable from the remote end under its uid (remote nodes register themselves
     * when they build); returns this.
     * @throws InvalidValueError when another node already has that uid here
     */
    public registerNode(node: RemoteNode<any, any, any>): this {
        const other = this.nodes.get(node.uid);
        if (other !== undefined && other !== node)
            throw new InvalidValueError(`Remote service ${this.name}: two remote nodes have the uid "${node.uid}"`);
        this.nodes.set(node.uid, node);
        node.once('destroy', () => {
            if (this.nodes.get(node.uid) === node) this.nodes.delete(node.uid);
        });
        return this;
    }

    /** Remember how to settle a service call; returns the request id to send with it. */
    protected registerPromise(resolve: (data?: any) => void, reject: (ex?: any) => void): string {
        const uuid = generateUUID();
        this.promises.set(uuid, { resolve, reject });
        return uuid;
    }

    /**
     * The settlement of a waiting service call (each is handed out once).
     * @throws InvalidValueError for a request id that no call is waiting for (unknown or answered already)
     */
    protected getPromise(uuid: string): { resolve: (data?: any) => void; reject: (ex?: any) => void } {
        const promise = typeof uuid === 'string' ? this.promises.get(uuid) : undefined;
        if (promise === undefined)
            throw new InvalidValueError(
                `Remote service ${this.name}: no service call is waiting for the answer ${String(uuid).slice(0, 64)}`,
            );
        this.promises.delete(uuid);
        return promise;
    }

    /** The registered remote node of a uid received from the transport. */
    protected remoteNode(uid: unknown): RemoteNode<any, any, any> {
        const problem = identifierProblem(uid, 'A remote node uid');
        if (problem) throw new RemoteNodeNotFoundError(`Remote service ${this.name}: ${problem}`);
        const node = this.nodes.get(uid as string);
        if (node === undefined)
            throw new RemoteNodeNotFoundError(`Remote service ${this.name}: no remote node "${uid as string}" in this model`);
        return node;
    }

    /**
     * A frame received for a remote node: the node pushes it into the nodes after it. `frame` is a
     * DataFrame or a serialised one (a `DataSerializer` document). The push's own failures are
     * reported as `error` events (which the node sends back), so this does not wait for them.
     * The transport's options are not passed into the graph.
     * @throws RemoteNodeNotFoundError for an unknown node uid
     * @throws InvalidFrameError when `frame` is not a frame (or frames)
     */
    public localPush(uid: string, frame: DataFrame | DataFrame[] | unknown, _options?: RemotePushOptions): void {
        const node = this.remoteNode(uid);
        let value = frame;
        if (!(value instanceof DataFrame) && !Array.isArray(value)) value = DataSerializer.deserialize(value as any);
        if (Array.isArray(value)) value = value.map((f) => (f instanceof DataFrame ? f : DataSerializer.deserialize(f)));
        const frames = Array.isArray(value) ? value : [value];
        if (frames.length === 0 || !frames.every((f) => f instanceof DataFrame)) {
            throw new InvalidFrameError(`Remote service ${this.name}: node "${uid}" received something that is not a DataFrame`);
        }
        node.onLocalPush(value as DataFrame | DataFrame[]);
    }

    /**
     * A pull received for a remote node: it pulls the nodes before it (their sources answer with
     * pushes). Only a positive integer `count` is taken from the options.
     * @throws RemoteNodeNotFoundError for an unknown node uid
     * @throws InvalidValueError for a `count` that is not a positive integer
     */
    public localPull(uid: string, options?: RemotePullOptions): void {
        const node = this.remoteNode(uid);
        const count = options?.count;
        if (count !== undefined && !(Number.isInteger(count) && count >= 1)) {
            throw new InvalidValueError(`Remote service ${this.name}: pull count must be a positive integer, got ${String(count)}`);
        }
        node.onLocalPull(count === undefined ? {} : { count });
    }

    /**
     * An event received for a remote node, emitted upstream from it in this model: `completed`
     * ({ frameUID, objectUIDs }) or `error` (an Error or `{ name, message }`, rebuilt here as a
     * new Error with that name and message, without the remote stack).
     * @throws RemoteNodeNotFoundError for an unknown node uid
     * @throws InvalidValueError for another event name or a malformed completed event
     */
    public localEvent(uid: string, event: string, ...args: any[]): void {
        const node = this.remoteNode(uid);
        const [payload] = args;
        if (event === 'error') {
            node.onLocalEvent('error', deserializeError(errorFields(payload)));
        } else if (event === 'completed') {
            const e = payload as CompletedEvent;
            const uids = e?.objectUIDs;
            if (
                typeof e?.frameUID !== 'string' ||
                (uids !== undefined && !(Array.isArray(uids) && uids.every((u) => typeof u === 'string')))
            ) {
                throw new InvalidValueError(
                    `Remote service ${this.name}: a completed event needs { frameUID: string, objectUIDs: string[] }`,
                );
            }
            node.onLocalEvent('completed', { frameUID: e.frameUID, objectUIDs: (uids ?? []).slice() });
        } else {
            throw new InvalidValueError(
                `Remote service ${this.name}: remote nodes take the events completed and error, not ${String(event).slice(0, 64)}`,
            );
        }
    }

    /**
     * What the remote end may call on a service of this model, or undefined when the service is
     * not exposed. Default (upstream's): every service of the model, with all its public methods
     * (those of its classes below Service), but the remote services themselves and the services
     * proxied to a remote model. Override to narrow it (e.g. `new ServiceExposure(service)`
     * exposes a data service read-only).
     */
    protected exposure(service: Service): ServiceExposure | undefined {
        if (proxiedServices.has(service) || service instanceof RemoteService) return undefined;
        return new ServiceExposure(service, { methods: publicServiceMethods(service) });
    }

    /**
     * A service call received from the remote end: call `method` of this model's service with
     * the uid (or name) `uid`, and resolve with its result.
     * Rejects with a ServiceCallForbiddenError when there is no such service here, or when
     * `method` is not one of its exposed methods (`constructor`, `__proto__`, `emit`, a property
     * that is not a method ... never are), and with the method's own error otherwise.
     */
    public localServiceCall(uid: string, method: string, ...args: any[]): Promise<any> {
        const problem = identifierProblem(uid, 'A service uid') ?? identifierProblem(method, 'A method name');
        if (problem) return Promise.reject(new ServiceCallForbiddenError(`Remote service ${this.name}: ${problem}`));
        const model = this.model;
        const service = model?.findService(uid) ?? model?.findDataService(uid);
        const exposure = service ? this.exposure(service) : undefined;
        if (exposure === undefined)
            return Promise.reject(new ServiceCallForbiddenError(`Remote service ${this.name}: no service "${uid}" can be called remotely`));
        return exposure.call(method, args);
    }

    /** Send a frame (or frames) to the remote node of a uid; resolves once it is sent. */
    public abstract remotePush<T extends DataFrame | DataFrame[]>(uid: string, frame: T, options?: RemotePushOptions): Promise<void>;

    /** Send a pull to the remote node of a uid. */
    public abstract remotePull(uid: string, options?: RemotePullOptions): Promise<void>;

    /** Send an event (`completed` or `error`, with its payload) to the remote node of a uid. */
    public abstract remoteEvent(uid: string, event: string, ...args: any[]): Promise<void>;

    /** Call a method of the remote model's service of a uid; resolves with its result. */
    public abstract remoteServiceCall(uid: string, method: string, ...args: any[]): Promise<any>;
}

/** Options of a {@link RemoteServiceProxy}. */
export interface RemoteServiceOptions<S extends RemoteService = RemoteService> {
    /** The uid of the service in the remote model. Default the proxied service's uid. */
    uid?: string;
    /** The class of the model's remote service the calls go through. Default any RemoteService. */
    service?: RemoteServiceClass<S>;
}

/**
 * Forwards a service's method calls to the service of the same uid in a remote model
 * (upstream's `RemoteServiceProxy`). Give it to `addService` after the service:
 * `addService(service, new RemoteServiceProxy({ service: MyTransport }))`. The model then holds
 * the service behind this proxy: the service's public methods (of its classes below Service)
 * become remote calls that resolve with the remote result, or reject with the remote error;
 * everything else (uid, name, events, `dataType`) is the local service's own. A proxied service
 * is never exposed to remote calls itself.
 *
 * @example
 * ```ts
 * ModelBuilder.create().addService(new MyTransport())
 *   .addService(new KeyValueDataService('settings'), new RemoteServiceProxy({ service: MyTransport }))
 *   .from().to().build();
 * await model.findDataService<KeyValueDataService>('settings').setValue('a', 1); // stored remotely
 * ```
 */
export class RemoteServiceProxy<T extends Service = Service, S extends RemoteService = RemoteService>
    extends Service
    implements ProxyHandler<T>
{
    /** The options it was made with. */
    public readonly options: RemoteServiceOptions<S>;
    private _methods?: Set<string>;

    constructor(options: RemoteServiceOptions<S> = {}) {
        super();
        if (options === null || typeof options !== 'object') throw new InvalidValueError('RemoteServiceProxy takes { uid?, service? }');
        if (options.uid !== undefined) {
            const problem = identifierProblem(options.uid, 'RemoteServiceProxy uid');
            if (problem) throw new InvalidValueError(problem);
            this.uid = options.uid;
        }
        this.options = options;
    }

    /** The service behind this proxy (what `addService(service, proxy)` adds to the model). */
    public wrap(service: T): T {
        if (!(service instanceof Service)) throw new InvalidValueError(`RemoteServiceProxy forwards a Service, got ${String(service)}`);
        const proxied = new Proxy(service, this);
        proxiedServices.add(proxied);
        return proxied;
    }

    /** A forwarded method for the service's public methods; any other property is the service's own. */
    public get(target: T, property: string | symbol): any {
        this._methods ??= new Set(publicServiceMethods(target));
        if (typeof property === 'string' && this._methods.has(property)) {
            return (...args: any[]) => this.call(target, property, args);
        }
        const value = Reflect.get(target, property, target);
        return typeof value === 'function' && value.prototype === undefined ? value.bind(target) : value;
    }

    /** Send one call through the model's remote service. */
    private call(target: T, method: string, args: any[]): Promise<any> {
        const type = (this.options.service ?? RemoteService) as RemoteServiceClass<S>;
        const remote = target.model?.findService<S>(type);
        if (remote === undefined) {
            return Promise.reject(
                new ServiceNotFoundError(`RemoteServiceProxy of ${target.name}: the model has no ${type.name} (addService)`),
            );
        }
        return remote.remoteServiceCall(this.options.uid ?? target.uid, method, ...args);
    }
}

/**
 * Upstream's `addService(service, proxy)`: a {@link RemoteServiceProxy} after a service puts the
 * service behind that proxy.
 */
const coreAddService = ModelBuilder.prototype.addService;
ModelBuilder.prototype.addService = function addService(this: ModelBuilder<any, any>, ...services: Service[]) {
    const out: Service[] = [];
    for (const s of services) {
        if (s instanceof RemoteServiceProxy) {
            const previous = out.pop();
            if (previous === undefined)
                throw new InvalidValueError('A RemoteServiceProxy follows the service it forwards: addService(service, proxy)');
            out.push(s.wrap(previous));
        } else out.push(s);
    }
    return coreAddService.apply(this, out);
};

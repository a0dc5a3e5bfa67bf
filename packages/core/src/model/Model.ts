import { Node } from '../graph/Node';
import { PushPromise, whenCompleted } from '../graph/completion';
import { PullOptions, PushOptions } from '../graph/options';
import { DataFrame } from '../data/DataFrame';
import { DataObject } from '../data/object/DataObject';
import { ReferenceSpace } from '../data/space/ReferenceSpace';
import { Service } from '../services/Service';
import { DataService } from '../services/DataService';
import { TimeService } from '../services/TimeService';
import { DataSerializer } from '../serialization/DataSerializer';
import { MemoryBufferNode } from '../nodes/shapes/MemoryBufferNode';
import { InvalidFrameError, InvalidValueError, ServiceNotFoundError } from '../utils/errors';
import { nextMacrotask } from '../utils/macrotask';

/** Log levels of a model's logger. */
export type LogLevel = 'debug' | 'info' | 'warn' | 'error';
/** A logger: `(level, message, data?) => void`. */
export type Logger = (level: LogLevel, message: string, data?: unknown) => void;

/** The default logger: warnings and errors to the console, nothing else. */
export const defaultLogger: Logger = (level, message, data) => {
    if (level === 'error') console.error(`[openhps] ${message}`, data ?? '');
    else if (level === 'warn') console.warn(`[openhps] ${message}`, data ?? '');
};

/**
 * A positioning model: the built graph of nodes with its services (data storage, time) and its
 * global reference space. Built by {@link ModelBuilder}. A model is itself a node: push frames
 * into its inlet (`from()`), pull all its sources, and listen to `completed` and `error`.
 *
 * @example
 * ```ts
 * const model = await ModelBuilder.create().from().via(node).to().build();
 * model.on('completed', (e) => console.log('stored', e.objectUIDs));
 * model.on('error', (e) => console.error(e));
 * await model.push(new DataFrame(new DataObject('phone')));
 * await model.destroy();
 * ```
 */
export class Model<In extends DataFrame = DataFrame, Out extends DataFrame = In> extends Node<In, Out> {
    /** @internal number of pushes and pulls in progress, for idleness */
    public _pending = 0;
    /** @internal called each time the count of work in progress falls to zero (a worker's runner reports idleness with it) */
    public _onIdle?: () => void;
    /**
     * The global reference space, in which positions are stored. It is kept in the model's
     * service for ReferenceSpace (`findDataService(ReferenceSpace)`), not among the data objects.
     */
    public referenceSpace: ReferenceSpace = new ReferenceSpace(undefined, 'global');
    /** The logger of the model. */
    public logger: Logger = defaultLogger;
    private _nodes: Node<any, any>[] = [];
    /** @internal */
    public _services: Service[] = [];
    /** the node `from()` pushes into */
    private _inlet?: Node<any, any>;
    private _serviceCache = new Map<Function, DataService<any, any> | null>();
    private _built = false;

    /** Every node of the model (without the model itself). */
    public get nodes(): Node<any, any>[] {
        return this._nodes.slice();
    }

    /** Every service of the model. */
    public get services(): Service[] {
        return this._services.slice();
    }

    /** @internal the time service, cached for the push path */
    public _time?: TimeService;

    /** The model's time service: the clock of every frame this model handles. */
    public get timeService(): TimeService {
        return this._time ?? (this._time = this.findService(TimeService)!);
    }

    /** Number of pushes and pulls being handled in the model. */
    public pendingCount(): number {
        return this._pending;
    }

    /**
     * Count a piece of asynchronous work that is not a push or a pull (file or device I/O, a
     * worker call) as activity of the model, so `whenIdle()` and a virtual clock wait for it.
     * @returns the same promise
     *
     * @example
     * ```ts
     * const line = await this.model.track(reader.next());
     * ```
     */
    public track<T>(work: Promise<T>): Promise<T> {
        const done = this.hold();
        work.then(done, done);
        return work;
    }

    /**
     * Count one piece of work of the model as started (a push or pull a node handles; {@link track}
     * for other work). Every call is matched by one {@link _workEnded}.
     * @internal
     */
    public _workStarted(): void {
        this._pending++;
    }

    /** Count one piece of work of the model as finished. @internal */
    public _workEnded(): void {
        if (--this._pending === 0 && this._onIdle) this._onIdle();
    }

    /**
     * Count one piece of activity that is not a promise (a worker thread that is busy) until the
     * returned function is called (once; later calls do nothing).
     * @internal
     */
    public hold(): () => void {
        this._pending++;
        let held = true;
        return () => {
            if (!held) return;
            held = false;
            if (--this._pending === 0 && this._onIdle) this._onIdle();
        };
    }

    /** Resolve when no push or pull is in progress (after chained promises settled). */
    public async whenIdle(): Promise<void> {
        do {
            await nextMacrotask();
        } while (this._pending > 0);
    }

    /** The node with a uid, or undefined. */
    public findNodeByUID<N extends Node<any, any> = Node<any, any>>(uid: string): N | undefined {
        return this._nodes.find((n) => n.uid === uid) as N | undefined;
    }

    /** The node with a name (the first one), or undefined. */
    public findNodeByName<N extends Node<any, any> = Node<any, any>>(name: string): N | undefined {
        return this._nodes.find((n) => n.name === name) as N | undefined;
    }

    /** Every node of a class (abstract classes too: `findAllNodes(SinkNode)`). */
    public findAllNodes<N extends Node<any, any>>(type: abstract new (...args: any[]) => N): N[] {
        return this._nodes.filter((n) => n instanceof type) as N[];
    }

    /** The first service of a class (or with a name), or undefined. */
    public findService<S extends Service>(type: (abstract new (...args: any[]) => S) | string): S | undefined {
        if (typeof type === 'string') return this._services.find((s) => s.name === type || s.uid === type) as S | undefined;
        return this._services.find((s) => s instanceof type) as S | undefined;
    }

    /** Every service of a class. */
    public findAllServices<S extends Service>(type?: abstract new (...args: any[]) => S): S[] {
        return (type ? this._services.filter((s) => s instanceof type) : this._services.slice()) as S[];
    }

    /**
     * The data service that stores a kind of object: by class, by instance, or by class name; a
     * string also finds a data service by its uid (`findDataService("settings")` for a KeyValueDataService).
     * The service of the nearest registered superclass is used when a class has none of its own.
     * Given a data service class (`findDataService(DataObjectService)`), the first service of that class.
     * @returns the service, or undefined when none stores that kind of object
     *
     * @example
     * ```ts
     * this.model.findDataService(DataObject);
     * this.model.findDataService(myObject);
     * this.model.findDataService("RFDataObject");
     * ```
     */
    public findDataService<S extends DataService<any, any> = DataService<any, any>>(type: Function | object | string): S | undefined {
        let ctor: Function | undefined;
        if (typeof type === 'string') {
            const direct = this._services.find(
                (s) =>
                    s instanceof DataService &&
                    (s.uid === type || DataSerializer.typeName(s.dataType) === type || s.dataType.name === type),
            );
            if (direct) return direct as S;
            ctor = DataSerializer.findTypeByName(type);
            if (!ctor) return undefined;
        } else if (typeof type === 'function') {
            // a data service class (upstream's form): the first service of that class
            if (type.prototype instanceof DataService || type === DataService) return this.findService(type as any) as S | undefined;
            ctor = type;
        } else if (type !== null && typeof type === 'object') {
            ctor = (type as object).constructor;
        }
        if (!ctor) return undefined;
        const cached = this._serviceCache.get(ctor);
        if (cached !== undefined) return (cached ?? undefined) as S | undefined;
        let found: DataService<any, any> | undefined;
        let proto: any = ctor;
        while (proto && proto !== Function.prototype && !found) {
            found = this._services.find((s) => s instanceof DataService && s.dataType === proto) as DataService<any, any> | undefined;
            proto = Object.getPrototypeOf(proto);
        }
        this._serviceCache.set(ctor, found ?? null);
        return found as S | undefined;
    }

    /**
     * The data service that stores a kind of object, as {@link findDataService}, for code that
     * needs it: it throws instead of returning undefined.
     * @throws ServiceNotFoundError naming the type when no data service stores it
     *
     * @example
     * ```ts
     * const phone = await model.getDataService(DataObject).findByUID('phone');
     * ```
     */
    public getDataService<T extends object>(type: abstract new (...args: any[]) => T): DataService<string, T>;
    public getDataService<S extends DataService<any, any> = DataService<any, any>>(type: Function | object | string): S;
    public getDataService<S extends DataService<any, any> = DataService<any, any>>(type: Function | object | string): S {
        const service = this.findDataService<S>(type);
        if (service) return service;
        const name = typeof type === 'string' ? type : typeof type === 'function' ? type.name : (type as object).constructor?.name;
        throw new ServiceNotFoundError(`No data service stores ${name} (add one with ModelBuilder.addService)`);
    }

    /**
     * @deprecated The paper's spelling of {@link findDataService}, kept so its listing works.
     */
    public findDataSerice<S extends DataService<any, any> = DataService<any, any>>(type: Function | object | string): S | undefined {
        return this.findDataService<S>(type);
    }

    /** @internal add a service (before build) */
    public _addService(service: Service): void {
        this._services.push(service);
        this._serviceCache.clear();
        if (service instanceof TimeService) this._time = undefined;
    }

    /**
     * Push a frame (or frames) into the model's inlet. The result resolves when the inlet has
     * handled it; its `completed()` resolves when a sink has (see {@link PushPromise}).
     *
     * @example
     * ```ts
     * await model.push(new DataFrame(object)).completed();
     * ```
     */
    public push(frame: In | In[], options: PushOptions = {}): PushPromise<void> {
        const uids = (Array.isArray(frame) ? frame : [frame]).map((f) => f?.uid);
        return PushPromise._of(super.push(frame, options), () => whenCompleted(this, uids, 'model'));
    }

    /**
     * The data services whose type is `dataType` or one of its superclasses, the most specific
     * type first and, for the same type, the highest priority first (then in the order they were added).
     *
     * @example
     * ```ts
     * model.findAllDataServices(Sensor); // [the Sensor services by priority, ..., the DataObject service]
     * ```
     */
    public findAllDataServices<S extends DataService<any, any> = DataService<any, any>>(dataType: Function): S[] {
        const depth = (t: Function): number => {
            let d = 0;
            for (let p = dataType; p && p !== Function.prototype; p = Object.getPrototypeOf(p), d++) if (p === t) return d;
            return -1;
        };
        // Array.prototype.sort is stable (ES2019): services of the same depth and priority keep their order
        return this._services
            .filter((s): s is S => s instanceof DataService && depth(s.dataType) >= 0)
            .map((s) => ({ s, d: depth(s.dataType) }))
            .sort((a, b) => a.d - b.d || b.s.priority - a.s.priority)
            .map((e) => e.s);
    }

    protected async handlePush(frame: In | In[], options: PushOptions): Promise<void> {
        // without a from() inlet, a push enters every node that nothing feeds (a shape starting at a source)
        const entries = this._inlet ? [this._inlet] : this._nodes.filter((n) => !n.inlets.length);
        if (!entries.length) throw new InvalidFrameError('This model has no inlet: start a shape with from() to push into the model');
        await Promise.all(entries.map((n) => n.push(frame, options)));
    }

    /** A model answers pulls when one of its nodes does (a nested model with sources). */
    public get answersPull(): boolean {
        return this._nodes.some((n) => n.answersPull);
    }

    /**
     * Pull every node that can answer a pull ({@link Node.answersPull}): sources, WorkerNodes
     * whose graphs have sources, then buffers (so a frame a source just pushed into a buffer can
     * be handed out by the same pull). Each node is pulled at most once per model pull, also when
     * a pull forwarded upstream reaches it again. With `{ sourceNode: uid }` only that node is
     * pulled (an InvalidValueError when the model has no node of that uid or name).
     */
    protected async handlePull(options: PullOptions): Promise<void> {
        const visited = new Set<string>();
        if (options.sourceNode !== undefined) {
            const uid = options.sourceNode;
            const node = this.findNodeByUID(uid) ?? this.findNodeByName(uid);
            if (!node) throw new InvalidValueError(`No node "${uid}" to pull`);
            return node.pull({ ...options, sourceNode: undefined, _visited: visited });
        }
        const answering = this._nodes.filter((n) => n.answersPull);
        const first = answering.filter((n) => !(n instanceof MemoryBufferNode));
        const buffers = answering.filter((n) => n instanceof MemoryBufferNode);
        await Promise.all(first.map((n) => n.pull({ ...options, _visited: visited })));
        await Promise.all(buffers.map((n) => n.pull({ ...options, _visited: visited })));
    }

    /** @internal a frame that left through the outlet goes on to the nodes after the model */
    public forwardFromOutlet(frame: DataFrame | DataFrame[], options?: PushOptions): void {
        this.forward(frame as Out, options);
    }

    /** @internal an upstream event that reached the model */
    public emitModelEvent(event: string, payload: unknown): void {
        const handled = this.emit(event, payload);
        if (event === 'error' && !handled && this.inlets.length === 0) {
            this.logger('error', payload instanceof Error ? payload.message : String(payload), payload);
        }
        // a nested model passes events on to the graph around it
        if (this.inlets.length > 0) for (const inlet of this.inlets) inlet.inputNode.emitUpstream(event, payload, true);
    }

    /** Whether build() finished. */
    public get isBuilt(): boolean {
        return this._built;
    }

    /**
     * Set the model's nodes and the node `from()` pushes into (by the builder, before the nodes build).
     * @internal
     */
    public _setGraph(nodes: Node<any, any>[], inlet: Node<any, any> | undefined): void {
        this._nodes = nodes;
        this._inlet = inlet;
    }

    /** @internal */
    public _markBuilt(): void {
        this._built = true;
    }

    /** Destroy every node and service. */
    public async destroy(): Promise<void> {
        if (this.isDestroyed) return;
        await super.destroy();
        await Promise.all(this._nodes.map((n) => n.destroy()));
        for (const s of this._services) await s.emitAsync('destroy');
    }

    /** Store an object in its data service (shortcut for `findDataService(object).insert`). */
    public async storeObject(object: DataObject): Promise<void> {
        await this.findDataService(object)?.insert(object.uid, object);
    }
}

import { Node } from '../graph/Node';
import { DataFrame } from '../data/DataFrame';
import { DataObject } from '../data/object/DataObject';
import { ReferenceSpace } from '../data/space/ReferenceSpace';
import { Service } from '../services/Service';
import { DataService } from '../services/DataService';
import { DataObjectService } from '../services/DataObjectService';
import { MemoryDataService } from '../services/MemoryDataService';
import { NodeDataService } from '../services/NodeDataService';
import { NodeData } from '../services/NodeData';
import { TimeService } from '../services/TimeService';
import { VirtualTimeService } from '../services/VirtualTimeService';
import { PlaceholderNode } from '../nodes/PlaceholderNode';
import { OutletNode } from '../nodes/sinks/OutletNode';
import { GraphValidationError, InvalidValueError } from '../utils/errors';
import { EventEmitter } from '../utils/EventEmitter';
import { GraphBuilder } from './GraphBuilder';
import { INLET, OUTLET, NodeRef } from './refs';
import { Logger, Model } from './Model';

/**
 * Builds a positioning model: its services and the flow of data from sources to sinks, then
 * `build()` resolves the immutable {@link Model}. Flows can be drawn directly on the model
 * builder or as separate shapes (`addShape(GraphBuilder...)`).
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .addService(new DataObjectService(new MemoryDataService(DataObject)))
 *   .addShape(GraphBuilder.create()
 *     .from(new MySource())
 *     .via(new MyProcessingNode())
 *     .to(new MySink()))
 *   .build().then((model: Model) => { ... });
 * ```
 */
export class ModelBuilder<In extends DataFrame = DataFrame, Out extends DataFrame = In> extends GraphBuilder<In, Out> {
    protected _services: Service[] = [];
    protected _logger?: Logger;
    protected _name?: string;
    protected _referenceSpace?: ReferenceSpace;

    /** A new model builder. */
    public static create<In extends DataFrame = DataFrame, Out extends DataFrame = In>(): ModelBuilder<In, Out> {
        return new this<In, Out>();
    }

    protected _events = new EventEmitter();

    /** Add a service (data services, a time service, ...). Called without a service it does nothing. */
    public addService(...services: Service[]): this {
        for (const s of services) if (s !== undefined) this._services.push(s);
        return this;
    }

    /** Add several services (the same as `addService(a, b, ...)`). */
    public addServices(...services: Service[]): this {
        return this.addService(...services);
    }

    /**
     * Listen to the build: `prebuild` (this builder) before anything is built, `postbuild` (the
     * model) once it is built and ready. Async listeners are awaited; one that throws fails the build.
     *
     * @example
     * ```ts
     * ModelBuilder.create().on('postbuild', (model) => model.findNodeByName('input')!.push(frame)).from('input').to();
     * ```
     */
    public on(event: 'prebuild', listener: (builder: this) => unknown): this;
    public on(event: 'postbuild', listener: (model: Model<In, Out>) => unknown): this;
    public on(event: 'prebuild' | 'postbuild', listener: (arg: any) => unknown): this {
        if (event !== 'prebuild' && event !== 'postbuild') {
            throw new InvalidValueError(`ModelBuilder has the events 'prebuild' and 'postbuild', not '${String(event)}'`);
        }
        this._events.on(event, listener);
        return this;
    }

    /** Set the model's logger: `(level, message, data) => void`. */
    public withLogger(logger: Logger): this {
        this._logger = logger;
        return this;
    }

    /** Name the model. */
    public withName(name: string): this {
        this._name = name;
        return this;
    }

    /** Use a given global reference space. */
    public withReferenceSpace(space: ReferenceSpace): this {
        this._referenceSpace = space;
        return this;
    }

    /**
     * Build the model: resolve names, wire the edges, check the graph, build the services and
     * then every node (awaiting their `build` listeners), and emit `ready`. Services the model
     * needs and was not given are added: a DataObjectService for DataObject, a DataService for
     * ReferenceSpace (in memory; it holds the global space, so the first counts data objects
     * only), a NodeDataService and a real-time TimeService. A model without nodes is `from().to()`.
     * @throws GraphValidationError for a graph that cannot run
     */
    public async build(): Promise<Model<In, Out>> {
        await this._events.emitAsync('prebuild', this);
        const model = new Model<In, Out>({ name: this._name });
        if (this._logger) model.logger = this._logger;
        if (this._referenceSpace) model.referenceSpace = this._referenceSpace;
        const { nodes, edges } = this._collect();
        if (nodes.size === 0 && edges.length === 0) edges.push([INLET, OUTLET]); // an empty model passes frames on

        // names and uids of the nodes given as instances
        const byName = new Map<string, Node<any, any>>();
        const byUID = new Map<string, Node<any, any>>();
        for (const n of nodes) {
            if (n.model && n.model.isBuilt) throw new GraphValidationError(`Node "${n.name}" already belongs to another model`);
            byUID.set(n.uid, n);
            if (n.hasName) {
                const other = byName.get(n.name);
                if (other && other !== n) throw new GraphValidationError(`Two different nodes are named "${n.name}"`);
                byName.set(n.name, n);
            }
        }
        const placeholders = new Map<string, PlaceholderNode>();
        let inlet: Node<any, any> | undefined;
        let outlet: Node<any, any> | undefined;
        const resolve = (ref: NodeRef): Node<any, any> => {
            if (ref === INLET) return (inlet ??= new PlaceholderNode('__inlet__'));
            if (ref === OUTLET) return (outlet ??= new OutletNode({ name: '__outlet__' }));
            if (typeof ref === 'string') {
                const node = byName.get(ref) ?? byUID.get(ref);
                if (node) return node;
                let p = placeholders.get(ref);
                if (!p) placeholders.set(ref, (p = new PlaceholderNode(ref)));
                return p;
            }
            return ref as Node<any, any>;
        };
        const all = new Set<Node<any, any>>(nodes);
        const seenEdges = new Set<string>();
        const wired: [Node<any, any>, Node<any, any>][] = [];
        for (const [a, b] of edges) {
            const from = resolve(a);
            const to = resolve(b);
            if (from === to) throw new GraphValidationError(`Node "${from.name}" is connected to itself`);
            const key = `${from.uid}->${to.uid}`;
            if (seenEdges.has(key)) continue;
            seenEdges.add(key);
            wired.push([from, to]);
            all.add(from);
            all.add(to);
        }
        for (const [from, to] of wired) from._link(to);
        try {
            this.validate(all, placeholders);
        } catch (e) {
            for (const [from, to] of wired) from._unlink(to);
            throw e;
        }

        // services: defaults for what every model needs
        const services = this._services.slice();
        if (!services.some((s) => s instanceof DataService && s.dataType === DataObject)) services.push(new DataObjectService());
        // reference spaces (the global one included) have a data service of their own (a plain
        // DataService, so the model's DataObjectServices are the user's), and the data objects'
        // service counts data objects only
        if (!services.some((s) => s instanceof DataService && s.dataType === ReferenceSpace)) {
            services.push(new DataService<string, ReferenceSpace>(new MemoryDataService(ReferenceSpace)));
        }
        if (!services.some((s) => s instanceof DataService && s.dataType === NodeData)) services.push(new NodeDataService());
        if (!services.some((s) => s instanceof TimeService)) services.push(new TimeService());
        for (const s of services) {
            s.model = model;
            model._addService(s);
        }
        // the model's own clock; the process default is never changed (time belongs to a model).
        // From here to `ready`, compat/ModelSerializer.ts (finishBuild) repeats these steps for a
        // deserialised model: keep the two in step (one shared method would not fit the core bundle).
        const time = model.timeService;
        if (time instanceof VirtualTimeService) {
            time.track(model);
            model.on('destroy', () => time.untrack(model));
        }
        // the time service first, so others can read the time while they build
        await time.emitAsync('build', model);
        for (const s of services) if (s !== time) await s.emitAsync('build', model);
        await model.findDataService(ReferenceSpace)!.insert(model.referenceSpace.uid, model.referenceSpace);

        model._setGraph(Array.from(all), inlet);
        for (const n of all) n.model = model;
        for (const n of all) {
            try {
                await n.emitAsync('build', this);
            } catch (e) {
                await model.destroy().catch(() => undefined);
                // an Error is wrapped (its message and cause kept); any other reason is the rejection
                if (!(e instanceof Error)) throw e;
                throw new GraphValidationError(`Node "${n.name}" failed to build: ${e.message}`, e);
            }
        }
        for (const n of all) n.emit('ready');
        model._markBuilt();
        model.emit('ready');
        await this._events.emitAsync('postbuild', model);
        return model;
    }

    /** Check the graph: every named placeholder leads somewhere, and every cycle can be broken. */
    protected validate(all: Set<Node<any, any>>, placeholders: Map<string, PlaceholderNode>): void {
        for (const [name, p] of placeholders) {
            if (p.outlets.length === 0) {
                const known = Array.from(all)
                    .filter((n) => n.hasName && !(n instanceof PlaceholderNode))
                    .map((n) => `"${n.name}"`);
                throw new GraphValidationError(
                    `"${name}" is used as a node name but nothing follows it and no node has that name` +
                        (known.length ? ` (named nodes: ${known.join(', ')})` : ''),
                );
            }
        }
        for (const scc of stronglyConnected(all)) {
            if (scc.length === 1 && !scc[0].outlets.some((e) => e.outputNode === scc[0])) continue;
            if (!scc.some((n) => n.breaksCycles)) {
                throw new GraphValidationError(
                    `Endless loop: the cycle ${scc.map((n) => `"${n.name}"`).join(' -> ')} has no node that can drop, delay or hold frames ` +
                        '(add a debounce, filter, throttle, buffer or a merge with minCount)',
                );
            }
        }
    }
}

/** Tarjan's strongly connected components. */
function stronglyConnected(nodes: Set<Node<any, any>>): Node<any, any>[][] {
    let index = 0;
    const idx = new Map<Node<any, any>, number>();
    const low = new Map<Node<any, any>, number>();
    const onStack = new Set<Node<any, any>>();
    const stack: Node<any, any>[] = [];
    const out: Node<any, any>[][] = [];
    const visit = (v: Node<any, any>) => {
        idx.set(v, index);
        low.set(v, index);
        index++;
        stack.push(v);
        onStack.add(v);
        for (const e of v.outlets) {
            const w = e.outputNode;
            if (!idx.has(w)) {
                visit(w);
                low.set(v, Math.min(low.get(v)!, low.get(w)!));
            } else if (onStack.has(w)) {
                low.set(v, Math.min(low.get(v)!, idx.get(w)!));
            }
        }
        if (low.get(v) === idx.get(v)) {
            const comp: Node<any, any>[] = [];
            let w: Node<any, any>;
            do {
                w = stack.pop()!;
                onStack.delete(w);
                comp.push(w);
            } while (w !== v);
            out.push(comp);
        }
    };
    for (const n of nodes) if (!idx.has(n)) visit(n);
    return out;
}

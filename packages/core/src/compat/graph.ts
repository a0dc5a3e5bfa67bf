/**
 * Upstream 1.x's ways of drawing graphs: `GraphBuilder.build()` (a shape as a model of its own),
 * `builder.graph` (the shape usable before `build()`), an unbuilt GraphBuilder given as a node
 * (`.via(GraphBuilder.create()...)`), `addEdge(new Edge(a, b))` and `model.edges`.
 *
 * @module
 */
import { DataFrame } from '../data/DataFrame';
import { Edge } from '../graph/Edge';
import { Node } from '../graph/Node';
import { PullOptions, PushOptions } from '../graph/options';
import { GraphBuilder } from '../model/GraphBuilder';
import { GraphShapeBuilder } from '../model/GraphShapeBuilder';
import { Model, defaultLogger } from '../model/Model';
import { ModelBuilder } from '../model/ModelBuilder';
import { INLET, NodeRef, OUTLET } from '../model/refs';
import { PlaceholderNode } from '../nodes/PlaceholderNode';
import { GraphValidationError, InvalidValueError } from '../utils/errors';

export { Edge };

/** The models that `builder.graph` built, by builder: `build()` then resolves the same model. */
const graphModels = new WeakMap<GraphBuilder<any, any>, Promise<Model<any, any>>>();

const coreModelBuild = ModelBuilder.prototype.build;

/** Build a builder's model (a GraphBuilder's shape with the default services), once. */
function buildOnce<In extends DataFrame, Out extends DataFrame>(builder: GraphBuilder<In, Out>): Promise<Model<In, Out>> {
    let built = graphModels.get(builder);
    if (!built) {
        built = builder instanceof ModelBuilder ? coreModelBuild.call(builder) : ModelBuilder.create().addShape(builder).build();
        graphModels.set(builder, built);
        // a failed build is told once, through the builder's logger, also when no push is awaited
        built.catch((e) => ((builder as any)._logger ?? defaultLogger)('error', `builder.graph failed to build: ${e?.message ?? e}`, e));
    }
    return built as Promise<Model<In, Out>>;
}

/**
 * Upstream's `GraphBuilder.create()...build()`: the shape built on its own, as a model (with the
 * default services), which another model can use as a node (`.via(graph)`).
 */
function buildShape<In extends DataFrame, Out extends DataFrame>(this: GraphBuilder<In, Out>): Promise<Model<In, Out>> {
    return graphModels.get(this) ?? ModelBuilder.create<In, Out>().addShape(this).build();
}
Object.defineProperty(GraphBuilder.prototype, 'build', { value: buildShape, writable: true, configurable: true });

// a ModelBuilder whose graph was used (`builder.graph.push(...)`) resolves that model when built
ModelBuilder.prototype.build = function build<In extends DataFrame, Out extends DataFrame>(this: ModelBuilder<In, Out>) {
    return (graphModels.get(this) as Promise<Model<In, Out>> | undefined) ?? coreModelBuild.call(this);
} as typeof coreModelBuild;

/**
 * Upstream's `builder.graph`: the shape of a GraphBuilder (or ModelBuilder) usable before
 * `build()`. The first push or pull builds the model (once: later changes to the builder are
 * not seen, and `builder.build()` resolves this model); then it goes to the model.
 *
 * @example
 * ```ts
 * const builder = GraphBuilder.create().from().via(new CallbackNode((f) => console.log(f.uid))).to();
 * builder.graph.push(new DataFrame());
 * ```
 */
export class BuilderGraph<In extends DataFrame = DataFrame, Out extends DataFrame = In> {
    constructor(private readonly builder: GraphBuilder<In, Out>) {}

    /** The built model of the shape (built by the first call). A failed build rejects it. */
    public model(): Promise<Model<In, Out>> {
        return buildOnce(this.builder);
    }

    /**
     * Build the model if it is not built yet, then push into it. The promise rejects when the
     * build or the push fails and need not be awaited: a node's failure is reported by the model
     * (its `error` event), a failed build through the builder's logger (level `error`).
     */
    public push(frame: In | In[], options?: PushOptions): Promise<void> {
        const pushed = this.model().then((m) => m.push(frame, options));
        pushed.catch(() => undefined);
        return pushed;
    }

    /** Build the model if it is not built yet, then pull from it. */
    public pull(options?: PullOptions): Promise<void> {
        return this.model().then((m) => m.pull(options));
    }
}

const graphs = new WeakMap<GraphBuilder<any, any>, BuilderGraph<any, any>>();
Object.defineProperty(GraphBuilder.prototype, 'graph', {
    configurable: true,
    get(this: GraphBuilder<any, any>): BuilderGraph<any, any> {
        let graph = graphs.get(this);
        if (!graph) graphs.set(this, (graph = new BuilderGraph(this)));
        return graph;
    },
});

/** Upstream's `addEdge(new Edge(from, to))`: connect two nodes (added to the shape if they are not). */
function addEdge<B extends GraphBuilder<any, any>>(this: B, edge: Edge): B {
    if (!(edge instanceof Edge) || !(edge.inputNode instanceof Node) || !(edge.outputNode instanceof Node))
        throw new InvalidValueError(`addEdge needs an Edge between two nodes (new Edge(from, to)), got ${String(edge)}`);
    this._connect(this._ref(edge.inputNode), this._ref(edge.outputNode));
    return this;
}
Object.defineProperty(GraphBuilder.prototype, 'addEdge', { value: addEdge, writable: true, configurable: true });

/**
 * Put the nodes and edges of `shape` into `into`, its `from()` and `to()` becoming two
 * pass-through nodes: the one frames enter the shape through, and the one they leave it by.
 */
function embed(into: GraphBuilder<any, any>, shape: GraphBuilder<any, any>): [Node<any, any>, Node<any, any>] {
    if (shape === into) throw new GraphValidationError('A GraphBuilder cannot be a node of itself');
    const entry = new PlaceholderNode(undefined as unknown as string);
    const exit = new PlaceholderNode(undefined as unknown as string);
    const { nodes, edges } = shape._collect();
    for (const n of nodes) into._ref(n);
    const map = (ref: NodeRef): NodeRef => (ref === INLET ? entry : ref === OUTLET ? exit : into._ref(ref));
    for (const [a, b] of edges) into._connect(map(a), map(b));
    return [entry, exit];
}

const coreVia = GraphShapeBuilder.prototype.via;
/** `via(...)` also takes unbuilt GraphBuilders: their shape runs in this flow. */
GraphShapeBuilder.prototype.via = function via(
    this: GraphShapeBuilder<any>,
    ...nodes: Array<Node<any, any> | string | GraphBuilder<any, any>>
) {
    if (!nodes.some((n) => n instanceof GraphBuilder)) return coreVia.apply(this, nodes as Array<Node<any, any> | string>);
    const entries: Array<Node<any, any> | string> = [];
    const exits: Array<Node<any, any> | string> = [];
    for (const n of nodes) {
        if (n instanceof GraphBuilder) {
            const [entry, exit] = embed(this.builder, n);
            entries.push(entry);
            exits.push(exit);
        } else {
            entries.push(n);
            exits.push(n);
        }
    }
    coreVia.apply(this, entries);
    this.previous = exits.map((n) => this.builder._ref(n));
    return this;
} as typeof coreVia;

const coreFrom = GraphBuilder.prototype.from;
/** `from(...)` also takes unbuilt GraphBuilders: the flow starts where their shape ends. */
GraphBuilder.prototype.from = function from(
    this: GraphBuilder<any, any>,
    ...nodes: Array<Node<any, any> | string | GraphBuilder<any, any>>
) {
    if (!nodes.some((n) => n instanceof GraphBuilder)) return coreFrom.apply(this, nodes as Array<Node<any, any> | string>);
    const starts = nodes.map((n) => (n instanceof GraphBuilder ? embed(this, n)[1] : n));
    return coreFrom.apply(this, starts);
} as typeof coreFrom;

/** Upstream's `model.edges`: every edge between the model's nodes. */
Object.defineProperty(Model.prototype, 'edges', {
    configurable: true,
    get(this: Model<any, any>): Edge[] {
        const nodes = new Set(this.nodes);
        return this.nodes.flatMap((n) => n.outlets.filter((e) => nodes.has(e.outputNode)));
    },
});

declare module '../model/GraphBuilder' {
    interface GraphBuilder<In extends DataFrame = DataFrame, Out extends DataFrame = In> {
        /**
         * Build the shape as a model of its own, to use as a node (`.via(graph)`).
         * @deprecated add the shape to a model with `ModelBuilder.addShape(shape)`
         */
        build(): Promise<Model<In, Out>>;
        /**
         * The shape, usable before `build()` (built on the first push or pull).
         * @deprecated build the model: `const model = await builder.build()`
         */
        readonly graph: BuilderGraph<In, Out>;
        /**
         * Connect two nodes: `addEdge(new Edge(from, to))`.
         * @deprecated draw the flow: `from(a).to(b)`
         */
        addEdge(edge: Edge): this;
        /** Start a flow; a GraphBuilder given here starts it where that shape ends. */
        from(...nodes: Array<Node<any, any> | string | GraphBuilder<any, any>>): GraphShapeBuilder<this>;
    }
}

declare module '../model/GraphShapeBuilder' {
    // eslint-disable-next-line @typescript-eslint/no-unused-vars -- declaration merging needs the class's type parameter
    interface GraphShapeBuilder<Builder> {
        /** Continue the flow; a GraphBuilder given here runs its shape in this flow. */
        via(...nodes: Array<Node<any, any> | string | GraphBuilder<any, any>>): this;
    }
}

declare module '../model/Model' {
    // eslint-disable-next-line @typescript-eslint/no-unused-vars -- declaration merging needs the class's type parameters
    interface Model<In, Out> {
        /**
         * Every edge between the model's nodes.
         * @deprecated read `node.outputNodes` of `model.nodes`
         */
        readonly edges: Edge[];
    }
}

import { Node } from '../graph/Node';
import { DataFrame } from '../data/DataFrame';
import { GraphShapeBuilder } from './GraphShapeBuilder';

import { INLET, OUTLET, NodeRef } from './refs';

/**
 * Builds a graph shape: nodes and the edges between them, drawn as `from(...).via(...).to(...)`.
 * Nodes can be given as instances or by name; names that no node carries become named
 * pass-through nodes, so shapes built separately join where they use the same name. Add the
 * shape to a model with `ModelBuilder.addShape()`, or export it from a worker file.
 *
 * @example
 * ```ts
 * export default GraphBuilder.create()
 *   .from()
 *   .via(new MyProcessingNode())
 *   .to();
 * ```
 */
// eslint-disable-next-line @typescript-eslint/no-unused-vars -- Out types the shape for users (ModelBuilder<In, Out>)
export class GraphBuilder<In extends DataFrame = DataFrame, Out extends DataFrame = In> {
    /** @internal node instances of this shape */
    public _nodes: Node<any, any>[] = [];
    /** @internal edges, by reference */
    public _edges: [NodeRef, NodeRef][] = [];
    /** @internal shapes added to this one */
    public _shapes: GraphBuilder<any, any>[] = [];

    /** A new, empty graph builder. */
    public static create<In extends DataFrame = DataFrame, Out extends DataFrame = In>(): GraphBuilder<In, Out> {
        return new this<In, Out>();
    }

    /**
     * Start a flow at one or more nodes (instances or names). Without arguments the flow starts
     * at the model's inlet, where `model.push()` enters.
     */
    public from(...nodes: Array<Node<any, any> | string>): GraphShapeBuilder<this> {
        const refs: NodeRef[] = nodes.length === 0 ? [INLET] : nodes.map((n) => this._ref(n));
        return new GraphShapeBuilder(this, refs);
    }

    /** Add a node without connecting it; other shapes can reach it by its name. */
    public addNode(node: Node<any, any>): this {
        this._ref(node);
        return this;
    }

    /** Add another shape (a GraphBuilder) or a single node to this one. */
    public addShape(shape: GraphBuilder<any, any> | Node<any, any>): this {
        if (shape instanceof GraphBuilder) this._shapes.push(shape);
        else this.addNode(shape);
        return this;
    }

    /** @internal */
    public _ref(node: Node<any, any> | string | typeof INLET | typeof OUTLET): NodeRef {
        if (node instanceof Node && !this._nodes.includes(node)) this._nodes.push(node);
        return node;
    }

    /** @internal */
    public _connect(from: NodeRef, to: NodeRef): void {
        this._edges.push([from, to]);
    }

    /** @internal every node and edge of this shape and the shapes added to it */
    public _collect(
        nodes: Set<Node<any, any>> = new Set(),
        edges: [NodeRef, NodeRef][] = [],
    ): { nodes: Set<Node<any, any>>; edges: [NodeRef, NodeRef][] } {
        for (const n of this._nodes) nodes.add(n);
        edges.push(...this._edges);
        for (const s of this._shapes) s._collect(nodes, edges);
        return { nodes, edges };
    }
}

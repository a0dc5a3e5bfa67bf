/**
 * How a worker's graph is made from what the WorkerNode gave: a builder function's source
 * evaluated with the scope it documents, and the model's inlet and outlet replaced by the
 * worker's.
 * @internal
 * @module
 */
import type { GraphBuilder } from '../model/GraphBuilder';
import type { GraphShapeBuilder } from '../model/GraphShapeBuilder';
import type { ModelBuilder } from '../model/ModelBuilder';
import { INLET, OUTLET, NodeRef } from '../model/refs';
import { InvalidValueError } from '../utils/errors';
import type { WorkerInletNode } from './WorkerInletNode';
import type { WorkerOutletNode } from './WorkerOutletNode';
import type { RunnerEnvironment } from './WorkerRunnerCore';

/** The function given to `new WorkerNode(fn)`, as evaluated in the worker. */
export type BuilderFunction = (builder: GraphShapeBuilder<any>, modelBuilder: ModelBuilder<any, any>, args?: unknown) => unknown;

/** Replace `from()`/`to()` (the model's inlet and outlet) in a shape and the shapes added to it with the worker's. */
export function rewireEnds(builder: GraphBuilder<any, any>, inlet: WorkerInletNode, outlet: WorkerOutletNode): void {
    const map = (ref: NodeRef): NodeRef => (ref === INLET ? inlet : ref === OUTLET ? outlet : ref);
    builder._edges = builder._edges.map(([a, b]) => [map(a), map(b)] as [NodeRef, NodeRef]);
    for (const shape of builder._shapes) rewireEnds(shape, inlet, outlet);
}

/**
 * Evaluate a builder function's source (`fn.toString()` on the main thread) with the
 * environment's `require`, `__filename` and `__dirname` of the file that created the
 * WorkerNode, and `path` (Node's, as upstream 1.x gave it). Method shorthand
 * (`build(builder) { ... }`) is accepted too.
 */
export function evaluate(source: string, filename: string, env: RunnerEnvironment): BuilderFunction {
    const make = (expression: string) =>
        new Function('require', '__filename', '__dirname', 'path', `return (${expression});`)(
            env.require,
            filename,
            env.dirname,
            pathModule(env),
        );
    let fn: unknown;
    try {
        fn = make(source);
    } catch (e) {
        if (!(e instanceof SyntaxError)) throw e;
        try {
            const holder = make(`{ ${source} }`) as Record<string, unknown>;
            fn = Object.values(holder)[0];
        } catch {
            throw new InvalidValueError(`The WorkerNode builder function could not be evaluated in the worker: ${e.message}\n${source}`, e);
        }
    }
    if (typeof fn !== 'function') throw new InvalidValueError(`The WorkerNode builder is not a function: ${source}`);
    return fn as BuilderFunction;
}

/** Node's `path` module for builder functions that use it unrequired (upstream 1.x gave them `path`); undefined in browsers. */
function pathModule(env: RunnerEnvironment): unknown {
    try {
        return env.require('path');
    } catch {
        return undefined;
    }
}

export function describe(v: unknown): string {
    if (v === null || v === undefined) return String(v);
    if (typeof v === 'object') return `a ${(v as object).constructor?.name ?? 'object'}`;
    return `a ${typeof v}`;
}

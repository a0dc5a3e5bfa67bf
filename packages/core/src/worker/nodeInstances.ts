/**
 * Node instances given to a WorkerNode (`new WorkerNode(node, { imports })`, upstream 1.x's
 * "node worker serialisation"), the project's way: no code crosses the thread boundary and none
 * is evaluated from data. The main thread sends the node's class name, the modules the user named
 * in `imports` (code the user gives, loaded like a graph file) and the node's plain data; the
 * worker loads the modules, takes the exported class of that name (it must extend Node), creates
 * it with no arguments (so its constructor sets up its listeners) and assigns the data.
 * @internal
 * @module
 */
import { Node } from '../graph/Node';
import { DataSerializer } from '../serialization/DataSerializer';
import { InvalidValueError } from '../utils/errors';
import { Encoded, NodeDescription, decode, encode } from './protocol';

let baseline: Set<string> | undefined;

/** The own properties every node has (its machinery, not its data). */
function nodeMachinery(): Set<string> {
    if (!baseline) baseline = new Set(Object.keys(new Node()));
    return baseline;
}

/** Whether a value is data that crosses as it is: primitives, and plain objects and arrays of them. */
function isPlain(value: unknown, depth = 0): boolean {
    if (value === null || value === undefined) return true;
    const t = typeof value;
    if (t === 'string' || t === 'number' || t === 'boolean') return true;
    if (t !== 'object' || depth > 32) return false;
    if (Array.isArray(value)) return value.every((v) => isPlain(v, depth + 1));
    const proto = Object.getPrototypeOf(value);
    if (proto !== Object.prototype && proto !== null) return false;
    return Object.values(value as object).every((v) => isPlain(v, depth + 1));
}

/**
 * Whether a property of a node crosses to the workers: plain data, registered objects, arrays of
 * them (nested at most 32 deep: an array that contains itself does not cross).
 */
function crosses(value: unknown, depth = 0): boolean {
    if (isPlain(value)) return true;
    if (Array.isArray(value)) return depth < 32 && value.every((v) => crosses(v, depth + 1));
    return typeof value === 'object' && DataSerializer.isRegistered((value as object).constructor);
}

/**
 * Describe a node instance for the workers.
 * @param node the node given to the WorkerNode
 * @param imports the absolute paths of the modules that define its class
 */
export function describeNode(node: Node<any, any>, imports: string[]): NodeDescription {
    const className = node.constructor.name;
    if (!className || className === 'Node') throw new InvalidValueError('WorkerNode: a node instance must be of a named subclass of Node');
    const machinery = nodeMachinery();
    const state: Record<string, Encoded> = {};
    for (const key of Object.keys(node)) {
        if (machinery.has(key)) continue;
        const value = (node as any)[key];
        if (crosses(value)) state[key] = encode(value);
    }
    return { imports, className, state };
}

/**
 * Create the node a description names, in a worker.
 * @param load loads a module (Node.js `require`)
 * @throws {InvalidValueError} when no module of `imports` exports a Node subclass of that name
 */
export function nodeFromDescription(description: NodeDescription, load: (file: string) => unknown): Node<any, any> {
    const { imports, className, state } = description;
    let found: unknown;
    for (const file of imports) {
        const mod = load(file) as Record<string, unknown> | undefined;
        if (!mod) continue;
        const candidates = [mod[className], (mod as any).default, mod];
        found = candidates.find((c) => typeof c === 'function' && (c as Function).name === className);
        if (found) break;
    }
    if (typeof found !== 'function' || !((found as Function).prototype instanceof Node))
        throw new InvalidValueError(`WorkerNode: no module of imports (${imports.join(', ')}) exports a Node subclass named ${className}`);
    const node = new (found as new () => Node<any, any>)();
    for (const key of Object.keys(state)) (node as any)[key] = decode(state[key]);
    return node;
}

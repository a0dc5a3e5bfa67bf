import { Model } from '../model/Model';
import { Node } from '../graph/Node';
import { DataSerializer } from '../serialization/DataSerializer';
import { DeserializationError } from '../serialization/DeserializationError';
import { SerializationError } from '../serialization/SerializationError';
import { InvalidValueError } from '../utils/errors';
import { MissingFunctionError } from './MissingFunctionError';

// One node of a model document (see ModelSerializer): the registry of node classes by name, the
// checks of a document's node, and a node written and read. The model-level document and the
// build of a deserialised model are ModelSerializer's.

/** A serialised node: its registered class name and its data, never code. */
export interface SerializedNode {
    /** The node's class, by its registered name ({@link ModelSerializer.registerNode}). */
    type: string;
    uid: string;
    /** The name, when one was given. */
    name?: string;
    /** The plain values of the node's options (functions among them are listed in `functions`). */
    options: Record<string, unknown>;
    /** The node's own data properties: `{ value }` for plain data, `{ object }` for a serialised registered object. */
    data: Record<string, { value?: unknown; object?: unknown }>;
    /** The properties that held functions (`pushCallback`, `options.objectFilter`): not serialised. */
    functions: string[];
}

/** The functions of a document's nodes given back to deserialisation, by node uid (see ModelDeserializationOptions). */
export type NodeCallbacks = Record<string, ((...args: any[]) => unknown) | Record<string, (...args: any[]) => unknown>>;

interface NodeType {
    type: Function;
    create: () => Node<any, any>;
}
const FORBIDDEN = new Set(['__proto__', 'constructor', 'prototype']);
const types = new Map<string, NodeType>();

/**
 * Makes a node class known by its name (`Class.name`, or the name given, for minified code), as
 * {@link ModelSerializer.registerNode} documents.
 * @throws {InvalidValueError} for a value that is not a Node class, or a class without a name
 * @throws {SerializationError} when another class is registered under that name
 */
export function registerNodeType<T extends Node<any, any>>(type: new (...args: any[]) => T, create?: () => T, givenName?: string): void {
    if (typeof type !== 'function' || !(type.prototype instanceof Node))
        throw new InvalidValueError(`ModelSerializer.registerNode needs a Node class, got ${String(type)}`);
    const name = givenName ?? type.name;
    if (typeof name !== 'string' || name === '')
        throw new InvalidValueError(
            'ModelSerializer.registerNode: the class has no name (minified?): give one, registerNode(Type, factory, "Name")',
        );
    const known = types.get(name);
    if (known && known.type !== type) throw new SerializationError(`Two different node classes are registered as "${name}"`);
    types.set(name, { type, create: create ?? (() => new (type as new () => T)()) });
}

/**
 * The own properties every node has (its machinery, not its data), read from a fresh Node for
 * each node written or read (not cached in the module, so a process never keeps a wrong set).
 */
function nodeMachinery(): Set<string> {
    return new Set([...Object.keys(new Node()), '_model', '_pushHandlers']);
}

/** Whether a value is plain JSON data: primitives, plain objects and arrays of them. */
function isPlain(value: unknown, depth = 0): boolean {
    if (value === null || value === undefined) return true;
    const t = typeof value;
    if (t === 'string' || t === 'boolean' || (t === 'number' && Number.isFinite(value))) return true;
    if (t !== 'object' || depth > 32) return false;
    if (Array.isArray(value)) return value.every((v) => isPlain(v, depth + 1));
    const proto = Object.getPrototypeOf(value);
    if (proto !== Object.prototype && proto !== null) return false;
    return Object.values(value as object).every((v) => isPlain(v, depth + 1));
}

/** Check that a document's value is plain data without forbidden keys. */
function checkPlain(value: unknown, path: string, depth = 0): void {
    if (value === null || typeof value !== 'object') return;
    if (depth > 32) throw new DeserializationError('Nested too deeply', path);
    if (Array.isArray(value)) return value.forEach((v, i) => checkPlain(v, `${path}[${i}]`, depth + 1));
    for (const key of Object.keys(value)) {
        if (FORBIDDEN.has(key)) throw new DeserializationError(`Forbidden key "${key}"`, `${path}.${key}`);
        checkPlain((value as any)[key], `${path}.${key}`, depth + 1);
    }
}

/** The value of an own property of an object (undefined for one it only inherits, or for no object). */
export function ownValue(object: unknown, key: string): any {
    return typeof object === 'object' && object !== null && Object.prototype.hasOwnProperty.call(object, key)
        ? (object as any)[key]
        : undefined;
}

/** The registered name of a node class, registering it (with a no-argument factory) when it has none. */
function typeNameOf(node: Node<any, any>): string {
    const type = node.constructor;
    for (const [name, entry] of types) if (entry.type === type) return name;
    registerNodeType(type as new () => Node<any, any>);
    return type.name;
}

/** Whether a function of a node is the one its class gives every instance (same source text). */
function madeByClass(fresh: any, key: string, value: (...args: any[]) => unknown): boolean {
    const own = key.startsWith('options.') ? fresh?.options?.[key.slice(8)] : fresh?.[key];
    return typeof own === 'function' && String(own) === String(value);
}

/** A function standing in for one that was not serialised: it raises a MissingFunctionError. */
function missing(type: string, uid: string, name: string, key: string): () => never {
    return () => {
        throw new MissingFunctionError(
            `Node "${name}" (${type} ${uid}) was deserialised without its function ${key}: functions are not serialised; ` +
                `give it back with ModelSerializer.deserialize(json, { callbacks: { "${uid}": { "${key}": fn } } })`,
            uid,
            key,
        );
    };
}

/** Describe one node. */
export function serializeNode(node: Node<any, any>): SerializedNode {
    if (node instanceof Model) throw new SerializationError(`Node "${node.name}" is a model: nested models are not serialised`);
    const type = typeNameOf(node);
    let fresh: Node<any, any> | undefined;
    try {
        fresh = types.get(type)!.create();
    } catch {
        fresh = undefined; // a class that needs arguments: every function of the node is the user's
    }
    const functions: string[] = [];
    const options: Record<string, unknown> = {};
    for (const [key, value] of Object.entries(node.options ?? {})) {
        if (key === 'uid' || key === 'name' || value === undefined) continue;
        if (typeof value === 'function') {
            if (!madeByClass(fresh, `options.${key}`, value as () => unknown)) functions.push(`options.${key}`);
        } else if (isPlain(value)) options[key] = value;
    }
    const data: SerializedNode['data'] = {};
    const skip = nodeMachinery();
    for (const key of Object.keys(node)) {
        if (skip.has(key)) continue;
        const value = (node as any)[key];
        if (typeof value === 'function') {
            if (!madeByClass(fresh, key, value)) functions.push(key);
        } else if (isPlain(value)) data[key] = { value };
        else if (typeof value === 'object' && DataSerializer.isRegistered(value.constructor))
            data[key] = { object: DataSerializer.serialize(value) };
        // anything else is the node's run-time state (queues, timers, maps), which its constructor makes again
    }
    const out: SerializedNode = { type, uid: node.uid, options, data, functions };
    if (node.hasName) out.name = node.name;
    return out;
}

/** Read one node of a document. */
export function deserializeNode(doc: any, path: string, callbacks: NodeCallbacks): Node<any, any> {
    if (doc === null || typeof doc !== 'object' || Array.isArray(doc)) throw new DeserializationError('A node must be an object', path);
    if (typeof doc.type !== 'string') throw new DeserializationError('A node needs its type (a string)', `${path}.type`);
    if (typeof doc.uid !== 'string') throw new DeserializationError('A node needs its uid (a string)', `${path}.uid`);
    if (doc.name !== undefined && typeof doc.name !== 'string') throw new DeserializationError('A name is a string', `${path}.name`);
    const entry = types.get(doc.type);
    if (!entry)
        throw new DeserializationError(
            `Unknown node type "${doc.type}": register the class with ModelSerializer.registerNode(${doc.type})`,
            `${path}.type`,
        );
    for (const key of ['options', 'data'] as const) {
        if (doc[key] !== undefined && (doc[key] === null || typeof doc[key] !== 'object' || Array.isArray(doc[key])))
            throw new DeserializationError(`${key} must be an object`, `${path}.${key}`);
    }
    checkPlain(doc.options ?? {}, `${path}.options`);
    const functions: unknown = doc.functions ?? [];
    if (!Array.isArray(functions) || functions.some((f) => typeof f !== 'string'))
        throw new DeserializationError('functions must be an array of property names', `${path}.functions`);

    let node: Node<any, any>;
    try {
        node = entry.create();
    } catch (e) {
        throw new DeserializationError(
            `Node type "${doc.type}" cannot be created without arguments: register it with a factory, ` +
                `ModelSerializer.registerNode(${doc.type}, () => new ${doc.type}(...))`,
            `${path}.type`,
            e,
        );
    }
    node.uid = doc.uid;
    node.setOptions({ ...(doc.options ?? {}), uid: doc.uid, ...(doc.name !== undefined ? { name: doc.name } : {}) });
    const skip = nodeMachinery();
    for (const [key, item] of Object.entries<any>(doc.data ?? {})) {
        const at = `${path}.data.${key}`;
        // skip holds `options` (an own property of every node) with the rest of a node's machinery
        if (FORBIDDEN.has(key) || skip.has(key)) throw new DeserializationError(`"${key}" is not a data property of a node`, at);
        if (item === null || typeof item !== 'object') throw new DeserializationError('A data property is { value } or { object }', at);
        if ('object' in item) (node as any)[key] = DataSerializer.deserialize(item.object as any);
        else {
            checkPlain(item.value, `${at}.value`);
            (node as any)[key] = item.value;
        }
    }
    // own properties only: a document's uid "constructor" or "toString" names no callback
    const given = ownValue(callbacks, doc.uid);
    if (given !== undefined && typeof given !== 'function' && (given === null || typeof given !== 'object'))
        throw new InvalidValueError(
            `callbacks["${doc.uid}"] must be a function or an object of functions by property, got ${String(given)}`,
        );
    if (typeof given === 'function' && functions.length > 1)
        throw new InvalidValueError(
            `Node "${node.name}" had ${functions.length} functions (${functions.join(', ')}): give callbacks["${doc.uid}"] as an object by property`,
        );
    // a callback for a function the document does not list would be dropped without a word
    // (a function with the source text of its class's own is not listed: the class gives it)
    const listed = functions.join(', ') || 'none';
    if (typeof given === 'function' && functions.length === 0)
        throw new InvalidValueError(`callbacks["${doc.uid}"]: node "${node.name}" has no function to give back in the document`);
    for (const key of typeof given === 'object' ? Object.keys(given) : []) {
        if (!functions.includes(key))
            throw new InvalidValueError(
                `callbacks["${doc.uid}"]["${key}"]: node "${node.name}" has no such function in the document (its functions: ${listed})`,
            );
    }
    for (const key of functions as string[]) {
        const fn = typeof given === 'function' ? given : ownValue(given, key);
        if (fn !== undefined && typeof fn !== 'function')
            throw new InvalidValueError(`callbacks["${doc.uid}"]["${key}"] must be a function, got ${String(fn)}`);
        const value = fn ?? missing(doc.type, doc.uid, node.name, key);
        if (key.startsWith('options.')) node.options = { ...node.options, [key.slice(8)]: value };
        else {
            if (FORBIDDEN.has(key) || skip.has(key))
                throw new DeserializationError(`"${key}" is not a function property of a node`, `${path}.functions`);
            (node as any)[key] = value;
        }
    }
    return node;
}

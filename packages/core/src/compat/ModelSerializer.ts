import { DataFrame } from '../data/DataFrame';
import { DataObject } from '../data/object/DataObject';
import { ReferenceSpace } from '../data/space/ReferenceSpace';
import { Node } from '../graph/Node';
import { PushOptions, PullOptions } from '../graph/options';
import { PushPromise, whenCompleted } from '../graph/completion';
import { Model } from '../model/Model';
import { ModelBuilder } from '../model/ModelBuilder';
import { CallbackNode } from '../nodes/CallbackNode';
import { PlaceholderNode } from '../nodes/PlaceholderNode';
import { CallbackSinkNode } from '../nodes/sinks/CallbackSinkNode';
import { LoggingSinkNode } from '../nodes/sinks/LoggingSinkNode';
import { OutletNode } from '../nodes/sinks/OutletNode';
import { CallbackSourceNode } from '../nodes/sources/CallbackSourceNode';
import { ListSourceNode } from '../nodes/sources/ListSourceNode';
import { DataSerializer } from '../serialization/DataSerializer';
import { DeserializationError } from '../serialization/DeserializationError';
import { SerializationError } from '../serialization/SerializationError';
import { DataObjectService } from '../services/DataObjectService';
import { DataService } from '../services/DataService';
import { MemoryDataService } from '../services/MemoryDataService';
import { NodeData } from '../services/NodeData';
import { NodeDataService } from '../services/NodeDataService';
import { Service } from '../services/Service';
import { TimeService } from '../services/TimeService';
import { VirtualTimeService } from '../services/VirtualTimeService';
import { GraphValidationError, InvalidValueError } from '../utils/errors';
import { MissingFunctionError } from './MissingFunctionError';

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

/** A serialised model: its uid, name, nodes and edges (by node uid). Services are not serialised. */
export interface SerializedModel {
    uid: string;
    name?: string;
    /** The uid of the node `model.push()` enters. */
    inlet?: string;
    nodes: SerializedNode[];
    edges: Array<{ from: string; to: string }>;
}

/** Options of {@link ModelSerializer.deserialize}. */
export interface ModelDeserializationOptions {
    /**
     * The functions of the nodes, by node uid: a function for a node that had one, or an object
     * by property (`{ pushCallback: fn, pullCallback: fn2 }`, `{ 'options.objectFilter': fn }`).
     * A node's function that is not given raises a {@link MissingFunctionError} when it is called.
     * A callback for a node or a function the document does not list (a function with the source
     * text of its class's own is not listed: the class gives it back) is an InvalidValueError.
     */
    callbacks?: Record<string, ((...args: any[]) => unknown) | Record<string, (...args: any[]) => unknown>>;
    /** Services of the model (as `ModelBuilder.addService`); the defaults are added as a build adds them. */
    services?: Service[];
}

interface NodeType {
    type: Function;
    create: () => Node<any, any>;
}

const FORBIDDEN = new Set(['__proto__', 'constructor', 'prototype']);
const types = new Map<string, NodeType>();
/** The models being built after deserialisation: their pushes and pulls wait for it. */
const building = new WeakMap<Model<any, any>, Promise<Model<any, any>>>();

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
function ownValue(object: unknown, key: string): any {
    return typeof object === 'object' && object !== null && Object.prototype.hasOwnProperty.call(object, key)
        ? (object as any)[key]
        : undefined;
}

/** The registered name of a node class, registering it (with a no-argument factory) when it has none. */
function typeNameOf(node: Node<any, any>): string {
    const type = node.constructor;
    for (const [name, entry] of types) if (entry.type === type) return name;
    ModelSerializer.registerNode(type as new () => Node<any, any>);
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
function serializeNode(node: Node<any, any>): SerializedNode {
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
function deserializeNode(doc: any, path: string, callbacks: NonNullable<ModelDeserializationOptions['callbacks']>): Node<any, any> {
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

/**
 * Upstream's `ModelSerializer`: a model's graph as a JSON document and back. A node is written as
 * its registered class name with its uid, name, plain options and data properties; a document
 * never carries code. The functions of a node (a CallbackNode's callback, a function option) are
 * listed by name, not written: give them back to `deserialize` (`{ callbacks: { [uid]: fn } }`);
 * one that is not given raises a {@link MissingFunctionError} naming the node when it is called,
 * which fails that push like any node error (reported as the model's `error` event).
 *
 * Node classes are known by name once registered ({@link registerNode}) or once a model with
 * them was serialised in this process; the core's callback, placeholder, list and logging nodes
 * are registered. Services are not serialised: the deserialised model gets the default ones and
 * those given in `options.services`.
 *
 * @example
 * ```ts
 * const json = ModelSerializer.serialize(model);
 * const copy = ModelSerializer.deserialize(json, { callbacks: { [callbackNode.uid]: (frame) => frame } });
 * ```
 */
export class ModelSerializer {
    /**
     * Make a node class known to deserialisation by its name (`Class.name`, or the name given,
     * for minified code). `create` makes an instance to fill with the document's data (default
     * `new Class()`).
     * @throws {SerializationError} when another class is registered under that name
     */
    public static registerNode<T extends Node<any, any>>(type: new (...args: any[]) => T, create?: () => T, givenName?: string): void {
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
     * The model's graph as a JSON document (registering the classes of its nodes).
     * @throws {SerializationError} for a model that holds a nested model
     */
    public static serialize(model: Model<any, any>): SerializedModel {
        if (!(model instanceof Model)) throw new SerializationError(`ModelSerializer.serialize needs a Model, got ${String(model)}`);
        const out: SerializedModel = {
            uid: model.uid,
            nodes: model.nodes.map(serializeNode),
            edges: model.edges.map((e) => ({ from: e.inputNode.uid, to: e.outputNode.uid })),
        };
        if (model.hasName) out.name = model.name;
        const inlet = (model as any)._inlet as Node<any, any> | undefined;
        if (inlet) out.inlet = inlet.uid;
        return out;
    }

    /**
     * The model of a document (an object or its JSON text), returned at once while it builds:
     * pushes and pulls wait for the build ({@link whenBuilt} resolves then).
     * @throws {DeserializationError} for a document of the wrong shape, with a forbidden key or an unknown node type
     * @throws {GraphValidationError} for a graph that cannot run
     */
    public static deserialize<In extends DataFrame = DataFrame, Out extends DataFrame = In>(
        json: SerializedModel | string,
        options: ModelDeserializationOptions = {},
    ): Model<In, Out> {
        let doc: any = json;
        if (typeof json === 'string') {
            try {
                doc = JSON.parse(json);
            } catch (e) {
                throw new DeserializationError(`Not JSON: ${(e as Error).message}`, '$', e);
            }
        }
        if (doc === null || typeof doc !== 'object' || Array.isArray(doc))
            throw new DeserializationError('A model document is an object', '$');
        if (typeof doc.uid !== 'string') throw new DeserializationError('A model needs its uid (a string)', '$.uid');
        if (doc.name !== undefined && typeof doc.name !== 'string') throw new DeserializationError('A name is a string', '$.name');
        if (!Array.isArray(doc.nodes)) throw new DeserializationError('nodes must be an array', '$.nodes');
        if (!Array.isArray(doc.edges)) throw new DeserializationError('edges must be an array', '$.edges');
        const callbacks = options.callbacks ?? {};
        const byUID = new Map<string, Node<any, any>>();
        doc.nodes.forEach((n: any, i: number) => {
            const node = deserializeNode(n, `$.nodes[${i}]`, callbacks);
            if (byUID.has(node.uid)) throw new DeserializationError(`Two nodes have the uid "${node.uid}"`, `$.nodes[${i}].uid`);
            byUID.set(node.uid, node);
        });
        for (const uid of Object.keys(callbacks)) {
            if (!byUID.has(uid)) throw new InvalidValueError(`callbacks["${uid}"]: the document has no node with that uid`);
        }
        const links: [Node<any, any>, Node<any, any>][] = doc.edges.map((e: any, i: number) => {
            const from = byUID.get(e?.from);
            const to = byUID.get(e?.to);
            if (!from || !to) throw new DeserializationError('An edge connects the uids of two nodes of the document', `$.edges[${i}]`);
            return [from, to];
        });
        let inlet: Node<any, any> | undefined;
        if (doc.inlet !== undefined) {
            inlet = byUID.get(doc.inlet);
            if (!inlet) throw new DeserializationError('The inlet is the uid of a node of the document', '$.inlet');
        }

        const model = new Model<In, Out>({ uid: doc.uid, name: doc.name });
        const all = new Set(byUID.values());
        for (const [from, to] of links) from._link(to);
        try {
            (ModelBuilder.prototype as any).validate.call(ModelBuilder.create(), all, new Map());
        } catch (e) {
            for (const [from, to] of links) from._unlink(to);
            throw e;
        }
        // the services a ModelBuilder gives a model it builds
        const services = (options.services ?? []).slice();
        const has = (type: Function) => services.some((s) => s instanceof DataService && s.dataType === type);
        if (!has(DataObject)) services.push(new DataObjectService());
        if (!has(ReferenceSpace)) services.push(new DataService<string, ReferenceSpace>(new MemoryDataService(ReferenceSpace)));
        if (!has(NodeData)) services.push(new NodeDataService());
        if (!services.some((s) => s instanceof TimeService)) services.push(new TimeService());
        for (const s of services) {
            s.model = model;
            model._addService(s);
        }
        model._setGraph(Array.from(all), inlet);
        const built = finishBuild(model, services, all);
        building.set(model, built);
        // until the build is done, this model's pushes and pulls wait for it (own methods of the
        // instance, removed then, so other models' push path is untouched)
        const push = model.push;
        const pull = model.pull;
        Object.defineProperty(model, 'push', {
            configurable: true,
            writable: true,
            value: (frame: In | In[], pushOptions?: PushOptions) => {
                const uids = (Array.isArray(frame) ? frame : [frame]).map((f) => f?.uid);
                return PushPromise._of(
                    built.then(() => push.call(model, frame, pushOptions)),
                    () => whenCompleted(model, uids, 'model'),
                );
            },
        });
        Object.defineProperty(model, 'pull', {
            configurable: true,
            writable: true,
            value: (pullOptions?: PullOptions) => built.then(() => pull.call(model, pullOptions)),
        });
        const waiting = { push: model.push, pull: model.pull };
        const done = () => {
            building.delete(model);
            // a push or pull the caller put in their place meanwhile stays
            for (const key of ['push', 'pull'] as const) if (ownValue(model, key) === waiting[key]) delete (model as any)[key];
        };
        built.then(done, (e) => {
            done();
            model.logger('error', `The deserialised model "${model.name}" failed to build: ${(e as Error)?.message ?? e}`, e);
        });
        return model;
    }

    /** Resolves a model once it is built (at once for a model that is not being deserialised). */
    public static whenBuilt<M extends Model<any, any>>(model: M): Promise<M> {
        return (building.get(model) as Promise<M> | undefined) ?? Promise.resolve(model);
    }
}

/**
 * The asynchronous part of a build, as ModelBuilder.build does it: services, then nodes, then
 * `ready`. Keep it in step with ModelBuilder.build (see the note there).
 */
async function finishBuild<M extends Model<any, any>>(model: M, services: Service[], all: Set<Node<any, any>>): Promise<M> {
    const time = model.timeService;
    if (time instanceof VirtualTimeService) {
        time.track(model);
        model.on('destroy', () => time.untrack(model));
    }
    await time.emitAsync('build', model);
    for (const s of services) if (s !== time) await s.emitAsync('build', model);
    await model.findDataService(ReferenceSpace)!.insert(model.referenceSpace.uid, model.referenceSpace);
    for (const n of all) n.model = model;
    for (const n of all) {
        try {
            await n.emitAsync('build', model);
        } catch (e) {
            await model.destroy().catch(() => undefined);
            if (!(e instanceof Error)) throw e;
            throw new GraphValidationError(`Node "${n.name}" failed to build: ${e.message}`, e);
        }
    }
    for (const n of all) n.emit('ready');
    model._markBuilt();
    model.emit('ready');
    return model;
}

// by their names as written here: a minified bundle renames the classes themselves
const builtIn: Array<[Function, string]> = [
    [CallbackNode, 'CallbackNode'],
    [CallbackSinkNode, 'CallbackSinkNode'],
    [CallbackSourceNode, 'CallbackSourceNode'],
    [PlaceholderNode, 'PlaceholderNode'],
    [OutletNode, 'OutletNode'],
    [ListSourceNode, 'ListSourceNode'],
    [LoggingSinkNode, 'LoggingSinkNode'],
];
for (const [type, name] of builtIn) ModelSerializer.registerNode(type as new () => Node<any, any>, undefined, name);

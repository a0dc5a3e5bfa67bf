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
import { deserializeNode, NodeCallbacks, ownValue, registerNodeType, SerializedNode, serializeNode } from './nodeDocument';

export type { SerializedNode };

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
    callbacks?: NodeCallbacks;
    /** Services of the model (as `ModelBuilder.addService`); the defaults are added as a build adds them. */
    services?: Service[];
}

/** The models being built after deserialisation: their pushes and pulls wait for it. */
const building = new WeakMap<Model<any, any>, Promise<Model<any, any>>>();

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
        registerNodeType(type, create, givenName);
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

/**
 * The messages a WorkerNode and its workers exchange, and how values cross the thread boundary.
 * Frames and registered objects travel as `DataSerializer` documents (plain JSON objects, which
 * `postMessage` copies with the structured clone algorithm); other values are cloned as they are.
 * @internal
 * @module
 */
import { DataSerializer, Serialized } from '../serialization/DataSerializer';
import { serializeError, deserializeError } from '../services/ServiceCall';
import type { SerializedError } from '../services/ServiceCall';

export { serializeError, deserializeError };
export type { SerializedError };

/** A value as it crosses the thread boundary. @internal */
export type Encoded =
    | { k: 0; v: unknown } // structured clone
    | { k: 1; v: Serialized } // DataSerializer document
    | { k: 2; v: Encoded[] } // array
    | { k: 3 } // undefined
    | { k: 4; v: SerializedError }; // error

/** Push options that can be copied to a worker (primitive values only). @internal */
export type WireOptions = Record<string, string | number | boolean | null>;

/** Main thread -> worker. @internal */
export type ToWorker =
    | { t: 'push'; id: number; frames: Serialized; options?: WireOptions }
    | { t: 'pull'; id: number; options?: WireOptions }
    | { t: 'fire'; id: number }
    | { t: 'res'; id: number; ok: boolean; value?: Encoded; error?: SerializedError }
    | { t: 'evt'; service: string; event: string; args: Encoded[] }
    | { t: 'invoke'; id: number; method: string; args: Encoded[] }
    | { t: 'destroy' };

/** A batch of messages to a worker: its sequence number and the main thread's time. @internal */
export interface ToWorkerBatch {
    s: number;
    time: number;
    m: ToWorker[];
}

/**
 * A worker as the pool sees it: the part of Node's `worker_threads.Worker` it uses. Web Workers
 * are wrapped to look the same (`WebWorkerThread`), so one pool drives both. @internal
 */
export interface ThreadLike {
    /** An id, unique in the process or page. */
    readonly threadId: number;
    /** `message` (a batch from the worker), `error` (uncaught in the worker), `messageerror`, `exit` (with the code). */
    on(event: 'message' | 'error' | 'messageerror' | 'exit', listener: (...args: any[]) => void): unknown;
    /** Post a batch to the worker. */
    postMessage(message: unknown): void;
    /** Stop the worker; resolves with its exit code. */
    terminate(): Promise<number>;
}

/** What a worker's graph looks like, reported when it is ready. @internal */
export interface WorkerGraphInfo {
    hasInlet: boolean;
    hasSources: boolean;
}

/** Worker -> main thread. @internal */
export type FromWorker =
    | { t: 'ready'; info: WorkerGraphInfo }
    | { t: 'init-error'; error: SerializedError }
    | { t: 'ack'; id: number; error?: SerializedError }
    | { t: 'ret'; id: number; ok: boolean; value?: Encoded; error?: SerializedError }
    | { t: 'out'; frames: Serialized }
    | { t: 'idle'; s: number }
    | { t: 'event'; name: string; payload: Encoded }
    | { t: 'pull' }
    | { t: 'call'; id: number; service: string; method: string; args: Encoded[] }
    | { t: 'sub'; service: string; event: string }
    | { t: 'timer'; id: number; delay: number }
    | { t: 'clear'; id: number }
    | { t: 'log'; level: 'debug' | 'info' | 'warn' | 'error'; message: string }
    | { t: 'destroyed' };

/** A main-thread service as a worker sees it. @internal */
export interface ServiceDescriptor {
    uid: string;
    name: string;
    /** `data` for a DataService (proxied through a driver), `service` for any other service. */
    kind: 'data' | 'service';
    /** For data services: the nearest core class (`DataObjectService`, `NodeDataService`, ...). */
    base?: string;
    /** For data services: the `__type` name of the stored class. */
    dataType?: string;
    /** For other services: the methods that can be called. */
    methods?: string[];
}

/** TypeScript support in a worker. @internal */
export interface TsSetup {
    /** Absolute path of the ts-node package, used to compile a file that is not in the cache. */
    tsNode: string;
    /** The tsconfig ts-node uses (the main thread's), if known. */
    project?: string;
    /** Where to look for a tsconfig when `project` is not known. */
    searchDir?: string;
    /** Compiler options for files that no tsconfig covers. */
    compilerOptions?: Record<string, unknown>;
    /** Fingerprint of the compiler and its options: part of every cache key. */
    key: string;
    /** Directory of the compiled-file cache, or undefined for none. */
    cacheDir?: string;
}

/** The `workerData` every worker starts with. @internal */
export interface WorkerInit {
    /** Absolute path of the worker-side runner module. */
    runner: string;
    ts?: TsSetup;
    kind: 'function' | 'file' | 'node';
    /** The builder function's source, the absolute path of the graph file, or a node's description (JSON of a {@link NodeDescription}). */
    source: string;
    /** The file whose `require` the builder function uses (the caller of `new WorkerNode`). */
    filename: string;
    args?: unknown;
    services: ServiceDescriptor[];
    proxyServices: boolean;
    time: { unit: string; virtual: boolean; now: number };
    referenceSpace?: Serialized;
    forwardOutputs: boolean;
    /** Milliseconds of work after which a worker sends its results (see WorkerNodeOptions.workerBatchTime). */
    batchTime: number;
    name: string;
    index: number;
    /** The sources of the functions `invokeMethod` calls, by name. */
    methods?: Array<{ name: string; source: string }>;
}

/** A node instance as it crosses to a worker: where its class is, and its data. @internal */
export interface NodeDescription {
    /** Absolute paths of the modules that define the class. */
    imports: string[];
    /** The class's name (the export to take). */
    className: string;
    /** The node's own data properties, encoded. */
    state: Record<string, Encoded>;
}

/** Encode a value for postMessage. @internal */
export function encode(value: unknown): Encoded {
    if (value === undefined) return { k: 3 };
    if (value === null || typeof value !== 'object') return { k: 0, v: value };
    if (Array.isArray(value)) return { k: 2, v: value.map(encode) };
    if (value instanceof Error) return { k: 4, v: serializeError(value) };
    if (DataSerializer.isRegistered((value as object).constructor)) return { k: 1, v: DataSerializer.serialize(value) };
    return { k: 0, v: value };
}

/** Decode a value encoded with {@link encode}. @internal */
export function decode(value: Encoded): any {
    switch (value.k) {
        case 0:
            return value.v;
        case 1:
            return DataSerializer.deserialize(value.v);
        case 2:
            return value.v.map(decode);
        case 3:
            return undefined;
        case 4:
            return deserializeError(value.v);
    }
}

/** Copy the primitive values of push/pull options (the rest cannot cross threads). @internal */
export function wireOptions(options: Record<string, unknown> | undefined): WireOptions | undefined {
    if (!options) return undefined;
    let out: WireOptions | undefined;
    for (const k in options) {
        if (k === 'sourceNode' || k === 'lastNode' || k === 'requestedNode' || k.startsWith('_')) continue;
        const v = options[k];
        if (v === null || typeof v === 'string' || typeof v === 'number' || typeof v === 'boolean') (out ??= {})[k] = v;
    }
    return out;
}

/** How worker-side proxies reach the main thread. @internal */
export interface WorkerLink {
    /** Post a message to the main thread (batched). */
    post(message: FromWorker): void;
    /** Call a method of a main-thread service; resolves with its (decoded) result. */
    call(service: string, method: string, args: unknown[]): Promise<any>;
    /** Ask the main thread to forward an event of one of its services. */
    subscribe(service: string, event: string): void;
}

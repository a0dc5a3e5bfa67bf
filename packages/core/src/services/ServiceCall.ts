/**
 * Calling a service's methods and subscribing to its events across a message channel: the rules
 * of what a channel may reach, and how errors cross it. Used by the two channels of the project,
 * a WorkerNode's worker threads (which call the main thread's services) and `@openhps/remote`
 * (whose `exposeService` serves remote models), so both apply the same exposure rules:
 *
 * - a DataService exposes its read methods ({@link READ_SERVICE_METHODS}) unless writes are
 *   allowed, which adds {@link WRITE_SERVICE_METHODS};
 * - any other service exposes the methods listed, or with `allowWrites` all its public methods
 *   ({@link publicServiceMethods});
 * - an explicit `methods` list replaces those defaults, but never reaches the methods of
 *   EventEmitter and Service (`emit`, `on`, `setModel`, ...), `constructor` or a name starting
 *   with `_`.
 *
 * How values are encoded is the channel's: structured clone between threads, JSON text (with the
 * checks of a trust boundary) between processes.
 * @module
 */
import { EventEmitter } from '../utils/EventEmitter';
import { NodeError } from '../utils/errors';
import { OpenHPSError } from '../utils/OpenHPSError';
import { Service } from './Service';
import { DataService } from './DataService';

/** The DataService methods that only read: what a channel may call by default. */
export const READ_SERVICE_METHODS: readonly string[] = Object.freeze(['findByUID', 'findOne', 'findAll', 'count']);
/** The DataService methods that change data: callable only where writes are allowed. */
export const WRITE_SERVICE_METHODS: readonly string[] = Object.freeze(['insert', 'delete', 'deleteAll']);

/** A method call refused by a {@link ServiceExposure}: the method is not exposed, or the service is unknown. */
export class ServiceCallForbiddenError extends OpenHPSError {}

/** Methods never callable across a channel, whatever a `methods` list says. */
const NEVER_EXPOSED = new Set(
    ['constructor'].concat(Object.getOwnPropertyNames(EventEmitter.prototype), Object.getOwnPropertyNames(Service.prototype)),
);

/** Whether a method name may ever be exposed (not private, not EventEmitter's or Service's own). */
function exposable(name: string): boolean {
    return !name.startsWith('_') && !NEVER_EXPOSED.has(name);
}

/**
 * The public methods of a service: functions of its classes below Service (and own function
 * properties), without private (`_`) names and the methods of EventEmitter and Service.
 */
export function publicServiceMethods(service: Service): string[] {
    const names = new Set<string>();
    let proto = Object.getPrototypeOf(service);
    while (proto && proto !== Service.prototype && proto !== EventEmitter.prototype && proto !== Object.prototype) {
        for (const name of Object.getOwnPropertyNames(proto)) {
            if (!exposable(name)) continue;
            const d = Object.getOwnPropertyDescriptor(proto, name);
            if (d && typeof d.value === 'function') names.add(name);
        }
        proto = Object.getPrototypeOf(proto);
    }
    for (const name of Object.keys(service)) {
        if (exposable(name) && typeof (service as any)[name] === 'function') names.add(name);
    }
    return Array.from(names);
}

/** What a channel may do with a service. */
export interface ServiceExposureOptions {
    /** The methods that may be called (replaces the defaults; private and EventEmitter/Service methods stay refused). */
    methods?: readonly string[];
    /** Also allow the writing methods (DataService: insert, delete, deleteAll; other services: all public methods). Default false. */
    allowWrites?: boolean;
    /** Who calls, for refusal messages: `remotely`, `by a worker`. Default `remotely`. */
    caller?: string;
}

/**
 * One service as a channel sees it: which methods may be called, calling them, and listening to
 * its events.
 *
 * @example
 * ```ts
 * const exposure = new ServiceExposure(objects); // findByUID, findOne, findAll, count
 * await exposure.call('count', []);
 * await exposure.call('deleteAll', []); // rejects with a ServiceCallForbiddenError (read-only)
 * ```
 */
export class ServiceExposure {
    /** The methods that may be called. */
    public readonly methods: ReadonlySet<string>;
    private caller: string;

    /**
     * @param service the exposed service
     * @param name the name callers use for it (default `service.name`)
     * @param options what may be called
     */
    constructor(
        public readonly service: Service,
        options: ServiceExposureOptions = {},
        public readonly name: string = service.name,
    ) {
        const methods =
            options.methods ??
            (service instanceof DataService || !options.allowWrites
                ? options.allowWrites
                    ? READ_SERVICE_METHODS.concat(WRITE_SERVICE_METHODS)
                    : READ_SERVICE_METHODS
                : publicServiceMethods(service));
        this.methods = new Set(methods.filter(exposable));
        this.caller = options.caller ?? 'remotely';
    }

    /** Why `method` cannot be called, or undefined when it can. */
    public refusal(method: unknown): string | undefined {
        if (typeof method === 'string' && this.methods.has(method) && typeof (this.service as any)[method] === 'function') return undefined;
        const readOnly = typeof method === 'string' && WRITE_SERVICE_METHODS.includes(method) && !this.methods.has(method);
        return `Method ${String(method)} of service ${this.name} cannot be called ${this.caller}${
            readOnly ? ' (the service is exposed read-only: expose it with allowWrites)' : ''
        }`;
    }

    /**
     * Call a method; resolves with its result. Rejects with a {@link ServiceCallForbiddenError}
     * when the method is not exposed, and with the method's error (thrown or rejected) otherwise.
     */
    public call(method: string, args: readonly unknown[]): Promise<unknown> {
        const refused = this.refusal(method);
        if (refused) return Promise.reject(new ServiceCallForbiddenError(refused));
        try {
            return Promise.resolve((this.service as any)[method](...args));
        } catch (e) {
            return Promise.reject(e);
        }
    }

    /** Listen to an event of the service; returns the function that removes the listener. */
    public on(event: string, listener: (...args: unknown[]) => void): () => void {
        this.service.on(event, listener);
        return () => {
            this.service.off(event, listener);
        };
    }
}

/** An error as it crosses a channel. */
export interface SerializedError {
    name: string;
    message: string;
    /** Only where the channel carries details (threads of one process), never across a trust boundary. */
    stack?: string;
    nodeUID?: string;
    frameUID?: string;
}

/** Longest error name and message accepted from a channel. */
const MAX_NAME = 100;
const MAX_MESSAGE = 10000;

/**
 * Turn an error into something a channel can carry.
 * @param details also the stack and the node/frame uids of a NodeError (default true; false across a trust boundary)
 */
export function serializeError(e: unknown, details = true): SerializedError {
    if (e instanceof Error) {
        const out: SerializedError = { name: e.name || 'Error', message: e.message };
        if (!details) return out;
        out.stack = e.stack;
        if (e instanceof NodeError) {
            out.nodeUID = e.nodeUID;
            out.frameUID = e.frameUID;
        }
        return out;
    }
    return { name: 'Error', message: String(e) };
}

/**
 * The name and message of an error that crossed a channel, checked: strings of bounded length
 * (`Error` and a placeholder when missing).
 */
export function errorFields(e: Partial<SerializedError> | undefined): { name: string; message: string } {
    return {
        name: typeof e?.name === 'string' ? e.name.slice(0, MAX_NAME) : 'Error',
        message: typeof e?.message === 'string' ? e.message.slice(0, MAX_MESSAGE) : 'unknown remote error',
    };
}

/** Rebuild a plain Error (with the name and stack it had) from a serialized one. */
export function deserializeError(e: SerializedError): Error {
    const { name, message } = errorFields(e);
    const err = new Error(message);
    err.name = name;
    if (typeof e.stack === 'string') err.stack = e.stack;
    return err;
}

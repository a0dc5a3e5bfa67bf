/**
 * The types of a remote endpoint: options, counters, what the authorisation hook sees, and the
 * identifier check every name on the wire passes.
 * @module
 */
import type { Logger, TimeService } from '@openhps/core';
import type { DataFrame } from '@openhps/core';
import { identifierProblem, MessageKind, RemoteMessage } from './protocol';
import { RemoteIdentifierError, RemoteOptionError } from './errors';
import type { RemoteEndpoint } from './RemoteEndpoint';

/** Why an incoming message was dropped. */
export type DropReason =
    | 'oversize'
    | 'malformed'
    | 'invalid'
    | 'deserialize'
    | 'unknown-node'
    | 'unknown-service'
    | 'forbidden-method'
    | 'unauthorized'
    | 'unexpected-sender'
    | 'busy';

/**
 * What the `authorize` hook knows about a request: who sent it, as far as the transport proves it.
 */
export interface RemoteContext {
    /** The receiving endpoint. */
    endpoint: RemoteEndpoint;
    /** The sender's endpoint id (the message's `from`, which the transport checked against `origin`). */
    sender: string;
    /**
     * Whether the transport vouches for `sender`: over socket.io the endpoint id bound at the
     * handshake; over MQTT the topic's sender level, which the broker proves only when its ACL
     * binds it to the client id or user name (docs/remote.md). False for transports that cannot tell.
     */
    proven: boolean;
    /** The identity the transport's authentication gave (socket.io: what the server's `auth` function returned). */
    identity?: string;
    /** `push`, `pull` or `service`. */
    kind: MessageKind;
    /** The node uid or service name. */
    uid: string;
    /** Service calls: the method. */
    method?: string;
}

/**
 * Decides a request before it runs: return (or resolve) true to run it. A refused request is
 * answered with a {@link RemoteForbiddenError} and counted (`droppedBy.unauthorized`).
 *
 * @example
 * ```ts
 * const authorize: RemoteAuthorizer = (ctx) => ctx.method === 'count' || (ctx.proven && ctx.sender === 'admin');
 * ```
 */
export type RemoteAuthorizer = (context: RemoteContext, message: RemoteMessage) => boolean | Promise<boolean>;

/** Counters of an endpoint, for monitoring and tests. */
export interface RemoteStats {
    /** Messages sent (re-sends included). */
    sent: number;
    /** Messages received (own echoes excluded). */
    received: number;
    /** Requests re-sent after their acknowledgement timeout or a reconnection. */
    retries: number;
    /** Pushes whose frame uid was already handled (answered from the de-duplication window). */
    duplicates: number;
    /** Responses to requests that were already answered (late or duplicate acknowledgements). */
    lateResponses: number;
    /** Dropped messages, total. */
    dropped: number;
    /** Dropped messages by reason. */
    droppedBy: Record<DropReason, number>;
    /** Reconnections of the transport. */
    reconnects: number;
}

/** Where a transport received a message (MQTT: from its topic). */
export interface MessageTopic {
    /** The uid level of the topic. */
    uid: string;
    /** The kind level. */
    kind: MessageKind;
    /** Responses: the addressed endpoint level. */
    to?: string;
}

/** Who sent a message, as far as the transport can tell. */
export interface MessageOrigin {
    /**
     * The sender the transport saw: the MQTT topic's sender level (proven by the broker when its
     * ACL binds it to the client id or user name), the endpoint id bound to the socket.io
     * connection at its handshake. A message whose `from` differs is dropped as invalid.
     */
    sender: string;
    /** The identity the transport's authentication established (socket.io: what the `auth` function returned). */
    identity?: string;
}

/** Options every endpoint (transport) accepts. */
export interface RemoteEndpointOptions {
    /** Id of this endpoint (responses are addressed to it). Default a random id. */
    id?: string;
    /** Largest accepted incoming message in bytes; larger ones are dropped. Default 1 MiB. */
    maxMessageSize?: number;
    /** Milliseconds to wait for an acknowledgement before a request is sent again. Default 2000. */
    ackTimeout?: number;
    /** Milliseconds after which an unacknowledged request is rejected with a RemoteTimeoutError. Default 60000. */
    requestTimeout?: number;
    /** How many handled frame uids (and request ids) are remembered for de-duplication. Default 100000. */
    dedupWindow?: number;
    /**
     * Bytes (as JSON text) of service results kept to answer duplicate requests. Past it the
     * oldest results are let go and only their outcome is kept: a duplicate of such a request is
     * answered with a RemoteError saying it ran, never run twice. Default 8 MiB.
     */
    dedupBytes?: number;
    /** Requests of this endpoint that may wait for their answers at once; more reject with a RemoteBusyError. Default 10000. */
    maxPending?: number;
    /**
     * Incoming requests (pushes, pulls, service calls) that may run here at once; more are answered
     * with a RemoteBusyError (and not remembered, so a re-send later runs). Default 1000.
     */
    maxInFlight?: number;
    /** Where warnings (dropped messages) go. Default: warnings and errors to the console. */
    logger?: Logger;
    /**
     * Decides every push, pull and service request this endpoint receives (after the service's
     * own `authorize`, if any). Default: every request that reaches an exposed method or a
     * registered node runs.
     */
    authorize?: RemoteAuthorizer;
    /**
     * The endpoint id of the remote end requests go to by default (a {@link RemoteService} or
     * remote node may name another). With it, only that endpoint handles them, a response from
     * any other endpoint is dropped (`droppedBy['unexpected-sender']`), and node events are
     * accepted only from it. Without it a request goes to whoever holds the uid, and the first
     * response wins.
     */
    peer?: string;
    /**
     * The clock of acknowledgement timeouts, re-sends and request deadlines (`ackTimeout` and
     * `requestTimeout` stay in milliseconds). Default the TimeService of the first model whose
     * remote node is built on this endpoint, and a real-time clock until then. A
     * VirtualTimeService makes retries and timeouts run when that clock is advanced.
     */
    timeService?: TimeService;
}

/** What a {@link RemoteNode} does with messages for it. Implemented by the remote nodes. */
export interface RemoteNodeHandler {
    /** A frame pushed by the remote end: resolve when handled here. */
    onRemotePush(frame: DataFrame, from: string): Promise<void>;
    /** A pull from the remote end: resolve when the pull was handled here. */
    onRemotePull(count: number | undefined, from: string): Promise<void>;
    /** A `completed`/`error` event from the remote end. */
    onRemoteEvent(event: string, payload: unknown, from: string): void;
}

/** Options of {@link RemoteEndpoint.exposeService}. */
export interface ExposeServiceOptions {
    /** Name the service is called by (default `service.name`). */
    name?: string;
    /**
     * Methods remote callers may call. Default the read-only DataService methods
     * ({@link READ_SERVICE_METHODS}: findByUID, findOne, findAll, count), plus
     * {@link WRITE_SERVICE_METHODS} (insert, delete, deleteAll) with `allowWrites`; a service that
     * is not a DataService: with `allowWrites` all its public methods. Private (`_`) methods and
     * those of EventEmitter and Service are never callable (core's `ServiceExposure` rules).
     */
    methods?: string[];
    /** Also let remote callers insert and delete (ignored when `methods` is given). Default false. */
    allowWrites?: boolean;
    /** Decides every call of this service (before the endpoint's `authorize`). */
    authorize?: RemoteAuthorizer;
    /** Events forwarded to remote listeners. Default `insert` and `delete`. */
    events?: string[];
}

/**
 * Throw a {@link RemoteIdentifierError} when `value` cannot be an identifier on the wire (see
 * {@link identifierProblem}).
 * @param what what the value is, for the message (`node uid`, `endpoint id`...)
 */
export function assertIdentifier(what: string, value: unknown): asserts value is string {
    const problem = identifierProblem(value);
    if (problem) throw new RemoteIdentifierError(`The ${what} ${JSON.stringify(value)} ${problem}`);
}

/** The range of a numeric option: at least `min` (above it with `above`), a whole number with `whole`. @internal */
export interface OptionRange {
    min: number;
    above?: true;
    whole?: true;
}

/** The range of each numeric endpoint option. */
const ENDPOINT_LIMITS: Record<string, OptionRange> = {
    maxMessageSize: { min: 1, whole: true },
    ackTimeout: { min: 0, above: true },
    requestTimeout: { min: 0, above: true },
    dedupWindow: { min: 0, whole: true },
    dedupBytes: { min: 0 },
    maxPending: { min: 1, whole: true },
    maxInFlight: { min: 1, whole: true },
};

/**
 * Check numeric options (by default the endpoint's): each one given must be a finite number in its
 * range (timeouts above 0 milliseconds, sizes and counts at least 0 or 1, counts whole), else a
 * RemoteOptionError names it and the value given. An option left out (undefined) takes its default.
 * @internal
 */
export function checkLimits(options: object, limits: Record<string, OptionRange> = ENDPOINT_LIMITS): void {
    for (const [name, { min, above, whole }] of Object.entries(limits)) {
        const v = (options as Record<string, unknown>)[name];
        if (v === undefined) continue;
        const ok = typeof v === 'number' && Number.isFinite(v) && (above ? v > min : v >= min) && (!whole || Number.isInteger(v));
        if (!ok) {
            const range = `${whole ? 'a whole number' : 'a finite number'} ${above ? '>' : '>='} ${min}`;
            throw new RemoteOptionError(`${name} must be ${range} (got ${typeof v === 'string' ? JSON.stringify(v) : String(v)})`);
        }
    }
}

/** The default logger: warnings and errors to the console. @internal */
export const defaultLogger: Logger = (level, message) => {
    if (level === 'warn' || level === 'error') console.warn(message);
};

/** Counters that all start at zero. @internal */
export function emptyStats(): RemoteStats {
    return {
        sent: 0,
        received: 0,
        retries: 0,
        duplicates: 0,
        lateResponses: 0,
        dropped: 0,
        reconnects: 0,
        droppedBy: {
            oversize: 0,
            malformed: 0,
            invalid: 0,
            deserialize: 0,
            'unknown-node': 0,
            'unknown-service': 0,
            'forbidden-method': 0,
            unauthorized: 0,
            'unexpected-sender': 0,
            busy: 0,
        },
    };
}

/** What the request servers of an endpoint (nodes, services) need from it. @internal */
export interface RequestHost {
    /** Count and log a dropped message. */
    drop(reason: DropReason, detail: string): void;
    /** Answer a request once `answer` settles; `cacheKey`: its result counts against `dedupBytes`. */
    respond(req: RemoteMessage, answer: Promise<Partial<RemoteMessage>>, cacheKey?: string): void;
    /** The endpoint's counters. */
    readonly stats: RemoteStats;
}

import { EventEmitter } from 'events';
import {
    DataFrame,
    DataSerializer,
    DeserializationError,
    generateUUID,
    READ_SERVICE_METHODS,
    Service,
    ServiceExposure,
    TimeService,
    TimeUnit,
    WRITE_SERVICE_METHODS,
} from '@openhps/core';
import { identifierProblem, MessageKind, PROTOCOL_VERSION, RemoteMessage, validateMessage } from './protocol';
import { RemoteBusyError, RemoteClosedError, RemoteError, RemoteIdentifierError, RemoteTimeoutError } from './errors';
import { decodeValue, encodeValue, fromWireError, toWireError } from './values';

/** A logger, as a model's: `(level, message, data?)`. */
export type RemoteLogger = (level: 'debug' | 'info' | 'warn' | 'error', message: string, data?: unknown) => void;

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
    logger?: RemoteLogger;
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

interface Pending {
    msg: RemoteMessage;
    resolve: (result: unknown) => void;
    reject: (e: unknown) => void;
    /** The acknowledgement timer on the endpoint's TimeService. */
    timer?: unknown;
    /** When the request times out, in the TimeService's unit. */
    deadline: number;
}

interface Exposed {
    exposure: ServiceExposure;
    authorize?: RemoteAuthorizer;
    detach: () => void;
}

/** core's READ_SERVICE_METHODS and WRITE_SERVICE_METHODS, re-exported where remote users found them. */
export { READ_SERVICE_METHODS, WRITE_SERVICE_METHODS };
/** The methods an exposed service allows by default (core's {@link READ_SERVICE_METHODS}). */
export const DEFAULT_SERVICE_METHODS = READ_SERVICE_METHODS;

/**
 * Throw a {@link RemoteIdentifierError} when `value` cannot be an identifier on the wire (see
 * {@link identifierProblem}).
 * @param what what the value is, for the message (`node uid`, `endpoint id`...)
 */
export function assertIdentifier(what: string, value: unknown): asserts value is string {
    const problem = identifierProblem(value);
    if (problem) throw new RemoteIdentifierError(`The ${what} ${JSON.stringify(value)} ${problem}`);
}

const defaultLogger: RemoteLogger = (level, message) => {
    if (level === 'warn' || level === 'error') console.warn(message);
};

/**
 * One end of a link between models: the transport-neutral part of every transport (MQTT,
 * socket.io). It carries requests with ids and waits for their acknowledgements, sends them
 * again after `ackTimeout` and after every reconnection until `requestTimeout`, answers
 * duplicates from a de-duplication window (by frame uid for pushes, by request id otherwise),
 * and drops bad input (malformed JSON, invalid messages, frames that do not deserialise,
 * unknown node uids, oversized payloads) with a logged, counted reason — the link stays up.
 *
 * Transports extend it and implement `openTransport`, `closeTransport`, `sendMessage` and
 * `subscribeUID`, and call `receive()` with every incoming payload and `reconnected()` after a
 * reconnection. Events: `drop` ({ reason, detail }), `connect`, `reconnect`, `close`.
 */
export abstract class RemoteEndpoint extends EventEmitter {
    /** Id of this endpoint. */
    public readonly id: string;
    /** Counters. */
    public readonly stats: RemoteStats = {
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
    /** The options the endpoint was created with. */
    public readonly endpointOptions: Required<Omit<RemoteEndpointOptions, 'id' | 'logger' | 'authorize' | 'peer' | 'timeService'>> & {
        logger: RemoteLogger;
        authorize?: RemoteAuthorizer;
        peer?: string;
    };
    private _nodes = new Map<string, RemoteNodeHandler>();
    private _eventSenders = new Map<string, string>();
    private _services = new Map<string, Exposed>();
    private _pending = new Map<string, Pending>();
    private _handledFrames = new Map<string, Promise<void>>();
    private _handledRequests = new Map<string, Promise<Partial<RemoteMessage>>>();
    private _cachedResults = new Map<string, number>(); // request keys whose cached answer holds a result: its bytes, oldest first
    private _cachedBytes = 0;
    private _inFlight = 0;
    private _serviceListeners = new Map<string, (event: string, payload: unknown[]) => void>();
    private _connecting?: Promise<void>;
    private _closed = false;
    private _time: TimeService;
    private _timeGiven: boolean;

    /** @param options see {@link RemoteEndpointOptions} */
    constructor(options: RemoteEndpointOptions = {}) {
        super();
        this.id = options.id ?? `openhps-${generateUUID().replace(/-/g, '').slice(0, 16)}`;
        assertIdentifier('endpoint id', this.id);
        this.endpointOptions = {
            maxMessageSize: options.maxMessageSize ?? 1024 * 1024,
            ackTimeout: options.ackTimeout ?? 2000,
            requestTimeout: options.requestTimeout ?? 60000,
            dedupWindow: options.dedupWindow ?? 100000,
            dedupBytes: options.dedupBytes ?? 8 * 1024 * 1024,
            maxPending: options.maxPending ?? 10000,
            maxInFlight: options.maxInFlight ?? 1000,
            logger: options.logger ?? defaultLogger,
            authorize: options.authorize,
            peer: options.peer,
        };
        if (options.peer !== undefined) assertIdentifier('peer endpoint id', options.peer);
        this._timeGiven = options.timeService !== undefined;
        this._time = options.timeService ?? new TimeService();
    }

    /** The clock of this endpoint's acknowledgements, re-sends and deadlines. */
    public get timeService(): TimeService {
        return this._time;
    }

    /**
     * @internal Use a model's TimeService when none was given and no model's was adopted yet
     * (remote nodes call it when they are built), while no request waits.
     */
    public adoptTimeService(time: TimeService | undefined): void {
        if (this._timeGiven || time === undefined || this._pending.size > 0) return;
        this._timeGiven = true;
        this._time = time;
    }

    /** Milliseconds (the unit of the options) in the TimeService's unit. */
    private ms(value: number): number {
        return this._time.toUnit(value, TimeUnit.MILLISECOND);
    }

    /** Open the transport; calling it again returns the same promise. */
    public connect(): Promise<void> {
        if (this._closed) return Promise.reject(new RemoteClosedError(`Endpoint ${this.id} is closed`));
        if (!this._connecting) {
            this._connecting = this.openTransport().then(() => {
                this.emit('connect');
            });
            this._connecting.catch(() => {
                this._connecting = undefined;
            });
        }
        return this._connecting;
    }

    /** Whether {@link close} was called. */
    public get isClosed(): boolean {
        return this._closed;
    }

    /** Number of requests waiting for an acknowledgement. */
    public get pendingRequests(): number {
        return this._pending.size;
    }

    /** Close the transport; waiting requests reject with a RemoteClosedError. */
    public async close(): Promise<void> {
        if (this._closed) return;
        this._closed = true;
        for (const [id, p] of this._pending) {
            if (p.timer !== undefined) this._time.clearTimeout(p.timer);
            this._pending.delete(id);
            p.reject(new RemoteClosedError(`Endpoint ${this.id} closed while waiting for ${p.msg.kind} ${id} to ${p.msg.uid}`));
        }
        for (const e of this._services.values()) e.detach();
        this._services.clear();
        await this.closeTransport();
        this.emit('close');
    }

    /**
     * Receive the messages for a node uid (done by the remote nodes when they are built).
     * @param peer the only endpoint whose events for this uid are accepted (default the endpoint's `peer`; none: any)
     */
    public async registerNode(
        uid: string,
        handler: RemoteNodeHandler,
        peer: string | undefined = this.endpointOptions.peer,
    ): Promise<void> {
        assertIdentifier('node uid', uid);
        if (peer !== undefined) {
            assertIdentifier('peer endpoint id', peer);
            this._eventSenders.set(uid, peer);
        }
        this._nodes.set(uid, handler);
        await this.connect();
        await this.subscribeUID(uid, ['push', 'pull', 'event']);
    }

    /** Stop receiving the messages for a node uid. */
    public async unregisterNode(uid: string): Promise<void> {
        this._nodes.delete(uid);
        this._eventSenders.delete(uid);
        if (!this._closed) await this.unsubscribeUID(uid, ['push', 'pull', 'event']);
    }

    /**
     * Let remote {@link RemoteService}s call a service of this model: only the listed methods
     * (read-only by default: writes need `allowWrites` or an explicit `methods` list), each call
     * decided by `authorize` hooks, and its events are forwarded.
     *
     * @example
     * ```ts
     * await link.exposeService(objects); // findByUID, findOne, findAll, count
     * await link.exposeService(objects, { allowWrites: true, authorize: (ctx) => ctx.proven && ctx.sender === 'editor' });
     * ```
     */
    public async exposeService(service: Service, options: ExposeServiceOptions = {}): Promise<void> {
        const name = options.name ?? service.name;
        assertIdentifier('service name', name);
        const events = options.events ?? ['insert', 'delete'];
        const exposure = new ServiceExposure(
            service,
            { methods: options.methods, allowWrites: options.allowWrites, caller: 'remotely' },
            name,
        );
        const offs = events.map((event) => exposure.on(event, (...args: unknown[]) => this.sendEvent(name, event, args.map(encodeValue))));
        const detach = () => {
            for (const off of offs) off();
        };
        this._services.get(name)?.detach();
        this._services.set(name, { exposure, authorize: options.authorize, detach });
        await this.connect();
        await this.subscribeUID(name, ['service']);
    }

    /**
     * @internal receive the events of a remote service (used by RemoteService)
     * @param peer the only endpoint whose events are accepted (default the endpoint's `peer`; none: any)
     */
    public async watchService(
        name: string,
        listener: (event: string, payload: unknown[]) => void,
        peer: string | undefined = this.endpointOptions.peer,
    ): Promise<void> {
        assertIdentifier('service name', name);
        if (peer !== undefined) {
            assertIdentifier('peer endpoint id', peer);
            this._eventSenders.set(`service:${name}`, peer);
        }
        this._serviceListeners.set(name, listener);
        await this.connect();
        await this.subscribeUID(name, ['event']);
    }

    /**
     * Send a request and resolve with the remote result once it is acknowledged. Re-sent after
     * `ackTimeout` and after reconnections, rejected after `requestTimeout`. `fields.to` (default
     * the endpoint's `peer`) addresses one endpoint: only its response is accepted.
     */
    public async request(kind: 'push' | 'pull' | 'service', uid: string, fields: Partial<RemoteMessage>): Promise<unknown> {
        assertIdentifier(kind === 'service' ? 'service name' : 'node uid', uid);
        const to = fields.to ?? this.endpointOptions.peer;
        if (to !== undefined) assertIdentifier('addressed endpoint id', to);
        await this.connect();
        if (this._pending.size >= this.endpointOptions.maxPending)
            throw new RemoteBusyError(
                `${this._pending.size} requests of ${this.id} are waiting for their answers (maxPending ${this.endpointOptions.maxPending}): ${kind} to ${uid} not sent`,
            );
        const id = generateUUID();
        const msg: RemoteMessage = { v: PROTOCOL_VERSION, kind, uid, from: this.id, id, ...fields, ...(to !== undefined ? { to } : {}) };
        return new Promise((resolve, reject) => {
            const p: Pending = { msg, resolve, reject, deadline: this._time.now() + this.ms(this.endpointOptions.requestTimeout) };
            this._pending.set(id, p);
            this.transmit(p, false);
        });
    }

    /**
     * Push a frame to the remote node `uid`; resolves when the remote end handled it.
     * @param to the endpoint to push to (default the endpoint's `peer`)
     */
    public pushFrame(uid: string, frame: DataFrame, to?: string): Promise<void> {
        return this.request('push', uid, {
            frame: DataSerializer.serialize(frame),
            frameUID: frame.uid,
            ...(to !== undefined ? { to } : {}),
        }).then(() => undefined);
    }

    /** Send an event (no acknowledgement). */
    public sendEvent(uid: string, event: string, payload: unknown): void {
        if (this._closed) return;
        const msg: RemoteMessage = { v: PROTOCOL_VERSION, kind: 'event', uid, from: this.id, event, payload };
        this.send(msg);
    }

    private transmit(p: Pending, retry: boolean): void {
        if (p.timer !== undefined) this._time.clearTimeout(p.timer);
        if (retry) this.stats.retries++;
        this.send(p.msg);
        const time = this._time;
        const wait = Math.min(this.ms(this.endpointOptions.ackTimeout), Math.max(this.ms(1), p.deadline - time.now()));
        p.timer = time.setTimeout(() => {
            p.timer = undefined;
            if (!this._pending.has(p.msg.id!)) return;
            if (time.now() >= p.deadline) {
                this._pending.delete(p.msg.id!);
                p.reject(
                    new RemoteTimeoutError(
                        `No acknowledgement of ${p.msg.kind} ${p.msg.id} to ${p.msg.uid} within ${this.endpointOptions.requestTimeout} ms`,
                    ),
                );
                return;
            }
            this.transmit(p, true);
        }, wait);
    }

    /** @returns the bytes sent (of the JSON text), 0 when it could not be sent */
    private send(msg: RemoteMessage): number {
        this.stats.sent++;
        try {
            const data = JSON.stringify(msg);
            this.sendMessage(msg, data);
            return data.length;
        } catch (e) {
            this.log('warn', `@openhps/remote ${this.id}: could not send a ${msg.kind} message to ${msg.uid}: ${(e as Error).message}`);
            return 0;
        }
    }

    /** Transports call this after a reconnection: every waiting request is sent again. */
    protected reconnected(): void {
        this.stats.reconnects++;
        this.emit('reconnect');
        for (const p of this._pending.values()) this.transmit(p, true);
    }

    /** Log through the endpoint's logger. Never pass credentials. */
    protected log(level: 'debug' | 'info' | 'warn' | 'error', message: string, data?: unknown): void {
        this.endpointOptions.logger(level, message, data);
    }

    /** Count and log a dropped message. */
    protected drop(reason: DropReason, detail: string): void {
        this.stats.dropped++;
        this.stats.droppedBy[reason]++;
        this.log('warn', `@openhps/remote ${this.id}: dropped a message (${reason}): ${detail}`);
        this.emit('drop', { reason, detail });
    }

    /**
     * Transports call this with every incoming payload.
     * @param data the raw payload
     * @param topic the uid and kind the transport received it for (MQTT topics), if known
     */
    protected receive(data: string | Uint8Array, topic?: MessageTopic, origin?: MessageOrigin): void {
        try {
            this.receiveUnsafe(data, topic, origin);
        } catch (e) {
            // a listener of ours (drop, a node or service event) threw: the link stays up
            this.log('error', `@openhps/remote ${this.id}: handling an incoming message failed: ${(e as Error)?.message ?? String(e)}`);
        }
    }

    private receiveUnsafe(data: string | Uint8Array, topic?: MessageTopic, origin?: MessageOrigin): void {
        const size = typeof data === 'string' ? Buffer.byteLength(data) : data.byteLength;
        if (size > this.endpointOptions.maxMessageSize) {
            this.drop('oversize', `${size} bytes > ${this.endpointOptions.maxMessageSize}${topic ? ` on ${topic.uid}/${topic.kind}` : ''}`);
            return;
        }
        let msg: RemoteMessage;
        try {
            msg = JSON.parse(typeof data === 'string' ? data : Buffer.from(data.buffer, data.byteOffset, data.byteLength).toString('utf8'));
        } catch (e) {
            this.drop('malformed', `invalid JSON (${(e as Error).message})`);
            return;
        }
        const invalid = validateMessage(msg);
        if (invalid) {
            this.drop('invalid', invalid);
            return;
        }
        if (msg.from === this.id) return; // our own message, echoed by a broker
        if (topic && (topic.uid !== msg.uid || topic.kind !== msg.kind)) {
            this.drop('invalid', `a ${msg.kind} message for ${msg.uid} on the topic of ${topic.uid}/${topic.kind}`);
            return;
        }
        if (topic?.to !== undefined && topic.to !== msg.to) {
            this.drop('invalid', `a ${msg.kind} message to ${msg.to} on the topic of ${topic.to}`);
            return;
        }
        if (origin && origin.sender !== msg.from) {
            this.drop('invalid', `a ${msg.kind} message that claims to be from ${msg.from} on the link of ${origin.sender}`);
            return;
        }
        if (msg.to !== undefined && msg.to !== this.id) return; // addressed to another endpoint
        this.stats.received++;
        switch (msg.kind) {
            case 'response':
                return this.onResponse(msg);
            case 'event':
                return this.onEvent(msg);
            case 'push':
            case 'pull':
            case 'service':
                return this.onRequest(msg, origin);
        }
    }

    private onResponse(msg: RemoteMessage): void {
        const p = this._pending.get(msg.id!);
        if (!p) {
            this.stats.lateResponses++;
            return;
        }
        if (p.msg.to !== undefined && msg.from !== p.msg.to) {
            this.drop('unexpected-sender', `a response to ${p.msg.kind} ${msg.id} from ${msg.from}; the request went to ${p.msg.to}`);
            return;
        }
        this._pending.delete(msg.id!);
        if (p.timer !== undefined) this._time.clearTimeout(p.timer);
        if (msg.ok) {
            let result: unknown;
            try {
                result = decodeValue(msg.result);
            } catch (e) {
                this.drop('deserialize', `the result of ${p.msg.kind} ${msg.id}: ${(e as Error).message}`);
                p.reject(
                    new RemoteError(
                        `The result of ${p.msg.method ?? p.msg.kind} did not deserialise: ${(e as Error).message}`,
                        'DeserializationError',
                        e,
                    ),
                );
                return;
            }
            p.resolve(result);
        } else {
            p.reject(fromWireError(msg.error!));
        }
    }

    private onEvent(msg: RemoteMessage): void {
        const node = this._nodes.get(msg.uid);
        const serviceListener = this._serviceListeners.get(msg.uid);
        if (!node && !serviceListener) return; // events are broadcast: not every endpoint has every node
        const expected = node ? this._eventSenders.get(msg.uid) : this._eventSenders.get(`service:${msg.uid}`);
        if (expected !== undefined && msg.from !== expected) {
            this.drop('unexpected-sender', `event ${msg.event} of ${msg.uid} from ${msg.from}; only ${expected} is listened to`);
            return;
        }
        let payload: unknown;
        try {
            payload = decodeValue(msg.payload);
        } catch (e) {
            this.drop('deserialize', `the payload of event ${msg.event} of ${msg.uid}: ${(e as Error).message}`);
            return;
        }
        if (node) {
            try {
                node.onRemoteEvent(msg.event!, payload, msg.from);
            } catch (e) {
                this.log('error', `@openhps/remote ${this.id}: a listener of ${msg.event} on ${msg.uid} failed: ${(e as Error).message}`);
            }
        }
        if (serviceListener) {
            try {
                serviceListener(msg.event!, Array.isArray(payload) ? payload : [payload]);
            } catch (e) {
                this.log(
                    'error',
                    `@openhps/remote ${this.id}: a listener of ${msg.event} on service ${msg.uid} failed: ${(e as Error)?.message ?? String(e)}`,
                );
            }
        }
    }

    /**
     * Answer a request once `answer` settles.
     * @param cacheKey the request's key when `answer` is the one just remembered for it: its result's bytes count against `dedupBytes`
     */
    private respond(req: RemoteMessage, answer: Promise<Partial<RemoteMessage>>, cacheKey?: string): void {
        answer.then((fields) => {
            if (this._closed) return;
            const bytes = this.send({
                v: PROTOCOL_VERSION,
                kind: 'response',
                uid: req.uid,
                from: this.id,
                to: req.from,
                id: req.id,
                ...fields,
            } as RemoteMessage);
            if (cacheKey !== undefined && fields.result !== undefined && this._handledRequests.get(cacheKey) === answer)
                this.countCachedResult(cacheKey, req, bytes);
        });
    }

    /** Count a cached result's bytes; past `dedupBytes`, keep only the outcome of the oldest ones. */
    private countCachedResult(key: string, req: RemoteMessage, bytes: number): void {
        this._cachedResults.set(key, bytes);
        this._cachedBytes += bytes;
        while (this._cachedBytes > this.endpointOptions.dedupBytes && this._cachedResults.size > 0) {
            const [oldest, size] = this._cachedResults.entries().next().value as [string, number];
            this.forgetCachedResult(oldest);
            if (!this._handledRequests.has(oldest)) continue;
            const outcome: Partial<RemoteMessage> = {
                ok: false,
                error: {
                    name: 'RemoteError',
                    message: `request ${oldest.slice(oldest.lastIndexOf('/') + 1)} (${req.method ?? req.kind}) ran once here; its result (${size} bytes) is no longer kept for duplicates`,
                },
            };
            this._handledRequests.set(oldest, Promise.resolve(outcome));
        }
    }

    private forgetCachedResult(key: string): void {
        const size = this._cachedResults.get(key);
        if (size === undefined) return;
        this._cachedResults.delete(key);
        this._cachedBytes -= size;
    }

    /** Bytes of service results kept for duplicate requests (at most about `dedupBytes`). */
    public get cachedResultBytes(): number {
        return this._cachedBytes;
    }

    /** Incoming requests running here now (at most `maxInFlight`). */
    public get inFlightCount(): number {
        return this._inFlight;
    }

    private remember<V>(map: Map<string, V>, key: string, value: V): void {
        map.set(key, value);
        if (map.size > this.endpointOptions.dedupWindow) {
            const oldest = map.keys().next().value as string;
            map.delete(oldest);
            if (map === (this._handledRequests as Map<string, unknown>)) this.forgetCachedResult(oldest);
        }
    }

    /** Authorise a request (service hook, then endpoint hook), then run it; refusals are answered. */
    private onRequest(msg: RemoteMessage, origin?: MessageOrigin): void {
        const exposed = msg.kind === 'service' ? this._services.get(msg.uid) : undefined;
        const hooks = [exposed?.authorize, this.endpointOptions.authorize].filter((h): h is RemoteAuthorizer => h !== undefined);
        const known = msg.kind === 'service' ? exposed !== undefined : this._nodes.has(msg.uid);
        const seen = this._handledRequests.has(`${msg.from}/${msg.id}`);
        const run = () => (msg.kind === 'service' ? this.onServiceRequest(msg) : this.onNodeRequest(msg));
        if (!known || seen) return void run();
        if (this._inFlight >= this.endpointOptions.maxInFlight) {
            const message = `${this._inFlight} requests are running at ${this.id} (maxInFlight ${this.endpointOptions.maxInFlight}): ${msg.kind} ${msg.id} not run`;
            this.drop('busy', message);
            this.respond(msg, Promise.resolve({ ok: false, error: { name: 'RemoteBusyError', message } }));
            return;
        }
        this._inFlight++;
        const release = () => void this._inFlight--;
        if (hooks.length === 0) {
            const work = run();
            if (work) work.then(release, release);
            else release();
            return;
        }
        const context: RemoteContext = {
            endpoint: this,
            sender: msg.from,
            proven: origin !== undefined,
            ...(origin?.identity !== undefined ? { identity: origin.identity } : {}),
            kind: msg.kind,
            uid: msg.uid,
            ...(msg.method !== undefined ? { method: msg.method } : {}),
        };
        const decide = async (): Promise<boolean> => {
            for (const hook of hooks) if ((await hook(context, msg)) !== true) return false;
            return true;
        };
        decide().then(
            (ok) => {
                if (this._closed) return release();
                if (ok) {
                    const work = run();
                    if (work) work.then(release, release);
                    else release();
                    return;
                }
                release();
                this.refuse(
                    msg,
                    `${msg.kind === 'service' ? `Calling ${msg.method} of service` : `A ${msg.kind} of node`} ${msg.uid} is not authorised for ${msg.from}`,
                );
            },
            (e) => {
                release();
                this.log('error', `@openhps/remote ${this.id}: the authorize hook failed: ${(e as Error)?.message ?? String(e)}`);
                this.refuse(msg, `The authorisation of ${msg.kind} ${msg.id} failed`);
            },
        );
    }

    private refuse(msg: RemoteMessage, message: string): void {
        this.drop('unauthorized', message);
        this.respond(msg, Promise.resolve({ ok: false, error: { name: 'RemoteForbiddenError', message } }));
    }

    /** @returns the answer when the request ran here */
    private onNodeRequest(msg: RemoteMessage): Promise<unknown> | undefined {
        const node = this._nodes.get(msg.uid);
        if (!node) {
            this.drop('unknown-node', `${msg.kind} ${msg.id} for node ${msg.uid}`);
            return;
        }
        const requestKey = `${msg.from}/${msg.id}`;
        const seen = this._handledRequests.get(requestKey);
        if (seen) {
            if (msg.kind === 'push') this.stats.duplicates++;
            this.respond(msg, seen);
            return undefined;
        }
        let answer: Promise<Partial<RemoteMessage>>;
        if (msg.kind === 'push') {
            const frameKey = `${msg.uid}/${msg.frameUID}`;
            let handled = this._handledFrames.get(frameKey);
            if (handled) {
                this.stats.duplicates++;
            } else {
                let frame: DataFrame;
                try {
                    frame = DataSerializer.deserialize(msg.frame);
                    if (!(frame instanceof DataFrame))
                        throw new DeserializationError(`expected a DataFrame, got ${(frame as any)?.constructor?.name}`, '$');
                    if (frame.uid !== msg.frameUID)
                        throw new DeserializationError(`frame uid ${frame.uid} does not match ${msg.frameUID}`, '$.uid');
                } catch (e) {
                    this.drop('deserialize', `frame ${msg.frameUID} for node ${msg.uid}: ${(e as Error).message}`);
                    this.respond(
                        msg,
                        Promise.resolve({
                            ok: false,
                            error: {
                                name: 'DeserializationError',
                                message: `frame ${msg.frameUID} did not deserialise at the remote end: ${(e as Error).message}`,
                            },
                        }),
                    );
                    return;
                }
                handled = Promise.resolve().then(() => node.onRemotePush(frame, msg.from));
                handled.catch(() => undefined);
                this.remember(this._handledFrames, frameKey, handled);
            }
            answer = handled.then(
                () => ({ ok: true }),
                (e) => ({ ok: false, error: toWireError(e) }),
            );
        } else {
            answer = Promise.resolve()
                .then(() => node.onRemotePull(msg.count, msg.from))
                .then(
                    () => ({ ok: true }),
                    (e) => ({ ok: false, error: toWireError(e) }),
                );
        }
        this.remember(this._handledRequests, requestKey, answer);
        this.respond(msg, answer);
        return answer;
    }

    /** @returns the answer when the call ran here */
    private onServiceRequest(msg: RemoteMessage): Promise<unknown> | undefined {
        const exposed = this._services.get(msg.uid);
        if (!exposed) {
            this.drop('unknown-service', `call of ${msg.method} on service ${msg.uid}`);
            return;
        }
        const requestKey = `${msg.from}/${msg.id}`;
        const seen = this._handledRequests.get(requestKey);
        if (seen) {
            this.respond(msg, seen);
            return undefined;
        }
        const refused = exposed.exposure.refusal(msg.method);
        if (refused) {
            this.drop('forbidden-method', `${msg.method} of service ${msg.uid}`);
            this.respond(msg, Promise.resolve({ ok: false, error: { name: 'RemoteForbiddenError', message: refused } }));
            return;
        }
        let args: unknown[];
        try {
            args = msg.args!.map((a, i) => decodeValue(a, `$.args[${i}]`));
        } catch (e) {
            this.drop('deserialize', `arguments of ${msg.method} on service ${msg.uid}: ${(e as Error).message}`);
            this.respond(msg, Promise.resolve({ ok: false, error: { name: 'DeserializationError', message: (e as Error).message } }));
            return;
        }
        const answer = Promise.resolve()
            .then(() => exposed.exposure.call(msg.method!, args))
            .then(
                (result) => ({ ok: true, result: encodeValue(result) }),
                (e) => ({ ok: false, error: toWireError(e) }),
            );
        this.remember(this._handledRequests, requestKey, answer);
        this.respond(msg, answer, requestKey);
        return answer;
    }

    /** Open the connection. */
    protected abstract openTransport(): Promise<void>;
    /** Close the connection. */
    protected abstract closeTransport(): Promise<void>;
    /** Send one message (`data` is its JSON text). Must not throw for a lost connection: queue or drop. */
    protected abstract sendMessage(msg: RemoteMessage, data: string): void;
    /** Start receiving the messages of these kinds for a uid. */
    protected abstract subscribeUID(uid: string, kinds: MessageKind[]): Promise<void>;
    /** Stop receiving the messages of these kinds for a uid. */
    protected abstract unsubscribeUID(uid: string, kinds: MessageKind[]): Promise<void>;
}

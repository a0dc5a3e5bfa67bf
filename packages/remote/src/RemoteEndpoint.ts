import { EventEmitter } from 'events';
import { DataFrame, DataSerializer, generateUUID, READ_SERVICE_METHODS, Service, TimeService, WRITE_SERVICE_METHODS } from '@openhps/core';
import type { Logger } from '@openhps/core';
import { MessageKind, PROTOCOL_VERSION, RemoteMessage } from './protocol';
import { RemoteClosedError } from './errors';
import { decodeValue } from './values';
import {
    assertIdentifier,
    checkLimits,
    defaultLogger,
    DropReason,
    emptyStats,
    ExposeServiceOptions,
    MessageOrigin,
    MessageTopic,
    RemoteAuthorizer,
    RemoteEndpointOptions,
    RemoteNodeHandler,
    RemoteStats,
} from './endpointTypes';
import { ReliableDelivery } from './ReliableDelivery';
import { DedupWindow } from './Deduplication';
import { NodeServer } from './NodeServer';
import { ServiceServer } from './ServiceServer';
import { RequestGate } from './RequestGate';
import { readEnvelope } from './routing';

export * from './endpointTypes';

/** core's READ_SERVICE_METHODS and WRITE_SERVICE_METHODS, re-exported where remote users found them. */
export { READ_SERVICE_METHODS, WRITE_SERVICE_METHODS };
/** The methods an exposed service allows by default (core's {@link READ_SERVICE_METHODS}). */
export const DEFAULT_SERVICE_METHODS = READ_SERVICE_METHODS;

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
    public readonly stats: RemoteStats = emptyStats();
    /** The options the endpoint was created with. */
    public readonly endpointOptions: Required<Omit<RemoteEndpointOptions, 'id' | 'logger' | 'authorize' | 'peer' | 'timeService'>> & {
        logger: Logger;
        authorize?: RemoteAuthorizer;
        peer?: string;
    };
    private _eventSenders = new Map<string, string>();
    /** Requests sent and waiting for their acknowledgements. */
    private _delivery: ReliableDelivery;
    /** What was handled, to answer duplicates. */
    private _dedup: DedupWindow;
    /** Pushes and pulls for the registered nodes. */
    private _nodeServer: NodeServer;
    /** Calls of the exposed services. */
    private _serviceServer: ServiceServer;
    /** Authorises and bounds incoming requests. */
    private _gate: RequestGate;
    private _serviceListeners = new Map<string, (event: string, payload: unknown[]) => void>();
    private _connecting?: Promise<void>;
    private _closed = false;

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
        checkLimits(this.endpointOptions);
        if (options.peer !== undefined) assertIdentifier('peer endpoint id', options.peer);
        const host = {
            id: this.id,
            stats: this.stats,
            drop: this.drop.bind(this),
            send: this.send.bind(this),
            respond: this.respond.bind(this),
            log: this.log.bind(this),
        };
        this._delivery = new ReliableDelivery(host, this.endpointOptions, options.timeService);
        this._dedup = new DedupWindow(this.endpointOptions);
        this._nodeServer = new NodeServer(host, this._dedup);
        this._serviceServer = new ServiceServer(host, this._dedup);
        this._gate = new RequestGate(this, host, this._dedup, this._nodeServer, this._serviceServer);
    }

    /** The clock of this endpoint's acknowledgements, re-sends and deadlines. */
    public get timeService(): TimeService {
        return this._delivery.timeService;
    }

    /**
     * @internal Use a model's TimeService when none was given and no model's was adopted yet
     * (remote nodes call it when they are built), while no request waits.
     */
    public adoptTimeService(time: TimeService | undefined): void {
        this._delivery.adopt(time);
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
        return this._delivery.size;
    }

    /** Close the transport; waiting requests reject with a RemoteClosedError. */
    public async close(): Promise<void> {
        if (this._closed) return;
        this._closed = true;
        this._delivery.closeAll();
        this._serviceServer.clear();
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
        this._nodeServer.nodes.set(uid, handler);
        await this.connect();
        await this.subscribeUID(uid, ['push', 'pull', 'event']);
    }

    /** Stop receiving the messages for a node uid. */
    public async unregisterNode(uid: string): Promise<void> {
        this._nodeServer.nodes.delete(uid);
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
        this._serviceServer.expose(name, service, options, (event, args) => this.sendEvent(name, event, args));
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
        const id = generateUUID();
        const msg: RemoteMessage = { v: PROTOCOL_VERSION, kind, uid, from: this.id, id, ...fields, ...(to !== undefined ? { to } : {}) };
        return this._delivery.request(msg as RemoteMessage & { id: string });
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
        this._delivery.resendAll();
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
        const msg = readEnvelope(data, topic, origin, this.id, this.endpointOptions.maxMessageSize, (r, d) => this.drop(r, d));
        if (msg === undefined) return;
        if (msg.to !== undefined && msg.to !== this.id) return; // addressed to another endpoint
        this.stats.received++;
        switch (msg.kind) {
            case 'response':
                return this._delivery.onResponse(msg);
            case 'event':
                return this.onEvent(msg);
            case 'push':
            case 'pull':
            case 'service':
                return this._gate.admit(msg, origin);
        }
    }

    private onEvent(msg: RemoteMessage): void {
        const node = this._nodeServer.nodes.get(msg.uid);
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

    /** Answer a request once `answer` settles (`cacheKey`: its result counts against `dedupBytes`). */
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
            if (cacheKey !== undefined && fields.result !== undefined) this._dedup.countResult(cacheKey, answer, req, bytes);
        });
    }

    /** Bytes of service results kept for duplicate requests (at most about `dedupBytes`). */
    public get cachedResultBytes(): number {
        return this._dedup.resultBytes;
    }

    /** Incoming requests running here now (at most `maxInFlight`). */
    public get inFlightCount(): number {
        return this._gate.inFlight;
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

import type { IClientOptions, MqttClient } from 'mqtt';
import { assertIdentifier, checkLimits, RemoteEndpoint, RemoteEndpointOptions } from '../RemoteEndpoint';
import type { MessageKind, RemoteMessage } from '../protocol';
import { RemoteError, RemoteIdentifierError } from '../errors';

/** Options of an {@link MQTTClient}. */
export interface MQTTClientOptions extends RemoteEndpointOptions {
    /** Broker url: `mqtt://127.0.0.1:1883`, `mqtts://host:8883`, `ws://host/mqtt`. Default `mqtt://127.0.0.1:1883`. */
    url?: string;
    /** User name (never logged). */
    username?: string;
    /** Password (never logged). */
    password?: string;
    /** TLS: CA certificate(s), client certificate and key (PEM), server name check. */
    tls?: {
        ca?: string | Buffer | string[] | Buffer[];
        cert?: string | Buffer;
        key?: string | Buffer;
        rejectUnauthorized?: boolean;
        servername?: string;
    };
    /** MQTT client id. Default the endpoint id (which defaults to a random id). */
    clientId?: string;
    /** Topic prefix. Default `openhps`. */
    prefix?: string;
    /** QoS of every publish and subscription: 0, 1 or 2. Default 1. */
    qos?: 0 | 1 | 2;
    /** Clean session. Default true. With false (and a fixed client id) the broker keeps subscriptions and queued QoS 1/2 messages while the client is away. */
    clean?: boolean;
    /** Milliseconds between reconnection attempts. Default 1000. */
    reconnectPeriod?: number;
    /** Milliseconds to wait for the broker's CONNACK. Default 10000. */
    connectTimeout?: number;
    /** MQTT protocol version (4 = 3.1.1, 5). Default 4. */
    protocolVersion?: 4 | 5;
    /** More mqtt.js client options (they win over the ones above). */
    mqttOptions?: IClientOptions;
}

/**
 * An MQTT link (mqtt.js) to a broker such as Mosquitto, EMQX, HiveMQ or the
 * {@link EmbeddedBroker}. Both models connect to the same broker and prefix.
 *
 * **Topic layout** (per node uid, or per service name for services; `{prefix}` default `openhps`):
 * | topic | carries |
 * | --- | --- |
 * | `{prefix}/{uid}/push/{sender}` | frames pushed to the node `uid` (request with id and frame uid) |
 * | `{prefix}/{uid}/pull/{sender}` | pull requests |
 * | `{prefix}/{uid}/event/{sender}` | `completed` / `error` events of the node, `insert` / `delete` of a service |
 * | `{prefix}/{uid}/service/{sender}` | calls of the exposed service `uid` |
 * | `{prefix}/{uid}/response/{endpointId}/{sender}` | acknowledgements and results, to the requesting endpoint |
 *
 * `{sender}` is the sending endpoint's id, which must equal the message's `from` (else it is
 * dropped as invalid). With a broker ACL that lets a client publish only under its own client id
 * or user name (Mosquitto: `pattern write openhps/+/+/%c`, see docs/remote.md) the sender level
 * is proven by the broker, and it is the identity the `authorize` hook gets.
 *
 * Every message is one JSON document (see `RemoteMessage`). Both ends subscribe to a node's
 * push/pull/event topics and ignore their own messages. mqtt.js reconnects automatically
 * (`reconnectPeriod`) and re-subscribes when the broker lost the session; after a reconnection
 * every unacknowledged request is sent again, and the receiver answers duplicates from its
 * de-duplication window, so a push is handled once even across a broker restart.
 * Credentials are passed to mqtt.js only, never logged: logs show the url without user info.
 */
export class MQTTClient extends RemoteEndpoint {
    /** The options the client was created with. */
    public readonly options: MQTTClientOptions;
    /** The topic prefix. */
    public readonly prefix: string;
    /** The QoS of publishes and subscriptions. */
    public readonly qos: 0 | 1 | 2;
    private _client?: MqttClient;
    private _subscriptions = new Set<string>();
    private _connectedOnce = false;

    /** @param options broker url, credentials, TLS, client id, prefix, QoS, clean session, endpoint options */
    constructor(options: MQTTClientOptions = {}) {
        super({ ...options, id: options.id ?? options.clientId });
        this.options = options;
        this.prefix = (options.prefix ?? 'openhps').replace(/\/+$/, '');
        this.qos = options.qos ?? 1;
        if (![0, 1, 2].includes(this.qos)) throw new RemoteError(`MQTT QoS must be 0, 1 or 2 (got ${options.qos})`);
        if (this.prefix.length === 0 || /[#+\u0000-\u001f\u007f-\u009f]/.test(this.prefix) || this.prefix.startsWith('$'))
            throw new RemoteIdentifierError(
                `MQTT topic prefix must be non-empty, without wildcards, control characters or a leading "$" (got ${JSON.stringify(this.prefix)})`,
            );
        if (options.clientId !== undefined) assertIdentifier('MQTT client id', options.clientId);
        checkLimits(options, { reconnectPeriod: { min: 0 }, connectTimeout: { min: 0, above: true } });
    }

    /** The broker url without credentials (safe to log). */
    public get safeUrl(): string {
        const url = this.options.url ?? 'mqtt://127.0.0.1:1883';
        return url.replace(/\/\/[^@/]*@/, '//');
    }

    /** The mqtt.js client (after connect). */
    public get client(): MqttClient | undefined {
        return this._client;
    }

    /**
     * The topic of a uid and kind sent by `sender` (default this endpoint); responses also name
     * the addressed endpoint. `'+'` as sender gives the subscription filter.
     */
    public topic(uid: string, kind: MessageKind, endpointId?: string, sender: string = this.id): string {
        return kind === 'response'
            ? `${this.prefix}/${uid}/response/${endpointId ?? this.id}/${sender}`
            : `${this.prefix}/${uid}/${kind}/${sender}`;
    }

    protected async openTransport(): Promise<void> {
        const mqtt = await import('mqtt');
        const o = this.options;
        const opts: IClientOptions = {
            clientId: o.clientId ?? this.id,
            clean: o.clean ?? true,
            reconnectPeriod: o.reconnectPeriod ?? 1000,
            connectTimeout: o.connectTimeout ?? 10000,
            protocolVersion: o.protocolVersion ?? 4,
            resubscribe: true,
            queueQoSZero: true,
            ...(o.username !== undefined ? { username: o.username } : {}),
            ...(o.password !== undefined ? { password: o.password } : {}),
            ...(o.tls ?? {}),
            ...(o.mqttOptions ?? {}),
        };
        const client = (mqtt.connect ?? (mqtt as any).default.connect)(o.url ?? 'mqtt://127.0.0.1:1883', opts);
        this._client = client;
        client.on('message', (topic: string, payload: Buffer, packet: { retain?: boolean }) =>
            this.onMessage(topic, payload, packet?.retain === true),
        );
        client.on('error', (e: Error) => this.log('warn', `@openhps/remote ${this.id}: MQTT error at ${this.safeUrl}: ${e.message}`));
        client.on('connect', () => {
            // small request/acknowledgement messages: do not let Nagle's algorithm hold them back
            (client.stream as { setNoDelay?: (b: boolean) => void } | undefined)?.setNoDelay?.(true);
            if (this._connectedOnce) this.reconnected();
            this._connectedOnce = true;
        });
        await new Promise<void>((resolve, reject) => {
            const timeout = o.connectTimeout ?? 10000;
            const timer = setTimeout(() => onError(new Error(`no connection within ${timeout} ms`)), timeout);
            const onConnect = () => {
                clearTimeout(timer);
                client.off('error', onError);
                resolve();
            };
            const onError = (e: Error) => {
                clearTimeout(timer);
                client.off('connect', onConnect);
                client.off('error', onError);
                client.end(true);
                this._client = undefined;
                reject(new RemoteError(`Cannot connect to the MQTT broker at ${this.safeUrl}: ${e.message}`, undefined, e));
            };
            client.once('connect', onConnect);
            client.once('error', onError);
        });
        await this.subscribe([`${this.prefix}/+/response/${this.id}/+`]);
    }

    private onMessage(topic: string, payload: Buffer, retained: boolean): void {
        if (!topic.startsWith(this.prefix + '/')) return;
        if (retained) {
            // endpoints never retain: a retained message is someone else's, replayed to every later subscriber
            this.drop('invalid', `a retained message on ${JSON.stringify(topic.slice(0, 300))}`);
            return;
        }
        const parts = topic.slice(this.prefix.length + 1).split('/');
        const kind = parts[1] as MessageKind;
        const levels = kind === 'response' ? 4 : 3;
        if (parts.length !== levels) {
            this.drop('invalid', `a message on the topic ${JSON.stringify(topic.slice(0, 300))}, which is not of the layout`);
            return;
        }
        const sender = parts[levels - 1];
        this.receive(payload, { uid: parts[0], kind, ...(kind === 'response' ? { to: parts[2] } : {}) }, { sender });
    }

    private async subscribe(topics: string[]): Promise<void> {
        const client = this._client!;
        const fresh = topics.filter((t) => !this._subscriptions.has(t));
        if (fresh.length === 0) return;
        for (const t of fresh) this._subscriptions.add(t);
        await new Promise<void>((resolve, reject) => {
            client.subscribe(fresh, { qos: this.qos }, (err) =>
                err ? reject(new RemoteError(`MQTT subscribe failed: ${err.message}`, undefined, err)) : resolve(),
            );
        });
    }

    protected async subscribeUID(uid: string, kinds: MessageKind[]): Promise<void> {
        assertIdentifier('remote uid', uid);
        await this.subscribe(kinds.map((k) => this.topic(uid, k, undefined, '+')));
    }

    protected async unsubscribeUID(uid: string, kinds: MessageKind[]): Promise<void> {
        const client = this._client;
        if (!client) return;
        const topics = kinds.map((k) => this.topic(uid, k, undefined, '+')).filter((t) => this._subscriptions.delete(t));
        if (topics.length === 0) return;
        await new Promise<void>((resolve) => client.unsubscribe(topics, () => resolve()));
    }

    protected sendMessage(msg: RemoteMessage, data: string): void {
        const client = this._client;
        if (!client) return;
        const topic = msg.kind === 'response' ? this.topic(msg.uid, 'response', msg.to) : this.topic(msg.uid, msg.kind);
        client.publish(topic, data, { qos: this.qos }, () => undefined);
    }

    protected async closeTransport(): Promise<void> {
        const client = this._client;
        if (!client) return;
        await new Promise<void>((resolve) => client.end(false, {}, () => resolve()));
    }
}

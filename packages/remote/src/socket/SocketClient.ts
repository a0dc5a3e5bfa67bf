import type { Socket } from 'socket.io-client';
import { checkLimits, RemoteEndpoint, RemoteEndpointOptions } from '../RemoteEndpoint';
import type { MessageKind, RemoteMessage } from '../protocol';
import { RemoteAuthError, RemoteError } from '../errors';
import { SOCKET_EVENT } from './SocketServer';

/** Options of a {@link SocketClient}. */
export interface SocketClientOptions extends RemoteEndpointOptions {
    /** Server url, e.g. `http://127.0.0.1:3000`. */
    url: string;
    /** socket.io namespace. Default `/openhps`. */
    namespace?: string;
    /** socket.io path. Default `/socket.io`. */
    path?: string;
    /** The token the server's auth middleware checks (never logged). */
    token?: string;
    /** Reconnect automatically after a lost connection. Default true. */
    reconnection?: boolean;
    /** Milliseconds before the first reconnection attempt. Default 500. */
    reconnectionDelay?: number;
    /** Milliseconds to wait for the first connection. Default 10000. */
    connectTimeout?: number;
    /**
     * TLS for an `https://` url: the CA certificate(s) to trust (a private CA), a client
     * certificate and key (PEM), `rejectUnauthorized` (default true: never turn it off outside tests).
     */
    tls?: {
        ca?: string | Buffer | Array<string | Buffer>;
        cert?: string | Buffer;
        key?: string | Buffer;
        rejectUnauthorized?: boolean;
    };
}

/**
 * The client end of a socket.io link (see {@link SocketServer}). It reconnects automatically
 * (socket.io's back-off) and then sends every unacknowledged request again. A refused token
 * makes `connect()` (and so the model's build) reject with a {@link RemoteAuthError}.
 */
export class SocketClient extends RemoteEndpoint {
    /** The options the client was created with. */
    public readonly options: SocketClientOptions;
    /** The socket.io socket (after connect). */
    public socket?: Socket;

    /** @param options url, namespace, token, reconnection, endpoint options */
    constructor(options: SocketClientOptions) {
        super(options);
        this.options = options;
        checkLimits(options, { reconnectionDelay: { min: 0 }, connectTimeout: { min: 0, above: true } });
    }

    protected async openTransport(): Promise<void> {
        const { io } = await import('socket.io-client');
        const base = this.options.url.replace(/\/+$/, '');
        const socket = io(base + (this.options.namespace ?? '/openhps'), {
            path: this.options.path ?? '/socket.io',
            auth: { token: this.options.token, endpoint: this.id },
            reconnection: this.options.reconnection ?? true,
            reconnectionDelay: this.options.reconnectionDelay ?? 500,
            timeout: this.options.connectTimeout ?? 10000,
            transports: ['websocket'],
            ...(this.options.tls ?? {}),
        } as Parameters<typeof io>[1]);
        this.socket = socket;
        socket.on(SOCKET_EVENT, (data: unknown) => {
            if (typeof data !== 'string' && !(data instanceof Uint8Array)) {
                this.drop('malformed', `a socket.io message of type ${typeof data}`);
                return;
            }
            this.receive(data);
        });
        await new Promise<void>((resolve, reject) => {
            const onConnect = () => {
                socket.off('connect_error', onError);
                socket.io.on('reconnect', () => this.reconnected());
                resolve();
            };
            const onError = (e: Error) => {
                socket.off('connect', onConnect);
                socket.disconnect();
                if (e.message === 'unauthorized') reject(new RemoteAuthError(`The socket.io server at ${base} refused the token`));
                else if (e.message === 'endpoint in use')
                    reject(new RemoteAuthError(`The socket.io server at ${base} already has a client with the endpoint id ${this.id}`));
                else if (e.message === 'invalid endpoint')
                    reject(new RemoteAuthError(`The socket.io server at ${base} refused the endpoint id ${this.id}`));
                else reject(new RemoteError(`Cannot connect to ${base}: ${e.message}`, undefined, e));
            };
            socket.once('connect', onConnect);
            socket.once('connect_error', onError);
        });
    }

    protected sendMessage(_msg: RemoteMessage, data: string): void {
        this.socket?.emit(SOCKET_EVENT, data);
    }

    protected async subscribeUID(_uid: string, _kinds: MessageKind[]): Promise<void> {
        // the server sends everything to its clients
    }

    protected async unsubscribeUID(_uid: string, _kinds: MessageKind[]): Promise<void> {
        // nothing to undo
    }

    protected async closeTransport(): Promise<void> {
        this.socket?.disconnect();
    }
}

import type { Server as HttpServer } from 'http';
import type { Namespace, Server as IOServer, Socket } from 'socket.io';
import { RemoteEndpoint, RemoteEndpointOptions } from '../RemoteEndpoint';
import { identifierProblem, MessageKind, RemoteMessage } from '../protocol';

/** The socket.io event name every message travels on. */
export const SOCKET_EVENT = 'openhps';

/** Options of a {@link SocketServer}. */
export interface SocketServerOptions extends RemoteEndpointOptions {
    /** The http or https server to attach to. */
    server: HttpServer;
    /** The socket.io namespace. Default `/openhps`. */
    namespace?: string;
    /** socket.io path. Default `/socket.io`. */
    path?: string;
    /**
     * Authentication: a token the clients must present (`auth: { token }`), or a function that
     * accepts or refuses a token. The function gets the endpoint id the client claims, too, and
     * may return a string: the identity the token proves, given to the `authorize` hook (bind a
     * token to one endpoint by refusing other endpoint ids). Without it every client is accepted.
     */
    auth?: string | ((token: string | undefined, endpoint: string) => boolean | string | Promise<boolean | string>);
}

/**
 * The server end of a socket.io link, on an http/https server. Clients ({@link SocketClient})
 * connect to its namespace, authenticated by a token middleware (a refused client gets a
 * connect error, and the token is never logged). Messages from the server go to the addressed
 * client (responses) or to every client of the namespace (requests, events); clients send to
 * the server only (a star, not a relay).
 */
export class SocketServer extends RemoteEndpoint {
    /** The options the server was created with. */
    public readonly options: SocketServerOptions;
    /** The socket.io server (after connect). */
    public io?: IOServer;
    /** The namespace (after connect). */
    public nsp?: Namespace;
    private _sockets = new Map<string, Socket>();
    /** Connections refused by the auth middleware. */
    public refused = 0;

    /** @param options http server, namespace, auth, endpoint options */
    constructor(options: SocketServerOptions) {
        super(options);
        this.options = options;
    }

    /** Number of connected clients. */
    public get clientCount(): number {
        return this._sockets.size;
    }

    protected async openTransport(): Promise<void> {
        const { Server } = await import('socket.io');
        const io = new Server(this.options.server, {
            path: this.options.path ?? '/socket.io',
            maxHttpBufferSize: this.endpointOptions.maxMessageSize * 2,
            serveClient: false,
        });
        this.io = io;
        const nsp = io.of(this.options.namespace ?? '/openhps');
        this.nsp = nsp;
        const auth = this.options.auth;
        const refuse = (socket: Socket, next: (e?: Error) => void, why: string, reason: string) => {
            this.refused++;
            this.log('warn', `@openhps/remote ${this.id}: refused a socket.io client from ${socket.handshake.address} (${why})`);
            next(new Error(reason));
        };
        nsp.use((socket, next) => {
            const claimed = socket.handshake.auth?.endpoint;
            const endpoint = claimed === undefined ? socket.id : claimed;
            const problem = identifierProblem(endpoint);
            if (problem) return refuse(socket, next, `its endpoint id ${problem}`, 'invalid endpoint');
            const existing = this._sockets.get(endpoint as string);
            if (existing?.connected || endpoint === this.id)
                return refuse(socket, next, `endpoint ${endpoint} is already connected`, 'endpoint in use');
            socket.data.endpoint = endpoint;
            if (auth === undefined) return next();
            const token = typeof socket.handshake.auth?.token === 'string' ? socket.handshake.auth.token : undefined;
            // an auth function that throws refuses the client as one that rejects (called in the
            // executor: a throw here would escape socket.io's middleware and leave the client waiting)
            new Promise<boolean | string>((resolve) =>
                resolve(typeof auth === 'string' ? token === auth : auth(token, endpoint as string)),
            ).then(
                (ok) => {
                    if (ok === false) return refuse(socket, next, 'bad or missing token', 'unauthorized');
                    if (typeof ok === 'string') socket.data.identity = ok;
                    // a second connection for the same endpoint may have been accepted meanwhile
                    if (this._sockets.get(endpoint as string)?.connected)
                        return refuse(socket, next, `endpoint ${endpoint} is already connected`, 'endpoint in use');
                    next();
                },
                () => refuse(socket, next, 'the auth function failed', 'unauthorized'),
            );
        });
        nsp.on('connection', (socket) => {
            const endpoint: string = socket.data.endpoint;
            const origin = { sender: endpoint, ...(typeof socket.data.identity === 'string' ? { identity: socket.data.identity } : {}) };
            this._sockets.set(endpoint, socket);
            socket.on(SOCKET_EVENT, (data: unknown) => {
                if (typeof data !== 'string' && !(data instanceof Uint8Array)) {
                    this.drop('malformed', `a socket.io message of type ${typeof data}`);
                    return;
                }
                this.receive(data, undefined, origin);
            });
            socket.on('disconnect', () => {
                if (this._sockets.get(endpoint) === socket) this._sockets.delete(endpoint);
            });
        });
    }

    protected sendMessage(msg: RemoteMessage, data: string): void {
        const nsp = this.nsp;
        if (!nsp) return;
        if (msg.to !== undefined) {
            const socket = this._sockets.get(msg.to);
            if (socket) socket.emit(SOCKET_EVENT, data);
            return;
        }
        nsp.emit(SOCKET_EVENT, data);
    }

    protected async subscribeUID(_uid: string, _kinds: MessageKind[]): Promise<void> {
        // every message reaches the server
    }

    protected async unsubscribeUID(_uid: string, _kinds: MessageKind[]): Promise<void> {
        // nothing to undo
    }

    protected async closeTransport(): Promise<void> {
        const io = this.io;
        if (!io) return;
        for (const s of this._sockets.values()) s.disconnect(true);
        this._sockets.clear();
        // io.close() would also close the user's http server: only detach the engine
        io.engine.close();
        io.removeAllListeners();
    }
}

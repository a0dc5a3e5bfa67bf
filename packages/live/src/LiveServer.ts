import * as http from 'http';
import type { AddressInfo } from 'net';
import type { Server as IOServer, Socket } from 'socket.io';
import { DataSerializer, Model } from '@openhps/core';
import { AccessControl, TOKEN_COOKIE } from './AccessControl';
import { GraphLayout } from './GraphLayout';
import { ModelMonitor, ModelMonitorOptions } from './ModelMonitor';
import { PageChannel, TickShared } from './PageChannel';
import { PageFiles, send } from './PageFiles';
import { PageMessages } from './PageMessages';
import { LiveConfigError, LiveError, LivePortInUseError, PageMessageError } from './errors';
import { LiveServerOptions } from './LiveServerOptions';
import { ModelMessage, NODE_COUNTERS, PROTOCOL_VERSION, GraphInfo, FloorInfo } from './protocol';

const round = (v: number, k: number) => (Number.isFinite(v) ? Math.round(v * k) / k : 0);

/**
 * A live view of a running model in the browser: an HTTP server for the page and a socket.io
 * endpoint that streams the tracked objects' positions (with accuracy, orientation and the source
 * that produced them), per-node statistics and the graph's structure, about 20 times a second.
 * It reads the model through its public events and services only (see {@link ModelMonitor}).
 *
 * Each page has a window of unacknowledged updates: a slow or stalled page gets fewer updates,
 * never a queue, so it cannot slow the model or grow the server's memory. Page messages are
 * validated ({@link PageMessages}); anything else closes the page's connection. The server binds
 * 127.0.0.1 by default; binding another address requires a token.
 *
 * @example
 * ```ts
 * const live = new LiveServer({ port: 8080, floorPlan: { bounds: { minX: 0, minY: 0, maxX: 10, maxY: 8 } } });
 * await live.start();
 * live.attach(model);
 * console.log(`live view: ${live.url}`);
 * // ... later
 * await live.stop();
 * ```
 */
export class LiveServer {
    /** The options the server was created with. */
    public readonly options: LiveServerOptions;
    /** The HTTP server (after start). */
    public http?: http.Server;
    /** The socket.io server (after start). */
    public io?: IOServer;
    /** Connections and page messages refused so far. */
    public refused = 0;
    private readonly _access: AccessControl;
    private readonly _host: string;
    private _files?: PageFiles;
    private _port = 0;
    private _monitor?: ModelMonitor;
    private _modelMessage?: ModelMessage;
    private _nodeUIDs = new Set<string>();
    private readonly _channels = new Map<string, PageChannel>();
    private _timer?: ReturnType<typeof setInterval>;
    private readonly _connections = new Set<import('net').Socket>();
    private readonly _log: NonNullable<LiveServerOptions['logger']>;

    /**
     * @param options port, host, token, floor plan and limits (every field has a default)
     * @throws LiveConfigError for options that cannot work (another host without a token, a bad port, a
     *   page limit that is not a positive number)
     */
    constructor(options: LiveServerOptions = {}) {
        this.options = options;
        this._host = options.host ?? '127.0.0.1';
        const port = options.port ?? 8080;
        if (!Number.isInteger(port) || port < 0 || port > 65535)
            throw new LiveConfigError(`port must be a whole number from 0 to 65535, not ${port}`);
        const hz = options.updateHz ?? 20;
        if (!(hz >= 0 && hz <= 100)) throw new LiveConfigError(`updateHz must be from 0 (updates only on flush()) to 100, not ${hz}`);
        // the page limits: a window of 0, a NaN stall timeout or a negative budget would leave every
        // page without updates (or disconnect it at once) without a word
        for (const name of ['maxPages', 'window', 'pointsPerTrack', 'pointsPerUpdate', 'trailPoints'] as const) {
            const v = options[name];
            if (v !== undefined && !(Number.isInteger(v) && v >= 1))
                throw new LiveConfigError(`${name} must be a whole number of at least 1, not ${v}`);
        }
        for (const name of ['stallTimeout', 'messageRate'] as const) {
            const v = options[name];
            if (v !== undefined && !(typeof v === 'number' && v > 0 && Number.isFinite(v)))
                throw new LiveConfigError(`${name} must be a finite number above 0, not ${v}`);
        }
        if (options.floorPlan?.image !== undefined && options.floorPlan.space === undefined) {
            throw new LiveConfigError('a floor image needs its reference space (floorPlan.space maps global coordinates to image pixels)');
        }
        this._access = new AccessControl(this._host, options.token);
        this._log = options.logger ?? ((level, message) => (level === 'info' ? console.log(message) : console.warn(message)));
    }

    /** The bound port (after start). */
    public get port(): number {
        return this._port;
    }

    /** The token pages need, if any (the generated one for `token: true`). */
    public get token(): string | undefined {
        return this._access.token;
    }

    /** The page's URL, with the token when one is required. */
    public get url(): string {
        const host =
            this._host === '0.0.0.0' || this._host === '::' ? '127.0.0.1' : this._host.includes(':') ? `[${this._host}]` : this._host;
        const token = this._access.token;
        return `http://${host}:${this._port}/${token ? `?token=${encodeURIComponent(token)}` : ''}`;
    }

    /** The monitor of the attached model, if any. */
    public get monitor(): ModelMonitor | undefined {
        return this._monitor;
    }

    /** The connected pages. */
    public get pages(): PageChannel[] {
        return Array.from(this._channels.values());
    }

    /**
     * Listen for pages.
     * @throws LivePortInUseError when the port is taken; LiveConfigError for an unreadable floor image
     */
    public async start(): Promise<void> {
        if (this.http) throw new LiveError('the live server is already started');
        const coreBundle = this.options.coreBundle ?? resolveCoreBundle();
        this._files = new PageFiles(coreBundle, this.options.floorPlan?.image);
        for (const m of this._files.missing.values()) this._log('warn', `@openhps/live: ${m}`);
        const server = http.createServer((req, res) => this.onRequest(req, res));
        server.on('connection', (socket) => {
            this._connections.add(socket);
            socket.once('close', () => this._connections.delete(socket));
        });
        const port = this.options.port ?? 8080;
        await new Promise<void>((resolve, reject) => {
            const fail = (e: NodeJS.ErrnoException) => {
                server.off('listening', ok);
                if (e.code === 'EADDRINUSE') reject(new LivePortInUseError(this._host, port, e));
                else if (e.code === 'EACCES')
                    reject(new LiveConfigError(`not allowed to bind ${this._host}:${port} (ports below 1024 need privileges)`, e));
                else reject(new LiveError(`cannot listen on ${this._host}:${port}: ${e.message}`, e));
            };
            const ok = () => {
                server.off('error', fail);
                resolve();
            };
            server.once('error', fail);
            server.once('listening', ok);
            server.listen(port, this._host);
        });
        server.on('error', (e) => this._log('error', `@openhps/live: ${e.message}`));
        this.http = server;
        this._port = (server.address() as AddressInfo).port;
        this._access.bound(this._port);
        const { Server } = await import('socket.io');
        const maxPages = this.options.maxPages ?? 16;
        this.io = new Server(server, {
            path: '/socket.io',
            serveClient: false,
            transports: ['websocket'],
            maxHttpBufferSize: 16 * 1024,
            connectTimeout: 10_000,
            allowRequest: (req, callback) => {
                const url = new URL(req.url ?? '/', 'http://localhost');
                const refusal =
                    this._access.refuse(req, url) ?? (this._channels.size >= maxPages ? `more than ${maxPages} pages` : undefined);
                if (refusal) {
                    this.refused++;
                    this._log('warn', `@openhps/live: refused a connection from ${req.socket.remoteAddress}: ${refusal}`);
                }
                callback(refusal ?? null, refusal === undefined);
            },
        });
        this.io.on('connection', (socket) => this.onConnection(socket));
        const hz = this.options.updateHz ?? 20;
        if (hz > 0) {
            this._timer = setInterval(() => this.flush(), 1000 / hz);
            this._timer.unref?.();
        }
    }

    /**
     * Watch a model (replacing the one watched before) and show it on every page.
     * @param model a built model
     * @param options overrides of the server's monitor options for this model
     * @returns the monitor (its statistics and tracks are what the pages see)
     */
    public attach(model: Model<any, any>, options: ModelMonitorOptions = {}): ModelMonitor {
        this.detach();
        const monitor = new ModelMonitor(model, { ...this.options, ...options });
        this._monitor = monitor;
        this._nodeUIDs = new Set(monitor.nodes.map((n) => n.uid));
        this._modelMessage = this.describe(monitor, GraphLayout.layout(monitor.nodes, monitor.edges));
        monitor.on('ended', (end: number) => {
            if (this._monitor !== monitor) return;
            this._modelMessage!.state = 'ended';
            this.flush();
            this.io?.emit('ended', { end });
        });
        for (const channel of this._channels.values()) this.hello(channel);
        return monitor;
    }

    /** Stop watching the model (the pages keep what they have). */
    public detach(): void {
        this._monitor?.detach();
        this._monitor = undefined;
        this._modelMessage = undefined;
    }

    /** Close every page and the server, and stop watching the model. */
    public async stop(): Promise<void> {
        if (this._timer) clearInterval(this._timer);
        this._timer = undefined;
        this.detach();
        for (const c of this._channels.values()) c.socket.disconnect(true);
        this._channels.clear();
        const io = this.io;
        this.io = undefined;
        const server = this.http;
        this.http = undefined;
        // socket.io closes the http server too; a page that stopped reading would hold its
        // WebSocket's closing handshake for 30 s, so every connection is cut rather than waited for
        const closed = server?.listening ? new Promise<void>((r) => server.once('close', () => r())) : Promise.resolve();
        if (io) io.close();
        else server?.close();
        for (const socket of this._connections) socket.destroy();
        this._connections.clear();
        await closed;
    }

    private describe(monitor: ModelMonitor, graph: GraphInfo): ModelMessage {
        const plan = this.options.floorPlan ?? {};
        const floor: FloorInfo = {};
        if (plan.bounds) floor.bounds = plan.bounds;
        if (plan.space && this._files?.floorRoute) {
            floor.image = this._files.floorRoute;
            floor.space = DataSerializer.serialize(plan.space);
        }
        const time = monitor.model.timeService;
        return {
            version: PROTOCOL_VERSION,
            name: monitor.model.name,
            uid: monitor.model.uid,
            state: monitor.running ? 'running' : 'ended',
            timeUnit: time.unit.name,
            start: monitor.start,
            now: monitor.now(),
            graph,
            floor,
            tracks: monitor.tracks.tracks.slice(),
            counters: NODE_COUNTERS,
            limits: { updateHz: this.options.updateHz ?? 20, trailPoints: this.options.trailPoints ?? 300 },
        };
    }

    private hello(channel: PageChannel): void {
        channel.reset();
        if (!this._modelMessage || !this._monitor) {
            channel.socket.emit('waiting');
            return;
        }
        channel.socket.emit('model', JSON.stringify({ ...this._modelMessage, now: this._monitor.now(), tracks: [] }));
    }

    private onConnection(socket: Socket): void {
        const o = this.options;
        const channel = new PageChannel(socket, {
            window: o.window ?? 2,
            pointsPerTrack: o.pointsPerTrack ?? 256,
            pointsPerUpdate: o.pointsPerUpdate ?? 4096,
            stallTimeout: o.stallTimeout ?? 30_000,
        });
        this._channels.set(socket.id, channel);
        const rate = o.messageRate ?? 20;
        let tokens = rate * 2;
        let refilled = Date.now();
        let replaying = false;
        socket.onAny((event: unknown, ...args: unknown[]) => {
            const now = Date.now();
            tokens = Math.min(rate * 2, tokens + ((now - refilled) * rate) / 1000);
            refilled = now;
            try {
                if (--tokens < 0) throw new PageMessageError(`more than ${rate} messages a second`);
                const request = PageMessages.parse(event, args, this._nodeUIDs);
                if (request.event === 'select') {
                    channel.select(
                        request.body.node === null ? -1 : (this._monitor?.nodes.findIndex((n) => n.uid === request.body.node) ?? -1),
                    );
                    request.ack?.({ ok: true });
                    return;
                }
                const monitor = this._monitor;
                if (!monitor) return request.ack({ ok: false, error: 'no model is attached yet' });
                if (replaying) return request.ack({ ok: false, error: 'a replay is already being prepared for this page' });
                replaying = true;
                const { from, to, points } = request.body;
                monitor.replay(from, to, points).then(
                    (answer) => {
                        replaying = false;
                        request.ack(answer);
                    },
                    (e) => {
                        replaying = false;
                        request.ack({ ok: false, error: `the replay failed: ${(e as Error).message}` });
                    },
                );
            } catch (e) {
                this.refused++;
                const message = e instanceof PageMessageError ? e.message : `bad message: ${(e as Error).message}`;
                this._log('warn', `@openhps/live: closed a page (${socket.handshake.address}): ${message}`);
                socket.emit('live:error', { error: message });
                socket.disconnect(true);
            }
        });
        socket.on('disconnect', () => this._channels.delete(socket.id));
        this.hello(channel);
    }

    /**
     * Send every page an update now (if its window allows): the timer does this `updateHz` times
     * a second; with `updateHz: 0` only calls of this method do.
     */
    public flush(): void {
        const monitor = this._monitor;
        if (!monitor || this._channels.size === 0) return;
        try {
            monitor.sample();
            const stats = monitor.statistics;
            const shared: TickShared = {
                now: monitor.now(),
                state: monitor.running ? 'running' : 'ended',
                nodes: stats.map((s, i) => [
                    s.in,
                    s.out,
                    round(s.inRate, 10),
                    round(s.outRate, 10),
                    monitor.queue(i),
                    s.drops,
                    s.errors,
                    round(s.lastMs, 1000),
                ]),
                edges: monitor.edgeCounts.slice(),
            };
            const wall = Date.now();
            for (const channel of this._channels.values()) {
                if (!channel.tick(monitor, shared, wall)) {
                    this._log(
                        'warn',
                        `@openhps/live: disconnected a page that acknowledged nothing for ${this.options.stallTimeout ?? 30_000} ms`,
                    );
                    channel.socket.disconnect(true);
                    this._channels.delete(channel.socket.id);
                }
            }
        } catch (e) {
            this._log('error', `@openhps/live: could not build an update: ${(e as Error).stack}`);
        }
    }

    private onRequest(req: http.IncomingMessage, res: http.ServerResponse): void {
        res.setHeader('X-Content-Type-Options', 'nosniff');
        res.setHeader('Referrer-Policy', 'no-referrer');
        res.setHeader('Cache-Control', 'no-store');
        let url: URL;
        try {
            url = new URL(req.url ?? '/', 'http://localhost');
        } catch {
            return send(res, 400, 'text/plain; charset=utf-8', 'bad request');
        }
        const refusal = this._access.refuse(req, url);
        if (refusal) {
            this.refused++;
            return send(res, 403, 'text/plain; charset=utf-8', refusal);
        }
        const token = url.searchParams.get('token');
        if (token !== null && this._access.token) {
            res.setHeader('Set-Cookie', `${TOKEN_COOKIE}=${encodeURIComponent(token)}; HttpOnly; SameSite=Strict; Path=/`);
        }
        if (this._files?.serve(req, res, url.pathname)) return;
        send(res, 404, 'text/plain; charset=utf-8', 'not found');
    }
}

/** The core's UMD bundle, if it can be found. */
function resolveCoreBundle(): string | undefined {
    try {
        return require.resolve('@openhps/core/web');
    } catch {
        return undefined;
    }
}

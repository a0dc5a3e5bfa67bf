import * as http from 'http';
import {
    ModelBuilder,
    Model,
    DataFrame,
    DataObject,
    Absolute2DPosition,
    Accuracy2D,
    CallbackNode,
    CallbackSinkNode,
    LengthUnit,
    Orientation,
    AngleUnit,
    TrajectoryService,
    TimeService,
    Node,
} from '@openhps/core';
import { io, Socket } from 'socket.io-client';

/**
 * A small fusion model: two named inlets ("camera", "odometry") into one node ("fusion") and a
 * sink ("sink"), with a TrajectoryService. `step(i)` pushes one frame of a ball moving along x
 * at 1 cm per step into each inlet.
 */
export class FusionModel {
    public model!: Model;
    public sunk = 0;
    /** The position the last frame into the sink carried (m). */
    public last?: { x: number; y: number };

    public static async build(
        time?: TimeService,
        fusion: Node<any, any> = new CallbackNode((f) => f, undefined, { name: 'fusion' }),
        trajectories = true,
    ): Promise<FusionModel> {
        const m = new FusionModel();
        const builder = ModelBuilder.create().withName('fusion-test');
        if (trajectories) builder.addService(new TrajectoryService());
        if (time) builder.addService(time);
        m.model = await builder
            .from('camera', 'odometry')
            .via(fusion)
            .to(
                new CallbackSinkNode(
                    (frame) => {
                        m.sunk++;
                        const p = (frame as DataFrame).getObjectByUID('ball')!.getPosition()!.toVector3(LengthUnit.METER);
                        m.last = { x: p.x, y: p.y };
                    },
                    { name: 'sink' },
                ),
            )
            .build();
        return m;
    }

    /** The frame of step `i` from an inlet: the ball at (i cm, 1 m), accuracy 10 x 20 cm, facing +Y. */
    public static frame(i: number, timestamp?: number): DataFrame {
        const ball = new DataObject('ball', 'the ball');
        const p = new Absolute2DPosition(i, 100, LengthUnit.CENTIMETER);
        p.accuracy = new Accuracy2D(10, 20, LengthUnit.CENTIMETER);
        p.orientation = Orientation.fromEuler({ yaw: 90, unit: AngleUnit.DEGREE });
        if (timestamp !== undefined) p.timestamp = timestamp;
        ball.setPosition(p);
        return new DataFrame(ball);
    }

    public async step(i: number, timestamp?: number): Promise<void> {
        await this.model.findNodeByName('camera')!.push(FusionModel.frame(i, timestamp));
        await this.model.findNodeByName('odometry')!.push(FusionModel.frame(i + 0.5, timestamp));
    }
}

/** A page in Node.js: a socket.io client that records what the server sends. */
export class TestPage {
    public socket: Socket;
    public models: any[] = [];
    public updates: any[] = [];
    public errors: any[] = [];
    public ended: any[] = [];
    public waiting = 0;
    public disconnected?: string;
    /** Acknowledge updates (a page that reads). */
    public ack = true;

    constructor(url: string, options: { token?: string; ack?: boolean; extraHeaders?: Record<string, string> } = {}) {
        this.ack = options.ack ?? true;
        this.socket = io(url, {
            transports: ['websocket'],
            reconnection: false,
            query: options.token ? { token: options.token } : undefined,
            extraHeaders: options.extraHeaders,
        });
        this.socket.on('model', (text: string) => this.models.push(JSON.parse(text)));
        this.socket.on('waiting', () => this.waiting++);
        this.socket.on('update', (text: string, ack: () => void) => {
            this.updates.push(JSON.parse(text));
            if (this.ack) ack();
        });
        this.socket.on('live:error', (e: any) => this.errors.push(e));
        this.socket.on('ended', (e: any) => this.ended.push(e));
        this.socket.on('disconnect', (reason: string) => (this.disconnected = reason));
    }

    /** Resolve when connected; reject with the server's refusal. */
    public connected(): Promise<void> {
        return new Promise((resolve, reject) => {
            if (this.socket.connected) return resolve();
            this.socket.once('connect', () => resolve());
            this.socket.once('connect_error', (e) => reject(e));
        });
    }

    /** Resolve when the server closed the connection. */
    public closed(): Promise<string> {
        return new Promise((resolve) => {
            if (this.disconnected) return resolve(this.disconnected);
            this.socket.once('disconnect', (reason: string) => resolve(reason));
        });
    }

    /** Emit with an acknowledgement and resolve with the answer. */
    public request(event: string, body: unknown): Promise<any> {
        return new Promise((resolve) => this.socket.emit(event, body, resolve));
    }

    /** Every sample the page got for a track, flat. */
    public samples(track: number): number[] {
        const out: number[] = [];
        for (const u of this.updates) for (const [id, , s] of u.samples) if (id === track) out.push(...s);
        return out;
    }

    /** Stop reading from the TCP connection (a page whose tab hangs): the server's writes pile up in the kernel. */
    public stopReading(): void {
        const ws = (this.socket.io as any).engine.transport.ws;
        ws._socket.pause();
    }

    public close(): void {
        this.socket.close();
    }
}

/** Resolve when `check()` holds, polling on the event loop; reject after `timeout` ms. */
export async function until(check: () => boolean, what = 'the condition', timeout = 15_000): Promise<void> {
    const started = Date.now();
    while (!check()) {
        if (Date.now() - started > timeout) throw new Error(`timed out waiting for ${what}`);
        await new Promise((r) => setTimeout(r, 5));
    }
}

/** A GET (or another method) on loopback with explicit headers; resolves the status, headers and body. */
export function request(
    port: number,
    path: string,
    headers: Record<string, string> = {},
    method = 'GET',
): Promise<{ status: number; headers: http.IncomingHttpHeaders; body: string }> {
    return new Promise((resolve, reject) => {
        const req = http.request({ host: '127.0.0.1', port, path, method, headers: { host: `127.0.0.1:${port}`, ...headers } }, (res) => {
            let body = '';
            res.setEncoding('utf8');
            res.on('data', (c) => (body += c));
            res.on('end', () => resolve({ status: res.statusCode!, headers: res.headers, body }));
        });
        req.on('error', reject);
        req.end();
    });
}

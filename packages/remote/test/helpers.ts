import { ChildProcess, fork } from 'child_process';
import * as path from 'path';
import type { TimeService } from '@openhps/core';
import { MessageKind, MessageOrigin, RemoteEndpoint, RemoteEndpointOptions, RemoteMessage } from '../src';

/** A remote model in a child process (test/peer.ts), driven over IPC. */
export class Peer {
    public child!: ChildProcess;
    public port?: number;
    private _next = 0;
    private _waiting = new Map<number, (m: any) => void>();

    public static async start(config: Record<string, unknown>): Promise<Peer> {
        const peer = new Peer();
        const root = path.resolve(__dirname, '../../..');
        peer.child = fork(path.join(__dirname, 'peer.ts'), [JSON.stringify(config)], {
            cwd: root,
            execArgv: ['--conditions=openhps-src', '-r', 'ts-node/register/transpile-only', '-r', 'reflect-metadata'],
            stdio: ['ignore', 'inherit', 'inherit', 'ipc'],
        });
        await new Promise<void>((resolve, reject) => {
            const onExit = (code: number) => reject(new Error(`peer exited with ${code} before it was ready`));
            peer.child.once('exit', onExit);
            peer.child.on('message', (m: any) => {
                if (m.ready) {
                    peer.port = m.port;
                    peer.child.off('exit', onExit);
                    resolve();
                } else if (typeof m.id === 'number') {
                    peer._waiting.get(m.id)?.(m);
                    peer._waiting.delete(m.id);
                }
            });
        });
        return peer;
    }

    public call(cmd: string, args: Record<string, unknown> = {}): Promise<any> {
        const id = ++this._next;
        return new Promise((resolve, reject) => {
            this._waiting.set(id, (m) => (m.ok ? resolve(m) : reject(new Error(m.error))));
            this.child.send({ cmd, id, ...args });
        });
    }

    public async stop(): Promise<void> {
        if (this.child.exitCode !== null) return;
        const exited = new Promise((r) => this.child.once('exit', r));
        await this.call('stop').catch(() => this.child.kill());
        await exited;
    }
}

/** Resolve when `predicate` holds, checking after each event of `emitter` (bounded by mocha's timeout). */
export function waitFor(check: () => boolean, emitter: { on: Function; off: Function }, event: string): Promise<void> {
    return new Promise((resolve) => {
        if (check()) return resolve();
        const listener = () => {
            if (check()) {
                emitter.off(event, listener);
                resolve();
            }
        };
        emitter.on(event, listener);
    });
}

/**
 * Two endpoints joined in memory (no broker): what one sends the other receives on the next
 * macrotask, unless `lose` says the message is lost on the way. `origin` is what this end's link
 * proves about the sender of every message it receives (as socket.io's handshake does); without
 * it the link proves nothing.
 */
export class MemoryLink extends RemoteEndpoint {
    public other?: MemoryLink;
    public lose: (msg: RemoteMessage) => boolean = () => false;
    public origin?: MessageOrigin;
    /** Every message sent, lost ones included. */
    public sent: RemoteMessage[] = [];
    public sentKinds: string[] = [];

    constructor(options: RemoteEndpointOptions) {
        super({ logger: () => undefined, ...options });
    }

    /** The last message of `kind` this end sent. */
    public lastSent(kind: RemoteMessage['kind']): RemoteMessage {
        const found = this.sent.filter((m) => m.kind === kind).pop();
        if (!found) throw new Error(`${this.id} sent no ${kind} message`);
        return found;
    }

    /** A payload arrives on this end's link now (what the transport would pass on). */
    public deliver(msg: RemoteMessage | string): void {
        this.receive(typeof msg === 'string' ? msg : JSON.stringify(msg), undefined, this.origin);
    }

    /** The link came back after a loss (as a transport reports it). */
    public relink(): void {
        this.reconnected();
    }

    protected async openTransport(): Promise<void> {}
    protected async closeTransport(): Promise<void> {}
    protected async subscribeUID(_uid: string, _kinds: MessageKind[]): Promise<void> {}
    protected async unsubscribeUID(_uid: string, _kinds: MessageKind[]): Promise<void> {}
    protected sendMessage(msg: RemoteMessage, data: string): void {
        this.sent.push(msg);
        this.sentKinds.push(msg.kind);
        if (this.lose(msg)) return;
        const to = this.other!;
        setImmediate(() => to.deliver(data));
    }
}

/** Endpoints `a` and `b` joined by a {@link MemoryLink} on `time`; `a` and `b` add options of one end. */
export function join(
    time: TimeService,
    options: RemoteEndpointOptions = {},
    own: { a?: RemoteEndpointOptions; b?: RemoteEndpointOptions } = {},
): [MemoryLink, MemoryLink] {
    const a = new MemoryLink({ id: 'a', timeService: time, ...options, ...own.a });
    const b = new MemoryLink({ id: 'b', timeService: time, ...options, ...own.b });
    a.other = b;
    b.other = a;
    return [a, b];
}

/** How a promise settled within `turns` macrotasks (no clock involved), or `pending`. */
export type Outcome<T> = { value: T } | { error: any } | 'pending';

/** Let `turns` macrotasks run (messages of a MemoryLink hop one each) and say how `p` settled. */
export async function outcome<T>(p: Promise<T>, turns = 50): Promise<Outcome<T>> {
    let result: Outcome<T> = 'pending';
    p.then(
        (value) => (result = { value }),
        (error) => (result = { error }),
    );
    for (let i = 0; i < turns && result === 'pending'; i++) await new Promise((r) => setImmediate(r));
    return result;
}

/** Let `n` macrotasks run (a message of a MemoryLink hops in one). */
export async function turns(n = 10): Promise<void> {
    for (let i = 0; i < n; i++) await new Promise((r) => setImmediate(r));
}

/** `p`, with its rejection handled for now (assert it later with {@link outcome}). */
export function later<T>(p: Promise<T>): Promise<T> {
    p.catch(() => undefined);
    return p;
}

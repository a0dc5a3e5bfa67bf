import { EventEmitter } from '../../utils/EventEmitter';
import type { ThreadLike, WorkerInit } from '../protocol';

/** The first message a Web Worker gets: what `workerData` is in Node. @internal */
export interface WebWorkerStart {
    __openhps: 'start';
    init: WorkerInit;
}

/** What a Web Worker posts when it dies of an uncaught error or rejection. @internal */
export interface WebWorkerFatal {
    __openhps: 'fatal';
    error: { name: string; message: string; stack?: string };
}

let nextThreadId = 1;

/**
 * A Web Worker with the interface of a Node.js worker thread, so that the same pool drives both.
 * The worker is a classic worker made from a small script (a Blob URL) that loads the given
 * scripts with `importScripts` (the OpenHPS bundles and the user's), then starts the worker-side
 * runner of the worker add-on with the init data of the first message.
 *
 * Node's semantics are kept: an uncaught error or unhandled rejection in the worker ends it
 * (`error`, then `exit` with code 1), and `terminate()` emits `exit`, so the pool replaces a
 * crashed worker exactly as it does on Node.
 * @internal
 */
export class WebWorkerThread extends EventEmitter implements ThreadLike {
    public readonly threadId = nextThreadId++;
    private worker: Worker;
    private exited = false;
    /** The Blob URL of the worker's script, until the worker has loaded it. */
    private url?: string;

    /**
     * @param init the worker's init data
     * @param scripts absolute URLs of the scripts every worker loads, in order
     */
    constructor(init: WorkerInit, scripts: string[]) {
        super();
        const source =
            `'use strict';\n` +
            `importScripts(${scripts.map((s) => JSON.stringify(s)).join(', ')});\n` +
            `self.OpenHPS.__runWebWorker(self);\n`;
        this.url = URL.createObjectURL(new Blob([source], { type: 'text/javascript' }));
        try {
            this.worker = new Worker(this.url, { name: `${init.name}#${init.index}` });
        } catch (e) {
            this.revoke();
            throw e;
        }
        this.worker.onmessage = (e: MessageEvent) => {
            this.revoke(); // the worker runs: its script was fetched
            const data = e.data as WebWorkerFatal | unknown;
            if (data && typeof data === 'object' && (data as WebWorkerFatal).__openhps === 'fatal') {
                const f = (data as WebWorkerFatal).error;
                const err = new Error(f.message);
                err.name = f.name;
                if (f.stack) err.stack = f.stack;
                this.crash(err);
                return;
            }
            this.emit('message', data);
        };
        this.worker.onmessageerror = () => this.emit('messageerror', new Error('a message from the Web Worker could not be deserialised'));
        this.worker.onerror = (e: ErrorEvent) => {
            // an error while loading or running the worker's script (importScripts failing, a syntax error)
            e.preventDefault();
            const where = e.filename ? ` (${e.filename}:${e.lineno}:${e.colno})` : '';
            const err = e.error instanceof Error ? e.error : new Error(`${e.message || 'the Web Worker failed'}${where}`);
            this.crash(err);
        };
        const start: WebWorkerStart = { __openhps: 'start', init };
        this.worker.postMessage(start);
    }

    public postMessage(message: unknown): void {
        if (!this.exited) this.worker.postMessage(message);
    }

    public terminate(): Promise<number> {
        this.exit(1);
        return Promise.resolve(1);
    }

    private crash(error: Error): void {
        if (this.exited) return;
        this.emit('error', error);
        this.exit(1);
    }

    private revoke(): void {
        if (this.url) URL.revokeObjectURL(this.url);
        this.url = undefined;
    }

    private exit(code: number): void {
        if (this.exited) return;
        this.exited = true;
        this.revoke();
        this.worker.terminate();
        // after the current task, as Node emits 'exit' asynchronously
        setTimeout(() => this.emit('exit', code), 0);
    }
}

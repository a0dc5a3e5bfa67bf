import type { DataFrame } from '../data/DataFrame';
import type { Serialized } from '../serialization/DataSerializer';
import { JobQueue } from './JobQueue';
import type { FromWorker, ToWorker, ToWorkerBatch, WireOptions, WorkerGraphInfo, WorkerInit, ThreadLike } from './protocol';
import type { WorkerState } from './WorkerNodeOptions';

/** A push or pull handed to a worker pool. @internal */
export interface WorkerJob {
    id: number;
    kind: 'push' | 'pull';
    frames?: DataFrame | DataFrame[];
    /** The frames serialised (once, when first sent). */
    payload?: Serialized;
    options?: WireOptions;
    /** How many times it was sent to a worker that then crashed. */
    attempts: number;
    resolve: () => void;
    reject: (error: unknown) => void;
}

/** What a handle needs from its pool. @internal */
export interface WorkerHandleHost {
    /** The main thread's time, sent with every batch. */
    now(): number;
    /** A message batch from the worker. */
    onMessages(handle: WorkerHandle, messages: FromWorker[]): void;
    /** The worker thread exited. */
    onExit(handle: WorkerHandle, code: number): void;
    /** The handle became busy (true) or idle (false). */
    onBusy(handle: WorkerHandle, busy: boolean): void;
}

/**
 * One worker thread of a {@link WorkerPool} and what the main thread knows about it: the jobs it
 * holds (sent, not yet acknowledged), the jobs waiting for it, and whether it may still be working
 * (a batch was sent after its last idle report). Outgoing messages are batched per microtask.
 * @internal
 */
export class WorkerHandle {
    /** What the slot is doing. */
    public state: WorkerState = 'starting';
    /** The thread, while there is one. */
    public thread?: ThreadLike;
    /** The thread's id (-1 before the first start). */
    public threadId = -1;
    /** Incremented for every new thread in this slot, so late answers to a dead thread are dropped. */
    public generation = 0;
    /** What the worker's graph looks like (reported when ready). */
    public info: WorkerGraphInfo = { hasInlet: true, hasSources: false };
    /** Jobs sent to the worker and not yet acknowledged, by id. */
    public inFlight = new Map<number, WorkerJob>();
    /** Jobs waiting on the main thread for this worker (the bounded queue). */
    public queue = new JobQueue<WorkerJob>();
    /** Frames accepted since the worker was last idle (reported if it crashes). */
    public accepted = new Set<string>();
    /** The worker's timers on the main TimeService: worker timer id -> handle. */
    public timers = new Map<number, unknown>();
    /** Main-thread service listeners added for the worker, as functions that remove them. */
    public subscriptions: Array<() => void> = [];
    /** The uncaught error the thread reported last, if any. */
    public lastError?: Error;
    /** Failed starts in a row. */
    public failures = 0;
    /** Whether the worker may be working (a batch was sent after its last idle report). */
    public busy = false;
    private sent = 0;
    private idleAt = 0;
    private outbox: ToWorker[] = [];
    private flushScheduled = false;
    private ready?: { resolve: () => void; reject: (e: unknown) => void };
    private destroyed?: () => void;

    /**
     * @param host the pool
     * @param index the slot's index in the pool
     */
    constructor(
        private host: WorkerHandleHost,
        public readonly index: number,
    ) {}

    /** Jobs held and waiting. */
    public get load(): number {
        return this.inFlight.size + this.queue.length;
    }

    /** Whether the thread is up (starting, ready or restarting with a thread). */
    public get alive(): boolean {
        return this.state !== 'dead' && this.state !== 'stopped';
    }

    /**
     * Start a thread in this slot; resolves when its graph is built and ready.
     * @param create creates the Worker (the pool knows the script and options)
     */
    public start(create: (init: WorkerInit) => ThreadLike, init: WorkerInit, timeout: number): Promise<void> {
        this.generation++;
        this.lastError = undefined;
        this.sent = 0;
        this.idleAt = 0;
        this.outbox = [];
        return new Promise<void>((resolve, reject) => {
            let settled = false;
            const watchdog = setTimeout(() => {
                if (settled) return;
                fail(new Error(`did not become ready within ${timeout} ms`));
                this.thread?.terminate().catch(() => undefined);
            }, timeout);
            if (typeof (watchdog as any).unref === 'function') (watchdog as any).unref();
            const fail = (e: unknown) => {
                if (settled) return;
                settled = true;
                clearTimeout(watchdog);
                this.ready = undefined;
                reject(e);
            };
            this.ready = {
                resolve: () => {
                    if (settled) return;
                    settled = true;
                    clearTimeout(watchdog);
                    this.ready = undefined;
                    this.state = 'ready';
                    resolve();
                },
                reject: fail,
            };
            let thread: ThreadLike;
            try {
                thread = create(init);
            } catch (e) {
                fail(e);
                return;
            }
            this.thread = thread;
            this.threadId = thread.threadId;
            const generation = this.generation;
            thread.on('message', (messages: FromWorker[]) => {
                if (generation === this.generation) this.host.onMessages(this, messages);
            });
            thread.on('error', (e: Error) => {
                if (generation === this.generation) this.lastError = e;
            });
            thread.on('messageerror', (e: Error) => {
                if (generation === this.generation) this.lastError = e;
            });
            thread.on('exit', (code: number) => {
                if (generation !== this.generation) return;
                this.thread = undefined;
                this.destroyed?.();
                this.host.onExit(this, code);
            });
        });
    }

    /** @internal the worker reported ready */
    public resolveReady(): void {
        this.ready?.resolve();
    }

    /** @internal the worker could not start */
    public rejectReady(e: unknown): void {
        this.ready?.reject(e);
    }

    /** Whether a start is in progress. */
    public get starting(): boolean {
        return this.ready !== undefined;
    }

    /**
     * Queue a message for the worker (sent with the others of this microtask). A message to an
     * idle worker goes at once: it waits for nothing, and a burst of pushes (each finishing on a
     * microtask of its own) would otherwise keep it idle until the whole burst has run.
     */
    public post(message: ToWorker): void {
        if (!this.thread) return;
        this.outbox.push(message);
        if (!this.busy) {
            this.busy = true;
            this.host.onBusy(this, true);
            if (!this.flushScheduled) {
                this.flush();
                return;
            }
        }
        if (!this.flushScheduled) {
            this.flushScheduled = true;
            queueMicrotask(this.flush);
        }
    }

    private flush = (): void => {
        this.flushScheduled = false;
        if (this.outbox.length === 0 || !this.thread) return;
        const batch: ToWorkerBatch = { s: ++this.sent, time: this.host.now(), m: this.outbox };
        this.outbox = [];
        this.thread.postMessage(batch);
    };

    /** @internal the worker was idle after batch `s` */
    public idle(s: number): void {
        if (s > this.idleAt) this.idleAt = s;
        if (this.busy && this.idleAt >= this.sent && this.outbox.length === 0) {
            this.busy = false;
            this.accepted.clear();
            this.host.onBusy(this, false);
        }
    }

    /** @internal forget that the worker was busy (it is gone) */
    public clearBusy(): void {
        this.outbox = [];
        if (this.busy) {
            this.busy = false;
            this.host.onBusy(this, false);
        }
    }

    /** Ask the worker to destroy its model, then terminate the thread (after `grace` ms at most). */
    public async stop(grace: number): Promise<void> {
        this.state = 'stopped';
        const thread = this.thread;
        if (!thread) return;
        await new Promise<void>((resolve) => {
            const timer = setTimeout(resolve, grace);
            if (typeof (timer as any).unref === 'function') (timer as any).unref();
            this.destroyed = () => {
                clearTimeout(timer);
                resolve();
            };
            this.post({ t: 'destroy' });
        });
        this.destroyed = undefined;
        this.generation++; // ignore whatever the thread still says
        this.thread = undefined;
        this.clearBusy();
        await thread.terminate().catch(() => undefined);
    }

    /** @internal the worker destroyed its model */
    public onDestroyed(): void {
        this.destroyed?.();
    }
}

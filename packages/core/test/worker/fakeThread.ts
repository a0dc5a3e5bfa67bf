import { EventEmitter } from 'events';
import type { FromWorker, ThreadLike, ToWorker, ToWorkerBatch, WorkerInit } from '../../src/worker/protocol';

/**
 * A worker thread as the main thread sees it, driven by a test: it records the batches posted to
 * it and how often it was terminated, and the test sends it the messages a worker's runner
 * (WorkerRunnerCore) sends. No thread starts.
 */
export class FakeThread extends EventEmitter implements ThreadLike {
    private static nextId = 100;
    /** The init data it was started with (when started by a pool). */
    public readonly init?: WorkerInit;
    public readonly threadId: number;
    /** The batches posted to it, in order. */
    public batches: ToWorkerBatch[] = [];
    public terminated = 0;
    /** When set, terminate() rejects with it. */
    public terminateError?: Error;
    /** Answer a `destroy` with `destroyed` (as a worker does), on the next microtask. */
    public answerDestroy: boolean;

    /**
     * @param options.init the init data (a pool's createThread gets it)
     * @param options.threadId the id (default: a new one from 100 on)
     * @param options.answerDestroy whether it answers `destroy` (default false)
     */
    constructor(options: { init?: WorkerInit; threadId?: number; answerDestroy?: boolean } = {}) {
        super();
        this.init = options.init;
        this.threadId = options.threadId ?? FakeThread.nextId++;
        this.answerDestroy = options.answerDestroy ?? false;
    }

    public postMessage(message: unknown): void {
        const batch = message as ToWorkerBatch;
        this.batches.push(batch);
        if (this.answerDestroy && batch.m.some((m) => m.t === 'destroy')) queueMicrotask(() => this.send({ t: 'destroyed' }));
    }

    public terminate(): Promise<number> {
        this.terminated++;
        return this.terminateError ? Promise.reject(this.terminateError) : Promise.resolve(1);
    }

    /** A batch from the worker. */
    public send(...messages: FromWorker[]): void {
        this.emit('message', messages);
    }

    /** The worker's graph is built. */
    public ready(hasSources = false): void {
        this.send({ t: 'ready', info: { hasInlet: true, hasSources } });
    }

    /** Every message posted to the thread, in order. */
    public get messages(): ToWorker[] {
        return this.batches.flatMap((b) => b.m);
    }

    /** The job ids of the messages of one kind (`push`, `pull`, `fire`, `res`, `invoke`), in order. */
    public ids(t: 'push' | 'pull' | 'fire' | 'res' | 'invoke'): number[] {
        return this.of(t).map((m) => m.id);
    }

    /** The messages of one kind. */
    public of<T extends ToWorker['t']>(t: T): Array<Extract<ToWorker, { t: T }>> {
        return this.messages.filter((m) => m.t === t) as any;
    }
}

import { Node } from '../graph/Node';
import { PullOptions, PushOptions } from '../graph/options';
import { overflowPolicy } from '../graph/overflow';
import { DataFrame } from '../data/DataFrame';
import { BackpressureError, InvalidValueError, NodeError } from '../utils/errors';
import { WorkerInfo, WorkerNodeOptions } from './WorkerNodeOptions';
import { WorkerPool } from './WorkerPool';
import { ThreadLike, wireOptions, WorkerInit } from './protocol';

/** How a WorkerNode of one environment starts its workers. @internal */
export interface WorkerPoolSetup extends Pick<WorkerInit, 'runner' | 'ts' | 'kind' | 'source' | 'filename' | 'methods'> {
    /** Start one worker (a Node.js worker thread, a Web Worker) with its init data. */
    createThread: (init: WorkerInit) => ThreadLike;
}

/**
 * What the WorkerNode of Node.js (worker threads) and of browsers (Web Workers) share: the pool
 * with its dispatching, queues, overflow policies, service proxies and crash recovery, pushes and
 * pulls, and the monitoring getters. A subclass only says how to start a worker.
 * @internal
 */
export abstract class WorkerNodeBase<In extends DataFrame = DataFrame, Out extends DataFrame = In> extends Node<In, Out> {
    declare public options: WorkerNodeOptions;
    /** The workers (created when the model is built). */
    protected pool?: WorkerPool;

    constructor(options: WorkerNodeOptions = {}) {
        super(options);
        this.on('destroy', () => this.pool?.stop());
    }

    /** The pool size when the options give none. */
    protected abstract defaultPoolSize(): number;

    /** Number of workers in the pool. */
    public get poolSize(): number {
        return this.pool?.handles.length ?? this.options.poolSize ?? this.defaultPoolSize();
    }

    /** How many workers were started again after a crash. */
    public get restarts(): number {
        return this.pool?.restarts ?? 0;
    }

    /** The state of every worker. */
    public get workers(): WorkerInfo[] {
        return (this.pool?.handles ?? []).map((h) => ({
            index: h.index,
            threadId: h.threadId,
            state: h.state,
            held: h.inFlight.size,
            queued: h.queue.length,
        }));
    }

    /** Check the pool size option (at construction, so a bad value fails early). */
    protected checkedPoolSize(): number {
        const poolSize = this.options.poolSize ?? this.defaultPoolSize();
        if (!(Number.isInteger(poolSize) && poolSize >= 1))
            throw new InvalidValueError(`WorkerNode poolSize must be an integer >= 1 (got ${this.options.poolSize})`);
        return poolSize;
    }

    /** Create the pool with the options' settings and start every worker. */
    protected async startPool(poolSize: number, setup: WorkerPoolSetup): Promise<void> {
        const o = this.options;
        const batchTime = o.workerBatchTime ?? 5;
        if (!(batchTime >= 0)) throw new InvalidValueError(`WorkerNode workerBatchTime must be >= 0 (got ${o.workerBatchTime})`);
        const { createThread, ...init } = setup;
        this.pool = new WorkerPool(this, {
            poolSize,
            concurrency: positive(o.workerConcurrency, 8, 'workerConcurrency', 1),
            queueSize: positive(o.workerQueueSize, 100, 'workerQueueSize', 0),
            overflow: overflowPolicy(o.workerOverflow, 'queue', 'WorkerNode workerOverflow'),
            maxRetries: positive(o.maxRetries, 1, 'maxRetries', 0),
            maxRestarts: positive(o.maxRestarts, 3, 'maxRestarts', 0),
            proxyServices: o.proxyServices !== false,
            startupTimeout: o.startupTimeout ?? 60000,
            init: { ...init, args: o.args, batchTime },
            createThread,
        });
        await this.pool.start();
    }

    /** Hand the frame to the least busy worker; resolves when that worker's graph has accepted it. */
    protected handlePush(frame: In | In[], options: PushOptions): Promise<void> {
        return this.pool!.push(frame, wireOptions(options));
    }

    /** A WorkerNode whose workers' graphs have sources answers pulls: `model.pull()` reaches it. */
    public get answersPull(): boolean {
        return this.pool?.hasSources ?? false;
    }

    /** Pull the nodes before this one and, when the workers' graphs have sources, the least busy worker. */
    protected handlePull(options: PullOptions): Promise<void> {
        const tasks: Promise<void>[] = [];
        if (this.inlets.length > 0) tasks.push(super.handlePull(options));
        if (this.pool?.hasSources) tasks.push(this.pool.pull(wireOptions(options)));
        return Promise.all(tasks).then(() => undefined);
    }

    /** A full pool rejects with a BackpressureError, as a full node queue does (not wrapped in a NodeError). */
    protected wrapError(e: unknown, frame?: DataFrame | DataFrame[]): NodeError {
        if (e instanceof BackpressureError) return e as unknown as NodeError;
        return super.wrapError(e, frame);
    }

    /** @internal frames that came out of a worker */
    public _output(frames: DataFrame | DataFrame[]): void {
        this.forward(frames as Out | Out[]);
    }

    /** @internal a pull reached a worker's inlet */
    public _pullInlets(): void {
        if (this.inlets.length === 0) return;
        super.handlePull({}).catch((e) => this.emitUpstream('error', this.wrapError(e)));
    }

    /** @internal */
    public get _hasOutlets(): boolean {
        return this.outlets.length > 0;
    }
}

function positive(value: number | undefined, fallback: number, name: string, min: number): number {
    const v = value ?? fallback;
    if (!(Number.isInteger(v) && v >= min)) throw new InvalidValueError(`WorkerNode ${name} must be an integer >= ${min} (got ${value})`);
    return v;
}

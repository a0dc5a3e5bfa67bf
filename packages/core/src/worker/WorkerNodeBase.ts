import { Node } from '../graph/Node';
import { PullOptions, PushOptions } from '../graph/options';
import { overflowPolicy } from '../graph/overflow';
import { DataFrame } from '../data/DataFrame';
import { BackpressureError, InvalidValueError, NodeError } from '../utils/errors';
import { WorkerInfo, WorkerMethod, WorkerNodeOptions } from './WorkerNodeOptions';
import { WorkerPool } from './WorkerPool';
import { ThreadLike, wireOptions, WorkerInit } from './protocol';

/** How a WorkerNode of one environment starts its workers. @internal */
export interface WorkerPoolSetup extends Pick<WorkerInit, 'runner' | 'ts' | 'kind' | 'source' | 'filename'> {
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
        methodSources(options.methods); // bad methods fail when the node is created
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
            init: { ...init, args: o.args, batchTime, methods: methodSources(o.methods) },
            createThread,
        });
        await this.pool.start();
    }

    /**
     * Call a function of `options.methods` in a worker (the least busy ready one) with its model
     * and `args`; resolves with what it returns (serialised across the thread boundary). Counted
     * as activity of the model while it runs.
     * @throws {InvalidValueError} (rejects) for a name that `options.methods` does not have
     * @throws {WorkerError} (rejects) when the function throws in the worker, or the worker crashes or is stopped
     *
     * @example
     * ```ts
     * const worker = new WorkerNode(new MyNode(), { imports: ['./MyNode'], methods: [{ name: 'space', handler: (model) => model.referenceSpace }] });
     * const space = await worker.invokeMethod('space');
     * ```
     */
    public invokeMethod<R = any>(name: string, ...args: unknown[]): Promise<R> {
        if (!(this.options.methods ?? []).some((m) => m.name === name))
            return Promise.reject(new InvalidValueError(`WorkerNode "${this.name}" has no method "${name}" (options.methods)`));
        if (!this.pool) return Promise.reject(new InvalidValueError(`WorkerNode "${this.name}" is not built: its workers are not running`));
        const work = this.pool.invoke(name, args) as Promise<R>;
        return this.model ? this.model.track(work) : work;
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

/** The sources of the functions `invokeMethod` calls (checked: a name and a function each). */
function methodSources(methods: WorkerMethod[] | undefined): Array<{ name: string; source: string }> | undefined {
    if (methods === undefined) return undefined;
    if (!Array.isArray(methods)) throw new InvalidValueError('WorkerNode methods must be an array of { name, handler }');
    return methods.map((m) => {
        if (typeof m?.name !== 'string' || typeof m.handler !== 'function')
            throw new InvalidValueError(`WorkerNode methods need a name and a handler function each (got ${JSON.stringify(m?.name)})`);
        return { name: m.name, source: m.handler.toString() };
    });
}

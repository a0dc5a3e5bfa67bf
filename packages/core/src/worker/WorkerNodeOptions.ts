import type { NodeOptions, OverflowPolicy } from '../graph/options';
import type { GraphShapeBuilder } from '../model/GraphShapeBuilder';
import type { ModelBuilder } from '../model/ModelBuilder';

/**
 * What a {@link WorkerNode} does with a frame when the least busy worker's queue is full: the
 * nodes' {@link OverflowPolicy}, with the same names:
 * - `queue`: the push waits (does not resolve) until there is room, so a producer that awaits
 *   its pushes slows down to the pool's pace;
 * - `drop-oldest`: the oldest frame waiting for that worker is dropped (its push resolves and a
 *   `drop` event with its frame is emitted) to make room: the freshest data wins;
 * - `drop-newest`: the incoming frame is dropped (its push resolves, `drop` event with it);
 * - `reject`: the push rejects with a BackpressureError;
 * - `block`: deprecated, the old name of `queue`.
 * @deprecated use {@link OverflowPolicy}; `block` is `queue`
 */
export type WorkerOverflowPolicy = OverflowPolicy | 'block';

/**
 * The function that builds a worker's graph. It is serialised (`toString()`) and evaluated in
 * every worker, so it cannot use variables of the file it is written in: `require` what it needs
 * inside (`require` resolves from the file that created the WorkerNode, so both package names
 * and relative paths work; `__dirname` and `__filename` are that file's too). It receives the
 * shape that starts at the worker's inlet (the WorkerNode's input) and ends, after it returns,
 * at the worker's outlet (the WorkerNode's output); the model builder, to add services; and
 * `options.args`.
 *
 * @example
 * ```ts
 * new WorkerNode((builder: GraphShapeBuilder) => {
 *   const { TrilaterationNode } = require('@openhps/core');
 *   builder.via(new TrilaterationNode());
 * }, { poolSize: 4 });
 * ```
 */
export type WorkerBuilderFunction = (
    builder: GraphShapeBuilder<any>,
    modelBuilder: ModelBuilder<any, any>,
    args?: any,
) => void | Promise<void> | unknown;

/** Options of a {@link WorkerNode}. Every option also has a documented default. */
export interface WorkerNodeOptions extends NodeOptions {
    /** Number of worker threads. Default: the number of logical CPUs minus one (at least 1). */
    poolSize?: number;
    /**
     * Directory that a relative graph file is resolved against (before the current working
     * directory), and the directory of the `require` a builder function uses. Default: the
     * directory of the file that called `new WorkerNode(...)`.
     */
    directory?: string;
    /** Data given to the builder function (third argument). Must be structured-cloneable. */
    args?: unknown;
    /**
     * Frames (and pulls) a worker holds at the same time: sent to it and not yet accepted by its
     * graph. Enough for two result batches keeps a worker busy while the main thread refills it,
     * also when the main thread is briefly descheduled; raise it (32) for very small frames; lower
     * it (1, with `workerBatchTime` 0) for the freshest data, since frames held by a worker cannot
     * be dropped by the overflow policy. Default 8.
     */
    workerConcurrency?: number;
    /**
     * Milliseconds of work after which a worker with a backlog sends its results (and
     * acknowledgements) back in one message; a worker that runs out of work sends at once, so
     * this adds latency only while frames queue up anyway. Every message wakes the main thread
     * (about 70 µs of its CPU on a small VM), so larger batches leave more CPU to the workers:
     * on 2 cores, 5 ms gave about 3% more frames/s than 2 ms with 5000-prime frames. 0 sends after
     * every frame. Default 5.
     */
    workerBatchTime?: number;
    /**
     * Frames that wait on the main thread for one worker when it holds `workerConcurrency` frames
     * already (the bounded queue per worker). Default 100.
     */
    workerQueueSize?: number;
    /** What happens when the least busy worker's queue is full (see {@link WorkerOverflowPolicy}). Default `queue`. */
    workerOverflow?: OverflowPolicy | 'block';
    /**
     * How often a frame (or pull) is given to another worker when the worker that held it
     * crashed before accepting it. After that its push rejects with a WorkerError. Default 1.
     */
    maxRetries?: number;
    /**
     * How many times in a row a crashed worker may fail to start again before its place in the
     * pool is given up (its frames go to the other workers). Default 3.
     */
    maxRestarts?: number;
    /**
     * Give workers proxies of the main thread's services (data services, unless the worker's
     * graph adds its own for the same data type; other services by name). Default true.
     */
    proxyServices?: boolean;
    /**
     * Wall-clock limit for a worker to build its graph and report ready, in milliseconds
     * (a watchdog on the thread, not model time). Default 60000.
     */
    startupTimeout?: number;
    /** Extra Node.js command-line options for the workers (added to the main thread's). */
    execArgv?: string[];
    /**
     * Where compiled TypeScript files for workers are kept (keyed by content and compiler
     * options, so never stale), or false to compile in every worker. Default: a directory in
     * the OS temporary directory.
     */
    tsCache?: string | false;
    /** Resource limits of each worker thread (see Node's `worker_threads` ResourceLimits). */
    resourceLimits?: {
        maxOldGenerationSizeMb?: number;
        maxYoungGenerationSizeMb?: number;
        codeRangeSizeMb?: number;
        stackSizeMb?: number;
    };
    /**
     * Browsers (Web Workers) only: the URLs of the scripts every worker loads with
     * `importScripts`, in order — the OpenHPS UMD bundles and any script of yours that the
     * builder function uses. Default: the OpenHPS bundles loaded in the page, in load order.
     */
    scripts?: string[];
    /**
     * With a node instance (`new WorkerNode(node, { imports })`): the modules (paths, resolved
     * like a graph file) that define its class. Every worker loads them, takes the exported class
     * of the node's class name, creates it with no arguments and gives it the node's data
     * properties (numbers, strings, booleans, plain objects and arrays of them, registered
     * serialisable objects). Nothing else of the node crosses: functions and listeners come from
     * the class's constructor in the worker.
     */
    imports?: string[];
    /**
     * Functions to call in a worker with {@link WorkerNode.invokeMethod}: each `handler` gets the
     * worker's model and the (serialised) arguments, and its result (or the value it resolves)
     * comes back serialised. Handlers are serialised (`toString()`) and evaluated in every worker,
     * as a builder function is: they use what they `require`, not variables of their file.
     */
    methods?: WorkerMethod[];
    /** Upstream 1.x's name of a graph file given in the options (`new WorkerNode(undefined, { worker })`). */
    worker?: string;
}

/** A function that {@link WorkerNode.invokeMethod} calls in a worker. */
export interface WorkerMethod {
    /** The name it is invoked by. */
    name: string;
    /** Runs in a worker with its model and the arguments; may return a promise. */
    handler: (model: any, ...args: any[]) => unknown;
}

/** The state of one worker of a pool: `starting`, `ready`, `restarting` (after a crash), `dead` (gave up) or `stopped`. */
export type WorkerState = 'starting' | 'ready' | 'restarting' | 'dead' | 'stopped';

/** What a worker of a {@link WorkerNode} is doing, for monitoring. */
export interface WorkerInfo {
    /** Index in the pool. */
    index: number;
    /** Node.js thread id (changes when the worker is replaced). */
    threadId: number;
    /** `starting`, `ready`, `restarting` (after a crash), `dead` (gave up) or `stopped`. */
    state: WorkerState;
    /** Frames and pulls the worker holds (sent, not yet accepted by its graph). */
    held: number;
    /** Frames and pulls waiting on the main thread for this worker. */
    queued: number;
}

import type * as WorkerThreads from 'worker_threads';
import { DataFrame } from '../data/DataFrame';
import { InvalidValueError } from '../utils/errors';
import { WorkerNotSupportedError } from './WorkerNotSupportedError';
import { WorkerBuilderFunction, WorkerMethod, WorkerNodeOptions } from './WorkerNodeOptions';
import { WorkerInvocations } from './WorkerInvocations';
import { WorkerNodeBase } from './WorkerNodeBase';
import { WorkerInit, TsSetup, ThreadLike, NodeDescription } from './protocol';
import { Node } from '../graph/Node';
import { describeNode } from './nodeInstances';
import { BOOTSTRAP_SOURCE } from './bootstrap';
import {
    builtin,
    callerFile,
    cpuCount,
    defaultTsCacheDir,
    loadWorkerThreads,
    mainRunsTsNode,
    prewarmTsCache,
    rememberInvalidExecArgv,
    resolveWorkerFile,
    runnerPath,
    runsFromSources,
    tsSetup,
    workerExecArgv,
} from './environment';

/**
 * A node that runs part of the graph on a pool of worker threads, for real parallelism: each
 * worker builds the same graph, pushes go to the least busy worker, and what leaves a worker's
 * graph is pushed on to this node's outlets. Frames cross the thread boundary serialised with
 * `DataSerializer` (so every frame and object class must be registered; the classes are loaded
 * in each worker by requiring `@openhps/core` and your own modules).
 *
 * **The graph** is given either as a builder function, serialised and evaluated in every worker
 * (see {@link WorkerBuilderFunction}: it must `require` what it uses), or as a file whose default
 * export is a `GraphBuilder` shape (`from()` is the WorkerNode's input, `to()` its output), a
 * `ModelBuilder` (its services are the worker's own), or a builder function. A relative file is
 * resolved against `options.directory`, else the directory of the file that creates the node,
 * then the working directory. `.ts` files (and the core's sources, when the main thread runs from
 * them with the `openhps-src` export condition) are compiled with ts-node in the worker, cached
 * on disk; `.js` files and the built `dist` load directly.
 *
 * **Semantics.**
 * - A push resolves when the worker's graph has accepted the frame (its first nodes handled it).
 *   It rejects with a {@link WorkerError} if they failed; errors further on in the worker's graph
 *   and `completed` events of its sinks are emitted upstream from this node, as for any node.
 * - A pull goes to the nodes before this node and, when the workers' graphs have sources, to the
 *   least busy worker, whose sources answer with pushes (the paper's `from("video")`). A pull
 *   that reaches a worker's inlet comes back to the nodes before this node.
 * - Each worker holds at most `workerConcurrency` frames; then frames wait in a bounded queue per
 *   worker (`workerQueueSize`), and `workerOverflow` decides (queue, drop-oldest, drop-newest, reject: the nodes' policies). A
 *   worker with room takes the oldest frames queued for a busier one, so none idles while
 *   another has a backlog. Results come back in batches of about `workerBatchTime` ms of work
 *   while a worker has a backlog, and at once when it has none.
 * - Services: unless the worker's graph adds its own, a worker's `findDataService(...)` returns a
 *   proxy of the main thread's data service for that type (reads, writes and `insert`/`delete`
 *   events go to the main thread's service), and other main services are {@link ServiceProxy}s
 *   found by name. Time: workers read the main thread's TimeService ({@link WorkerTimeService}),
 *   and the main model counts a busy worker as pending work, so a virtual clock waits for it.
 * - Faults: a worker that fails to build its graph fails `build()` with its stack. A worker that
 *   crashes later (an uncaught error, `process.exit`) is reported as a WorkerError `error` event
 *   and replaced; frames it held are given to another worker (`maxRetries`) or their pushes
 *   reject — never lost silently.
 * - `build` waits until every worker is ready; `destroy` destroys the workers' models and
 *   terminates the threads.
 *
 * In browsers the same node runs on Web Workers: load the worker add-on bundle
 * (`openhps-core-worker.min.js`) after the core bundle (docs/browser.md). Without it, and where
 * there are neither worker threads nor Web Workers, the constructor throws a
 * {@link WorkerNotSupportedError}.
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .from()
 *   .via(new WorkerNode((builder: GraphShapeBuilder) => {
 *     const { TrilaterationNode } = require('@openhps/core');
 *     builder.via(new TrilaterationNode());
 *   }, { poolSize: 4 }))
 *   .to()
 *   .build();
 *
 * // or a graph declared in video.ts: export default GraphBuilder.create().from().via(...).to();
 * ModelBuilder.create()
 *   .addNode(new WorkerNode("video.ts", { poolSize: 4, name: "video" }))
 *   .from("video")
 *   .via(new TimedPull(1, TimeUnit.MILLISECOND))
 *   .to(sink)
 *   .build();
 * ```
 */
export class WorkerNode<In extends DataFrame = DataFrame, Out extends DataFrame = In> extends WorkerNodeBase<In, Out> {
    /** The builder function's source, or the resolved graph file. */
    public readonly worker: string;
    /** Whether the graph comes from a builder function, a file or a node instance. */
    public readonly kind: 'function' | 'file' | 'node';
    private _caller: string;

    /**
     * @param worker a builder function (evaluated in every worker), the path of a graph file, or a
     *   node instance whose class `options.imports` defines (see {@link WorkerNodeOptions.imports});
     *   undefined with `options.worker` (a graph file, upstream 1.x's form)
     * @param options pool size, queueing, fault handling, ...
     * @throws WorkerNotSupportedError where there are no worker threads
     * @throws InvalidValueError for a graph file that does not exist
     */
    constructor(worker: WorkerBuilderFunction | string | Node<any, any> | undefined, options: WorkerNodeOptions = {}) {
        super(options);
        if (!(this.constructor as typeof WorkerNode).isSupported()) {
            throw new WorkerNotSupportedError(
                'WorkerNode is not supported in this environment: it needs Node.js worker_threads (Web Workers are not supported yet)',
            );
        }
        const path = builtin<typeof import('path')>('path');
        const caller = callerFile();
        const directory = options.directory ?? (caller ? path.dirname(caller) : process.cwd());
        // the builder function's require() resolves from the caller's file, or from `directory` when given
        this._caller = options.directory !== undefined || !caller ? path.join(directory, '[worker builder]') : caller;
        if (worker === undefined && typeof options.worker === 'string') worker = options.worker;
        if (worker instanceof Node) {
            this.kind = 'node';
            const imports = (options.imports ?? []).map((file) => {
                const resolved = typeof file === 'string' ? resolveWorkerFile(file, [directory, process.cwd()]) : undefined;
                if (!resolved)
                    throw new InvalidValueError(
                        `WorkerNode: cannot find the module "${file}" of imports (looked in ${directory} and ${process.cwd()})`,
                    );
                return resolved;
            });
            if (imports.length === 0)
                throw new InvalidValueError(
                    `WorkerNode: a node instance (${worker.constructor.name}) needs options.imports, the modules that define its class`,
                );
            this.worker = JSON.stringify(describeNode(worker, imports));
        } else if (typeof worker === 'function') {
            this.kind = 'function';
            this.worker = worker.toString();
        } else if (typeof worker === 'string') {
            this.kind = 'file';
            const resolved = resolveWorkerFile(worker, [directory, process.cwd()]);
            if (!resolved)
                throw new InvalidValueError(
                    `WorkerNode: cannot find the graph file "${worker}" (looked in ${directory} and ${process.cwd()})`,
                );
            this.worker = resolved;
        } else {
            throw new InvalidValueError('WorkerNode needs a builder function, the path of a graph file or a node instance');
        }
        methodSources(options.methods); // bad methods fail when the node is created
        const poolSize = this.checkedPoolSize();
        this.on('build', () => this.startThreads(poolSize));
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
        const invocations = (this.pool.invocations ??= new WorkerInvocations(this.pool, this)) as WorkerInvocations;
        const work = invocations.invoke(name, args) as Promise<R>;
        return this.model ? this.model.track(work) : work;
    }

    /** Whether worker threads are available here (Node.js with `worker_threads`). */
    public static isSupported(): boolean {
        return loadWorkerThreads() !== undefined;
    }

    protected defaultPoolSize(): number {
        return Math.max(1, cpuCount() - 1);
    }

    private async startThreads(poolSize: number): Promise<void> {
        const threads = loadWorkerThreads()!;
        const o = this.options;
        const fromSources = runsFromSources();
        const files =
            this.kind === 'file' ? [this.worker] : this.kind === 'node' ? (JSON.parse(this.worker) as NodeDescription).imports : [];
        const needsTs = fromSources || files.some((f) => /\.(c?ts|tsx)$/.test(f));
        let ts: TsSetup | undefined;
        if (!needsTs && mainRunsTsNode()) {
            // a ts-node application on the built core: its builder may require .ts modules, so the
            // workers compile TypeScript as the main thread does (or keep its preload, below)
            const path = builtin<typeof import('path')>('path');
            ts = tsSetup(path.dirname(this._caller), o.tsCache === undefined ? defaultTsCacheDir() : o.tsCache);
        }
        if (needsTs) {
            const path = builtin<typeof import('path')>('path');
            ts = tsSetup(path.dirname(files[0] ?? this._caller), o.tsCache === undefined ? defaultTsCacheDir() : o.tsCache);
            if (!ts)
                throw new InvalidValueError(
                    `WorkerNode "${this.name}" needs ts-node to run ${fromSources ? 'the core sources' : this.worker} in workers (npm install --save-dev ts-node)`,
                );
            prewarmTsCache(ts);
        }
        const options = (): WorkerThreads.WorkerOptions => ({
            execArgv: workerExecArgv(fromSources, o.execArgv, ts !== undefined),
            resourceLimits: o.resourceLimits,
        });
        const createThread = (init: WorkerInit): ThreadLike => {
            for (;;) {
                try {
                    return new threads.Worker(BOOTSTRAP_SOURCE, { ...options(), eval: true, workerData: init }) as unknown as ThreadLike;
                } catch (e) {
                    // an option of the main thread that workers refuse: leave it out and try again
                    if (!rememberInvalidExecArgv(e)) throw e;
                }
            }
        };
        return this.startPool(poolSize, {
            runner: runnerPath(),
            ts,
            kind: this.kind,
            source: this.worker,
            filename: this._caller,
            methods: methodSources(o.methods),
            createThread,
        });
    }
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

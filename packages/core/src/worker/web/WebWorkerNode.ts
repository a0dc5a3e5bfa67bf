import type { DataFrame } from '../../data/DataFrame';
import { InvalidValueError } from '../../utils/errors';
import { WorkerNotSupportedError } from '../WorkerNotSupportedError';
import { WorkerBuilderFunction, WorkerNodeOptions } from '../WorkerNodeOptions';
import { WorkerNodeBase } from '../WorkerNodeBase';
import type { WorkerInit } from '../protocol';
import { bundleScripts } from './bundleScripts';
import { WebWorkerThread } from './WebWorkerThread';

/**
 * `WorkerNode` in the browser (the worker add-on bundle, `openhps-core-worker.min.js`): the same
 * node as on Node.js — pool, dispatching, queues and overflow policies, service proxies, the main
 * clock, crash recovery — on Web Workers. Each worker loads the page's OpenHPS bundles (or
 * `options.scripts`) with `importScripts` and evaluates the builder function; in it,
 * `require('@openhps/core')` is the `OpenHPS` global with every loaded add-on. Graph files need
 * Node.js: pass a builder function.
 *
 * @example
 * ```html
 * <script src="openhps-core.min.js"></script>
 * <script src="openhps-core-rf.min.js"></script>
 * <script src="openhps-core-worker.min.js"></script>
 * <script>
 *   const { ModelBuilder, WorkerNode } = OpenHPS;
 *   ModelBuilder.create()
 *     .from()
 *     .via(new WorkerNode((builder) => {
 *       const { TrilaterationNode } = require('@openhps/core');
 *       builder.via(new TrilaterationNode());
 *     }, { poolSize: 2 }))
 *     .to()
 *     .build();
 * </script>
 * ```
 */
export class WorkerNode<In extends DataFrame = DataFrame, Out extends DataFrame = In> extends WorkerNodeBase<In, Out> {
    /** The builder function's source. */
    public readonly worker: string;
    /** Always `function` in the browser. */
    public readonly kind = 'function' as const;

    /**
     * @param worker the builder function, evaluated in every worker
     * @param options pool size, queueing, fault handling, `scripts`, ...
     * @throws WorkerNotSupportedError where there are no Web Workers
     * @throws InvalidValueError for a graph file (Node.js only) or no scripts to load
     */
    constructor(worker: WorkerBuilderFunction | string, options: WorkerNodeOptions = {}) {
        super(options);
        if (!WorkerNode.isSupported()) {
            throw new WorkerNotSupportedError(
                'WorkerNode is not supported in this environment: it needs Web Workers (Worker, Blob and URL.createObjectURL)',
            );
        }
        if (typeof worker !== 'function') {
            throw new InvalidValueError('WorkerNode in the browser needs a builder function (graph files need Node.js worker threads)');
        }
        const scripts = options.scripts ?? bundleScripts();
        if (scripts.length === 0) {
            throw new InvalidValueError(
                'WorkerNode: no OpenHPS bundle to load into the Web Workers. Load openhps-core.min.js with a <script> tag, or give the URLs in options.scripts',
            );
        }
        const absolute = scripts.map((s) => new URL(s, typeof location !== 'undefined' ? location.href : undefined).href);
        this.worker = worker.toString();
        const poolSize = this.checkedPoolSize();
        this.on('build', () =>
            this.startPool(poolSize, {
                kind: 'function',
                source: this.worker,
                filename: typeof location !== 'undefined' ? location.href : '',
                runner: '',
                createThread: (init: WorkerInit) => new WebWorkerThread(init, absolute),
            }),
        );
    }

    protected defaultPoolSize(): number {
        const cores = (globalThis as { navigator?: { hardwareConcurrency?: number } }).navigator?.hardwareConcurrency;
        return Math.max(1, (cores ?? 2) - 1);
    }

    /** Whether Web Workers are available here. */
    public static isSupported(): boolean {
        const g = globalThis as { Worker?: unknown; Blob?: unknown; URL?: { createObjectURL?: unknown } };
        return typeof g.Worker === 'function' && typeof g.Blob === 'function' && typeof g.URL?.createObjectURL === 'function';
    }
}

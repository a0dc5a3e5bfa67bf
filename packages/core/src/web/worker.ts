/**
 * Entry of the browser add-on bundle `dist/web/openhps-core-worker.min.js`: `WorkerNode` on Web
 * Workers. Loaded after `openhps-core.min.js` (and any other add-on the workers need), it
 * replaces the core bundle's `OpenHPS.WorkerNode`, which only throws `WorkerNotSupportedError`.
 * Inside each worker the same scripts are loaded, and this bundle starts the worker side there.
 *
 * @example
 * ```html
 * <script src="openhps-core.min.js"></script>
 * <script src="openhps-core-worker.min.js"></script>
 * <script>const node = new OpenHPS.WorkerNode((builder) => builder.via(...), { poolSize: 2 });</script>
 * ```
 * @module
 */
export { WorkerNode } from '../worker/web/WebWorkerNode';
/** @internal the Blob script of every Web Worker calls it after `importScripts` */
export { runWebWorker as __runWebWorker } from '../worker/web/runWebWorker';
export * from '../worker/WorkerTimeService';
export * from '../worker/WorkerDataServiceDriver';
export * from '../worker/ServiceProxy';

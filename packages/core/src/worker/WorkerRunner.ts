/**
 * The worker side of a {@link WorkerNode} in a Node.js worker thread: started by the bootstrap
 * script, it loads every registered class of core and runs {@link runWorkerWith} with the
 * `require` of the file that created the WorkerNode. Not exported from the package index (it
 * imports Node's modules).
 * @internal
 * @module
 */
import 'reflect-metadata';
import * as path from 'path';
import { createRequire } from 'module';
import type { MessagePort } from 'worker_threads';
import '../index'; // every registered class (frames, objects, positions, units) must exist in the worker
import type { WorkerInit } from './protocol';
import { runWorkerWith } from './WorkerRunnerCore';

/** Start the runner in this worker thread (called by the bootstrap script). @internal */
export function runWorker(port: MessagePort, init: WorkerInit): void {
    runWorkerWith(port, init, {
        require: createRequire(init.filename),
        dirname: path.dirname(init.filename),
        loadFile: (file) => require(file),
    });
}

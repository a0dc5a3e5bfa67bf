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
import { WorkerInit, decode, encode, serializeError } from './protocol';
import { InvalidValueError } from '../utils/errors';
import { evaluate } from './workerGraph';
import { RunnerEnvironment, runWorkerWith } from './WorkerRunnerCore';
import { nodeFromDescription } from './nodeInstances';

/** Start the runner in this worker thread (called by the bootstrap script). @internal */
export function runWorker(port: MessagePort, init: WorkerInit): void {
    const env: RunnerEnvironment = {
        require: createRequire(init.filename),
        dirname: path.dirname(init.filename),
        loadFile: (file) => require(file),
        loadNode: (description) => nodeFromDescription(description, (file) => require(file)),
    };
    const methods = new Map<string, (...args: unknown[]) => unknown>();
    // invokeMethod: run a function of the WorkerNode's `methods` with the worker's model, answer with its result
    env.invoke = ({ id, method, args }, model, post) => {
        Promise.resolve()
            .then(() => {
                let fn = methods.get(method);
                if (!fn) {
                    const source = init.methods?.find((m) => m.name === method)?.source;
                    if (source === undefined)
                        throw new InvalidValueError(`worker ${init.index} of "${init.name}" has no method "${method}"`);
                    methods.set(method, (fn = evaluate(source, init.filename, env) as (...a: unknown[]) => unknown));
                }
                return fn(model, ...args.map(decode));
            })
            .then(
                (value) => post({ t: 'ret', id, ok: true, value: encode(value) }),
                (e) => post({ t: 'ret', id, ok: false, error: serializeError(e) }),
            );
    };
    runWorkerWith(port, init, env);
}

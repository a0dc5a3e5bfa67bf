import { WorkerError } from './WorkerError';
import type { SerializedError } from './protocol';

/** What an error needs to name: the WorkerNode and the worker slot. @internal */
export interface WorkerErrorContext {
    /** The WorkerNode's name and uid. */
    owner: { readonly name: string; readonly uid: string };
    /** The slot's index and its current thread's id. */
    handle: { readonly index: number; readonly threadId: number };
}

/**
 * A WorkerError for a worker that failed to start (a WorkerError is kept as it is).
 * @internal
 */
export function startError({ owner, handle: h }: WorkerErrorContext, e: unknown): WorkerError {
    if (e instanceof WorkerError) return e;
    const cause = e instanceof Error ? e : new Error(String(e));
    const err = new WorkerError(`Worker ${h.index} of "${owner.name}" failed to start: ${cause.message}`, owner.uid, undefined, cause);
    err.workerIndex = h.index;
    err.threadId = h.threadId;
    err.remoteName = cause.name;
    err.remoteStack = cause.stack;
    err.stack = `${err.name}: ${err.message}\n${indent(cause.stack ?? '')}`;
    return err;
}

/**
 * A WorkerError for an error that happened in a worker: named after the slot, with the worker's
 * stack (indented under the main thread's message) and the uids the worker reported.
 * @param frame the frame the error belongs to, when the worker did not name one
 * @param prefix what happened (`crashed: `, `failed to start: `...)
 * @internal
 */
export function remoteError({ owner, handle: h }: WorkerErrorContext, e: SerializedError, frame?: string, prefix = ''): WorkerError {
    const err = new WorkerError(`Worker ${h.index} of "${owner.name}" ${prefix}${e.message}`, owner.uid, e.frameUID ?? frame);
    err.workerIndex = h.index;
    err.threadId = h.threadId;
    err.remoteName = e.name;
    err.remoteStack = e.stack;
    err.remoteNodeUID = e.nodeUID;
    err.stack = `${err.name}: ${err.message}\n    in worker ${h.index} (thread ${h.threadId}):\n${indent(e.stack ?? `${e.name}: ${e.message}`)}`;
    return err;
}

function indent(text: string): string {
    return text
        .split('\n')
        .map((l) => `    ${l.trimStart()}`)
        .join('\n');
}

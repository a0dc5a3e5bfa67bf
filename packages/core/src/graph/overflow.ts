/**
 * The one back-pressure policy of the project: what a bounded queue of pushes does when it is
 * full. Nodes (`NodeOptions.overflow`, a node's queue behind `concurrency`) and WorkerNodes
 * (`WorkerNodeOptions.workerOverflow`, the queue of each worker) use it, with the same names.
 * @module
 */
import { InvalidValueError } from '../utils/errors';
import type { OverflowPolicy } from './options';

/** Every policy name, and the deprecated aliases (`block` is WorkerNode's old name of `queue`). */
const POLICIES: Record<string, OverflowPolicy> = {
    queue: 'queue',
    'drop-oldest': 'drop-oldest',
    'drop-newest': 'drop-newest',
    reject: 'reject',
    block: 'queue',
};

/**
 * The policy an option names (`block` gives `queue`), `fallback` when it is undefined.
 * @throws {InvalidValueError} for any other value, naming the option (`what`)
 * @internal
 */
export function overflowPolicy(value: unknown, fallback: OverflowPolicy, what: string): OverflowPolicy {
    if (value === undefined) return fallback;
    const policy = typeof value === 'string' && Object.prototype.hasOwnProperty.call(POLICIES, value) ? POLICIES[value] : undefined;
    if (policy === undefined)
        throw new InvalidValueError(`${what} must be one of queue, drop-oldest, drop-newest, reject (got ${JSON.stringify(value)})`);
    return policy;
}

/** A queue the policy works on: the array-like part of an Array or a JobQueue. @internal */
export interface OverflowQueue<T> {
    readonly length: number;
    push(item: T): unknown;
    shift(): T | undefined;
}

/** What {@link overflow} did with an item. @internal */
export type OverflowOutcome<T> =
    /** The item was queued (with `queue`, past the limit; with `drop-oldest`, in place of `dropped`). */
    | { queued: true; dropped?: T }
    /** The item was not queued: dropped (`drop-newest`, or `drop-oldest` on an empty queue) or refused (`reject`). */
    | { queued: false; dropped?: T; rejected?: true };

/**
 * Apply a policy to an item that finds its queue full:
 * - `queue`: queued anyway (the queue grows; the push waits for its turn);
 * - `drop-oldest`: the oldest queued item is dropped and the item is queued (the freshest data
 *   wins; on an empty queue the item itself is dropped);
 * - `drop-newest`: the item is dropped;
 * - `reject`: the item is refused (the caller rejects it with a BackpressureError).
 * The caller announces a dropped item (`drop` event with its frames) and settles it.
 * @internal
 */
export function overflow<T>(queue: OverflowQueue<T>, item: T, policy: OverflowPolicy): OverflowOutcome<T> {
    switch (policy) {
        case 'queue':
            queue.push(item);
            return { queued: true };
        case 'drop-oldest': {
            if (queue.length === 0) return { queued: false, dropped: item };
            const dropped = queue.shift()!;
            queue.push(item);
            return { queued: true, dropped };
        }
        case 'drop-newest':
            return { queued: false, dropped: item };
        default:
            return { queued: false, rejected: true };
    }
}

/**
 * Runs `fn` after the current macrotask, once every pending promise callback has run: with
 * `setImmediate` in Node.js, with a `MessageChannel` message in browsers and Web Workers (which
 * have no `setImmediate`, and whose `setTimeout(0)` is clamped and throttled), else `setTimeout`.
 *
 * @example
 * ```ts
 * onNextMacrotask(() => flushBatch());
 * ```
 */
export const onNextMacrotask: (fn: () => void) => void = makeOnNextMacrotask();

/**
 * Resolves after the current macrotask (see {@link onNextMacrotask}).
 *
 * @example
 * ```ts
 * do await nextMacrotask(); while (model._pending > 0);
 * ```
 */
export function nextMacrotask(): Promise<void> {
    return new Promise<void>((resolve) => onNextMacrotask(resolve));
}

function makeOnNextMacrotask(): (fn: () => void) => void {
    const g = globalThis as { setImmediate?: (fn: () => void) => unknown; MessageChannel?: typeof MessageChannel };
    if (typeof g.setImmediate === 'function') {
        // looked up per call, as a bare `setImmediate` would be (fake timers in tests replace it)
        return (fn) => void g.setImmediate!(fn);
    }
    if (typeof g.MessageChannel === 'function') {
        const queue: Array<() => void> = [];
        const channel = new g.MessageChannel();
        channel.port1.onmessage = () => {
            // one message per waiter, so each waiter's callbacks settle before the next wakes
            queue.shift()?.();
        };
        return (fn) => {
            queue.push(fn);
            channel.port2.postMessage(0);
        };
    }
    return (fn) => void setTimeout(fn, 0);
}

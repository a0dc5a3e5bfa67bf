import type { MessagePort } from 'worker_threads';
import { runWorkerWith } from '../WorkerRunnerCore';
import { serializeError } from '../protocol';
import type { WebWorkerFatal, WebWorkerStart } from './WebWorkerThread';

/** The global scope of a Web Worker, as far as the runner needs it. @internal */
interface WorkerScope {
    OpenHPS?: Record<string, unknown>;
    postMessage(message: unknown): void;
    addEventListener(type: string, listener: (event: any) => void): void;
    removeEventListener(type: string, listener: (event: any) => void): void;
    close(): void;
}

/**
 * Start the worker-side runner in a Web Worker (the Blob script of a `WebWorkerThread` calls it
 * after `importScripts`). It waits for the start message with the init data, gives the runner a
 * port over the worker's global scope, and a `require` for builder functions that knows the
 * loaded bundles: `require('@openhps/core')` is the `OpenHPS` global (with every add-on loaded
 * into it). An uncaught error or unhandled rejection ends the worker, as it does on Node.
 * @internal
 */
export function runWebWorker(scope: WorkerScope): void {
    const fatal = (error: unknown) => {
        const message: WebWorkerFatal = { __openhps: 'fatal', error: serializeError(error) };
        scope.postMessage(message);
        scope.close();
    };
    scope.addEventListener('error', (e: ErrorEvent) => {
        e.preventDefault();
        fatal(e.error ?? new Error(e.message));
    });
    scope.addEventListener('unhandledrejection', (e: PromiseRejectionEvent) => {
        e.preventDefault();
        fatal(e.reason);
    });
    const listeners: Array<(data: unknown) => void> = [];
    const onStart = (e: MessageEvent) => {
        const start = e.data as WebWorkerStart;
        if (!start || start.__openhps !== 'start') return;
        scope.removeEventListener('message', onStart);
        scope.addEventListener('message', (m: MessageEvent) => listeners.forEach((l) => l(m.data)));
        const port = {
            on(event: string, listener: (data: unknown) => void) {
                if (event === 'message') listeners.push(listener);
                return port;
            },
            postMessage(message: unknown) {
                scope.postMessage(message);
            },
        };
        runWorkerWith(port as unknown as MessagePort, start.init, { require: webRequire(scope), dirname: '' });
    };
    scope.addEventListener('message', onStart);
}

/** `require` in a Web Worker: the OpenHPS global for `@openhps/core`, nothing else. */
function webRequire(scope: WorkerScope): (id: string) => unknown {
    return (id: string) => {
        if (id === '@openhps/core' && scope.OpenHPS) return scope.OpenHPS;
        throw new Error(
            `require("${id}") is not available in a Web Worker: only "@openhps/core" (the OpenHPS global, with the add-ons loaded into it) is; ` +
                'load other scripts into the workers with the WorkerNode option `scripts` and use their globals',
        );
    };
}

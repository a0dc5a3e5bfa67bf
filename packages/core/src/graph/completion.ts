import type { EventEmitter } from '../utils/EventEmitter';
import type { CompletedEvent } from './options';
import { DestroyedError } from '../utils/errors';

const noop = () => undefined;

/**
 * A promise that resolves when `emitter` (a node or a model) sees the `completed` event of every
 * frame uid in `frameUIDs` (a sink handled it), and rejects with a DestroyedError when the
 * emitter is destroyed first. The listeners are removed either way.
 */
export function whenCompleted(emitter: EventEmitter, frameUIDs: string[], what = 'node'): Promise<void> {
    const waiting = new Set(frameUIDs);
    if (waiting.size === 0) return Promise.resolve();
    return new Promise<void>((resolve, reject) => {
        const onCompleted = (event: CompletedEvent) => {
            if (!waiting.delete(event?.frameUID)) return;
            if (waiting.size > 0) return;
            cleanup();
            resolve();
        };
        const onDestroy = () => {
            cleanup();
            reject(new DestroyedError(`The ${what} was destroyed before frame ${Array.from(waiting).join(', ')} completed`));
        };
        const cleanup = () => {
            emitter.off('completed', onCompleted);
            emitter.off('destroy', onDestroy);
        };
        emitter.on('completed', onCompleted);
        emitter.on('destroy', onDestroy);
    });
}

/**
 * What `model.push()` returns: the push's own promise (it resolves when the model's inlet has
 * handled the frame), plus `completed()`, a promise that resolves when a sink has handled the
 * frame (its `completed` event reached the model). `completed()` rejects when the push fails.
 *
 * @example
 * ```ts
 * await model.push(frame).completed(); // the frame reached a sink
 * ```
 */
export class PushPromise<T = void> extends Promise<T> {
    // then/catch/finally return plain promises
    static get [Symbol.species](): PromiseConstructor {
        return Promise;
    }

    private _completion?: Promise<void>;
    private _wait?: () => Promise<void>;

    /** @internal wrap a push: `wait` starts listening for the completion (called once, lazily). */
    public static _of(push: Promise<void>, wait: () => Promise<void>): PushPromise<void> {
        const p = new PushPromise<void>((resolve, reject) => push.then(resolve, reject));
        p.catch(noop); // a push that nobody awaits must not become an unhandled rejection
        p._wait = wait;
        return p;
    }

    /**
     * Resolves when a sink has handled the pushed frame(s); rejects when the push fails or the
     * model is destroyed first. Call it right after `push()`. A listener, if given, is called then.
     */
    public completed(listener?: () => void): Promise<void> {
        if (!this._completion) {
            const done = this._wait ? this._wait() : Promise.resolve();
            this._completion = Promise.race([done, this.then(() => new Promise<void>(noop))]);
            this._completion.catch(noop);
        }
        if (listener) this._completion.then(listener, noop);
        return this._completion;
    }
}

import type { WorkerHandle } from './WorkerHandle';
import type { WorkerPool } from './WorkerPool';
import { WorkerError } from './WorkerError';
import { remoteError } from './workerErrors';
import { FromWorker, decode, encode } from './protocol';

/**
 * The calls of `WorkerNode.invokeMethod` (Node.js): each goes to the least busy ready worker of
 * the pool and settles with its `ret` message, or rejects when that worker crashes or the pool
 * stops. Not part of the Web Worker add-on.
 * @internal
 */
export class WorkerInvocations {
    private waiting = new Map<number, { h: WorkerHandle; resolve: (v: unknown) => void; reject: (e: unknown) => void }>();
    private nextId = 1;

    /**
     * @param pool the pool whose workers run the calls
     * @param owner the WorkerNode (names errors)
     */
    constructor(
        private pool: WorkerPool,
        private owner: { readonly name: string; readonly uid: string },
    ) {}

    /** Call a function of `options.methods` in the least busy ready worker; resolves with its result. */
    public invoke(method: string, args: unknown[]): Promise<unknown> {
        let h: WorkerHandle | undefined;
        for (const c of this.pool.handles) if (c.state === 'ready' && (!h || c.load < h.load)) h = c;
        if (!h) return Promise.reject(new WorkerError(`No worker of "${this.owner.name}" is running`, this.owner.uid));
        const id = this.nextId++;
        const target = h;
        return new Promise((resolve, reject) => {
            this.waiting.set(id, { h: target, resolve, reject });
            target.post({ t: 'invoke', id, method, args: args.map(encode) });
        });
    }

    /** A worker answered a call. */
    public onReturn(h: WorkerHandle, m: Extract<FromWorker, { t: 'ret' }>): void {
        const call = this.waiting.get(m.id);
        if (!call) return;
        this.waiting.delete(m.id);
        if (m.ok) call.resolve(m.value === undefined ? undefined : decode(m.value));
        else call.reject(remoteError({ owner: this.owner, handle: h }, m.error ?? { name: 'Error', message: 'the method failed' }));
    }

    /** Reject the calls a worker held (it crashed), or every call (the pool stops). */
    public fail(h: WorkerHandle | undefined, why: string): void {
        for (const [id, call] of this.waiting) {
            if (h && call.h !== h) continue;
            this.waiting.delete(id);
            call.reject(new WorkerError(`Worker ${call.h.index} of "${this.owner.name}" ${why} before a method returned`, this.owner.uid));
        }
    }
}

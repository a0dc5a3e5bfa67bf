import { BackpressureError } from '../utils/errors';
import type { OverflowPolicy } from '../graph/options';
import { overflow } from '../graph/overflow';
import { DataSerializer } from '../serialization/DataSerializer';
import { WorkerError } from './WorkerError';
import { JobQueue } from './JobQueue';
import type { WorkerHandle, WorkerJob } from './WorkerHandle';

/** The frame uid of a job that pushes one frame. @internal */
export function frameUID(job: WorkerJob): string | undefined {
    return job.frames && !Array.isArray(job.frames) ? job.frames.uid : undefined;
}

/** The sizes and policy a dispatcher works with. @internal */
export interface DispatchSettings {
    poolSize: number;
    concurrency: number;
    queueSize: number;
    overflow: OverflowPolicy;
}

/**
 * Which worker of a pool gets a push or pull: the least busy ready worker (round robin among
 * equals); at most `concurrency` jobs held by a worker, then a bounded queue per worker with the
 * overflow policy of nodes (`queue` holds jobs in one waiting line until a worker has room). A
 * worker with room takes what waits for it, then the waiting line, then the oldest job of the
 * longest other queue, so that no worker idles while another has a backlog.
 * @internal
 */
export class WorkerDispatcher {
    /** Jobs waiting for room because every queue is full (`queue` policy). */
    private waiting = new JobQueue<WorkerJob>();
    private rr = 0;
    /** Set when the pool stops: new jobs are let go. */
    public stopping = false;

    /**
     * @param owner the WorkerNode (names errors, emits `drop`)
     * @param settings sizes and policy
     * @param handles the pool's worker slots
     */
    constructor(
        private owner: { readonly name: string; readonly uid: string; emit(event: string, ...args: unknown[]): boolean },
        private settings: DispatchSettings,
        private handles: () => WorkerHandle[],
    ) {}

    /** Take the jobs of the waiting line (the pool stops). */
    public drain(): WorkerJob[] {
        return this.waiting.drain();
    }

    private pick(): WorkerHandle | undefined {
        const n = this.handles().length;
        let best: WorkerHandle | undefined;
        for (const readyOnly of [true, false]) {
            for (let k = 0; k < n; k++) {
                const h = this.handles()[(this.rr + k) % n];
                if (readyOnly ? h.state !== 'ready' : !h.alive) continue;
                if (!best || h.load < best.load) best = h;
            }
            if (best) break;
        }
        if (best) this.rr = (best.index + 1) % n;
        return best;
    }

    /** Give a job to a worker, or queue it; a retried job goes first in its worker's queue. */
    public dispatch(job: WorkerJob, retry = false): void {
        if (this.stopping) {
            job.resolve();
            return;
        }
        if (!retry && this.waiting.length > 0) {
            this.overflow(job, undefined);
            return;
        }
        const h = this.pick();
        if (!h) {
            job.reject(new WorkerError(`No worker of "${this.owner.name}" is running`, this.owner.uid, frameUID(job)));
            return;
        }
        if (h.state === 'ready' && h.inFlight.size < this.settings.concurrency) this.send(h, job);
        else if (retry) h.queue.unshift(job);
        else if (h.queue.length < this.settings.queueSize) h.queue.push(job);
        else this.overflow(job, h);
    }

    /**
     * A job found the least busy worker's queue full (or jobs already wait for room): the pool's
     * overflow policy decides. `queue` (old name `block`) holds it in the pool's waiting line
     * until a worker has room; the other policies work on that worker's queue.
     */
    private overflow(job: WorkerJob, h: WorkerHandle | undefined): void {
        const policy = this.settings.overflow;
        const outcome = overflow(policy === 'queue' || !h ? this.waiting : h.queue, job, policy);
        if (outcome.dropped) {
            if (outcome.dropped.frames) this.owner.emit('drop', outcome.dropped.frames);
            outcome.dropped.resolve();
        } else if (!outcome.queued) {
            job.reject(
                new BackpressureError(
                    `WorkerNode "${this.owner.name}" is full (${this.settings.poolSize} workers, ${this.settings.concurrency} held and ${this.settings.queueSize} queued each)`,
                ),
            );
        }
    }

    private send(h: WorkerHandle, job: WorkerJob): void {
        if (job.kind === 'pull') {
            h.inFlight.set(job.id, job);
            h.post({ t: 'pull', id: job.id, options: job.options });
            return;
        }
        if (job.payload === undefined) {
            try {
                job.payload = DataSerializer.serialize(job.frames);
            } catch (e) {
                job.reject(e);
                return;
            }
        }
        h.inFlight.set(job.id, job);
        h.post({ t: 'push', id: job.id, frames: job.payload, options: job.options });
    }

    /**
     * Send what waits for a worker that has room: its own queue first, then the jobs blocked for
     * room, then (so that no worker idles while another has a backlog) the oldest job of the
     * longest other queue.
     */
    public pump(h: WorkerHandle): void {
        if (h.state !== 'ready') return;
        const { concurrency, queueSize } = this.settings;
        while (h.inFlight.size < concurrency && h.queue.length > 0) this.send(h, h.queue.shift()!);
        while (this.waiting.length > 0 && (h.inFlight.size < concurrency || h.queue.length < queueSize)) {
            const job = this.waiting.shift()!;
            if (h.inFlight.size < concurrency) this.send(h, job);
            else h.queue.push(job);
        }
        while (h.inFlight.size < concurrency) {
            let victim: WorkerHandle | undefined;
            for (const other of this.handles()) if (other !== h && other.queue.length > (victim?.queue.length ?? 0)) victim = other;
            if (!victim) break;
            this.send(h, victim.queue.shift()!);
        }
    }
}

import type { Model } from '../model/Model';
import { DataFrame } from '../data/DataFrame';
import { DataSerializer } from '../serialization/DataSerializer';
import { Service } from '../services/Service';
import { DataService } from '../services/DataService';
import { DataServiceDriver } from '../services/DataServiceDriver';
import { DataObjectService } from '../services/DataObjectService';
import { DataFrameService } from '../services/DataFrameService';
import { NodeDataService } from '../services/NodeDataService';
import { TrajectoryService } from '../services/TrajectoryService';
import { TimeService } from '../services/TimeService';
import { VirtualTimeService } from '../services/VirtualTimeService';
import { BackpressureError } from '../utils/errors';
import { ServiceCallForbiddenError, ServiceExposure } from '../services/ServiceCall';
import { WorkerError } from './WorkerError';
import { JobQueue } from './JobQueue';
import { WorkerHandle, WorkerHandleHost, WorkerJob } from './WorkerHandle';
import type { OverflowPolicy } from '../graph/options';
import { overflow } from '../graph/overflow';
import {
    FromWorker,
    SerializedError,
    ThreadLike,
    ServiceDescriptor,
    WireOptions,
    WorkerInit,
    decode,
    encode,
    serializeError,
} from './protocol';

/** What the pool needs from its WorkerNode. @internal */
export interface WorkerPoolOwner {
    readonly uid: string;
    readonly name: string;
    readonly model?: Model<any, any>;
    emit(event: string, ...args: unknown[]): boolean;
    emitUpstream(event: string, payload: unknown): void;
    /** Push frames that came out of a worker on to the WorkerNode's outlets. */
    _output(frames: DataFrame | DataFrame[]): void;
    /** A pull reached a worker's inlet: pull the nodes before the WorkerNode. */
    _pullInlets(): void;
    /** Whether the WorkerNode has outlets (else workers do not send frames back). */
    readonly _hasOutlets: boolean;
}

/** Settings of a pool. @internal */
export interface WorkerPoolSettings {
    poolSize: number;
    concurrency: number;
    queueSize: number;
    overflow: OverflowPolicy;
    maxRetries: number;
    maxRestarts: number;
    proxyServices: boolean;
    startupTimeout: number;
    /** Everything of the workers' init data that does not depend on the model. */
    init: Pick<WorkerInit, 'runner' | 'ts' | 'kind' | 'source' | 'filename' | 'args' | 'batchTime'>;
    /** Start a worker with its init data: a Node.js worker thread, or a Web Worker in browsers. */
    createThread: (init: WorkerInit) => ThreadLike;
}

const CORE_DATA_SERVICES: Array<[string, Function]> = [
    ['TrajectoryService', TrajectoryService],
    ['NodeDataService', NodeDataService],
    ['DataFrameService', DataFrameService],
    ['DataObjectService', DataObjectService],
    ['DataService', DataService],
];

/**
 * The worker threads of a {@link WorkerNode} and the dispatching of pushes and pulls to them:
 * least busy worker first; at most `concurrency` jobs held by a worker, then a bounded queue per
 * worker with an overflow policy. It answers the workers' service calls and timers on the main
 * thread, turns their errors into WorkerErrors, and replaces workers that crash.
 * @internal
 */
export class WorkerPool implements WorkerHandleHost {
    /** The worker slots. */
    public handles: WorkerHandle[] = [];
    /** Jobs waiting for room because every queue is full (`queue` policy). */
    private waiting = new JobQueue<WorkerJob>();
    private nextJob = 1;
    private rr = 0;
    private exposures = new WeakMap<Service, ServiceExposure>();
    private started = false;
    private stopping = false;
    /** Number of workers started again after a crash. */
    public restarts = 0;

    /**
     * @param owner the WorkerNode
     * @param settings sizes, policies and what to start
     */
    constructor(
        private owner: WorkerPoolOwner,
        private settings: WorkerPoolSettings,
    ) {}

    private get model(): Model<any, any> {
        return this.owner.model!;
    }

    /** Whether the workers' graphs have sources (pulls are then sent to the workers). */
    public get hasSources(): boolean {
        return this.handles.some((h) => h.info.hasSources);
    }

    /** Start every worker; resolves when all are ready, rejects (after stopping them) if one fails. */
    public async start(): Promise<void> {
        this.handles = Array.from({ length: this.settings.poolSize }, (_, i) => new WorkerHandle(this, i));
        const results = await Promise.allSettled(this.handles.map((h) => this.spawn(h)));
        const failed = results.find((r) => r.status === 'rejected') as PromiseRejectedResult | undefined;
        if (failed) {
            await this.stop();
            throw failed.reason;
        }
        this.started = true;
    }

    private spawn(h: WorkerHandle): Promise<void> {
        return h.start(this.settings.createThread, this.initData(h.index), this.settings.startupTimeout).catch((e) => {
            throw this.startError(h, e);
        });
    }

    private startError(h: WorkerHandle, e: unknown): WorkerError {
        if (e instanceof WorkerError) return e;
        const cause = e instanceof Error ? e : new Error(String(e));
        const err = new WorkerError(
            `Worker ${h.index} of "${this.owner.name}" failed to start: ${cause.message}`,
            this.owner.uid,
            undefined,
            cause,
        );
        err.workerIndex = h.index;
        err.threadId = h.threadId;
        err.remoteName = cause.name;
        err.remoteStack = cause.stack;
        err.stack = `${err.name}: ${err.message}\n${indent(cause.stack ?? '')}`;
        return err;
    }

    /** The data every worker starts with. */
    private initData(index: number): WorkerInit {
        const model = this.model;
        const time = model.timeService;
        return {
            ...this.settings.init,
            services: this.describeServices(),
            proxyServices: this.settings.proxyServices,
            time: { unit: time.unit.name, virtual: time instanceof VirtualTimeService, now: time.now() },
            referenceSpace: DataSerializer.serialize(model.referenceSpace),
            forwardOutputs: this.owner._hasOutlets,
            name: this.owner.name,
            index,
        };
    }

    private describeServices(): ServiceDescriptor[] {
        const out: ServiceDescriptor[] = [];
        for (const s of this.model.services) {
            if (s instanceof TimeService || s instanceof DataServiceDriver) continue;
            if (s instanceof DataService) {
                const base = CORE_DATA_SERVICES.find(([, c]) => s instanceof (c as any))![0];
                const dataType = s.dataType ? (DataSerializer.typeName(s.dataType) ?? s.dataType.name) : undefined;
                out.push({ uid: s.uid, name: s.name, kind: 'data', base, dataType });
            } else {
                out.push({ uid: s.uid, name: s.name, kind: 'service', methods: Array.from(this.exposure(s).methods) });
            }
        }
        return out;
    }

    // ---------------------------------------------------------------- dispatch

    /** Hand frames to the least busy worker; resolves when that worker's graph accepted them. */
    public push(frames: DataFrame | DataFrame[], options?: WireOptions): Promise<void> {
        return new Promise<void>((resolve, reject) => {
            this.dispatch({ id: this.nextJob++, kind: 'push', frames, options, attempts: 0, resolve, reject });
        });
    }

    /** Pull the sources of the least busy worker's graph. */
    public pull(options?: WireOptions): Promise<void> {
        return new Promise<void>((resolve, reject) => {
            this.dispatch({ id: this.nextJob++, kind: 'pull', options, attempts: 0, resolve, reject });
        });
    }

    private pick(): WorkerHandle | undefined {
        const n = this.handles.length;
        let best: WorkerHandle | undefined;
        for (const readyOnly of [true, false]) {
            for (let k = 0; k < n; k++) {
                const h = this.handles[(this.rr + k) % n];
                if (readyOnly ? h.state !== 'ready' : !h.alive) continue;
                if (!best || h.load < best.load) best = h;
            }
            if (best) break;
        }
        if (best) this.rr = (best.index + 1) % n;
        return best;
    }

    private dispatch(job: WorkerJob, retry = false): void {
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
    private pump(h: WorkerHandle): void {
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
            for (const other of this.handles) if (other !== h && other.queue.length > (victim?.queue.length ?? 0)) victim = other;
            if (!victim) break;
            this.send(h, victim.queue.shift()!);
        }
    }

    // ---------------------------------------------------------------- messages from workers

    /** The main thread's time (sent with every batch to a worker). @internal */
    public now(): number {
        return this.model.timeService.now();
    }

    /** A worker became busy or idle: it counts as pending work of the model (so a virtual clock waits). @internal */
    public onBusy(_h: WorkerHandle, busy: boolean): void {
        const model = this.owner.model;
        if (model) model._pending += busy ? 1 : -1;
    }

    /** Handle a batch of messages from a worker. @internal */
    public onMessages(h: WorkerHandle, messages: FromWorker[]): void {
        for (let i = 0; i < messages.length; i++) {
            const m = messages[i];
            switch (m.t) {
                case 'ack':
                    this.onAck(h, m.id, m.error);
                    break;
                case 'out':
                    this.onOut(h, m.frames);
                    break;
                case 'idle':
                    h.idle(m.s);
                    break;
                case 'event':
                    if (m.payload.k === 4) this.owner.emitUpstream(m.name, this.remoteError(h, m.payload.v));
                    else this.owner.emitUpstream(m.name, decode(m.payload));
                    break;
                case 'pull':
                    this.owner._pullInlets();
                    break;
                case 'call':
                    this.onCall(h, m.id, m.service, m.method, m.args.map(decode));
                    break;
                case 'sub':
                    this.onSubscribe(h, m.service, m.event);
                    break;
                case 'timer':
                    this.onTimer(h, m.id, m.delay);
                    break;
                case 'clear': {
                    const handle = h.timers.get(m.id);
                    if (handle !== undefined) this.model.timeService.clearTimeout(handle);
                    h.timers.delete(m.id);
                    break;
                }
                case 'log':
                    this.model.logger(m.level, `[${this.owner.name}#${h.index}] ${m.message}`);
                    break;
                case 'ready':
                    h.info = m.info;
                    h.failures = 0;
                    h.resolveReady();
                    break;
                case 'init-error':
                    h.rejectReady(this.remoteError(h, m.error, undefined, 'failed to start: '));
                    h.thread?.terminate().catch(() => undefined);
                    break;
                case 'destroyed':
                    h.onDestroyed();
                    break;
            }
        }
    }

    private onAck(h: WorkerHandle, id: number, error?: SerializedError): void {
        const job = h.inFlight.get(id);
        if (!job) return;
        h.inFlight.delete(id);
        if (error) {
            job.reject(this.remoteError(h, error, frameUID(job)));
        } else {
            if (job.frames) {
                if (h.accepted.size >= 10000) h.accepted.delete(h.accepted.values().next().value as string);
                if (Array.isArray(job.frames)) for (const f of job.frames) h.accepted.add(f.uid);
                else h.accepted.add(job.frames.uid);
            }
            job.resolve();
        }
        this.pump(h);
    }

    private onOut(h: WorkerHandle, document: unknown): void {
        let frames: DataFrame | DataFrame[];
        try {
            frames = DataSerializer.deserialize(document);
        } catch (e) {
            this.owner.emitUpstream('error', this.remoteError(h, serializeError(e), undefined, 'sent a frame that cannot be read: '));
            return;
        }
        if (Array.isArray(frames)) for (const f of frames) h.accepted.delete(f.uid);
        else h.accepted.delete(frames.uid);
        this.owner._output(frames);
    }

    private findService(uid: string): Service | undefined {
        return this.model.services.find((s) => s.uid === uid);
    }

    /** How workers see a main-thread service: every DataService method, and every public method of other services. */
    private exposure(service: Service): ServiceExposure {
        let e = this.exposures.get(service);
        if (!e) this.exposures.set(service, (e = new ServiceExposure(service, { allowWrites: true, caller: 'by a worker' })));
        return e;
    }

    private onCall(h: WorkerHandle, id: number, uid: string, method: string, args: unknown[]): void {
        const generation = h.generation;
        const answer = (ok: boolean, value?: unknown, error?: unknown) => {
            if (h.generation !== generation) return; // the thread that asked is gone
            if (ok) h.post({ t: 'res', id, ok, value: value === undefined ? undefined : encode(value) });
            else h.post({ t: 'res', id, ok, error: serializeError(error) });
        };
        const service = this.findService(uid);
        if (!service) return answer(false, undefined, new ServiceCallForbiddenError(`No service ${uid} on the main thread`));
        this.exposure(service)
            .call(method, args)
            .then(
                // an inserted object is not sent back: the worker has it
                (value) => answer(true, service instanceof DataService && method === 'insert' ? undefined : value),
                (e) => answer(false, undefined, e),
            );
    }

    private onSubscribe(h: WorkerHandle, uid: string, event: string): void {
        const service = this.findService(uid);
        if (!service) return;
        const generation = h.generation;
        const listener = (...args: unknown[]) => {
            if (h.generation === generation) h.post({ t: 'evt', service: uid, event, args: args.map(encode) });
        };
        service.on(event, listener);
        h.subscriptions.push(() => service.off(event, listener));
    }

    private onTimer(h: WorkerHandle, id: number, delay: number): void {
        const generation = h.generation;
        const handle = this.model.timeService.setTimeout(() => {
            h.timers.delete(id);
            if (h.generation === generation) h.post({ t: 'fire', id });
        }, delay);
        h.timers.set(id, handle);
    }

    /** A WorkerError for an error that happened in a worker. */
    private remoteError(h: WorkerHandle, e: SerializedError, frame?: string, prefix = ''): WorkerError {
        const err = new WorkerError(`Worker ${h.index} of "${this.owner.name}" ${prefix}${e.message}`, this.owner.uid, e.frameUID ?? frame);
        err.workerIndex = h.index;
        err.threadId = h.threadId;
        err.remoteName = e.name;
        err.remoteStack = e.stack;
        err.remoteNodeUID = e.nodeUID;
        err.stack = `${err.name}: ${err.message}\n    in worker ${h.index} (thread ${h.threadId}):\n${indent(e.stack ?? `${e.name}: ${e.message}`)}`;
        return err;
    }

    // ---------------------------------------------------------------- faults

    /** Release what a thread held on the main thread (timers, subscriptions, idleness). */
    private release(h: WorkerHandle): void {
        for (const handle of h.timers.values()) this.model.timeService.clearTimeout(handle);
        h.timers.clear();
        for (const off of h.subscriptions) off();
        h.subscriptions = [];
        h.clearBusy();
    }

    /** A worker thread exited: report a crash, re-dispatch what it held and start a new one. @internal */
    public onExit(h: WorkerHandle, code: number): void {
        this.release(h);
        if (this.stopping || h.state === 'stopped') return;
        const cause = h.lastError;
        if (h.starting) {
            h.rejectReady(cause ?? new Error(`exited with code ${code} before it was ready`));
            return;
        }
        if (!this.started || h.state !== 'ready') return;
        // a ready worker crashed: report it, give its frames to the others, start a new one
        const err = cause
            ? this.remoteError(h, serializeError(cause), undefined, 'crashed: ')
            : new WorkerError(`Worker ${h.index} of "${this.owner.name}" exited with code ${code}`, this.owner.uid);
        err.workerIndex = h.index;
        err.threadId = h.threadId;
        err.exitCode = code;
        err.frameUIDs = Array.from(h.accepted);
        h.accepted.clear();
        h.state = 'restarting';
        this.restarts++;
        const held = Array.from(h.inFlight.values());
        h.inFlight.clear();
        this.owner.emitUpstream('error', err);
        for (const job of held.reverse()) this.retry(job, h);
        this.restart(h);
    }

    private retry(job: WorkerJob, h: WorkerHandle): void {
        job.attempts++;
        if (job.attempts > this.settings.maxRetries) {
            const uid = frameUID(job);
            job.reject(
                new WorkerError(
                    `Worker ${h.index} of "${this.owner.name}" crashed while holding ${uid ? `frame ${uid}` : 'a pull'} ` +
                        `(given to a worker ${job.attempts} time${job.attempts > 1 ? 's' : ''})`,
                    this.owner.uid,
                    uid,
                ),
            );
            return;
        }
        this.dispatch(job, true);
    }

    private restart(h: WorkerHandle): void {
        if (this.stopping) return;
        this.spawn(h).then(
            () => this.pump(h),
            (e) => {
                if (this.stopping || h.state === 'stopped') return;
                this.owner.emitUpstream('error', e);
                h.failures++;
                if (h.failures <= this.settings.maxRestarts) {
                    h.state = 'restarting';
                    this.restart(h);
                    return;
                }
                h.state = 'dead';
                const jobs = h.queue.drain();
                for (const job of jobs) this.dispatch(job, true);
            },
        );
    }

    /** Stop every worker; jobs that still wait are let go (like a destroyed node's queue). */
    public async stop(): Promise<void> {
        this.stopping = true;
        const jobs = this.waiting.drain();
        for (const h of this.handles) {
            for (const job of h.queue.drain()) jobs.push(job);
            for (const job of h.inFlight.values()) jobs.push(job);
        }
        for (const h of this.handles) h.inFlight.clear();
        await Promise.all(
            this.handles.map(async (h) => {
                await h.stop(2000);
                this.release(h);
            }),
        );
        for (const job of jobs) job.resolve();
    }
}

function frameUID(job: WorkerJob): string | undefined {
    return job.frames && !Array.isArray(job.frames) ? job.frames.uid : undefined;
}

function indent(text: string): string {
    return text
        .split('\n')
        .map((l) => `    ${l.trimStart()}`)
        .join('\n');
}

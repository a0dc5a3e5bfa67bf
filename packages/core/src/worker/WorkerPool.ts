import type { Model } from '../model/Model';
import { DataFrame } from '../data/DataFrame';
import { DataSerializer } from '../serialization/DataSerializer';
import { VirtualTimeService } from '../services/VirtualTimeService';
import type { OverflowPolicy } from '../graph/options';
import { WorkerError } from './WorkerError';
import { WorkerHandle, WorkerHandleHost, WorkerJob } from './WorkerHandle';
import { WorkerServiceHost } from './WorkerServiceHost';
import { WorkerDispatcher, frameUID } from './WorkerDispatcher';
import { remoteError, startError } from './workerErrors';
import { FromWorker, SerializedError, ThreadLike, WireOptions, WorkerInit, decode, serializeError } from './protocol';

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
    init: Pick<WorkerInit, 'runner' | 'ts' | 'kind' | 'source' | 'filename' | 'args' | 'batchTime' | 'methods'>;
    /** Start a worker with its init data: a Node.js worker thread, or a Web Worker in browsers. */
    createThread: (init: WorkerInit) => ThreadLike;
}

/**
 * The worker threads of a {@link WorkerNode}: it starts them, hands pushes and pulls to them
 * (through its {@link WorkerDispatcher}), handles their messages (services and timers through its
 * {@link WorkerServiceHost}, errors as WorkerErrors from ./workerErrors), and replaces workers
 * that crash.
 * @internal
 */
export class WorkerPool implements WorkerHandleHost {
    /** The worker slots. */
    public handles: WorkerHandle[] = [];
    private nextJob = 1;
    /** Which worker gets each job. */
    private dispatcher: WorkerDispatcher;
    /** The workers' services and timers on the main thread. */
    private services = new WorkerServiceHost(() => this.model);
    /** Answers `ret` messages and hears of crashes and the stop: the Node.js WorkerNode's invokeMethod (WorkerInvocations). */
    public invocations?: {
        onReturn(h: WorkerHandle, m: Extract<FromWorker, { t: 'ret' }>): void;
        fail(h: WorkerHandle | undefined, why: string): void;
    };
    /** Per busy worker: ends the model activity that the pool tracks for it. */
    private busyWork = new Map<WorkerHandle, () => void>();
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
    ) {
        this.dispatcher = new WorkerDispatcher(owner, settings, () => this.handles);
    }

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
            throw startError({ owner: this.owner, handle: h }, e);
        });
    }

    /** The data every worker starts with. */
    private initData(index: number): WorkerInit {
        const model = this.model;
        const time = model.timeService;
        return {
            ...this.settings.init,
            services: this.services.describe(),
            proxyServices: this.settings.proxyServices,
            time: { unit: time.unit.name, virtual: time instanceof VirtualTimeService, now: time.now() },
            referenceSpace: DataSerializer.serialize(model.referenceSpace),
            forwardOutputs: this.owner._hasOutlets,
            name: this.owner.name,
            index,
        };
    }

    // ---------------------------------------------------------------- dispatch

    /** Hand frames to the least busy worker; resolves when that worker's graph accepted them. */
    public push(frames: DataFrame | DataFrame[], options?: WireOptions): Promise<void> {
        return new Promise<void>((resolve, reject) => {
            this.dispatcher.dispatch({ id: this.nextJob++, kind: 'push', frames, options, attempts: 0, resolve, reject });
        });
    }

    /** Pull the sources of the least busy worker's graph. */
    public pull(options?: WireOptions): Promise<void> {
        return new Promise<void>((resolve, reject) => {
            this.dispatcher.dispatch({ id: this.nextJob++, kind: 'pull', options, attempts: 0, resolve, reject });
        });
    }

    // ---------------------------------------------------------------- messages from workers

    /** The main thread's time (sent with every batch to a worker). @internal */
    public now(): number {
        return this.model.timeService.now();
    }

    /** A worker became busy or idle: it counts as pending work of the model (so a virtual clock waits). @internal */
    public onBusy(h: WorkerHandle, busy: boolean): void {
        if (!busy) {
            this.busyWork.get(h)?.();
            this.busyWork.delete(h);
            return;
        }
        const model = this.owner.model;
        if (model && !this.busyWork.has(h)) this.busyWork.set(h, model.hold());
    }

    /** Handle a batch of messages from a worker. @internal */
    public onMessages(h: WorkerHandle, messages: FromWorker[]): void {
        for (let i = 0; i < messages.length; i++) {
            const m = messages[i];
            switch (m.t) {
                case 'ack':
                    this.onAck(h, m.id, m.error);
                    break;
                case 'ret':
                    this.invocations?.onReturn(h, m);
                    break;
                case 'out':
                    this.onOut(h, m.frames);
                    break;
                case 'idle':
                    h.idle(m.s);
                    break;
                case 'event':
                    if (m.payload.k === 4) this.owner.emitUpstream(m.name, remoteError({ owner: this.owner, handle: h }, m.payload.v));
                    else this.owner.emitUpstream(m.name, decode(m.payload));
                    break;
                case 'pull':
                    this.owner._pullInlets();
                    break;
                case 'call':
                    this.services.call(h, m.id, m.service, m.method, m.args.map(decode));
                    break;
                case 'sub':
                    this.services.subscribe(h, m.service, m.event);
                    break;
                case 'timer':
                    this.services.setTimer(h, m.id, m.delay);
                    break;
                case 'clear':
                    this.services.clearTimer(h, m.id);
                    break;
                case 'log':
                    this.model.logger(m.level, `[${this.owner.name}#${h.index}] ${m.message}`);
                    break;
                case 'ready':
                    h.info = m.info;
                    h.failures = 0;
                    h.resolveReady();
                    break;
                case 'init-error':
                    h.rejectReady(remoteError({ owner: this.owner, handle: h }, m.error, undefined, 'failed to start: '));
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
            job.reject(remoteError({ owner: this.owner, handle: h }, error, frameUID(job)));
        } else {
            if (job.frames) {
                if (h.accepted.size >= 10000) h.accepted.delete(h.accepted.values().next().value as string);
                if (Array.isArray(job.frames)) for (const f of job.frames) h.accepted.add(f.uid);
                else h.accepted.add(job.frames.uid);
            }
            job.resolve();
        }
        this.dispatcher.pump(h);
    }

    private onOut(h: WorkerHandle, document: unknown): void {
        let frames: DataFrame | DataFrame[];
        try {
            frames = DataSerializer.deserialize(document);
        } catch (e) {
            this.owner.emitUpstream(
                'error',
                remoteError({ owner: this.owner, handle: h }, serializeError(e), undefined, 'sent a frame that cannot be read: '),
            );
            return;
        }
        if (Array.isArray(frames)) for (const f of frames) h.accepted.delete(f.uid);
        else h.accepted.delete(frames.uid);
        this.owner._output(frames);
    }

    // ---------------------------------------------------------------- faults

    /** Release what a thread held on the main thread (timers, subscriptions, idleness). */
    private release(h: WorkerHandle): void {
        this.services.release(h);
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
            ? remoteError({ owner: this.owner, handle: h }, serializeError(cause), undefined, 'crashed: ')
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
        this.invocations?.fail(h, 'crashed');
        for (const job of held.reverse()) this.retry(job, h);
        this.restart(h);
    }

    private retry(job: WorkerJob, h: WorkerHandle): void {
        job.attempts++;
        if (job.attempts > this.settings.maxRetries) {
            const uid = frameUID(job);
            const held = uid ? `frame ${uid}` : job.frames ? `${(job.frames as DataFrame[]).length} frames` : 'a pull';
            job.reject(
                new WorkerError(
                    `Worker ${h.index} of "${this.owner.name}" crashed while holding ${held} ` +
                        `(given to a worker ${job.attempts} time${job.attempts > 1 ? 's' : ''})`,
                    this.owner.uid,
                    uid,
                ),
            );
            return;
        }
        this.dispatcher.dispatch(job, true);
    }

    private restart(h: WorkerHandle): void {
        if (this.stopping) return;
        this.spawn(h).then(
            () => this.dispatcher.pump(h),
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
                for (const job of jobs) this.dispatcher.dispatch(job, true);
            },
        );
    }

    /** Stop every worker; jobs that still wait are let go (like a destroyed node's queue). */
    public async stop(): Promise<void> {
        this.stopping = true;
        this.dispatcher.stopping = true;
        const jobs = this.dispatcher.drain();
        for (const h of this.handles) {
            for (const job of h.queue.drain()) jobs.push(job);
            for (const job of h.inFlight.values()) jobs.push(job);
        }
        for (const h of this.handles) h.inFlight.clear();
        await Promise.all(
            this.handles.map(async (h) => {
                await h.stop(2000);
                h.state = 'stopped'; // also if a restarted thread reported ready meanwhile
                this.release(h);
            }),
        );
        this.invocations?.fail(undefined, 'was stopped');
        for (const job of jobs) job.resolve();
    }
}

/**
 * The worker side of a {@link WorkerNode}, for any environment: it builds the worker's model
 * (from the builder function or the graph file), gives it proxies of the main thread's services
 * and clock, and answers the main thread's messages. `WorkerRunner` starts it in Node.js worker
 * threads, `web/runWebWorker` in Web Workers; each gives it a port and its `require`.
 * @internal
 * @module
 */
import type { MessagePort } from 'worker_threads';
import { ModelBuilder } from '../model/ModelBuilder';
import { GraphBuilder } from '../model/GraphBuilder';
import { Model } from '../model/Model';
import { SourceNode } from '../nodes/SourceNode';
import { DataSerializer } from '../serialization/DataSerializer';
import { Service } from '../services/Service';
import { DataService } from '../services/DataService';
import { DataObjectService } from '../services/DataObjectService';
import { DataFrameService } from '../services/DataFrameService';
import { NodeDataService } from '../services/NodeDataService';
import { TrajectoryService } from '../services/TrajectoryService';
import { KeyValueDataService } from '../services/KeyValueDataService';
import { TimeService } from '../services/TimeService';
import { Unit, TimeUnit } from '../units';
import { EventEmitter } from '../utils/EventEmitter';
import { onNextMacrotask } from '../utils/macrotask';
import { InvalidFrameError, InvalidValueError } from '../utils/errors';
import { WorkerInletNode } from './WorkerInletNode';
import { WorkerOutletNode } from './WorkerOutletNode';
import { WorkerTimeService } from './WorkerTimeService';
import { WorkerDataServiceDriver } from './WorkerDataServiceDriver';
import { ServiceProxy } from './ServiceProxy';
import { proxyDataService } from './proxyDataService';
import {
    FromWorker,
    NodeDescription,
    ToWorker,
    ToWorkerBatch,
    WorkerInit,
    WorkerLink,
    decode,
    deserializeError,
    encode,
    serializeError,
} from './protocol';
import type { Node } from '../graph/Node';
import { BuilderFunction, describe, evaluate, rewireEnds } from './workerGraph';

const DATA_SERVICE_CLASSES: Record<string, new (driver: any) => DataService<any, any>> = {
    DataService: DataService as any,
    DataObjectService,
    DataFrameService,
    NodeDataService,
    TrajectoryService,
    // its constructor takes (uid, driver): the proxy gives the driver alone
    KeyValueDataService: class extends KeyValueDataService {
        constructor(driver: any) {
            super(undefined, driver);
        }
    },
};

/** Stored classes that are not registered with the serializer: plain values (a KeyValueDataService's). */
const PLAIN_TYPES: Record<string, new (...args: any[]) => any> = { Object, String, Number, Boolean, Array };

/** What the runner needs from its environment. @internal */
export interface RunnerEnvironment {
    /** The `require` a builder function gets (Node: of the file that created the WorkerNode). */
    require: (id: string) => any;
    /** `__dirname` for a builder function. */
    dirname: string;
    /** Load a graph file (Node.js only). */
    loadFile?: (file: string) => unknown;
    /** Answer an `invokeMethod` call (Node.js only: `methods` of the WorkerNode's options). */
    invoke?: (m: Extract<ToWorker, { t: 'invoke' }>, model: Model<any, any> | undefined, post: (answer: FromWorker) => void) => void;
    /** Create the node a WorkerNode was given as an instance (Node.js only: it loads the node's imports). */
    loadNode?: (description: NodeDescription) => Node<any, any>;
}

/** Start the runner on a port (a worker thread's parentPort, a Web Worker's scope). @internal */
export function runWorkerWith(port: MessagePort, init: WorkerInit, env: RunnerEnvironment): void {
    new WorkerRunner(port, init, env).start();
}

/** @internal */
class WorkerRunner {
    private model?: Model<any, any>;
    private inlet: WorkerInletNode;
    private outlet: WorkerOutletNode;
    private time: WorkerTimeService;
    private hasInlet = false;
    private outbox: FromWorker[] = [];
    private turnScheduled = false;
    private calls = new Map<number, { resolve: (v: any) => void; reject: (e: unknown) => void }>();
    private nextCall = 1;
    private proxies = new Map<string, EventEmitter>();
    private lastBatch = 0;
    private reportedBatch = 0;
    private inbox: ToWorker[] = [];
    private inboxBatch: number[] = [];
    private inboxHead = 0;
    private pumpScheduled = false;
    private link: WorkerLink;

    constructor(
        private port: MessagePort,
        private init: WorkerInit,
        private env: RunnerEnvironment,
    ) {
        this.link = {
            post: (m) => this.post(m),
            call: (service, method, args) => this.call(service, method, args),
            subscribe: (service, event) => this.post({ t: 'sub', service, event }),
        };
        const unit = (Unit.findByName(init.time.unit, 'time') as TimeUnit | undefined) ?? TimeUnit.MILLISECOND;
        this.time = new WorkerTimeService(this.link, unit, init.time.virtual, init.time.now);
        this.inlet = new WorkerInletNode(this.link);
        this.outlet = new WorkerOutletNode(this.link);
        port.on('message', (batch: ToWorkerBatch) => this.onBatch(batch));
    }

    /** Build the worker's model and tell the main thread when it is ready (or why it is not). */
    public start(): void {
        this.build().then(
            (model) => {
                this.model = model;
                this.hookPending(model);
                this.post({
                    t: 'ready',
                    info: { hasInlet: this.hasInlet, hasSources: model.nodes.some((n) => n instanceof SourceNode) },
                });
            },
            (e) => this.post({ t: 'init-error', error: serializeError(e) }),
        );
    }

    private async build(): Promise<Model<any, any>> {
        const init = this.init;
        let builder: ModelBuilder<any, any> = ModelBuilder.create();
        const runFunction = async (fn: BuilderFunction) => {
            const shape = builder.from(this.inlet);
            await fn(shape, builder, init.args);
            shape.to(this.outlet);
        };
        if (init.kind === 'function') {
            await runFunction(evaluate(init.source, init.filename, this.env));
        } else if (init.kind === 'node') {
            if (!this.env.loadNode) throw new InvalidValueError('node instances need Node.js worker threads: pass a builder function');
            const node = this.env.loadNode(JSON.parse(init.source) as NodeDescription);
            await runFunction((shape) => shape.via(node));
        } else {
            if (!this.env.loadFile)
                throw new InvalidValueError(`graph files need Node.js worker threads: pass a builder function (${init.source})`);
            const mod = this.env.loadFile(init.source) as any;
            const exported = await (mod && typeof mod === 'object' && 'default' in mod ? mod.default : mod);
            if (exported instanceof ModelBuilder) {
                builder = exported;
            } else if (exported instanceof GraphBuilder) {
                builder.addShape(exported);
            } else if (typeof exported === 'function') {
                await runFunction(exported as BuilderFunction);
            } else {
                throw new InvalidValueError(
                    `${init.source} must export (default) a GraphBuilder shape, a ModelBuilder or a builder function; it exports ${describe(exported)}`,
                );
            }
        }
        rewireEnds(builder, this.inlet, this.outlet);
        builder.addNode(this.inlet).addNode(this.outlet);
        this.addServices(builder);
        const b = builder as unknown as { _referenceSpace?: unknown; _logger?: unknown; _name?: string };
        if (!b._referenceSpace && init.referenceSpace) builder.withReferenceSpace(DataSerializer.deserialize(init.referenceSpace));
        if (!b._logger) builder.withLogger((level, message) => this.post({ t: 'log', level, message }));
        if (!b._name) builder.withName(`${init.name}#${init.index}`);
        const model = await builder.build();
        this.hasInlet = this.inlet.outlets.length > 0;
        this.outlet.enabled = init.forwardOutputs;
        model.on('completed', (event: unknown) => this.post({ t: 'event', name: 'completed', payload: encode(event) }));
        model.on('error', (error: unknown) => this.post({ t: 'event', name: 'error', payload: encode(error) }));
        return model;
    }

    /** Proxies of the main thread's services that the worker's graph does not provide itself, and the main clock. */
    private addServices(builder: ModelBuilder<any, any>): void {
        const own: Service[] = ((builder as unknown as { _services?: Service[] })._services ?? []).slice();
        if (this.init.proxyServices) {
            for (const d of this.init.services) {
                if (d.kind === 'data') {
                    const dataType = d.dataType ? (DataSerializer.findTypeByName(d.dataType) ?? PLAIN_TYPES[d.dataType]) : undefined;
                    if (!dataType) continue; // the class is not loaded in this worker: nothing here can be stored in it
                    // the graph's own store of a class comes first (it was added first); a main store of the
                    // same class is still found by its uid (a KeyValueDataService beside the worker's own)
                    if (own.some((s) => s.uid === d.uid)) continue;
                    const Base = DATA_SERVICE_CLASSES[d.base ?? 'DataService'] ?? DataService;
                    const service = proxyDataService(Base as any, this.link, new WorkerDataServiceDriver(this.link, d.uid, dataType));
                    service.uid = d.uid;
                    service.name = d.name;
                    this.proxies.set(d.uid, service);
                    builder.addService(service);
                } else {
                    if (own.some((s) => s.name === d.name)) continue;
                    const proxy = new ServiceProxy(this.link, d);
                    this.proxies.set(d.uid, proxy);
                    builder.addService(proxy);
                }
            }
        }
        if (!own.some((s) => s instanceof TimeService)) builder.addService(this.time);
    }

    /** Watch the model's count of pushes and pulls in progress, to tell the main thread when it is idle. */
    private hookPending(model: Model<any, any>): void {
        model._onIdle = () => this.scheduleTurn();
    }

    private onBatch(batch: ToWorkerBatch): void {
        this.time.observe(batch.time);
        const messages = batch.m;
        for (let i = 0; i < messages.length; i++) {
            this.inbox.push(messages[i]);
            this.inboxBatch.push(batch.s);
        }
        if (!this.pumpScheduled) this.pump();
    }

    /**
     * Handle the messages in order. Pushes, pulls and timers run until `batchTime` milliseconds
     * of work are done, then what they produced is sent in one message and the rest waits for the
     * next macrotask (or sooner, when the worker runs out of work). Fewer, larger messages: every
     * message wakes the main thread, which costs more than a frame's serialisation.
     */
    private pump = (): void => {
        this.pumpScheduled = false;
        this.flush(); // what the previous jobs produced goes out before more work starts
        const inbox = this.inbox;
        const start = performance.now();
        while (this.inboxHead < inbox.length) {
            const m = inbox[this.inboxHead];
            this.lastBatch = this.inboxBatch[this.inboxHead];
            this.inboxHead++;
            this.handle(m);
            if (
                (m.t === 'push' || m.t === 'pull' || m.t === 'fire') &&
                this.inboxHead < inbox.length &&
                performance.now() - start >= this.init.batchTime
            ) {
                this.pumpScheduled = true;
                onNextMacrotask(this.pump);
                return;
            }
        }
        this.inbox = [];
        this.inboxBatch = [];
        this.inboxHead = 0;
        this.scheduleTurn();
    };

    private handle(m: ToWorker): void {
        switch (m.t) {
            case 'push':
                this.onPush(m.id, m.frames, m.options);
                break;
            case 'pull':
                this.onPull(m.id, m.options);
                break;
            case 'fire':
                this.time.fire(m.id);
                break;
            case 'res': {
                const call = this.calls.get(m.id);
                if (!call) break;
                this.calls.delete(m.id);
                if (m.ok) call.resolve(m.value ? decode(m.value) : undefined);
                else call.reject(deserializeError(m.error ?? { name: 'Error', message: 'service call failed' }));
                break;
            }
            case 'evt': {
                const proxy = this.proxies.get(m.service);
                if (proxy) EventEmitter.prototype.emit.call(proxy, m.event, ...m.args.map(decode));
                break;
            }
            case 'invoke':
                this.env.invoke?.(m, this.model, (answer) => this.post(answer));
                break;
            case 'destroy':
                this.destroy();
                break;
        }
    }

    private onPush(id: number, document: unknown, options?: Record<string, unknown>): void {
        if (!this.model || !this.hasInlet) {
            const reason = this.model ? 'the worker graph has no inlet: start a shape with from()' : 'the worker is not ready';
            this.post({
                t: 'ack',
                id,
                error: serializeError(
                    new InvalidFrameError(`Cannot push into worker ${this.init.index} of "${this.init.name}": ${reason}`),
                ),
            });
            return;
        }
        let frames: any;
        try {
            frames = DataSerializer.deserialize(document);
        } catch (e) {
            this.post({ t: 'ack', id, error: serializeError(e) });
            return;
        }
        this.inlet.push(frames, options ?? {}).then(
            () => this.post({ t: 'ack', id }),
            (e) => this.post({ t: 'ack', id, error: serializeError(e) }),
        );
    }

    private onPull(id: number, options?: Record<string, unknown>): void {
        if (!this.model) {
            this.post({ t: 'ack', id });
            return;
        }
        this.model.pull(options ?? {}).then(
            () => this.post({ t: 'ack', id }),
            (e) => this.post({ t: 'ack', id, error: serializeError(e) }),
        );
    }

    private destroy(): void {
        const done = () => {
            this.outbox.push({ t: 'destroyed' });
            this.flush();
        };
        (this.model ? this.model.destroy() : Promise.resolve()).then(done, done);
    }

    private call(service: string, method: string, args: unknown[]): Promise<any> {
        const id = this.nextCall++;
        return new Promise((resolve, reject) => {
            this.calls.set(id, { resolve, reject });
            this.post({ t: 'call', id, service, method, args: args.map(encode) });
        });
    }

    private post(m: FromWorker): void {
        this.outbox.push(m);
        this.scheduleTurn();
    }

    private flush(): void {
        if (this.outbox.length === 0) return;
        const batch = this.outbox;
        this.outbox = [];
        this.port.postMessage(batch);
    }

    /** At the end of this event-loop turn: report idleness if so, and send everything in one message. */
    private scheduleTurn(): void {
        if (this.turnScheduled) return;
        this.turnScheduled = true;
        onNextMacrotask(this.turn);
    }

    private turn = (): void => {
        this.turnScheduled = false;
        if (
            this.model &&
            this.model.pendingCount() === 0 &&
            this.calls.size === 0 &&
            !this.pumpScheduled &&
            this.lastBatch > this.reportedBatch
        ) {
            this.reportedBatch = this.lastBatch;
            this.outbox.push({ t: 'idle', s: this.lastBatch });
        }
        this.flush();
    };
}

import type { Model } from '../model/Model';
import { DataSerializer } from '../serialization/DataSerializer';
import { Service } from '../services/Service';
import { DataService } from '../services/DataService';
import { DataServiceDriver } from '../services/DataServiceDriver';
import { DataObjectService } from '../services/DataObjectService';
import { DataFrameService } from '../services/DataFrameService';
import { NodeDataService } from '../services/NodeDataService';
import { TrajectoryService } from '../services/TrajectoryService';
import { TimeService } from '../services/TimeService';
import { ServiceCallForbiddenError, ServiceExposure } from '../services/ServiceCall';
import type { WorkerHandle } from './WorkerHandle';
import { ServiceDescriptor, encode, serializeError } from './protocol';

const CORE_DATA_SERVICES: Array<[string, Function]> = [
    ['TrajectoryService', TrajectoryService],
    ['NodeDataService', NodeDataService],
    ['DataFrameService', DataFrameService],
    ['DataObjectService', DataObjectService],
    ['DataService', DataService],
];

/**
 * The main thread's side of the workers' services and timers: it describes the model's services
 * to new workers, answers their calls and forwards the events they subscribed to (through the
 * service-call rules of `ServiceExposure`: workers may call every DataService method and every
 * public method of other services), and runs their timers on the model's TimeService. What a
 * thread held is released when it is gone; answers to a thread that is gone are dropped.
 * @internal
 */
export class WorkerServiceHost {
    private exposures = new WeakMap<Service, ServiceExposure>();

    /** @param model the WorkerNode's model (read when needed: the node may move to another model before build) */
    constructor(private model: () => Model<any, any>) {}

    /** The model's services as workers see them. */
    public describe(): ServiceDescriptor[] {
        const out: ServiceDescriptor[] = [];
        for (const s of this.model().services) {
            if (s instanceof TimeService || s instanceof DataServiceDriver) continue;
            if (s instanceof DataService) {
                // a key-value store (upstream's KeyValueDataService, in the browser's upstream add-on) by its API
                const base = 'setValue' in s ? 'KeyValueDataService' : CORE_DATA_SERVICES.find(([, c]) => s instanceof (c as any))![0];
                const dataType = s.dataType ? (DataSerializer.typeName(s.dataType) ?? s.dataType.name) : undefined;
                out.push({ uid: s.uid, name: s.name, kind: 'data', base, dataType });
            } else {
                out.push({ uid: s.uid, name: s.name, kind: 'service', methods: Array.from(this.exposure(s).methods) });
            }
        }
        return out;
    }

    private findService(uid: string): Service | undefined {
        return this.model().services.find((s) => s.uid === uid);
    }

    /** How workers see a main-thread service: every DataService method, and every public method of other services. */
    private exposure(service: Service): ServiceExposure {
        let e = this.exposures.get(service);
        if (!e) this.exposures.set(service, (e = new ServiceExposure(service, { allowWrites: true, caller: 'by a worker' })));
        return e;
    }

    /** A worker called a method of a main-thread service: answer it with the result or the error. */
    public call(h: WorkerHandle, id: number, uid: string, method: string, args: unknown[]): void {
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

    /** A worker listens to an event of a main-thread service: forward it while the thread lives. */
    public subscribe(h: WorkerHandle, uid: string, event: string): void {
        const service = this.findService(uid);
        if (!service) return;
        const generation = h.generation;
        const off = this.exposure(service).on(event, (...args: unknown[]) => {
            if (h.generation === generation) h.post({ t: 'evt', service: uid, event, args: args.map(encode) });
        });
        h.subscriptions.push(off);
    }

    /** A worker set a timer: run it on the model's TimeService and tell the worker when it fires. */
    public setTimer(h: WorkerHandle, id: number, delay: number): void {
        const generation = h.generation;
        const handle = this.model().timeService.setTimeout(() => {
            h.timers.delete(id);
            if (h.generation === generation) h.post({ t: 'fire', id });
        }, delay);
        h.timers.set(id, handle);
    }

    /** A worker cleared a timer. */
    public clearTimer(h: WorkerHandle, id: number): void {
        const handle = h.timers.get(id);
        if (handle !== undefined) this.model().timeService.clearTimeout(handle);
        h.timers.delete(id);
    }

    /** Release what a thread held on the main thread: its timers and subscriptions. */
    public release(h: WorkerHandle): void {
        for (const handle of h.timers.values()) this.model().timeService.clearTimeout(handle);
        h.timers.clear();
        for (const off of h.subscriptions) off();
        h.subscriptions = [];
    }
}

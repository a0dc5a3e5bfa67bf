import { DataServiceDriver, NodeData, NodeDataService } from '@openhps/core';
import { frameContext } from './frameContext';

/** How a {@link ClusterNodeDataService} stores a node's state about an object. */
interface Versioned {
    /** Marks the format. */
    $cluster: 1;
    /** The frame whose processing wrote `data`. */
    frame?: string;
    /** The state. */
    data: unknown;
    /** The state before that frame (when there was one). */
    prev?: unknown;
    hasPrev?: boolean;
}

function isVersioned(v: unknown): v is Versioned {
    return typeof v === 'object' && v !== null && (v as Versioned).$cluster === 1;
}

function clone<T>(v: T): T {
    return v === undefined || v === null ? v : structuredClone(v);
}

/**
 * The NodeDataService of a clustered model: per-object node state (a filter's) on a driver all
 * replicas share, kept with the uid of the frame that wrote it and the state before that frame.
 * A frame that is processed again (its replica died after the state was written but before the
 * frame was acknowledged, and another replica got it) reads the state from *before* it, so the
 * replay computes the same result as the first run instead of applying the measurement twice.
 * Outside a cluster source's frame (no frame context) it behaves as a plain NodeDataService.
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .addService(new ClusterNodeDataService(new PostgresDataServiceDriver(NodeData, { connection })))
 *   .from(new ClusterSourceNode({ url }))
 *   .via(new PositionKalmanFilterNode({ uid: 'kf' }))   // a fixed uid: the same state key in every replica
 *   .to(new ClusterSinkNode());
 * ```
 */
export class ClusterNodeDataService extends NodeDataService {
    /** Reads that served a frame processed again the state from before its first run. */
    public replays = 0;

    constructor(driver?: DataServiceDriver<string, NodeData>) {
        super(driver);
    }

    /** The state a node keeps about an object, as the current frame must see it. */
    public async findData<T = any>(nodeUID: string, objectUID: string): Promise<T | undefined> {
        const key = `${nodeUID}:${objectUID}`;
        const stored = (await this.findByUID(key))?.data as unknown;
        const ctx = frameContext.getStore();
        if (!isVersioned(stored)) {
            if (ctx) ctx.states.set(key, stored === undefined ? null : { $cluster: 1, data: stored });
            return clone(stored) as T | undefined;
        }
        if (ctx) ctx.states.set(key, stored);
        // written by an earlier run of this frame (not by this run): read what that run read
        if (ctx && stored.frame === ctx.frameUID && !ctx.written.has(key)) {
            this.replays++;
            return (stored.hasPrev ? clone(stored.prev) : undefined) as T | undefined;
        }
        return clone(stored.data) as T | undefined;
    }

    /** Store the state a node keeps about an object (with the state it replaces). */
    public async insertData<T = any>(nodeUID: string, objectUID: string, data: T): Promise<T> {
        const key = `${nodeUID}:${objectUID}`;
        const ctx = frameContext.getStore();
        let previous: Versioned | null | undefined;
        if (ctx) {
            previous = ctx.states.get(key) as Versioned | null | undefined;
            if (previous === undefined) {
                const stored = (await this.findByUID(key))?.data as unknown;
                previous = stored === undefined ? null : isVersioned(stored) ? stored : { $cluster: 1, data: stored };
            }
        }
        const record: Versioned = { $cluster: 1, frame: ctx?.frameUID, data };
        if (previous) {
            if (previous.frame !== undefined && previous.frame === ctx?.frameUID) {
                record.prev = previous.prev;
                record.hasPrev = previous.hasPrev;
            } else {
                record.prev = previous.data;
                record.hasPrev = true;
            }
        }
        await this.insert(key, new NodeData(nodeUID, objectUID, record));
        if (ctx) {
            ctx.states.set(key, record);
            ctx.written.add(key);
        }
        return data;
    }
}

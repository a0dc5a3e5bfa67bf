/**
 * One replica of the clustered test model, in-process (buildReplica) or as a forked process
 * (`fork(replica.ts, [JSON config])`): ClusterSourceNode -> chain check -> PositionKalmanFilterNode
 * (state in a ClusterNodeDataService) -> optional busy work / poison -> ClusterSinkNode, with the
 * node data, the objects and the receipts on a shared PostgreSQL (or node data on Redis).
 */
import {
    Absolute2DPosition,
    Accuracy1D,
    CallbackNode,
    DataFrame,
    DataObject,
    DataObjectService,
    DataService,
    GraphShapeBuilder,
    LengthUnit,
    MemoryDataService,
    Model,
    ModelBuilder,
    NodeData,
    NodeDataService,
    PositionKalmanFilterNode,
} from '@openhps/core';
import { PostgresDataServiceDriver } from '@openhps/storage';
import { ClusterNodeDataService, ClusterSinkNode, ClusterSourceNode, FrameReceipt, RedisDataServiceDriver } from '@openhps/cluster';

/** What a replica needs to know. */
export interface ReplicaConfig {
    id: string;
    url: string;
    exchange: string;
    partitions: number;
    /** PostgreSQL connection string; the replica's tables live in `schema`. */
    pg?: string;
    schema?: string;
    /** Redis url: node data there instead of PostgreSQL. */
    redis?: string;
    /** Keep everything in memory (no shared state; the benchmark's CPU-bound model). */
    memory?: boolean;
    replica?: { index: number; count: number };
    standbyDelay?: number;
    prefetch?: number;
    maxAttempts?: number;
    /** Milliseconds of busy work per frame (a spin on the wall clock). */
    busyMs?: number;
    /**
     * Iterations of a fixed computation per frame ({@link fixedWork}): the same CPU work per frame
     * however busy the machine is (a wall-clock spin finishes early when its process waited for a core).
     */
    workIterations?: number;
    /** Frames of this object throw. */
    poison?: string;
    /** MQTT ingress topic (see ClusterTopologyOptions.mqttTopic). */
    mqttTopic?: string;
    /** Wait for a 'start' message before consuming. */
    manualStart?: boolean;
    /** Skip the Kalman filter (a pass-through model). */
    noFilter?: boolean;
}

/** What the receipt keeps: the estimate, the measurement time, the filter's time before this frame, the replica. */
export interface ReceiptData {
    x: number;
    y: number;
    t: number;
    prevT: number | null;
    replica: string;
}

/** The frame of object `i` at step `j`: a deterministic noisy walk, 100 ms apart. */
export function makeFrame(i: number, j: number): DataFrame {
    const object = new DataObject(`obj-${i}`);
    const noise = Math.sin(i * 12.9898 + j * 78.233) * 0.3;
    const p = new Absolute2DPosition(i + Math.cos(j / 7) * 3 + noise, Math.sin(j / 5) * 2 - noise, LengthUnit.METER);
    p.timestamp = 1_000_000 + j * 100;
    p.accuracy = new Accuracy1D(0.5 + (j % 3) * 0.25, LengthUnit.METER);
    object.position = p;
    return new DataFrame(object);
}

function busy(ms: number): void {
    const end = performance.now() + ms;
    while (performance.now() < end) {
        /* the CPU-bound part of the model */
    }
}

/** A fixed amount of CPU work: `iterations` steps of a floating-point recurrence. Returns its result (kept by the caller, so it cannot be optimised away). */
export function fixedWork(iterations: number): number {
    let a = 1.000001;
    let b = 0.5;
    for (let i = 0; i < iterations; i++) {
        a = a * 1.0000001 + Math.sqrt(b + i);
        b = (b + a) % 97.3;
    }
    return b;
}

/** Iterations of {@link fixedWork} that take about `ms` milliseconds of this process's CPU time. */
export function calibrateWork(ms: number): number {
    let n = 10000;
    for (;;) {
        const c0 = process.cpuUsage();
        fixedWork(n);
        const used = process.cpuUsage(c0);
        const usedMs = (used.user + used.system) / 1000;
        if (usedMs >= 50) return Math.max(1, Math.round((n * ms) / usedMs));
        n *= 2;
    }
}

/** The per-frame part of the model shared by the replicas and the single-process reference. */
function graph(builder: GraphShapeBuilder<any>, config: Pick<ReplicaConfig, 'busyMs' | 'workIterations' | 'poison' | 'noFilter'>) {
    const chain = new CallbackNode<DataFrame>(
        async (frame) => {
            const nodeData = frame && (chain.model!.findDataService(NodeData) as NodeDataService);
            const s = await nodeData.findData<{ t: number }>('kf', frame.source.uid);
            (frame as any).prevT = s ? s.t : null;
            if (config.poison && frame.source.uid === config.poison) throw new Error(`poison frame ${frame.uid}`);
            if (config.busyMs) busy(config.busyMs);
            if (config.workIterations) (frame as any).work = fixedWork(config.workIterations);
        },
        undefined,
        { name: 'chain' },
    );
    return config.noFilter
        ? builder.via(chain)
        : builder.via(chain).via(new PositionKalmanFilterNode({ uid: 'kf', name: 'kf', processNoise: 0.3 }));
}

/** The receipt of a frame. */
export function receiptOf(frame: DataFrame, replica: string): ReceiptData {
    const v = frame.source.position!.toVector3(LengthUnit.METER);
    return { x: v.x, y: v.y, t: frame.source.position!.timestamp, prevT: (frame as any).prevT ?? null, replica };
}

/** Build a replica model. */
export async function buildReplica(config: ReplicaConfig): Promise<{ model: Model; source: ClusterSourceNode; sink: ClusterSinkNode }> {
    const pg = config.pg ? { connection: { connectionString: config.pg, max: 4 }, schema: config.schema } : undefined;
    const nodeDriver = config.redis
        ? new RedisDataServiceDriver<string, NodeData>(NodeData, { url: config.redis, prefix: `${config.schema ?? 'openhps'}:node:` })
        : pg && !config.memory
          ? new PostgresDataServiceDriver<string, NodeData>(NodeData, pg)
          : new MemoryDataService<string, NodeData>(NodeData);
    const source = new ClusterSourceNode({
        url: config.url,
        exchange: config.exchange,
        partitions: config.partitions,
        replica: config.replica,
        standbyDelay: config.standbyDelay,
        prefetch: config.prefetch,
        maxAttempts: config.maxAttempts,
        autoStart: !config.manualStart,
        mqttTopic: config.mqttTopic,
        name: 'cluster',
    });
    const sink = new ClusterSinkNode({ receipt: (f) => receiptOf(f, config.id) });
    const builder = ModelBuilder.create()
        .addService(new ClusterNodeDataService(nodeDriver))
        .addService(
            new DataService<string, FrameReceipt>(
                pg && !config.memory ? new PostgresDataServiceDriver(FrameReceipt, pg) : new MemoryDataService(FrameReceipt),
            ),
        );
    if (pg && !config.memory) builder.addService(new DataObjectService(new PostgresDataServiceDriver(DataObject, pg)));
    const model = await graph(builder.from(source), config).to(sink).build();
    return { model, source, sink };
}

/** The single-process reference: the same per-frame model, frames pushed in publish order, state in memory. */
export async function referenceRun(frames: DataFrame[], config: Pick<ReplicaConfig, 'noFilter'> = {}): Promise<Map<string, ReceiptData>> {
    const out = new Map<string, ReceiptData>();
    const builder = ModelBuilder.create()
        .addService(new ClusterNodeDataService())
        .addService(new DataService(new MemoryDataService(FrameReceipt)));
    const model = await graph(builder.from(), config)
        .to(new ClusterSinkNode({ receipt: (f) => (out.set(f.uid, receiptOf(f, 'reference')), undefined) }))
        .build();
    for (const f of frames) await model.push(f).completed();
    await model.destroy();
    return out;
}

if (require.main === module) {
    const config = JSON.parse(process.argv[2]) as ReplicaConfig;
    buildReplica(config)
        .then(({ model, source, sink }) => {
            const nodeData = model.findDataService(NodeData) as ClusterNodeDataService;
            source.on('consuming', () => process.send?.({ id: config.id, consuming: true }));
            const report = () =>
                process.send?.({
                    replays: nodeData.replays,
                    id: config.id,
                    processed: source.processed,
                    acks: source.acknowledgements,
                    cpuMs: (() => {
                        const c = process.cpuUsage();
                        return (c.user + c.system) / 1000;
                    })(),
                    duplicates: source.duplicates + sink.duplicates,
                    stored: sink.stored,
                    dead: source.deadLettered,
                    owned: source.ownedPartitions,
                });
            source.on('reconnected', report);
            sink.on('completed', () => {
                if ((source.processed + 1) % 100 === 0) report();
                // and when nothing is left in process (the end of a run: the benchmark needs no polling)
                else setImmediate(() => source.inProcess === 0 && report());
            });
            setInterval(report, 200).unref();
            // the test (or whoever forked this replica) is gone: so is the replica
            process.on('disconnect', () => process.exit(0));
            process.on('message', (m: any) => {
                if (m === 'report') report();
                if (m === 'start') source.start();
            });
            process.send?.({ id: config.id, ready: true });
        })
        .catch((e) => {
            console.error(`replica ${config.id}:`, e);
            process.exit(1);
        });
}

/**
 * Soak check (DESIGN section 9): one million frames through a model shaped like the
 * demonstrator's — two sources (an absolute position and a velocity stream turned into dead
 * reckoning), the main feedback loop (debounce, clone with repack, velocity processing) and the
 * merge with a timeout and minCount 2, into a sink that persists the fused object in a data
 * service (SQLite by default, a file in the OS temporary directory).
 *
 * Passes when the heap after a forced GC at the end is within 10% of the heap after the first
 * 10 000 frames and no node's or service's listener count grew. Exits with status 1 otherwise.
 *
 *   npm run bench -- soak [frames = 1000000] [memory|sqlite]
 */
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import {
    ModelBuilder,
    GraphBuilder,
    CallbackSourceNode,
    SinkNode,
    DataFrame,
    DataObject,
    Absolute2DPosition,
    LinearVelocity,
    Orientation,
    VelocityProcessingNode,
    VirtualTimeService,
    TimeUnit,
    DataObjectService,
    MemoryDataService,
    Model,
    EventEmitter,
    LengthUnit,
} from '@openhps/core';
import { SQLiteDataServiceDriver } from '@openhps/storage';
import { gc, machine, table, writeResult } from '../lib/report';

const FRAMES = Number(process.argv[2] ?? 1_000_000);
const STORE = (process.argv[3] ?? 'sqlite') as 'memory' | 'sqlite';
const BASELINE_AT = 10_000;
const TICK_MS = 20;

/** Listener counts of every node and service, by "owner/event". */
function listenerCounts(model: Model<any, any>): Map<string, number> {
    const out = new Map<string, number>();
    const emitters: Array<[string, EventEmitter]> = [
        ['model', model as unknown as EventEmitter],
        ...model.nodes.map((n) => [`node ${n.name}`, n] as [string, EventEmitter]),
        ...model.findAllServices().map((s: any) => [`service ${s.name}`, s] as [string, EventEmitter]),
    ];
    for (const [owner, e] of emitters) {
        const map: Map<string | symbol, unknown[]> = (e as any)._listeners;
        for (const [event, list] of map) out.set(`${owner}/${String(event)}`, list.length);
    }
    return out;
}

async function main(): Promise<void> {
    console.log(`soak: ${FRAMES} frames through the demonstrator's shape (merge + feedback loop), objects stored in ${STORE}`);
    console.log(`machine: ${machine()}`);
    const time = new VirtualTimeService();
    let dbFile: string | undefined;
    const driver =
        STORE === 'sqlite'
            ? new SQLiteDataServiceDriver(DataObject, {
                  file: (dbFile = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-soak-')), 'objects.db')),
              })
            : new MemoryDataService(DataObject);
    const objects = new DataObjectService(driver);
    let fused = 0;
    const sink = new (class extends SinkNode<DataFrame> {
        public async onPush(frame: DataFrame): Promise<void> {
            fused++;
            void frame;
        }
    })({ name: 'sink' });
    const camera = new CallbackSourceNode<DataFrame>(() => undefined, { name: 'camera' });
    const imu = new CallbackSourceNode<DataFrame>(() => undefined, { name: 'imu' });
    const model = await ModelBuilder.create()
        .addService(time, objects)
        .addShape(GraphBuilder.create().from(camera).to('absolute'))
        .addShape(
            GraphBuilder.create()
                .from(imu)
                .via(new VelocityProcessingNode({ name: 'dead-reckoning' }))
                .to('relative'),
        )
        .addShape(
            GraphBuilder.create()
                .from('merged')
                .debounce(10, TimeUnit.MILLISECOND)
                .clone({ repack: true })
                .via(new VelocityProcessingNode({ name: 'feedback-dr' }))
                .to('feedback'),
        )
        .addShape(
            GraphBuilder.create()
                .from('absolute', 'relative', 'feedback')
                .merge((_frame: DataFrame, options: any) => options.sourceNode, {
                    timeout: 20,
                    timeoutUnit: TimeUnit.MILLISECOND,
                    minCount: 2,
                    objectFilter: (o: DataObject) => o.uid === 'ball',
                })
                .via('merged')
                .to(sink),
        )
        .build();
    let errors = 0;
    model.on('error', () => errors++);

    const cameraFrame = (i: number, t: number): DataFrame => {
        const ball = new DataObject('ball', 'ball');
        const p = new Absolute2DPosition(
            100 + 50 * Math.cos(t / 2000) + ((i * 7919) % 13) / 10,
            100 + 50 * Math.sin(t / 2000),
            LengthUnit.CENTIMETER,
        );
        p.accuracy.value = 2;
        p.timestamp = t;
        ball.setPosition(p);
        return new DataFrame(ball);
    };
    const imuFrame = (t: number): DataFrame => {
        const ball = new DataObject('ball', 'ball');
        const p = new Absolute2DPosition(100, 100, LengthUnit.CENTIMETER);
        p.timestamp = t - TICK_MS;
        p.velocity.linear = new LinearVelocity(0.25, 0, 0);
        p.orientation = Orientation.fromEuler({ yaw: t / 2000, pitch: 0, roll: 0 });
        ball.setPosition(p);
        return new DataFrame(ball);
    };

    const samples: Array<{ frames: number; heapMB: number; fps: number }> = [];
    let baselineHeap = 0;
    let baselineListeners = new Map<string, number>();
    const t0 = process.hrtime.bigint();
    let lastT = t0;
    let lastFrames = 0;
    let pushed = 0;
    for (let i = 0; pushed < FRAMES; i++) {
        const t = time.now();
        await camera.push(cameraFrame(i, t));
        await imu.push(imuFrame(t));
        pushed += 2;
        await time.advance(TICK_MS);
        if (pushed === BASELINE_AT || pushed % 100_000 === 0) {
            gc();
            const heap = process.memoryUsage().heapUsed;
            const now = process.hrtime.bigint();
            const fps = ((pushed - lastFrames) / Number(now - lastT)) * 1e9;
            lastT = now;
            lastFrames = pushed;
            samples.push({ frames: pushed, heapMB: heap / 2 ** 20, fps });
            if (pushed === BASELINE_AT) {
                baselineHeap = heap;
                baselineListeners = listenerCounts(model);
            }
            console.log(
                `  ${String(pushed).padStart(8)} frames  heap ${(heap / 2 ** 20).toFixed(2)} MiB  ${fps.toFixed(0)} frames/s  fused ${fused}`,
            );
        }
    }
    await time.advance(100);
    const seconds = Number(process.hrtime.bigint() - t0) / 1e9;
    gc();
    const finalHeap = process.memoryUsage().heapUsed;
    const finalListeners = listenerCounts(model);
    const grown = [...finalListeners].filter(([k, n]) => n > (baselineListeners.get(k) ?? 0));
    const stored = await objects.count();
    const ball = await objects.findByUID('ball');
    await model.destroy();
    if (dbFile) fs.rmSync(path.dirname(dbFile), { recursive: true, force: true });

    const growth = (finalHeap - baselineHeap) / baselineHeap;
    console.log('');
    console.log(
        table([
            [
                'frames pushed',
                'fused frames',
                'errors',
                'frames/s',
                `heap @${BASELINE_AT} (MiB)`,
                'heap at end (MiB)',
                'growth',
                'listeners grown',
            ],
            [
                pushed,
                fused,
                errors,
                pushed / seconds,
                baselineHeap / 2 ** 20,
                finalHeap / 2 ** 20,
                `${(growth * 100).toFixed(1)}%`,
                grown.length,
            ],
        ]),
    );
    console.log(
        `stored objects: ${stored}; the ball was last stored at (${ball?.position
            ?.toVector3()
            .toArray()
            .map((v) => v.toFixed(1))
            .join(', ')})`,
    );
    const pass = growth <= 0.1 && grown.length === 0 && errors === 0 && fused > 0;
    if (grown.length)
        console.log(`listener counts that grew: ${grown.map(([k, n]) => `${k} ${baselineListeners.get(k) ?? 0} -> ${n}`).join(', ')}`);
    const file = writeResult('soak', {
        frames: pushed,
        store: STORE,
        fused,
        errors,
        seconds,
        baselineHeap,
        finalHeap,
        growth,
        listenersGrown: grown,
        samples,
        pass,
    });
    console.log(
        `${pass ? 'PASS' : 'FAIL'}: heap growth ${(growth * 100).toFixed(1)}% (limit 10%), ${grown.length} listener counts grew; ${file}`,
    );
    if (!pass) process.exitCode = 1;
}

main().catch((e) => {
    console.error(e);
    process.exit(1);
});

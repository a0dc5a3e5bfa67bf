/**
 * State estimator: updates per second for 1, 100 and 10 000 tracked objects (one frame per
 * measurement, objects in turn, through a model: inlet -> StateEstimationNode -> sink, on
 * virtual time), and the cost of one late measurement with a 1 s history at 50 Hz.
 *
 *   npm run bench -- estimation [seconds-per-case]
 */
import {
    Absolute2DPosition,
    CallbackNode,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    Model,
    ModelBuilder,
    MotionModel2D,
    StateEstimationNode,
    VirtualTimeService,
} from '@openhps/core';
import { machine, table, writeResult } from '../lib/report';

const SECONDS = Number(process.argv[2] ?? 2);

function frame(uid: string, t: number, x: number, y: number): DataFrame {
    const p = new Absolute2DPosition(x, y);
    p.timestamp = t;
    p.accuracy = 0.05;
    const f = new DataFrame(new DataObject(uid).setPosition(p));
    f.createdTimestamp = t;
    return f;
}

async function build(
    historyLength = 1,
    passThrough = false,
    filter: 'ekf' | 'ukf' = 'ekf',
): Promise<{ model: Model; node: StateEstimationNode; time: VirtualTimeService; count: () => number }> {
    const time = new VirtualTimeService();
    let n = 0;
    const node = new StateEstimationNode({ model: new MotionModel2D(), historyLength, filter, inputs: [{ source: 'fix', measure: ['x', 'y'] }] });
    const model = await ModelBuilder.create()
        .addService(time)
        .from('fix')
        .via(passThrough ? new CallbackNode((f) => f) : node)
        .to(new CallbackSinkNode(() => void n++))
        .build();
    return { model, node, time, count: () => n };
}

async function updatesPerSecond(
    objects: number,
    historyLength: number,
    passThrough = false,
    filter: 'ekf' | 'ukf' = 'ekf',
): Promise<{ rate: number; depth: number }> {
    const { model, time, node } = await build(historyLength, passThrough, filter);
    const inlet = model.findNodeByName('fix')!;
    const uids = Array.from({ length: objects }, (_, i) => `o${i}`);
    let t = 0;
    const round = async () => {
        t += 20;
        time.setTime(t);
        for (let i = 0; i < objects; i++) await inlet.push(frame(uids[i], t, 0.01 * t + (i % 7) * 0.001, i));
    };
    // initialise every object and warm up
    const warm = Math.max(2, Math.ceil(2000 / objects));
    for (let r = 0; r < warm; r++) await round();
    let updates = 0;
    const start = process.hrtime.bigint();
    const end = start + BigInt(Math.round(SECONDS * 1e9));
    let now = start;
    while (now < end) {
        await round();
        updates += objects;
        now = process.hrtime.bigint();
    }
    const depth = passThrough ? 0 : ((await node.getHistoryDepth('o0')) ?? 0);
    await model.destroy();
    return { rate: updates / (Number(now - start) / 1e9), depth };
}

/** The cost of one measurement 0.9 s late in a 1 s history at 50 Hz (45 later updates re-applied), against an in-order one. */
async function lateCost(): Promise<{ inOrder: number; late: number; reapplied: number }> {
    const repeats = 200;
    let inOrder = 0;
    let late = 0;
    let reapplied = 0;
    for (let k = 0; k < repeats; k++) {
        const { model, node, time } = await build(1);
        const inlet = model.findNodeByName('fix')!;
        for (let i = 0; i <= 100; i++) {
            time.setTime(i * 20);
            await inlet.push(frame('o', i * 20, 0.01 * i, 0));
        }
        const t0 = process.hrtime.bigint();
        await inlet.push(frame('o', 2020, 1.01, 0));
        const t1 = process.hrtime.bigint();
        const before = node.reordered;
        await inlet.push(frame('o', 2030 - 900, 0.565, 0));
        const t2 = process.hrtime.bigint();
        if (node.reordered !== before + 1) throw new Error('the late measurement was not inserted');
        reapplied = 45;
        inOrder += Number(t1 - t0) / 1e3;
        late += Number(t2 - t1) / 1e3;
        await model.destroy();
    }
    return { inOrder: inOrder / repeats, late: late / repeats, reapplied };
}

async function main(): Promise<void> {
    console.log(
        `estimation: StateEstimationNode (MotionModel2D, x/y measurements; extended filter unless named) through a model on virtual time; ${SECONDS}s per case`,
    );
    console.log(`machine: ${machine()}`);
    const rows: (string | number)[][] = [
        ['tracked objects', 'updates/s, no history', 'updates/s, 1 s history', 'history entries per object', 'unscented (ukf), 1 s history', 'ekf / ukf'],
    ];
    const results: Record<string, { noHistory: number; history1s: number; depth: number; unscented1s: number }> = {};
    for (const n of [1, 100, 10000]) {
        const a = await updatesPerSecond(n, 0);
        const b = await updatesPerSecond(n, 1);
        const u = await updatesPerSecond(n, 1, false, 'ukf');
        results[String(n)] = { noHistory: a.rate, history1s: b.rate, depth: b.depth, unscented1s: u.rate };
        rows.push([n, Math.round(a.rate), Math.round(b.rate), b.depth, Math.round(u.rate), (b.rate / u.rate).toFixed(2)]);
    }
    console.log(table(rows));
    const pass = await updatesPerSecond(1, 0, true);
    console.log(
        `(measurements every 20 ms of virtual time per object; the same model with a pass-through node instead: ${Math.round(pass.rate)} frames/s)`,
    );
    const late = await lateCost();
    console.log(
        `one late measurement (0.9 s late, 1 s history at 50 Hz, ${late.reapplied} later updates re-applied): ${late.late.toFixed(0)} us; an in-order one: ${late.inOrder.toFixed(0)} us`,
    );
    const file = writeResult('estimation', {
        updatesPerSecond: results,
        passThroughFramesPerSecond: pass.rate,
        lateMeasurementMicros: late.late,
        inOrderMicros: late.inOrder,
    });
    console.log(`written to ${file}`);
}

main().catch((e) => {
    console.error(e);
    process.exit(1);
});

/**
 * Push throughput: N trivial frames through source -> 3 processing nodes -> sink, on this
 * project's @openhps/core and on the published upstream package (@openhps/core@1.0.16,
 * installed here under the alias "openhps-upstream"), side by side in one run.
 *
 *   npm run bench -- throughput [frames]
 */
import * as ours from '@openhps/core';
import { gc, machine, table, writeResult } from '../lib/report';

const upstream = require('openhps-upstream');

const N = Number(process.argv[2] ?? 100000);

interface Result {
    name: string;
    fps: number;
    retainedPerFrame: number;
    peakPerFrame: number;
}

async function run(lib: any, name: string, frames: number): Promise<Result> {
    let received = 0;
    let done!: () => void;
    const finished = new Promise<void>((r) => (done = r));
    const source = new lib.CallbackSourceNode(() => undefined);
    const mk = () => new lib.CallbackNode((frame: any) => frame);
    const sink = new lib.CallbackSinkNode(() => {
        if (++received === frames) done();
    });
    const model = await lib.ModelBuilder.create().from(source).via(mk()).via(mk()).via(mk()).to(sink).build();
    const object = new lib.DataObject('bench');
    gc();
    const before = process.memoryUsage().heapUsed;
    let peak = before;
    const start = process.hrtime.bigint();
    for (let i = 0; i < frames; i++) {
        await source.push(new lib.DataFrame(object));
        if ((i & 1023) === 0) peak = Math.max(peak, process.memoryUsage().heapUsed);
    }
    await finished;
    const seconds = Number(process.hrtime.bigint() - start) / 1e9;
    peak = Math.max(peak, process.memoryUsage().heapUsed);
    gc();
    const after = process.memoryUsage().heapUsed;
    await model.emitAsync?.('destroy');
    await model.destroy?.();
    return { name, fps: frames / seconds, retainedPerFrame: (after - before) / frames, peakPerFrame: (peak - before) / frames };
}

async function main() {
    console.log(`throughput: ${N} frames, source -> 3 processing nodes -> sink`);
    console.log(`machine: ${machine()}`);
    // warm up both, then measure alternately
    await run(ours, 'warm', 5000);
    await run(upstream, 'warm', 5000);
    const results: Result[] = [];
    for (let round = 0; round < 2; round++) {
        results.push(await run(ours, 'this project', N));
        results.push(await run(upstream, 'upstream 1.0.16', N));
    }
    const best = (name: string) => results.filter((r) => r.name === name).sort((a, b) => b.fps - a.fps)[0];
    const a = best('this project');
    const b = best('upstream 1.0.16');
    console.log(
        table([
            ['implementation', 'frames/s', 'retained B/frame', 'peak heap B/frame'],
            [a.name, a.fps, a.retainedPerFrame, a.peakPerFrame],
            [b.name, b.fps, b.retainedPerFrame, b.peakPerFrame],
        ]),
    );
    console.log(`ratio (this project / upstream): ${(a.fps / b.fps).toFixed(2)}x frames/s`);
    writeResult('throughput', { frames: N, results: [a, b], ratio: a.fps / b.fps });
    process.exit(0);
}

main().catch((e) => {
    console.error(e);
    process.exit(1);
});

/**
 * The paper's WorkerNode benchmark (Table 2), on this machine: a processing node computes 5000
 * primes per frame; frames carry a source object with a position, velocity and orientation.
 * Sequential (the node on the main thread), then a WorkerNode with 1, 2, ... os.cpus().length
 * workers; frames per second received by the sink, error (relative standard deviation over the
 * rounds), speed-up versus sequential (mean of the per-round ratios). The same runs on the
 * published upstream package (@openhps/core@1.0.16, installed under the alias "openhps-upstream"),
 * side by side in one run. Also: model start-up time (build() of the model with its worker pool)
 * and the per-frame dispatch overhead with a trivial node. See README.md for the method.
 *
 *   npm run bench -- worker [frames per run] [rounds]
 *
 * Each round runs every configuration of one implementation in a child process of its own, one
 * implementation after the other, so neither implementation's threads, globals or heap affect
 * the other's runs. BENCH_ONLY=this|upstream runs one of them; BENCH_WORKER_OPTIONS='{"...":...}'
 * adds options to this project's WorkerNode (for experiments).
 *
 * Writes benchmarks/results/worker.json and benchmarks/results/worker.svg.
 */
import * as os from 'os';
import * as fs from 'fs';
import * as path from 'path';
import { spawnSync } from 'child_process';
import * as ours from '@openhps/core';
import { gc, machine, table, writeResult } from '../lib/report';
const upstream = require('openhps-upstream');
const { primes } = require('./primes.js');

const FRAMES = Number(process.argv[2] ?? 3000);
const RUNS = Number(process.argv[3] ?? 5);
const PRIMES = 5000;
const TRIVIAL_FRAMES = 20000;
const LATENCY_FRAMES = 1000;
const CPUS = os.cpus().length;
/** Extra options for this project's WorkerNode (BENCH_WORKER_OPTIONS, JSON), for experiments. */
const EXTRA_OPTIONS: Record<string, unknown> = JSON.parse(process.env.BENCH_WORKER_OPTIONS ?? '{}');

type Lib = any;
interface Impl {
    name: string;
    lib: Lib;
    core: string;
}

const IMPLS: Impl[] = [
    { name: 'this project', lib: ours, core: require.resolve('@openhps/core') },
    { name: 'upstream 1.0.16', lib: upstream, core: require.resolve('openhps-upstream') },
].filter((i) => !process.env.BENCH_ONLY || i.name.startsWith(process.env.BENCH_ONLY)); // BENCH_ONLY=this|upstream for diagnosis

/**
 * The worker graph: one processing node that computes `count` primes per frame. Evaluated in every
 * worker (an arrow function: upstream evaluates the source with `eval`, which needs an expression).
 */
const workerBuilder = (builder: any, _modelBuilder: any, args: { core: string; primes: string; count: number }): void => {
    const core = require(args.core);
    const work = require(args.primes);
    const count = args.count;
    builder.via(
        new core.CallbackNode((frame: any) => {
            if (count > 0) work.primes(count);
            return frame;
        }),
    );
};

/** A frame with a source object that has a position, a velocity and an orientation. */
function makeFrame(lib: Lib, i: number): any {
    const object = new lib.DataObject(`bench-${i % 16}`, 'benchmark object');
    const position = new lib.Absolute3DPosition(1 + i, 2, 3);
    position.velocity.linear = new lib.LinearVelocity(0.1, 0.2, 0.3);
    position.velocity.angular = new lib.AngularVelocity(0.01, 0.02, 0.03);
    position.orientation = new lib.Orientation(0, 0, Math.SQRT1_2, Math.SQRT1_2);
    object.setPosition(position);
    return new lib.DataFrame(object);
}

interface Setup {
    model: any;
    source: any;
    startupMs: number;
    expect(n: number): Promise<void>;
}

/** Build source -> (node | WorkerNode) -> sink. `workers` 0 means the node runs on the main thread. */
async function setup(impl: Impl, workers: number, count: number, options: Record<string, unknown> = {}): Promise<Setup> {
    const { lib } = impl;
    let received = 0;
    let target = Infinity;
    let resolve: () => void = () => undefined;
    const source = new lib.CallbackSourceNode(() => undefined);
    const sink = new lib.CallbackSinkNode(() => {
        if (++received >= target) resolve();
    });
    const node =
        workers === 0
            ? new lib.CallbackNode((frame: any) => {
                  if (count > 0) primes(count);
                  return frame;
              })
            : new lib.WorkerNode(workerBuilder, {
                  poolSize: workers,
                  args: { core: impl.core, primes: require.resolve('./primes.js'), count },
                  ...options,
              });
    const t0 = process.hrtime.bigint();
    const model = await lib.ModelBuilder.create().from(source).via(node).to(sink).build();
    const startupMs = Number(process.hrtime.bigint() - t0) / 1e6;
    return {
        model,
        source,
        startupMs,
        expect(n: number) {
            received = 0;
            target = n;
            return new Promise<void>((r) => (resolve = r));
        },
    };
}

/** CPU time this process used during the last throughput run, as a share of one core (100 = one core busy). */
let lastCpuShare = 0;

/** Push `n` frames as fast as the source takes them; frames per second until the sink has all. */
async function throughput(impl: Impl, s: Setup, n: number): Promise<number> {
    const frames = Array.from({ length: n }, (_, i) => makeFrame(impl.lib, i));
    gc();
    const done = s.expect(n);
    const cpu0 = process.cpuUsage();
    const t0 = process.hrtime.bigint();
    for (const f of frames) s.source.push(f);
    await done;
    const seconds = Number(process.hrtime.bigint() - t0) / 1e9;
    const cpu = process.cpuUsage(cpu0);
    lastCpuShare = ((cpu.user + cpu.system) / 1e6 / seconds) * 100;
    return n / seconds;
}

/** One frame at a time: mean microseconds from push until the sink has it. */
async function latency(impl: Impl, s: Setup, n: number): Promise<number> {
    const frames = Array.from({ length: n }, (_, i) => makeFrame(impl.lib, i));
    const t0 = process.hrtime.bigint();
    for (const f of frames) {
        const done = s.expect(1);
        s.source.push(f);
        await done;
    }
    return Number(process.hrtime.bigint() - t0) / 1e3 / n;
}

async function teardown(s: Setup): Promise<void> {
    if (typeof s.model.destroy === 'function') await s.model.destroy();
    else await s.model.emitAsync?.('destroy');
}

interface Row {
    implementation: string;
    workers: number; // 0 = sequential
    fps: number;
    errorPct: number;
    speedup: number;
    /** Mean time to build the model with its worker pool, in ms. */
    startupMs: number;
    runs: number[];
    /** CPU this process got during each run, in % of one core (all threads). */
    cpu: number[];
}

function stats(values: number[]): { mean: number; rsd: number } {
    const mean = values.reduce((a, b) => a + b, 0) / values.length;
    const sd = Math.sqrt(values.reduce((a, b) => a + (b - mean) ** 2, 0) / Math.max(1, values.length - 1));
    return { mean, rsd: (sd / mean) * 100 };
}

/** One round of Table 2 for one implementation (run in a child process): every configuration in turn. */
async function tableRound(impl: Impl): Promise<RoundResult[]> {
    const out: RoundResult[] = [];
    for (let workers = 0; workers <= CPUS; workers++) {
        const s = await setup(impl, workers, PRIMES, workers > 0 && impl.lib === ours ? EXTRA_OPTIONS : {});
        await throughput(impl, s, Math.max(50, Math.round(FRAMES / 2))); // warm-up: compiled code settles
        const fps = await throughput(impl, s, FRAMES);
        out.push({ workers, fps, cpu: lastCpuShare, startupMs: s.startupMs });
        await teardown(s);
    }
    return out;
}

interface RoundResult {
    workers: number;
    fps: number;
    cpu: number;
    startupMs: number;
}

/**
 * The ceiling: the bare computation (no frames, no messages) on k threads at once, as a multiple
 * of one thread. Worker threads that only compute and post one number at the end.
 */
async function bareScaling(k: number, n: number): Promise<number> {
    const { Worker } = await import('worker_threads');
    const code = `const { primes } = require(${JSON.stringify(require.resolve('./primes.js'))});
const { parentPort } = require('worker_threads');
for (let i = 0; i < 100; i++) primes(${PRIMES});
parentPort.postMessage('warm');
parentPort.once('message', () => { for (let i = 0; i < ${n}; i++) primes(${PRIMES}); parentPort.postMessage('done'); });`;
    const workers = Array.from({ length: k }, () => new Worker(code, { eval: true, execArgv: [] }));
    await Promise.all(workers.map((w) => new Promise((r) => w.once('message', r))));
    const t0 = process.hrtime.bigint();
    await Promise.all(workers.map((w) => new Promise((r) => (w.once('message', r), w.postMessage('go')))));
    const seconds = Number(process.hrtime.bigint() - t0) / 1e9;
    await Promise.all(workers.map((w) => w.terminate()));
    return (k * n) / seconds;
}

/** Busy CPU time of the whole machine so far, in ms (Linux /proc/stat), or undefined elsewhere. */
function machineBusyMs(): number | undefined {
    try {
        const f = fs.readFileSync('/proc/stat', 'utf8').split('\n')[0].trim().split(/\s+/).slice(1).map(Number);
        // user nice system idle iowait irq softirq steal: everything but idle and iowait, in USER_HZ (1/100 s)
        return (f[0] + f[1] + f[2] + f[5] + f[6] + (f[7] ?? 0)) * 10;
    } catch {
        return undefined;
    }
}

/** CPU that other processes use right now, in cores (sampled over `ms`). */
function othersLoad(ms: number): number {
    const b0 = machineBusyMs();
    if (b0 === undefined) return 0;
    const c0 = process.cpuUsage();
    const t0 = Date.now();
    while (Date.now() - t0 < ms) Atomics.wait(new Int32Array(new SharedArrayBuffer(4)), 0, 0, 20);
    const own = process.cpuUsage(c0);
    return Math.max(0, (machineBusyMs()! - b0 - (own.user + own.system) / 1000) / (Date.now() - t0));
}

/** Wait (up to a minute) until other processes use less than `quiet` cores. */
function waitForQuiet(quiet = 0.15): number {
    let load = othersLoad(1000);
    for (let i = 0; i < 30 && load > quiet; i++) load = othersLoad(2000);
    return load;
}

/** The CPU other processes used while a child ran, in cores, next to the child's result. */
interface ChildRun<T> {
    result: T;
    others: number;
}

/** Run this benchmark in a child process for one task; its last output line is the JSON result. */
function child<T>(task: string, impl: Impl): ChildRun<T> {
    const b0 = machineBusyMs();
    const t0 = Date.now();
    const r = spawnSync(process.execPath, [...process.execArgv, __filename, String(FRAMES), String(RUNS)], {
        env: { ...process.env, WORKER_BENCH_TASK: task, WORKER_BENCH_IMPL: impl.name },
        encoding: 'utf8',
        maxBuffer: 64 * 1024 * 1024,
    });
    const wall = Date.now() - t0;
    const line = (r.stdout ?? '').trim().split('\n').pop() ?? '';
    if (r.status !== 0 || !line.startsWith('RESULT ')) {
        process.stderr.write(r.stdout ?? '');
        process.stderr.write(r.stderr ?? '');
        throw new Error(`benchmark child (${task}, ${impl.name}) failed with status ${r.status}`);
    }
    const { result, cpuMs } = JSON.parse(line.slice('RESULT '.length)) as { result: T; cpuMs: number };
    const others = b0 === undefined ? 0 : Math.max(0, (machineBusyMs()! - b0 - cpuMs) / wall);
    return { result, others };
}

/** Rounds in which other processes used more than this many cores are repeated. */
const DISTURBED = 0.15;
let disturbedRounds = 0;

/**
 * Table 2: `RUNS` rounds; in each, every implementation runs all its configurations in a fresh
 * process. A round starts when the machine is quiet, and is repeated (up to `RUNS` times in all)
 * when other processes used more than 0.15 cores meanwhile, so that the table measures the
 * WorkerNode rather than the neighbours.
 */
function table2(): Row[] {
    const runs = new Map<string, RoundResult[]>(); // `${impl}/${workers}` -> one result per round
    for (let r = 0, attempts = 0; r < RUNS; attempts++) {
        const ambient = waitForQuiet(DISTURBED);
        const line: string[] = [];
        const results: [Impl, RoundResult[]][] = [];
        let others = 0;
        for (const impl of IMPLS) {
            const c = child<RoundResult[]>('table', impl);
            others = Math.max(others, c.others);
            results.push([impl, c.result]);
            for (const res of c.result)
                line.push(
                    `${impl.lib === ours ? 'ours' : 'up'} ${label(res.workers)} ${res.fps.toFixed(0)} fps (${res.cpu.toFixed(0)}% cpu)`,
                );
        }
        const disturbed = others > DISTURBED && attempts < 2 * RUNS - 1;
        console.log(
            `  round ${r + 1}${disturbed ? ' (disturbed: repeated)' : ''}: ${line.join(', ')}; other processes ${others.toFixed(2)} cores (before: ${ambient.toFixed(2)})`,
        );
        if (disturbed) {
            disturbedRounds++;
            continue;
        }
        for (const [impl, list] of results) {
            for (const res of list) {
                const key = `${impl.name}/${res.workers}`;
                runs.set(key, [...(runs.get(key) ?? []), res]);
            }
        }
        r++;
    }
    const rows: Row[] = [];
    for (const impl of IMPLS) {
        const seq = runs.get(`${impl.name}/0`)!;
        for (let workers = 0; workers <= CPUS; workers++) {
            const list = runs.get(`${impl.name}/${workers}`)!;
            const { mean, rsd } = stats(list.map((x) => x.fps));
            rows.push({
                implementation: impl.name,
                workers,
                fps: mean,
                errorPct: rsd,
                speedup: stats(list.map((x, k) => x.fps / seq[k].fps)).mean,
                startupMs: stats(list.map((x) => x.startupMs)).mean,
                runs: list.map((x) => x.fps),
                cpu: list.map((x) => x.cpu),
            });
        }
    }
    return rows;
}

/** Dispatch overhead with a trivial node, for one implementation (run in a child process). */
async function overheadOf(impl: Impl): Promise<Overhead[]> {
    const out: Overhead[] = [];
    const configs: [string, number, Record<string, unknown>][] = [
        ['sequential', 0, {}],
        ['1 worker', 1, {}],
    ];
    if (impl.lib === ours) configs.push(['1 worker, workerConcurrency 32', 1, { workerConcurrency: 32 }]);
    let seqUs = 0;
    for (const [config, workers, options] of configs) {
        const s = await setup(impl, workers, 0, workers > 0 && impl.lib === ours ? { ...EXTRA_OPTIONS, ...options } : options);
        const warm = await throughput(impl, s, 500); // warm-up, and about how fast it is
        const n = Math.max(1000, Math.min(TRIVIAL_FRAMES, Math.round(warm * 2))); // about two seconds per run
        const fps = Math.max(await throughput(impl, s, n), await throughput(impl, s, n));
        await latency(impl, s, 100);
        const latencyUs = await latency(impl, s, Math.min(LATENCY_FRAMES, Math.max(200, Math.round(warm)))); // about a second
        await teardown(s);
        const us = 1e6 / fps;
        if (workers === 0) seqUs = us;
        out.push({ implementation: impl.name, config, frames: n, fps, usPerFrame: us, overheadUs: us - seqUs, latencyUs });
    }
    return out;
}

function dispatchOverhead(): Overhead[] {
    const out: Overhead[] = [];
    for (const impl of IMPLS) {
        waitForQuiet(DISTURBED);
        for (const o of child<Overhead[]>('overhead', impl).result) {
            out.push(o);
            console.log(
                `  ${impl.name.padEnd(16)} trivial node, ${o.config} (${o.frames} frames): ${o.fps.toFixed(0)} fps, ${o.usPerFrame.toFixed(1)} µs/frame, round trip ${o.latencyUs.toFixed(0)} µs`,
            );
        }
    }
    return out;
}

/** A grouped bar chart of frames/s per configuration, with error bars and speed-ups. */
function svg(rows: Row[], title: string): string {
    const W = 760,
        H = 420,
        left = 70,
        right = 20,
        top = 50,
        bottom = 60;
    const configs = Array.from(new Set(rows.map((r) => r.workers))).sort((a, b) => a - b);
    const max = Math.max(...rows.map((r) => r.fps * (1 + r.errorPct / 100))) * 1.15;
    const step = niceStep(max / 5);
    const yMax = Math.ceil(max / step) * step;
    const y = (v: number) => top + (H - top - bottom) * (1 - v / yMax);
    const groupW = (W - left - right) / configs.length;
    const barW = Math.min(60, (groupW - 20) / IMPLS.length);
    const colors = ['#1f77b4', '#ff7f0e'];
    const parts: string[] = [];
    parts.push(
        `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="sans-serif" font-size="12">`,
    );
    parts.push(`<rect width="${W}" height="${H}" fill="white"/>`);
    parts.push(`<text x="${W / 2}" y="22" text-anchor="middle" font-size="15" font-weight="bold">${esc(title)}</text>`);
    for (let v = 0; v <= yMax + 1e-9; v += step) {
        parts.push(`<line x1="${left}" x2="${W - right}" y1="${y(v)}" y2="${y(v)}" stroke="#ddd"/>`);
        parts.push(`<text x="${left - 6}" y="${y(v) + 4}" text-anchor="end">${Math.round(v)}</text>`);
    }
    parts.push(`<text transform="translate(18 ${(top + H - bottom) / 2}) rotate(-90)" text-anchor="middle">frames per second</text>`);
    configs.forEach((c, gi) => {
        const gx = left + gi * groupW + (groupW - barW * IMPLS.length) / 2;
        IMPLS.forEach((impl, ii) => {
            const r = rows.find((x) => x.workers === c && x.implementation === impl.name);
            if (!r) return;
            const x = gx + ii * barW;
            const err = (r.fps * r.errorPct) / 100;
            parts.push(
                `<rect x="${x + 2}" y="${y(r.fps)}" width="${barW - 4}" height="${y(0) - y(r.fps)}" fill="${colors[ii]}"><title>${esc(`${impl.name}, ${label(c)}: ${r.fps.toFixed(1)} fps ± ${r.errorPct.toFixed(2)}%`)}</title></rect>`,
            );
            parts.push(
                `<line x1="${x + barW / 2}" x2="${x + barW / 2}" y1="${y(r.fps + err)}" y2="${y(Math.max(0, r.fps - err))}" stroke="black"/>`,
            );
            if (c > 0)
                parts.push(
                    `<text x="${x + barW / 2}" y="${y(r.fps + err) - 5}" text-anchor="middle" font-size="11">${r.speedup.toFixed(2)}x</text>`,
                );
        });
        parts.push(`<text x="${left + gi * groupW + groupW / 2}" y="${H - bottom + 18}" text-anchor="middle">${label(c)}</text>`);
    });
    parts.push(`<line x1="${left}" x2="${W - right}" y1="${y(0)}" y2="${y(0)}" stroke="black"/>`);
    parts.push(
        `<text x="${(left + W - right) / 2}" y="${H - bottom + 38}" text-anchor="middle">workers (speed-up versus sequential above the bars)</text>`,
    );
    IMPLS.forEach((impl, ii) => {
        parts.push(`<rect x="${left + 10 + ii * 170}" y="34" width="12" height="12" fill="${colors[ii]}"/>`);
        parts.push(`<text x="${left + 27 + ii * 170}" y="44">${esc(impl.name)}</text>`);
    });
    parts.push('</svg>');
    return parts.join('\n');
}

function label(workers: number): string {
    return workers === 0 ? 'sequential' : String(workers);
}

function niceStep(raw: number): number {
    const p = 10 ** Math.floor(Math.log10(raw));
    for (const m of [1, 2, 5, 10]) if (raw <= m * p) return m * p;
    return 10 * p;
}

function esc(s: string): string {
    return s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
}

async function main(): Promise<void> {
    console.log(`worker: ${PRIMES} primes per frame, ${FRAMES} frames per run, ${RUNS} runs per configuration, 1..${CPUS} workers`);
    const loadStart = os.loadavg();
    console.log(`machine: ${machine()}; load average at start ${loadStart.map((l) => l.toFixed(2)).join(' ')}`);
    const t = process.hrtime.bigint();
    primes(PRIMES);
    const bare = 1e9 / Number(process.hrtime.bigint() - t);
    let n = 0;
    const t1 = process.hrtime.bigint();
    while (Number(process.hrtime.bigint() - t1) < 1e9) {
        primes(PRIMES);
        n++;
    }
    console.log(`${PRIMES} primes without frames: ${n} per second (first call ${bare.toFixed(0)}/s)`);

    waitForQuiet(DISTURBED);
    const ceiling: { threads: number; perSecond: number; scaling: number }[] = [];
    for (let k = 1; k <= CPUS; k++) {
        const perSecond = await bareScaling(k, 500);
        ceiling.push({ threads: k, perSecond, scaling: ceiling.length === 0 ? 1 : perSecond / ceiling[0].perSecond });
    }
    console.log(
        `bare computation on k threads at once (the ceiling for k workers): ${ceiling.map((b) => `${b.threads}: ${b.perSecond.toFixed(0)}/s (${b.scaling.toFixed(2)}x)`).join(', ')}`,
    );

    console.log('\nTable 2 (frames/s received by the sink):');
    const rows = table2();
    console.log('\nper-frame dispatch overhead, trivial node:');
    const overhead = dispatchOverhead();
    const loadEnd = os.loadavg();

    const header = ['#workers', ...IMPLS.flatMap((i) => [`${i.name} FPS`, 'error', 'speed-up', 'cpu %', 'start-up ms'])];
    const body = Array.from(new Set(rows.map((r) => r.workers))).map((w) => [
        label(w),
        ...IMPLS.flatMap((i) => {
            const r = rows.find((x) => x.workers === w && x.implementation === i.name)!;
            return [
                r.fps,
                `${r.errorPct.toFixed(2)}%`,
                w === 0 ? '-' : r.speedup.toFixed(2),
                stats(r.cpu).mean.toFixed(0),
                r.startupMs.toFixed(0),
            ];
        }),
    ]);
    console.log(`\nWorkerNode benchmark, ${PRIMES} primes per frame (machine: ${machine()})`);
    console.log(
        `cpu % = CPU time the benchmark process got during a run, in % of one core (${CPUS * 100}% = every core); less than the workers + main thread need means other processes took the rest`,
    );
    console.log(table([header, ...body]));
    console.log(
        '\nDispatch overhead with a trivial node (µs per frame at full throughput; overhead = minus sequential; round trip = one frame at a time)',
    );
    console.log(
        table([
            ['implementation', 'configuration', 'frames/s', 'µs/frame', 'overhead µs', 'round trip µs'],
            ...overhead.map((o) => [o.implementation, o.config, o.fps, o.usPerFrame, o.overheadUs, o.latencyUs]),
        ]),
    );
    const mine = (w: number) => rows.find((r) => r.implementation === IMPLS[0].name && r.workers === w);
    const up = (w: number) => rows.find((r) => r.implementation === IMPLS[1]?.name && r.workers === w);
    const targets = {
        oneWorkerVsSequential: mine(1)!.speedup,
        oneWorkerTarget: 0.97,
        twoWorkersVsSequential: mine(2)?.speedup,
        twoWorkersTarget: 1.8,
    };
    console.log(
        `\ntargets: 1 worker ${targets.oneWorkerVsSequential.toFixed(3)}x sequential (target >= 0.97)` +
            (targets.twoWorkersVsSequential !== undefined
                ? `, 2 workers ${targets.twoWorkersVsSequential.toFixed(3)}x (target >= 1.8)`
                : ''),
    );
    const ratios =
        IMPLS.length < 2
            ? []
            : Array.from(new Set(rows.map((r) => r.workers))).map((w) => ({ workers: w, ratio: mine(w)!.fps / up(w)!.fps }));
    console.log(`ratio (this project / upstream) frames/s: ${ratios.map((r) => `${label(r.workers)} ${r.ratio.toFixed(2)}x`).join(', ')}`);
    const ceiling2 = ceiling.find((b) => b.threads === 2)?.scaling;
    if (ceiling2 !== undefined)
        console.log(`ceiling: the bare computation on 2 threads runs ${ceiling2.toFixed(2)}x one thread on this machine`);
    console.log(`rounds repeated because other processes used more than ${DISTURBED} cores meanwhile: ${disturbedRounds}`);
    console.log(
        `load average at end ${loadEnd.map((l) => l.toFixed(2)).join(' ')} (other processes on this machine share its ${CPUS} cores)`,
    );

    const file = writeResult('worker', {
        primesPerFrame: PRIMES,
        framesPerRun: FRAMES,
        runs: RUNS,
        bareComputationsPerSecond: n,
        bareScaling: ceiling,
        error: 'relative standard deviation of frames/s over the runs',
        loadAverage: { start: loadStart, end: loadEnd },
        disturbedRoundsRepeated: disturbedRounds,
        table: rows,
        dispatchOverhead: overhead,
        targets,
        ratios,
    });
    const svgFile = path.join(path.dirname(file), 'worker.svg');
    fs.writeFileSync(svgFile, svg(rows, `WorkerNode benchmark: ${PRIMES} primes per frame (${CPUS} cores, Node ${process.version})`));
    console.log(`wrote ${file} and ${svgFile}`);
    process.exit(0);
}

/** In a child process: run one task and print its result as the last line. */
async function childMain(task: string, implName: string): Promise<void> {
    const impl = IMPLS.find((i) => i.name === implName)!;
    const result = task === 'table' ? await tableRound(impl) : await overheadOf(impl);
    const cpu = process.cpuUsage();
    process.stdout.write(`\nRESULT ${JSON.stringify({ result, cpuMs: (cpu.user + cpu.system) / 1000 })}\n`);
    process.exit(0);
}

(process.env.WORKER_BENCH_TASK ? childMain(process.env.WORKER_BENCH_TASK, process.env.WORKER_BENCH_IMPL ?? '') : main()).catch((e) => {
    console.error(e);
    process.exit(1);
});

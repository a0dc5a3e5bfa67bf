import * as fs from 'fs';
import * as path from 'path';
import {
    VirtualTimeService, TimeService, Logger, CallbackSinkNode, DataFrame, LengthUnit, ReferenceSpace, GraphBuilder, Model, SinkNode, TimeUnit, Service,
} from '@openhps/core';
import {
    InProcessTransport, SpheroDriver, SpheroMiniSimulator, SpheroSensorSource, SpheroInputSource, SpheroSensorEvent,
    SpheroTransport, SerialTransport, BleTransport,
} from '@openhps/sphero';
import { CSVDataSink } from '@openhps/csv';
import { buildDemoModel, spheroSpace, SourceName, ALL_SOURCES, SPHERO } from './model';
import { spiralCommands, totalDuration, RollCommand } from './trajectory';
import { ReplayDriver, DetectionReplaySource, Detection } from './replay';
import { Track, BlindSpot, inBlindSpot, keyPoints, trackError, recoveryTime, median } from './evaluation';
import { VideoSetup, VideoMapping } from './video';
import { AREA, START, BLIND_SPOTS } from './floor';
import { buildEstimatorModel, estimatorTrackSink, EstimatorConfig, DEFAULT_CONFIG } from './estimator';
export { AREA, START, BLIND_SPOTS };

/** Options of a demonstrator run. */
export interface DemoOptions {
    /** Seed of every noise source. Default 42. */
    seed?: number;
    /** Stop after this much of the trajectory, ms. Default: the whole trajectory (about 96 s). */
    duration?: number;
    /** Output folder (position.csv, report.md, plots). Default `out`. */
    out?: string;
    /** Run on the wall clock instead of virtual time. */
    realtime?: boolean;
    /** `sim` (default), `ble`, or `serial:PATH`. */
    sphero?: string;
    /** `sim` (default), `none`, a video file or a camera device. */
    camera?: string;
    /** Draw the plots. Default true. */
    plots?: boolean;
    /** Also run the evaluation variants. Default true. */
    variants?: boolean;
    /** Also run the state estimator's variants (the second table). Default true. */
    estimator?: boolean;
    /** Called with progress (virtual ms done, ms total, frames fused). */
    onProgress?: (done: number, total: number, frames: number, phase: string) => void;
    /** Video parts (given by the CLI; tests may inject them). */
    video?: VideoSetup;
    /** Extra services of the live run's model (`--live` adds a TrajectoryService for the replay). */
    services?: Service[];
    /** Called with the live run's model once it is built, before it runs (`--live` attaches the view). */
    onModel?: (model: Model) => void;
}

/** One row of the evaluation table. */
export interface ResultRow {
    name: string;
    sources: SourceName[];
    blind?: BlindSpot;
    track: Track;
    vsFused: { avg: number; max: number };
    vsTruth?: { avg: number; max: number };
    recovery?: { worst: number; exits: number };
    /** The video mapping of the row's detections, for rows that use video. */
    mapping?: VideoMapping;
}

/** What a run produced. */
export interface DemoResult {
    seed: number;
    duration: number;
    commands: RollCommand[];
    truth?: Track;
    rows: ResultRow[];
    /** The state estimator's rows (the second table), if run. */
    estimatorRows: ResultRow[];
    /** The video mapping of the run (undefined without a camera). */
    mapping?: VideoMapping;
    /**
     * The same detections through the other video mapping (when the camera's pose is known): the
     * video source alone and the estimator with all sources.
     */
    otherMapping?: { mapping: VideoMapping; rows: ResultRow[] };
    files: string[];
    detections: number;
    sensorSamples: number;
    wallMs: number;
    /** Wall time of each phase, ms. */
    phases: Record<string, number>;
}

/** What the live run records for the replays. */
export interface Recording {
    sensor: SpheroSensorEvent[];
    detections: Detection[];
    commands: { t: number; command: RollCommand }[];
    start: number;
    end: number;
}

function trackSink(track: Track): CallbackSinkNode {
    return new CallbackSinkNode((frame) => {
        for (const f of Array.isArray(frame) ? frame : [frame]) {
            const p = f.getObjectByUID(SPHERO)?.getPosition();
            if (!p) continue;
            const v = p.toVector3(LengthUnit.CENTIMETER);
            track.push({ t: f.createdTimestamp, x: v.x, y: v.y });
        }
    });
}

/** Advance virtual time until `promise` settles (real time: just wait). */
async function drive(time: TimeService, promise: Promise<unknown>, step: number, onStep?: () => void): Promise<void> {
    let done = false;
    let failure: unknown;
    promise.then(() => (done = true), (e) => { failure = e; done = true; });
    if (!(time instanceof VirtualTimeService)) {
        while (!done) {
            await new Promise((r) => setTimeout(r, 100));
            onStep?.();
        }
    } else {
        while (!done) {
            await time.advance(step);
            onStep?.();
        }
    }
    if (failure) throw failure;
}

async function connectSphero(spec: string, clock: TimeService, seed: number): Promise<{ driver: SpheroDriver; sim?: SpheroMiniSimulator }> {
    const quiet: Logger = (level, message) => {
        if (level === 'error') console.error(message);
    };
    if (spec === 'sim') {
        const [host, toy] = InProcessTransport.pair({ delivery: 'microtask' });
        const sim = new SpheroMiniSimulator({ clock, seed, logger: quiet });
        sim.attach(toy);
        return { driver: new SpheroDriver(host, { clock, logger: quiet }), sim };
    }
    let transport: SpheroTransport;
    if (spec === 'ble') transport = await BleTransport.connect({ name: 'SM-' });
    else if (spec.startsWith('serial:')) transport = await SerialTransport.open({ path: spec.slice('serial:'.length) });
    else throw new Error(`unknown --sphero "${spec}"`);
    return { driver: new SpheroDriver(transport, { clock }) };
}

/**
 * The live run: the paper's model with all four sources on the (simulated) hardware: the input
 * source drives the toy over the Sphero wire protocol, its streamed sensors come back through
 * the driver, the camera renders what it sees and the video shape detects the ball. Everything
 * the sources received is recorded for the evaluation variants.
 */
export async function runLive(options: Required<Pick<DemoOptions, 'seed' | 'sphero' | 'out'>> & DemoOptions, commands: RollCommand[], total: number) {
    const time: TimeService = options.realtime ? new TimeService() : new VirtualTimeService();
    // the model's TimeService (milliseconds) is the toy's clock as well
    const { driver, sim } = await connectSphero(options.sphero, time, options.seed);
    const recording: Recording = { sensor: [], detections: [], commands: [], start: 0, end: 0 };
    driver.on('sensor', (e: SpheroSensorEvent) => recording.sensor.push(e));
    const global = new ReferenceSpace(undefined, 'global');
    const space = spheroSpace(global, START);
    const sensor = new SpheroSensorSource({ driver, intervalMs: 100, referenceSpace: space, name: 'sphero-sensors' });
    const input = new SpheroInputSource({ driver, referenceSpace: space, name: 'input-control', updateInterval: 50 });
    const fused: Track = [];
    fs.mkdirSync(options.out, { recursive: true });
    const csv = new CSVDataSink(path.join(options.out, 'position.csv'), [
        { id: 'timestamp', title: 'timestamp' },
        { id: 'x', title: 'x' },
        { id: 'y', title: 'y' },
    ], (frame: DataFrame) => {
        const v = frame.source!.getPosition()!.toVector3(LengthUnit.CENTIMETER);
        fused.push({ t: frame.createdTimestamp, x: v.x, y: v.y });
        return { timestamp: frame.createdTimestamp, x: v.x.toFixed(3), y: v.y.toFixed(3) };
    });
    const video = options.video ? await options.video.live(time, sim, (d) => recording.detections.push(d)) : undefined;
    const model = await buildDemoModel({
        time,
        referenceSpace: global,
        video: video?.shape,
        sensor,
        input,
        sink: csv,
        sources: video ? ALL_SOURCES : ALL_SOURCES.filter((s) => s !== 'video'),
        services: options.services,
    });
    options.onModel?.(model);
    recording.start = time.now();
    const driving = (async () => {
        await driver.wake();
        for (const command of commands) {
            recording.commands.push({ t: time.now(), command });
            await input.roll(command.speed, command.heading, command.duration);
        }
        await driver.stop();
    })();
    await drive(time, driving, 100, () => options.onProgress?.(time.now() - recording.start, total, fused.length, 'live'));
    if (time instanceof VirtualTimeService) await time.advance(500);
    recording.end = time.now();
    await model.destroy();
    await driver.close();
    await video?.close();
    const truth: Track | undefined = sim
        ? sim.groundTruth().map((g) => ({ t: g.timestamp, x: START.x + g.y * 100, y: START.y - g.x * 100 }))
        : undefined;
    return { fused, truth, recording };
}

/**
 * A variant: the recorded data replayed through a model with some of the sources, fused by the
 * paper's merge (default) or by the state estimator (with `config`, default the demo's own);
 * `detections` replaces the recorded video detections (e.g. the other mapping's).
 */
export async function runReplay(
    recording: Recording,
    sources: SourceName[],
    blind?: BlindSpot,
    fusion: 'merge' | 'estimator' = 'merge',
    detections: Detection[] = recording.detections,
    config?: EstimatorConfig,
): Promise<Track> {
    const time = new VirtualTimeService({ start: recording.start });
    const global = new ReferenceSpace(undefined, 'global');
    const space = spheroSpace(global, START);
    const track: Track = [];
    const sink: SinkNode = fusion === 'merge' ? trackSink(track) : estimatorTrackSink(track);
    const sensor = new SpheroSensorSource({ driver: new ReplayDriver(time, recording.sensor), intervalMs: 100, referenceSpace: space });
    // the estimator's control inputs take a frame's command as in force from the frame's time on:
    // they need each command's frame at its start (the merge keeps the paper's frames)
    const input = new SpheroInputSource({ referenceSpace: space, updateInterval: 50, announce: fusion === 'estimator' });
    const video = GraphBuilder.create()
        .from(new DetectionReplaySource(detections, blind ? (d) => inBlindSpot(blind, d) : undefined))
        .to('video');
    const parts = { time, referenceSpace: global, video, sensor, input, sink, sources };
    const model: Model = fusion === 'merge' ? await buildDemoModel(parts) : await buildEstimatorModel(parts, config);
    const driving = (async () => {
        if (!sources.includes('input') || (fusion === 'estimator' && !(config ?? DEFAULT_CONFIG).input && !(config ?? DEFAULT_CONFIG).lateral && !(config ?? DEFAULT_CONFIG).control && !(config ?? DEFAULT_CONFIG).heading)) return; // the input control is not an input of the estimator
        for (const { t, command } of recording.commands) {
            if (t > time.now()) await new Promise<void>((r) => time.setTimeout(r, t - time.now(), TimeUnit.MILLISECOND));
            await input.roll(command.speed, command.heading, command.duration);
        }
    })();
    await drive(time, driving, 100);
    await time.runUntil(recording.end);
    await model.destroy();
    return track;
}

/** The variants of the paper's table. */
export const VARIANTS: { name: string; sources: SourceName[]; blind?: keyof typeof BLIND_SPOTS }[] = [
    { name: 'input control only', sources: ['input'] },
    { name: 'internal position only', sources: ['internal'] },
    { name: 'dead reckoning only', sources: ['deadreckoning'] },
    { name: 'video source only', sources: ['video'] },
    { name: 'all sources excl. video', sources: ['input', 'internal', 'deadreckoning'] },
    { name: 'blind spot left', sources: ALL_SOURCES, blind: 'left' },
    { name: 'blind spot right', sources: ALL_SOURCES, blind: 'right' },
];

/** The state estimator's variants (the second table). */
export const ESTIMATOR_VARIANTS: { name: string; sources: SourceName[]; blind?: keyof typeof BLIND_SPOTS }[] = [
    { name: 'all sources', sources: ALL_SOURCES },
    { name: 'all sources excl. video', sources: ['input', 'internal', 'deadreckoning'] },
    { name: 'blind spot left', sources: ALL_SOURCES, blind: 'left' },
    { name: 'blind spot right', sources: ALL_SOURCES, blind: 'right' },
];

/** Run the demonstrator: the live run, the variants, the evaluation and the output files. */
export async function runDemo(opts: DemoOptions = {}): Promise<DemoResult> {
    const started = Date.now();
    const options = { seed: 42, sphero: 'sim', out: 'out', ...opts };
    const commands = spiralCommands({ maxDuration: options.duration });
    const total = totalDuration(commands);
    const phases: Record<string, number> = {};
    let mark = Date.now();
    const lap = (name: string) => {
        const now = Date.now();
        phases[name] = now - mark;
        mark = now;
    };
    const live = await runLive(options, commands, total);
    lap('live run');
    const { recording, truth } = live;
    const start = recording.commands[0]?.t ?? recording.start;
    const points = keyPoints(start, start + total, 100);
    const rows: ResultRow[] = [];
    const mapping = options.video && recording.detections.length > 0 ? options.video.mapping : undefined;
    const row = (name: string, sources: SourceName[], track: Track, blind?: BlindSpot, rowMapping = mapping): ResultRow => {
        const r: ResultRow = { name, sources, blind, track, vsFused: trackError(track, live.fused, points) };
        if (sources.includes('video') && rowMapping) r.mapping = rowMapping;
        if (truth) r.vsTruth = trackError(track, truth, points);
        if (truth && blind) {
            const base = median(points.map((t) => trackError(live.fused, truth, [t]).avg));
            r.recovery = recoveryTime(track, truth, blind, Math.max(5, 2 * base));
        }
        return r;
    };
    rows.push(row('all sources', ALL_SOURCES, live.fused));
    if (options.variants !== false) {
        for (const v of VARIANTS) {
            if (v.sources.includes('video') && recording.detections.length === 0) continue;
            options.onProgress?.(0, 1, 0, v.name);
            const blind = v.blind ? BLIND_SPOTS[v.blind] : undefined;
            rows.push(row(v.name, v.sources, await runReplay(recording, v.sources, blind), blind));
        }
        lap('variants');
    }
    const estimatorRows: ResultRow[] = [];
    if (options.estimator !== false) {
        for (const v of ESTIMATOR_VARIANTS) {
            if (v.sources.includes('video') && recording.detections.length === 0) continue;
            options.onProgress?.(0, 1, 0, `estimator: ${v.name}`);
            const blind = v.blind ? BLIND_SPOTS[v.blind] : undefined;
            estimatorRows.push(row(v.name, v.sources, await runReplay(recording, v.sources, blind, 'estimator'), blind));
        }
        lap('estimator');
    }
    // the same blobs through the other mapping: the video source alone (its track is its detections) and the estimator
    let otherMapping: DemoResult['otherMapping'];
    const otherName = options.video?.otherMapping;
    if (otherName && options.variants !== false && recording.detections.length > 0 && recording.detections.every((d) => d.other)) {
        const other: Detection[] = recording.detections.map((d) => ({ t: d.t, ...d.other! }));
        const otherRows = [row('video source only', ['video'], other.map((d) => ({ t: d.t, x: d.x, y: d.y })), undefined, otherName)];
        if (options.estimator !== false) {
            options.onProgress?.(0, 1, 0, `estimator: all sources, ${otherName}`);
            otherRows.push(row('all sources (estimator)', ALL_SOURCES, await runReplay(recording, ALL_SOURCES, undefined, 'estimator', other), undefined, otherName));
        }
        otherMapping = { mapping: otherName, rows: otherRows };
        lap('other mapping');
    }
    const { writeOutputs } = await import('./report');
    const files = await writeOutputs(options.out, { options, rows, estimatorRows, otherMapping, truth, commands, total, recording }, options.plots !== false);
    lap('report and plots');
    return {
        seed: options.seed,
        duration: total,
        commands,
        truth,
        rows,
        estimatorRows,
        mapping,
        otherMapping,
        files: [path.join(options.out, 'position.csv'), ...files],
        detections: recording.detections.length,
        sensorSamples: recording.sensor.length,
        wallMs: Date.now() - started,
        phases,
    };
}

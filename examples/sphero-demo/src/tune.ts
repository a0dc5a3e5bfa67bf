/**
 * Tuning and evaluation harness of the demonstrator's estimator configuration.
 *
 *   node --conditions=openhps-src -r examples/ts-node-swc.js examples/sphero-demo/src/tune.ts record 100-109
 *   node ... tune.ts eval 100-109 [configName | JSON]
 *   node ... tune.ts report 1-5
 *
 * `record` runs the live run of each seed (simulated Sphero and camera, calibrated mapping, the
 * detections through both mappings) and caches the recording and ground truth in
 * `$TUNE_DIR` (default /tmp/openhps-tune). `eval` replays the cached recordings through the
 * estimator with the named configurations of CANDIDATES and prints the errors against ground
 * truth per seed and their mean (a JSON object is merged over UNTUNED_CONFIG). `report` prints
 * the seed table: the merge's and the estimator's rows against the best single and the
 * best non-video source. The demo's DEFAULT_CONFIG was chosen with `eval` on the
 * training seeds 100-109 only; seeds 1-5 and 42 are the test seeds that the README reports.
 */
import * as fs from 'fs';
import * as path from 'path';
import { runLive, runReplay, Recording } from './demo';
import { videoSetup } from './camera';
import { spiralCommands, totalDuration } from './trajectory';
import { Track, keyPoints, trackError, recoveryTime, median } from './evaluation';
import { BLIND_SPOTS } from './floor';
import { ALL_SOURCES, SourceName } from './model';
import { EstimatorConfig, UNTUNED_CONFIG, DEFAULT_CONFIG } from './estimator';
import type { Detection } from './replay';

const DIR = process.env.TUNE_DIR ?? '/tmp/openhps-tune';

/** The default before the commanded heading (the candidates up to controlOnlyFast were tried on it). */
const BEFORE_HEADING: EstimatorConfig = { ...DEFAULT_CONFIG, heading: false };

/** Named candidate configurations. */
export const CANDIDATES: Record<string, EstimatorConfig> = {
    untuned: UNTUNED_CONFIG,
    default: DEFAULT_CONFIG,
    // the default before the control input
    gatedOnly: { ...BEFORE_HEADING, control: undefined },
    // the commanded speed as a control input of the prediction (beside or instead of the gated
    // measurement). Training seeds 100-109, mean without video (default 1.95 cm, worst seed 2.23):
    // controlBeside 2.10, controlOnly 5.07, controlSlow 1.96, controlSlower 1.93, controlSlowest
    // 1.91 (worst seed 2.00), controlOnlyFast 7.74; the all-sources ratio and blind-spot maxima
    // are unchanged (0.312x, 1.51 / 2.13 cm) for the slow ones, worse for the others;
    // controlSlowest2 1.90 (worst 1.99), the best on the training seeds (these numbers are from
    // before the input control's frames were announced at each command's start, which brought
    // controlSlowest2 to 1.87 cm).
    controlBeside: { ...BEFORE_HEADING, control: { timeConstant: 0.15, processNoise: 0.01 } },
    controlOnly: { ...BEFORE_HEADING, input: false, control: { timeConstant: 0.15, processNoise: 0.01 } },
    controlSlow: { ...BEFORE_HEADING, control: { timeConstant: 0.3, processNoise: 0.01 } },
    controlSlower: { ...BEFORE_HEADING, control: { timeConstant: 0.6, processNoise: 0.002 } },
    controlSlowest: { ...BEFORE_HEADING, control: { timeConstant: 1.2, processNoise: 0.001 } },
    controlSlowest2: { ...BEFORE_HEADING, control: { timeConstant: 2.5, processNoise: 0.0005 } },
    controlOnlyFast: { ...BEFORE_HEADING, input: false, control: { timeConstant: 0.08, processNoise: 0.02 } },
    // the commanded heading as a control input too (a set point; the input control's frames
    // announced at each command's start). Training seeds 100-109 (controlSlowest2 with the
    // announced frames: 1.87 cm without video, 0.312x all sources, blind spots 1.51 / 2.13 cm):
    // heading 0.39 cm without video (0.251x, 1.49 / 1.70 cm); headingFast 0.36 (worst seed 0.43,
    // 0.250x, 1.49 / 1.63 cm): DEFAULT_CONFIG uses it; headingSlow 0.52 (0.285x, 1.48 / 2.07);
    // headingNoLimit 3.83 (1.83x, 6.9 / 6.8 cm, recovery 1980 ms: the toy turns at 360 deg/s, not
    // at once); headingNoise (a yaw process noise of 0.01 rad^2/s) 0.42 (0.254x, 1.50 / 1.69); headingAccel (the speed's control at the toy's 2 m/s^2
    // as well, beside the gated measurement) 2.38 (0.236x, 1.48 / 2.34); headingAccelOnly (the
    // same without the gated measurement) 1.69 (0.266x, 1.51 / 1.75). headingFast without the
    // announced frames (each command known 50 ms late): 1.92 cm without video, 0.690x with all
    // sources, blind spots 2.59 / 2.57 cm (a turn followed 50 ms late is worse than none).
    heading: { ...BEFORE_HEADING, heading: { timeConstant: 0.02, rateLimit: 2 * Math.PI } },
    headingFast: { ...BEFORE_HEADING, heading: { timeConstant: 0.005, rateLimit: 2 * Math.PI } },
    headingSlow: { ...BEFORE_HEADING, heading: { timeConstant: 0.05, rateLimit: 2 * Math.PI } },
    headingNoLimit: { ...BEFORE_HEADING, heading: { timeConstant: 0.05 } },
    headingNoise: { ...BEFORE_HEADING, heading: { timeConstant: 0.02, rateLimit: 2 * Math.PI, processNoise: 0.01 } },
    headingAccel: { ...BEFORE_HEADING, heading: { timeConstant: 0.02, rateLimit: 2 * Math.PI }, control: { timeConstant: 0.02, accelerationLimit: 2, processNoise: 0.0005 } },
    headingAccelOnly: { ...BEFORE_HEADING, input: false, heading: { timeConstant: 0.02, rateLimit: 2 * Math.PI }, control: { timeConstant: 0.02, accelerationLimit: 2, processNoise: 0.0005 } },
    // the unscented filter with the default configuration (StateEstimationNode filter: 'ukf'):
    // training seeds 0.250x all sources (the same), 0.49 cm without video (0.36 with the extended
    // filter), blind spots 1.49 / 1.71 cm: the default stays the extended filter
    ukf: { ...DEFAULT_CONFIG, filter: 'ukf' },
};

interface Cached {
    recording: Recording;
    truth: Track;
    fused: Track;
    start: number;
    total: number;
}

function seeds(spec: string): number[] {
    const [a, b] = spec.split('-').map(Number);
    return b === undefined ? [a] : Array.from({ length: b - a + 1 }, (_, i) => a + i);
}

async function record(seed: number): Promise<void> {
    const file = path.join(DIR, `seed-${seed}.json`);
    if (fs.existsSync(file)) return;
    const commands = spiralCommands({});
    const total = totalDuration(commands);
    const video = await videoSetup('sim', seed, 'fast', 'calibrated');
    const out = path.join(DIR, `out-${seed}`);
    const live = await runLive({ seed, sphero: 'sim', out, video }, commands, total);
    const start = live.recording.commands[0]?.t ?? live.recording.start;
    fs.writeFileSync(file, JSON.stringify({ recording: live.recording, truth: live.truth, fused: live.fused, start, total }));
    fs.rmSync(out, { recursive: true, force: true });
}

/** The estimator's four rows and the single sources' reference numbers for one cached seed. */
export async function evaluate(c: Cached, config: EstimatorConfig, mapping: 'calibrated' | 'floor-plane' = 'calibrated') {
    const points = keyPoints(c.start, c.start + c.total, 100);
    const detections: Detection[] = mapping === 'calibrated' ? c.recording.detections : c.recording.detections.map((d) => ({ t: d.t, ...d.other! }));
    const base = median(points.map((t) => trackError(c.fused, c.truth, [t]).avg));
    const tolerance = Math.max(5, 2 * base);
    const run = async (sources: SourceName[], blind?: keyof typeof BLIND_SPOTS) => {
        const b = blind ? BLIND_SPOTS[blind] : undefined;
        const track = await runReplay(c.recording, sources, b, 'estimator', detections, config);
        const err = trackError(track, c.truth, points);
        return { ...err, recovery: b ? recoveryTime(track, c.truth, b, tolerance).worst : undefined };
    };
    const video = trackError(detections.map((d) => ({ t: d.t, x: d.x, y: d.y })), c.truth, points);
    return {
        video: video.avg,
        all: (await run(ALL_SOURCES)).avg,
        noVideo: (await run(['input', 'internal', 'deadreckoning'])).avg,
        left: await run(ALL_SOURCES, 'left'),
        right: await run(ALL_SOURCES, 'right'),
    };
}

/** The demo's rows for one cached seed: the merge's and the estimator's (DEFAULT_CONFIG), against the targets of issue 18. */
async function report(seed: number): Promise<void> {
    const c: Cached = JSON.parse(fs.readFileSync(path.join(DIR, `seed-${seed}.json`), 'utf8'));
    const points = keyPoints(c.start, c.start + c.total, 100);
    const merge = async (sources: SourceName[], blind?: keyof typeof BLIND_SPOTS) =>
        trackError(await runReplay(c.recording, sources, blind ? BLIND_SPOTS[blind] : undefined), c.truth, points);
    const singles = {
        input: (await merge(['input'])).avg,
        internal: (await merge(['internal'])).avg,
        deadreckoning: (await merge(['deadreckoning'])).avg,
    };
    const e = await evaluate(c, DEFAULT_CONFIG);
    const bestNonVideo = Math.min(singles.input, singles.internal, singles.deadreckoning);
    const best = Math.min(bestNonVideo, e.video);
    const m = {
        all: trackError(c.fused, c.truth, points),
        noVideo: await merge(['input', 'internal', 'deadreckoning']),
        left: await merge(ALL_SOURCES, 'left'),
        right: await merge(ALL_SOURCES, 'right'),
    };
    const f = (v: number) => v.toFixed(2);
    console.log(
        `| ${seed} | ${f(best)} | ${f(m.all.avg)} | ${f(e.all)} (${f(e.all / best)}x) | ${f(bestNonVideo)} | ${f(m.noVideo.avg)} | ${f(e.noVideo)} (${f(e.noVideo / bestNonVideo)}x) | ` +
            `${f(m.left.max)} | ${f(e.left.max)} | ${f(m.right.max)} | ${f(e.right.max)} | ${e.left.recovery} / ${e.right.recovery} ms |`,
    );
}

async function main(): Promise<void> {
    const [cmd, spec, ...names] = process.argv.slice(2);
    fs.mkdirSync(DIR, { recursive: true });
    if (cmd === 'record') {
        for (const s of seeds(spec)) await record(s);
        return;
    }
    if (cmd === 'report') {
        console.log('| seed | best single (video) | merge all | estimator all | best non-video | merge excl. video | estimator excl. video | merge left max | estimator left max | merge right max | estimator right max | estimator recovery left / right |');
        console.log('|---|---|---|---|---|---|---|---|---|---|---|---|');
        for (const s of seeds(spec)) await report(s);
        return;
    }
    const list = names.length ? names : Object.keys(CANDIDATES);
    for (const name of list) {
        // a name of CANDIDATES, or a JSON object merged over the untuned configuration
        const config: EstimatorConfig | undefined = name.startsWith('{') ? { ...UNTUNED_CONFIG, ...JSON.parse(name) } : CANDIDATES[name];
        if (!config) throw new Error(`no candidate "${name}"`);
        const rows: string[] = [];
        const sums = { all: 0, video: 0, noVideo: 0, left: 0, right: 0, rec: 0 };
        let n = 0;
        for (const s of seeds(spec)) {
            const c: Cached = JSON.parse(fs.readFileSync(path.join(DIR, `seed-${s}.json`), 'utf8'));
            const r = await evaluate(c, config);
            n++;
            sums.all += r.all / r.video;
            sums.video += r.video;
            sums.noVideo += r.noVideo;
            sums.left += r.left.max;
            sums.right += r.right.max;
            sums.rec = Math.max(sums.rec, r.left.recovery!, r.right.recovery!);
            rows.push(
                `  seed ${s}: video ${r.video.toFixed(2)} all ${r.all.toFixed(2)} (${(r.all / r.video).toFixed(2)}x) noVideo ${r.noVideo.toFixed(2)} ` +
                    `left max ${r.left.max.toFixed(2)} (rec ${r.left.recovery}) right max ${r.right.max.toFixed(2)} (rec ${r.right.recovery})`,
            );
        }
        console.log(`${name}: mean ratio all/video ${(sums.all / n).toFixed(3)}, video ${(sums.video / n).toFixed(2)}, noVideo ${(sums.noVideo / n).toFixed(2)}, left max ${(sums.left / n).toFixed(2)}, right max ${(sums.right / n).toFixed(2)}, worst recovery ${sums.rec} ms`);
        if (process.env.TUNE_VERBOSE) console.log(rows.join('\n'));
    }
}

if (require.main === module) {
    main().then(() => process.exit(0), (e) => {
        console.error(e);
        process.exit(1);
    });
}

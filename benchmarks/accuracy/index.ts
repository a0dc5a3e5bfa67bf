/**
 * Accuracy of the RF positioning nodes on two public data sets with ground truth (see
 * ../shared/data/README.md). Every estimate comes from a model built with the public API:
 * a source pushing frames, the positioning nodes, a sink. Errors are Euclidean, in metres.
 *
 *   npm run bench -- accuracy [--data PATH]
 *
 * The data path is `--data PATH`, else $OPENHPS_DATA, else ../shared/data beside the checkout.
 *
 * liwste2017: ranges to three beacons (already converted from RSSI by the app) at 5 static
 *   points. Trilateration (closed form) and weighted least squares (Levenberg-Marquardt), each
 *   without and with an SMAFilterNode over the ranges of consecutive scans at the same point.
 *   The ranges come from RSSI, so their accuracy follows RelativeRSSIProcessing's model
 *   (σ_d = d · ln10 · 4 dB / (10 · 2)): proportional to the distance. Nothing is fitted to the
 *   ground truth.
 * baronti2018 (-6 dBm, self-positioning, user 1's phone):
 *   - fingerprinting: the survey (277 points x 4 orientations, 2 s windows) is the offline
 *     stage; k, weighting and the aggregation (per point, or per point and orientation) are
 *     chosen by leave-one-point-out cross-validation on the survey alone; the localisation walk
 *     (mean RSSI per anchor within +-1 s of each ground-truth timestamp) is the online stage.
 *   - RSSI ranging + multilateration: the path-loss parameters A and n of every anchor are
 *     fitted to the survey (the offline calibration), physically (n in [1.5, 5], an own fit only
 *     with >= 30 samples; the policy for an out-of-range anchor is chosen on the survey); the walk
 *     is then ranged and multilaterated, inside the surveyed area's bounding box, and a frame
 *     with colinear ranges gets a weighted centroid, so every walk frame is positioned.
 *   - the state estimator (pedestrian constant velocity) on the per-frame kNN and ranging fixes
 *     of the walk, and on the per-scan fixes of each liwste2017 static point.
 *   The walk's ground truth is used only to score.
 */
import * as fs from 'fs';
import * as path from 'path';
import {
    Absolute2DPosition,
    AngleUnit,
    CallbackNode,
    CallbackSinkNode,
    CellIdentificationNode,
    MotionModel2D,
    StateEstimationNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    Fingerprint,
    FingerprintService,
    FingerprintingNode,
    ModelBuilder,
    PathLossCalibration,
    Multilateration,
    MultilaterationNode,
    Node,
    Orientation,
    RelativeDistance,
    RelativeRSSI,
    RelativeRSSIProcessing,
    Service,
    SMAFilterNode,
    SerializableMember,
    SerializableObject,
} from '@openhps/core';
import { machine, table, writeResult } from '../lib/report';

// ---------------------------------------------------------------- helpers

function dataRoot(): string {
    const i = process.argv.indexOf('--data');
    const arg = process.argv.find((a) => a.startsWith('--data='))?.slice(7) ?? (i >= 0 ? process.argv[i + 1] : undefined);
    return path.resolve(arg ?? process.env.OPENHPS_DATA ?? path.join(__dirname, '..', '..', '..', 'shared', 'data'));
}

interface Stats {
    n: number;
    total: number;
    mean: number;
    median: number;
    p90: number;
}

function quantile(sorted: number[], q: number): number {
    if (sorted.length === 0) return NaN;
    const pos = (sorted.length - 1) * q;
    const lo = Math.floor(pos),
        hi = Math.ceil(pos);
    return sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo);
}

function stats(errors: number[], total: number): Stats {
    const s = errors.slice().sort((a, b) => a - b);
    return { n: s.length, total, mean: s.reduce((a, b) => a + b, 0) / s.length, median: quantile(s, 0.5), p90: quantile(s, 0.9) };
}

/**
 * Run frames one after the other through source -> nodes -> sink and return, per input frame,
 * the source object's position when the model produced a fresh one for it (timestamp of the frame).
 */
async function run(
    frames: DataFrame[],
    nodes: Node<any, any>[],
    options: { services?: Service[]; persistence?: boolean; setup?: (model: any) => Promise<void> } = {},
): Promise<(Absolute2DPosition | undefined)[]> {
    const out = new Map<string, Absolute2DPosition | undefined>();
    const source = new CallbackSourceNode(() => undefined, { persistence: options.persistence ?? false });
    let builder: any = ModelBuilder.create()
        .withLogger(() => undefined) // the nodes' bad-input warnings are expected here (frames with too few anchors)
        .addService(...(options.services ?? []))
        .from(source);
    for (const n of nodes) builder = builder.via(n);
    const model = await builder
        .to(
            new CallbackSinkNode((f) => {
                const frame = f as DataFrame;
                const p = frame.source?.getPosition() as Absolute2DPosition | undefined;
                out.set(frame.uid, p && p.timestamp === frame.createdTimestamp ? p : undefined);
            }),
        )
        .build();
    if (options.setup) await options.setup(model);
    for (const frame of frames) {
        await source.push(frame);
        await model.whenIdle();
    }
    await model.destroy();
    return frames.map((f) => out.get(f.uid));
}

function errorsOf(estimates: (Absolute2DPosition | undefined)[], truth: { x: number; y: number }[]): Stats {
    const e: number[] = [];
    estimates.forEach((p, i) => {
        if (p) e.push(Math.hypot(p.x - truth[i].x, p.y - truth[i].y));
    });
    return stats(e, truth.length);
}

function lines(file: string): string[] {
    return fs
        .readFileSync(file, 'utf8')
        .split(/\r?\n/)
        .map((l) => l.trim())
        .filter((l) => l.length > 0);
}

// ---------------------------------------------------------------- liwste2017

async function liwste(root: string): Promise<Record<string, Stats>> {
    const dir = path.join(root, 'liwste2017');
    const beacons = lines(path.join(dir, 'beacons.csv'))
        .slice(1)
        .map((l) => {
            const [uid, x, y] = l.split(',');
            return new DataObject(uid).setPosition(new Absolute2DPosition(Number(x), Number(y))); // metres
        });
    // Distance A,Distance B,Distance C,Position X,Position Y,Date,Time -- the date holds an unquoted
    // comma ("Feb 09, 2017 12:20:22.583"): the first five fields are numbers, the rest is the time
    const scans = lines(path.join(dir, 'scans.csv'))
        .slice(1)
        .map((l) => {
            const f = l.split(',');
            return {
                ranges: f.slice(0, 3).map(Number), // metres; 0.0 = missing
                truth: { x: Number(f[3]) / 100, y: Number(f[4]) / 100 }, // centimetres
                time: Date.parse(f.slice(5).join(',')),
            };
        });
    const frames = (): DataFrame[] =>
        scans.map((s) => {
            // one object per static point: the filter averages consecutive scans at the same point
            const phone = new DataObject(`phone@${s.truth.x},${s.truth.y}`);
            s.ranges.forEach((r, i) => {
                if (!(r > 0)) return; // 0.0 = missing
                const rel = new RelativeDistance(beacons[i].uid, r);
                rel.timestamp = s.time;
                rel.accuracy = RelativeRSSIProcessing.distanceStdDev(r); // proportional to the range
                phone.addRelativePosition(rel);
            });
            const frame = new DataFrame(phone);
            frame.createdTimestamp = s.time;
            beacons.forEach((b) => frame.addObject(b));
            return frame;
        });
    const truth = scans.map((s) => s.truth);
    const sma = () =>
        new SMAFilterNode(
            (obj, frame) =>
                obj
                    .getRelativePositions()
                    .filter((r) => r instanceof RelativeDistance && r.timestamp === frame.createdTimestamp)
                    .map((r) => ({ key: r.referenceObjectUID, value: r.referenceValue as number })),
            (key, value, obj) => {
                obj.getRelativePosition(key, RelativeDistance)!.referenceValue = value;
            },
            { taps: 10 },
        );
    const out: Record<string, Stats> = {};
    // the state estimator on the per-scan LM fixes (each with its own accuracy), one tracked
    // object per static point, the same pedestrian constant-velocity model as on the walk: every
    // scan is estimated; the converged estimate is the last one at each point
    const estimated = await run(frames(), [
        new MultilaterationNode({ method: 'nonlinear', maxAge: 0 }),
        ...tracker((o) => o.uid.startsWith('phone@')),
    ]);
    out['liwste2017 least squares (weighted LM) + state estimator (every scan)'] = errorsOf(estimated, truth);
    const last = new Map<string, number>();
    scans.forEach((s, i) => last.set(`${s.truth.x},${s.truth.y}`, i));
    const converged = Array.from(last.values());
    out['liwste2017 least squares (weighted LM) + state estimator (converged: last estimate per point)'] = errorsOf(
        converged.map((i) => estimated[i]),
        converged.map((i) => truth[i]),
    );
    for (const method of ['linear', 'nonlinear'] as const) {
        const name = method === 'linear' ? 'trilateration (closed form)' : 'least squares (weighted LM)';
        // unfiltered: only this scan's ranges (a scan with a missing range gets the two-range fallback)
        out[`liwste2017 ${name}`] = errorsOf(await run(frames(), [new MultilaterationNode({ method, maxAge: 0 })]), truth);
        // filtered: SMA over the last 10 ranges per beacon at this point; with persistence the
        // last filtered range of a beacon that was missed in a scan stands in for it
        out[`liwste2017 ${name} + SMA(10) ranges`] = errorsOf(
            await run(frames(), [sma(), new MultilaterationNode({ method })], { persistence: true }),
            truth,
        );
    }
    return out;
}

/**
 * The walk as one tracked object: each frame's fix (on the frame's own object) is moved onto
 * the object "walker", which a StateEstimationNode tracks with a pedestrian constant-velocity
 * model (walking speeds change by about 0.5 m/s within a second: velocity process noise
 * 0.5 (m/s)^2/s). The fix's noise is `sigma` (m), or its own accuracy. A frame without a fix
 * gets the estimator's prediction to its time, with the prediction's accuracy.
 */
function walker(sigma?: number): Node<any, any>[] {
    return [
        new CallbackNode((frame: DataFrame) => {
            const p = frame.source?.getPosition();
            const w = new DataObject('walker');
            if (p) w.setPosition(p.clone());
            frame.removeObject(frame.source!);
            frame.source = w;
            return frame;
        }),
        ...tracker((o) => o.uid === 'walker', sigma),
    ];
}

/** The pedestrian constant-velocity estimator of {@link walker} on the objects `filter` selects. */
function tracker(filter: (o: DataObject) => boolean, sigma?: number): Node<any, any>[] {
    return [
        new StateEstimationNode({
            objectFilter: filter,
            model: new MotionModel2D({ processNoise: { x: 0.01, y: 0.01, vx: 0.5, vy: 0.5 } }),
            inputs: [{ source: () => true, measure: ['x', 'y'], ...(sigma ? { noise: { x: sigma, y: sigma } } : {}) }],
        }),
    ];
}

/**
 * Records per frame uid how MultilaterationNode positioned it: 'full' (>= 3 ranges that fix a
 * position), 'fallback' (its fallback for 1 or 2 ranges), 'centroid' (its weighted centroid of
 * colinear references, option `degenerate`) or 'none' (no range, or no fresh position).
 */
function rangingKinds(kinds: Map<string, string>, anchors: Map<string, Absolute2DPosition>): Node<any, any> {
    return new CallbackNode((frame: DataFrame) => {
        const o = frame.source!;
        const ranges = o
            .getRelativePositions()
            .filter((r) => r instanceof RelativeDistance && anchors.has(r.referenceObjectUID)) as RelativeDistance[];
        const p = o.getPosition();
        if (!p || p.timestamp !== frame.createdTimestamp || ranges.length === 0) kinds.set(frame.uid, 'none');
        else if (ranges.length < 3) kinds.set(frame.uid, 'fallback');
        else {
            const points = ranges.map((r) => {
                const a = anchors.get(r.referenceObjectUID)!;
                return { x: a.x, y: a.y, z: 0 };
            });
            kinds.set(frame.uid, Multilateration.geometryConditioning(points, 2) < 0.01 ? 'centroid' : 'full');
        }
        return frame;
    });
}

// ---------------------------------------------------------------- baronti2018

/** An anchor with its calibrated path-loss parameters, read by RelativeRSSIProcessing. */
@SerializableObject({ name: 'BenchmarkBLEAnchor' })
class BLEAnchor extends DataObject {
    @SerializableMember({ type: Number })
    public calibratedRSSI?: number;
    @SerializableMember({ type: Number })
    public environmentFactor?: number;
}

interface Packet {
    ts: number;
    sender: string;
    rssi: number;
}

const ANCHORS = ['1062', '1063', '1064', '1069', '1070', '1071', '1079', '1080'];

/** Mean RSSI per anchor of the packets in [from, to] (ms); sender 1 is the user's own tag, not an anchor. */
function windowRSSI(packets: Packet[], from: number, to: number): Map<string, number> {
    let lo = 0,
        hi = packets.length;
    while (lo < hi) {
        const mid = (lo + hi) >> 1;
        if (packets[mid].ts < from) lo = mid + 1;
        else hi = mid;
    }
    const sum = new Map<string, [number, number]>();
    for (let i = lo; i < packets.length && packets[i].ts <= to; i++) {
        const p = packets[i];
        if (!ANCHORS.includes(p.sender)) continue;
        const s = sum.get(p.sender) ?? [0, 0];
        s[0] += p.rssi;
        s[1]++;
        sum.set(p.sender, s);
    }
    return new Map(Array.from(sum, ([k, [s, n]]) => [k, s / n]));
}

function rssiFrame(uid: string, features: Map<string, number>, time: number, position?: Absolute2DPosition, label?: string): DataFrame {
    const phone = new DataObject(uid, label);
    if (position) phone.setPosition(position);
    for (const [anchor, rssi] of features) {
        const rel = new RelativeRSSI(anchor, rssi);
        rel.timestamp = time;
        phone.addRelativePosition(rel);
    }
    const frame = new DataFrame(phone);
    frame.createdTimestamp = time;
    return frame;
}

async function baronti(root: string): Promise<{ results: Record<string, Stats>; chosen: Record<string, unknown> }> {
    const dir = path.join(root, 'baronti2018');
    const coords = new Map<string, { x: number; y: number }>();
    for (const l of lines(path.join(dir, 'Ground Truth', 'Coordinates.csv'))) {
        const [id, x, y] = l.split(';');
        coords.set(id, { x: Number(x) / 100, y: Number(y) / 100 }); // centimetres
    }
    const readPackets = (file: string): Packet[] =>
        lines(file)
            .map((l) => l.split(','))
            .filter((f) => f.length >= 4)
            .map(([ts, , sender, rssi]) => ({ ts: Number(ts), sender, rssi: Number(rssi) }))
            .sort((a, b) => a.ts - b.ts);
    const surveyPackets = readPackets(path.join(dir, 'Self-Positioning', 'TxPower_-6dBm', 'survey.csv'));
    const walkPackets = readPackets(path.join(dir, 'Self-Positioning', 'TxPower_-6dBm', 'localization.csv'));
    const surveyWindows = lines(path.join(dir, 'Ground Truth', 'TxPower_-6dBm', 'survey.csv')).map((l) => {
        const [start, end, , point, orientation] = l.split(',').map(Number);
        return { start, end, point: String(point), orientation };
    });
    const walk = lines(path.join(dir, 'Ground Truth', 'TxPower_-6dBm', 'localization.csv')).map((l) => {
        const [ts, , point] = l.split(',').map(Number);
        return { ts, point: String(point) };
    });
    const survey = surveyWindows.map((w) => ({ ...w, features: windowRSSI(surveyPackets, w.start, w.end), truth: coords.get(w.point)! }));
    const online = walk.map((w) => ({ ...w, features: windowRSSI(walkPackets, w.ts - 1000, w.ts + 1000), truth: coords.get(w.point)! }));
    const results: Record<string, Stats> = {};
    const chosen: Record<string, unknown> = {};

    // ---- fingerprinting: offline stage, two aggregations
    const surveyFrames = () =>
        survey.map((s) => {
            const p = new Absolute2DPosition(s.truth.x, s.truth.y);
            p.orientation = Orientation.fromEuler({ yaw: (s.orientation - 1) * 90, unit: AngleUnit.DEGREE });
            return rssiFrame('user1', s.features, s.end, p, s.point);
        });
    const point = (fp: Fingerprint) => (fp.metadata as { point: string }).point;
    const databases: Record<string, FingerprintService> = {};
    for (const aggregation of ['point', 'point+orientation', 'window'] as const) {
        const service = new FingerprintService();
        await run(
            surveyFrames(),
            [
                new FingerprintingNode({
                    mode: 'offline',
                    aggregationKey:
                        aggregation === 'point'
                            ? (p) => `${p.toVector3().x},${p.toVector3().y}`
                            : aggregation === 'window'
                              ? (p, o, f) => `${p.toVector3().x},${p.toVector3().y}#${f.createdTimestamp}` // one fingerprint per survey window
                              : (p) =>
                                    `${p.toVector3().x},${p.toVector3().y}@${Math.round(p.orientation!.toYawPitchRoll(AngleUnit.DEGREE).yaw)}`,
                    metadata: (o) => ({ point: o.displayName }), // the survey point id
                }),
            ],
            { services: [service] },
        );
        databases[aggregation] = service;
    }

    // ---- model selection on the survey only: leave-one-point-out cross-validation
    const cvFrames = () => survey.map((s, j) => rssiFrame(`cv:${j}`, s.features, s.end, undefined, s.point));
    const cvTruth = survey.map((s) => s.truth);
    let best: { aggregation: string; k: number; weighted: boolean; cv: Stats } | undefined;
    let plain: Stats | undefined; // the plain per-window k=5 unweighted kNN, for the comparison
    const cvTable: (string | number)[][] = [['aggregation', 'k', 'weighted', 'CV mean', 'CV median', 'CV p90']];
    for (const aggregation of Object.keys(databases)) {
        for (const k of [1, 3, 5, 7, 10, 15, 20]) {
            for (const weighted of [false, true]) {
                const node = new FingerprintingNode({
                    k,
                    weighted,
                    missingValue: -100,
                    fingerprintFilter: (fp, obj) => point(fp) !== obj.displayName, // leave the query's point out
                });
                const cv = errorsOf(await run(cvFrames(), [node], { services: [databases[aggregation]] }), cvTruth);
                cvTable.push([aggregation, k, String(weighted), cv.mean, cv.median, cv.p90]);
                if (!best || cv.mean < best.cv.mean) best = { aggregation, k, weighted, cv };
                if (aggregation === 'window' && k === 5 && !weighted) plain = cv;
            }
        }
    }
    chosen.fingerprinting = {
        aggregation: best!.aggregation,
        k: best!.k,
        weighted: best!.weighted,
        distance: 'euclidean',
        missingValue: -100,
        cvMean: +best!.cv.mean.toFixed(3),
        plainWindowK5CvMean: +plain!.mean.toFixed(3),
    };
    console.log('\nbaronti2018 fingerprinting, leave-one-point-out cross-validation on the survey (offline data only):');
    console.log(table(cvTable));

    // ---- online stage: the walk
    const walkFrames = () => online.map((w, j) => rssiFrame(`walk:${j}`, w.features, w.ts));
    const walkTruth = online.map((w) => w.truth);
    const knn = (k: number, weighted: boolean, aggregation: string) =>
        run(walkFrames(), [new FingerprintingNode({ k, weighted, missingValue: -100 })], { services: [databases[aggregation]] });
    results[
        `baronti2018 kNN (CV choice: ${best!.aggregation}, k=${best!.k}, ${best!.weighted ? 'weighted' : 'unweighted'}; LOPO CV mean ${best!.cv.mean.toFixed(2)})`
    ] = errorsOf(await knn(best!.k, best!.weighted, best!.aggregation), walkTruth);
    results['baronti2018 kNN (node defaults: per point, k=3, weighted)'] = errorsOf(await knn(3, true, 'point'), walkTruth);
    results[`baronti2018 kNN (plain: per window, k=5, unweighted; LOPO CV mean ${plain!.mean.toFixed(2)})`] = errorsOf(
        await knn(5, false, 'window'),
        walkTruth,
    );
    // the state estimator on the per-frame kNN fixes of the walk: one walker, a pedestrian
    // constant-velocity model; the fixes' noise is the kNN's cross-validated error on the survey
    // (per axis: mean 2D error / 1.25, the Rayleigh relation), nothing tuned on the walk
    const fixSigma = best!.cv.mean / 1.25;
    results[`baronti2018 kNN (CV choice) + state estimator (sigma ${fixSigma.toFixed(2)} m)`] = errorsOf(
        await run(
            walkFrames(),
            [new FingerprintingNode({ k: best!.k, weighted: best!.weighted, missingValue: -100 }), ...walker(fixSigma)],
            {
                services: [databases[best!.aggregation]],
            },
        ),
        walkTruth,
    );

    // ---- RSSI ranging + multilateration: offline calibration of A and n per anchor
    const anchors = ANCHORS.map((id) => {
        const a = new BLEAnchor(id);
        a.setPosition(new Absolute2DPosition(coords.get(id)!.x, coords.get(id)!.y));
        return a;
    });
    // the path-loss fit per anchor on the survey. Before: unconstrained (n may be unphysical).
    // After: physical (PathLossCalibration.fitPerReference: n in [1.5, 5], an anchor's own fit only with >= 30
    // samples); an out-of-range anchor gets the global fit or its own fit clamped to the range,
    // whichever multilaterates the survey (training data) better.
    const samples = new Map(
        anchors.map((a) => {
            const pos = a.getPosition() as Absolute2DPosition;
            return [
                a.uid,
                survey
                    .filter((s) => s.features.has(a.uid))
                    .map((s) => ({ rssi: s.features.get(a.uid)!, distance: Math.hypot(s.truth.x - pos.x, s.truth.y - pos.y) })),
            ];
        }),
    );
    const xs = Array.from(new Set(survey.map((s) => s.point))).map((p) => coords.get(p)!);
    const bounds: [Absolute2DPosition, Absolute2DPosition] = [
        new Absolute2DPosition(Math.min(...xs.map((p) => p.x)), Math.min(...xs.map((p) => p.y))),
        new Absolute2DPosition(Math.max(...xs.map((p) => p.x)), Math.max(...xs.map((p) => p.y))),
    ];
    const anchorPositions = new Map(anchors.map((a) => [a.uid, a.getPosition() as Absolute2DPosition]));
    const storeAnchors = (list: BLEAnchor[]) => async (model: any) => {
        for (const a of list) await model.findDataService(DataObject).insert(a.uid, a);
    };
    /** Anchors carrying the given models, and the RSSI sigma: the pooled residual of those models on each anchor's own samples. */
    const calibrated = (models: Map<string, { calibratedRSSI: number; environmentFactor: number }>) => {
        let ss = 0,
            count = 0;
        const list = anchors.map((a) => {
            const m = models.get(a.uid)!;
            const b = new BLEAnchor(a.uid);
            b.setPosition(a.getPosition()!.clone());
            b.calibratedRSSI = m.calibratedRSSI;
            b.environmentFactor = m.environmentFactor;
            for (const s of samples.get(a.uid)!)
                ss += (s.rssi - RelativeRSSIProcessing.rssi(Math.max(s.distance, 0.5), m.calibratedRSSI, m.environmentFactor)) ** 2;
            count += samples.get(a.uid)!.length;
            return b;
        });
        return { list, rssiStdDev: Math.sqrt(ss / (count - 2 * anchors.length)) };
    };
    const unconstrained = calibrated(new Map(anchors.map((a) => [a.uid, RelativeRSSIProcessing.fitPathLoss(samples.get(a.uid)!, 0.5)])));
    const policies = (['global', 'clamp'] as const).map((outOfRange) => {
        const fit = PathLossCalibration.fitPerReference(samples, {
            exponentRange: [1.5, 5],
            minSamples: 30,
            minDistance: 0.5,
            outOfRange,
        });
        return { outOfRange, fit, ...calibrated(fit.references) };
    });
    // leave-one-point-out on the survey: the models are fitted without the query's point and
    // carried by the anchors in its frames (the nodes look references up in the frame first);
    // the RSSI sigma is each policy's full-survey one (it only weights the ranges)
    const points = Array.from(new Set(survey.map((w) => w.point)));
    const foldModels = (
        fitter: (
            m: Map<string, { rssi: number; distance: number }[]>,
        ) => Map<string, { calibratedRSSI: number; environmentFactor: number }>,
    ) =>
        new Map(
            points.map((pt) => {
                const without = new Map(
                    anchors.map((a) => {
                        const pos = a.getPosition() as Absolute2DPosition;
                        return [
                            a.uid,
                            survey
                                .filter((w) => w.point !== pt && w.features.has(a.uid))
                                .map((w) => ({ rssi: w.features.get(a.uid)!, distance: Math.hypot(w.truth.x - pos.x, w.truth.y - pos.y) })),
                        ];
                    }),
                );
                return [pt, calibrated(fitter(without)).list];
            }),
        );
    const surveyErrors = async (rssiSigma: number, list: BLEAnchor[], folds?: Map<string, BLEAnchor[]>) => {
        const frames = cvFrames();
        if (folds) frames.forEach((f, j) => folds.get(survey[j].point)!.forEach((a) => f.addObject(a)));
        return errorsOf(
            await run(
                frames,
                [
                    new RelativeRSSIProcessing({ rssiStdDev: rssiSigma }),
                    new MultilaterationNode({ bounds }),
                    rangingKinds(new Map(), anchorPositions),
                ],
                folds ? {} : { setup: storeAnchors(list) },
            ),
            cvTruth,
        );
    };
    const policyTable: (string | number)[][] = [['path-loss fit', 'RSSI sigma', 'in-sample mean', 'LOPO mean', 'LOPO median', 'LOPO p90']];
    const fitOptions = { exponentRange: [1.5, 5] as [number, number], minSamples: 30, minDistance: 0.5 };
    {
        const inSample = await surveyErrors(unconstrained.rssiStdDev, unconstrained.list);
        const lopo = await surveyErrors(
            unconstrained.rssiStdDev,
            [],
            foldModels((m) => new Map(Array.from(m, ([uid, list]) => [uid, PathLossCalibration.fit(list, 0.5)]))),
        );
        policyTable.push([
            'unconstrained per anchor (before)',
            +unconstrained.rssiStdDev.toFixed(3),
            inSample.mean,
            lopo.mean,
            lopo.median,
            lopo.p90,
        ]);
    }
    let physical = policies[0],
        bestSurvey = Infinity;
    for (const policy of policies) {
        const inSample = await surveyErrors(policy.rssiStdDev, policy.list);
        const lopo = await surveyErrors(
            policy.rssiStdDev,
            [],
            foldModels((m) => PathLossCalibration.fitPerReference(m, { ...fitOptions, outOfRange: policy.outOfRange }).references),
        );
        policyTable.push([
            policy.outOfRange === 'global' ? 'physical, out of range: the global fit' : 'physical, out of range: own fit, n clamped',
            +policy.rssiStdDev.toFixed(3),
            inSample.mean,
            lopo.mean,
            lopo.median,
            lopo.p90,
        ]);
        if (lopo.mean < bestSurvey) {
            bestSurvey = lopo.mean;
            physical = policy;
        }
    }
    console.log('\nbaronti2018 path-loss policy, chosen by leave-one-point-out multilateration of the survey (training data only):');
    console.log(table(policyTable));
    const rssiStdDev = physical.rssiStdDev;
    const calibration: Record<
        string,
        { before: { A: number; n: number }; after: { A: number; n: number; source: string }; samples: number }
    > = {};
    anchors.forEach((a, i) => {
        const fit = physical.fit.references.get(a.uid)!;
        a.calibratedRSSI = fit.calibratedRSSI;
        a.environmentFactor = fit.environmentFactor;
        const u = unconstrained.list[i];
        calibration[a.uid] = {
            before: { A: +u.calibratedRSSI!.toFixed(2), n: +u.environmentFactor!.toFixed(3) },
            after: {
                A: +fit.calibratedRSSI.toFixed(2),
                n: +fit.environmentFactor.toFixed(3),
                source: fit.source === 'reference' ? 'own' : `${fit.source} (${fit.reason})`,
            },
            samples: samples.get(a.uid)!.length,
        };
    });
    const global = physical.fit.global;
    console.log('\nbaronti2018 path-loss fit per anchor on the survey (before: unconstrained; after: physical, n in [1.5, 5]):');
    console.log(
        table([
            ['anchor', 'samples', 'A before', 'n before', 'A after', 'n after', 'after from'],
            ...Object.entries(calibration).map(([id, c]) => [id, c.samples, c.before.A, c.before.n, c.after.A, c.after.n, c.after.source]),
            [
                'global',
                global.count,
                '',
                '',
                +global.calibratedRSSI.toFixed(2),
                +global.environmentFactor.toFixed(3),
                global.clamped ? 'clamped' : 'in range',
            ],
        ]),
    );
    chosen.pathLoss = {
        perAnchor: calibration,
        global: {
            A: +global.calibratedRSSI.toFixed(2),
            n: +global.environmentFactor.toFixed(3),
            clamped: global.clamped,
        },
        outOfRange: physical.outOfRange,
        beforeRssiStdDev: +unconstrained.rssiStdDev.toFixed(3),
        rssiStdDev: +rssiStdDev.toFixed(3),
        bounds: bounds.map((b) => [b.x, b.y]),
    };
    const kinds = new Map<string, string>();
    const ranging = () => [
        new RelativeRSSIProcessing({ rssiStdDev }),
        new MultilaterationNode({ bounds }),
        rangingKinds(kinds, anchorPositions),
    ];
    results['baronti2018 RSSI ranging + multilateration (walk; before: unconstrained per-anchor fit, no centroid)'] = errorsOf(
        await run(
            walkFrames(),
            [
                new RelativeRSSIProcessing({ rssiStdDev: unconstrained.rssiStdDev }),
                new MultilaterationNode({ bounds, degenerate: 'unchanged' }),
            ],
            {
                setup: storeAnchors(unconstrained.list),
            },
        ),
        walkTruth,
    );
    const wf = walkFrames();
    const ranged = await run(wf, ranging(), { setup: storeAnchors(anchors) });
    results['baronti2018 RSSI ranging + multilateration (walk)'] = errorsOf(ranged, walkTruth);
    const coverage: Record<string, number> = { full: 0, fallback: 0, centroid: 0, none: 0 };
    for (const kind of ['full', 'fallback', 'centroid'] as const) {
        const idx = wf.map((f, i) => (kinds.get(f.uid) === kind ? i : -1)).filter((i) => i >= 0);
        coverage[kind] = idx.length;
        results[
            `baronti2018 ranging walk frames: ${kind === 'full' ? 'full (>= 3 ranges)' : kind === 'fallback' ? 'fallback (1-2 ranges)' : 'centroid (colinear / no solution)'}`
        ] = errorsOf(
            idx.map((i) => ranged[i]),
            idx.map((i) => walkTruth[i]),
        );
        // the honesty of the stated accuracy: its mean beside the errors
        const acc = idx.map((i) => ranged[i]?.accuracy.valueOf()).filter((v): v is number => typeof v === 'number');
        (coverage as any)[`${kind}MeanAccuracy`] = acc.length ? +(acc.reduce((a, b) => a + b, 0) / acc.length).toFixed(2) : NaN;
    }
    coverage.none = wf.length - coverage.full - coverage.fallback - coverage.centroid;
    chosen.rangingCoverage = { ...coverage, percent: +((100 * ranged.filter(Boolean).length) / wf.length).toFixed(1) };
    console.log(`\nbaronti2018 ranging coverage of the walk: ${JSON.stringify(chosen.rangingCoverage)}`);
    results['baronti2018 RSSI ranging + multilateration + state estimator (walk)'] = errorsOf(
        await run(walkFrames(), [...ranging(), ...walker()], { setup: storeAnchors(anchors) }),
        walkTruth,
    );
    // the baseline: the strongest anchor's position
    results['baronti2018 cell identification (strongest anchor)'] = errorsOf(
        await run(walkFrames(), [new CellIdentificationNode()], { setup: storeAnchors(anchors) }),
        walkTruth,
    );
    results['baronti2018 RSSI ranging + multilateration (survey, in-sample)'] = errorsOf(
        await run(cvFrames(), ranging(), { setup: storeAnchors(anchors) }),
        cvTruth,
    );
    return { results, chosen };
}

// ---------------------------------------------------------------- main

const TARGETS: Record<string, { mean?: number; p90?: number }> = {
    liwste2017: { mean: 0.8 },
    'baronti2018 kNN (CV': { mean: 1.4, p90: 2.5 },
    'baronti2018 RSSI ranging + multilateration (walk)': { mean: 2.2 },
};

async function main() {
    const root = dataRoot();
    console.log('accuracy: RF positioning nodes on real data (errors in metres)');
    console.log(`machine: ${machine()}`);
    console.log(`data: ${root}`);
    if (!fs.existsSync(path.join(root, 'liwste2017')) || !fs.existsSync(path.join(root, 'baronti2018'))) {
        console.log(`SKIPPED: the data sets are not at ${root} (set OPENHPS_DATA or pass --data PATH)`);
        process.exit(0);
    }
    const started = Date.now();
    const results: Record<string, Stats> = await liwste(root);
    const b = await baronti(root);
    Object.assign(results, b.results);
    const rows: (string | number)[][] = [['method', 'estimated', 'mean', 'median', 'p90', 'target']];
    for (const [name, s] of Object.entries(results)) {
        const key = Object.keys(TARGETS).find((k) => name.startsWith(k));
        const t = key ? TARGETS[key] : undefined;
        const target = t
            ? [t.mean !== undefined ? `mean <= ${t.mean}` : '', t.p90 !== undefined ? `p90 <= ${t.p90}` : ''].filter(Boolean).join(', ')
            : '';
        const met = t
            ? (t.mean === undefined || s.mean <= t.mean) && (t.p90 === undefined || s.p90 <= t.p90)
                ? ' (met)'
                : ' (NOT met)'
            : '';
        rows.push([name, `${s.n}/${s.total}`, s.mean, s.median, s.p90, target ? target + met : '']);
    }
    console.log('\n' + table(rows));
    console.log(`\nchosen on offline data: ${JSON.stringify(b.chosen)}`);
    console.log(`(${((Date.now() - started) / 1000).toFixed(1)} s)`);
    writeResult('accuracy', { data: root, results, chosen: b.chosen });
    process.exit(0);
}

main().catch((e) => {
    console.error(e);
    process.exit(1);
});

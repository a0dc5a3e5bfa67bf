import * as fs from 'fs';
import * as path from 'path';
import type { ResultRow } from './demo';
import type { Track } from './evaluation';
import { inBlindSpot } from './evaluation';
import type { RollCommand } from './trajectory';
import { renderPlot, Series } from './plot/plots';

/** What the report is written from. */
export interface ReportData {
    options: { seed: number; sphero: string; camera?: string; realtime?: boolean };
    rows: ResultRow[];
    /** The state estimator's rows (the second table). */
    estimatorRows?: ResultRow[];
    /** The rows of the other video mapping. */
    otherMapping?: { mapping: string; rows: ResultRow[] };
    truth?: Track;
    commands: RollCommand[];
    total: number;
    recording: { sensor: unknown[]; detections: unknown[] };
}

const cm = (v: number | undefined) => (v === undefined || !Number.isFinite(v) ? 'n/a' : `${v.toFixed(2)} cm`);

/** What the mapping tags of the rows mean. */
export const MAPPINGS =
    'Rows with video say how the video space maps a blob: [calibrated] onto the plane of the ball\'s centre (a PerspectivePlaneSpace with the camera\'s ' +
    'centre and the ball\'s 2.1 cm height; the default of the simulated camera), [floor-plane] onto the floor (the paper\'s video space; `--floor-plane`).';

/** The evaluation table as text (the paper's Table 3, plus the error against the ground truth). */
export function formatTable(rows: ResultRow[]): string {
    const header = ['Source(s)', 'Avg error', 'Max error', 'Avg vs truth', 'Max vs truth'];
    const body = rows.map((r) => [r.mapping ? `${r.name} [${r.mapping}]` : r.name, cm(r.vsFused.avg), cm(r.vsFused.max), cm(r.vsTruth?.avg), cm(r.vsTruth?.max)]);
    const widths = header.map((h, i) => Math.max(h.length, ...body.map((b) => b[i].length)));
    const line = (cells: string[]) => `| ${cells.map((c, i) => c.padEnd(widths[i])).join(' | ')} |`;
    return [line(header), `|${widths.map((w) => '-'.repeat(w + 2)).join('|')}|`, ...body.map(line)].join('\n');
}

/** Write report.md and the plots; returns the files written. */
export async function writeOutputs(out: string, data: ReportData, plots: boolean): Promise<string[]> {
    fs.mkdirSync(out, { recursive: true });
    const files: string[] = [];
    const rows = data.rows;
    const byName = (n: string) => rows.find((r) => r.name === n);
    const figures: { file: string; title: string; series: Series[]; blind?: ResultRow['blind'] }[] = [];
    const truthSeries: Series[] = data.truth ? [{ name: 'ground truth', track: data.truth, mark: 'line' }] : [];
    const indiv = ['input control only', 'internal position only', 'dead reckoning only', 'video source only'];
    indiv.forEach((n, i) => {
        const r = byName(n);
        if (r) figures.push({ file: `individual-${'abcd'[i]}`, title: `(${'abcd'[i]}) ${n}`, series: [...truthSeries, { name: n, track: r.track }] });
    });
    for (const [file, n] of [['fused', 'all sources'], ['fused-novideo', 'all sources excl. video']] as const) {
        const r = byName(n);
        if (r) figures.push({ file, title: `Fused position: ${n}`, series: [...truthSeries, { name: n, track: r.track }] });
    }
    for (const [file, n] of [['blind-left', 'blind spot left'], ['blind-right', 'blind spot right']] as const) {
        const r = byName(n);
        if (r && r.blind) {
            const b = r.blind;
            figures.push({ file, title: `Fused position with a camera ${n}`, blind: b, series: [...truthSeries, { name: 'fused', track: r.track, splitBy: (p) => inBlindSpot(b, p) }] });
        }
    }
    const md: string[] = [];
    md.push('# OpenHPS Sphero demonstrator: evaluation', '');
    md.push(`Seed ${data.options.seed}; Sphero: ${data.options.sphero}; camera: ${data.options.camera ?? 'sim'}; ${data.options.realtime ? 'wall clock' : 'virtual time'}.`);
    md.push(`Trajectory: ${data.commands.length} rolls at speed ${data.commands[0]?.speed ?? 0} (${(((data.commands[0]?.speed ?? 0) / 255)).toFixed(3)} m/s), ${(data.total / 1000).toFixed(1)} s; ` +
        `${data.recording.sensor.length} sensor samples, ${data.recording.detections.length} video detections.`, '');
    md.push('Errors at 100 key points evenly spaced over the whole run: against the fused position of all sources (the paper\'s method) and against the simulator\'s ground truth.', '');
    md.push(MAPPINGS, '');
    md.push(formatTable(rows), '');
    for (const r of rows) if (r.recovery) md.push(`- ${r.name}: back within tolerance at most ${(r.recovery.worst / 1000).toFixed(2)} s after leaving the blind spot (${r.recovery.exits} exits).`);
    md.push('');
    const est = data.estimatorRows ?? [];
    if (est.length > 0) {
        md.push('## The state estimator', '');
        md.push('The same recording fused by a `StateEstimationNode` (an extended Kalman filter; see docs/fusion.md) instead of the merge; "Avg error" is again against the merge\'s fused position of all sources.', '');
        md.push(formatTable(est), '');
        for (const r of est) if (r.recovery) md.push(`- estimator, ${r.name}: back within tolerance at most ${(r.recovery.worst / 1000).toFixed(2)} s after leaving the blind spot (${r.recovery.exits} exits).`);
        md.push('');
        for (const [file, n] of [['estimator', 'all sources'], ['estimator-novideo', 'all sources excl. video']] as const) {
            const r = est.find((x) => x.name === n);
            if (r) figures.push({ file, title: `State estimator: ${n}`, series: [...truthSeries, { name: `estimator, ${n}`, track: r.track }] });
        }
    }
    if (data.otherMapping) {
        md.push(`### The other video mapping (${data.otherMapping.mapping})`, '');
        md.push('The same blobs through the other mapping of the video space: the video source alone, and (unless `--no-estimator`) the estimator with all sources.', '');
        md.push(formatTable(data.otherMapping.rows), '');
    }
    if (plots) {
        for (const f of figures) {
            const { svg, png } = await renderPlot({ title: f.title, series: f.series, blindSpots: f.blind ? [f.blind] : undefined, width: 260, height: 200 });
            for (const [ext, content] of [['svg', svg], ['png', png]] as const) {
                const file = path.join(out, `${f.file}.${ext}`);
                fs.writeFileSync(file, content);
                files.push(file);
            }
            md.push(`![${f.title}](${f.file}.png)`);
        }
    }
    const report = path.join(out, 'report.md');
    fs.writeFileSync(report, md.join('\n') + '\n');
    files.unshift(report);
    return files;
}

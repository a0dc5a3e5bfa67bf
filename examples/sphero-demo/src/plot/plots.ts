import type { Track, BlindSpot } from '../evaluation';

const esmImport: (specifier: string) => Promise<any> = require('./esmImport.js');

/** One series of a plot. */
export interface Series {
    name: string;
    track: Track;
    /** Mark type: points (default) or a line. */
    mark?: 'point' | 'line';
    /** Points in blind spots drawn in another colour (the paper's blue/red). */
    splitBy?: (p: { x: number; y: number }) => boolean;
}

/** What to draw. */
export interface PlotSpec {
    title: string;
    series: Series[];
    blindSpots?: BlindSpot[];
    /** Floor size in cm. */
    width: number;
    height: number;
}

/** Render a trajectory plot (vega-lite) to SVG, and the SVG to PNG (resvg). */
export async function renderPlot(spec: PlotSpec): Promise<{ svg: string; png: Buffer }> {
    const vega = await esmImport('vega');
    const vl = await esmImport('vega-lite');
    const values: any[] = [];
    for (const s of spec.series) {
        const step = Math.max(1, Math.floor(s.track.length / 4000)); // keep plots light
        for (let i = 0; i < s.track.length; i += step) {
            const p = s.track[i];
            const label = s.splitBy ? (s.splitBy(p) ? `${s.name} (no video)` : `${s.name} (video)`) : s.name;
            values.push({ x: round(p.x), y: round(p.y), t: p.t, series: label, mark: s.mark ?? 'point' });
        }
    }
    const scale = { x: { domain: [-10, spec.width + 10] }, y: { domain: [-10, spec.height + 10] } };
    const layers: any[] = [];
    if (spec.blindSpots?.length) {
        layers.push({
            data: { values: spec.blindSpots.map((b) => ({ x0: b.x0, x1: b.x1, y0: b.y0, y1: b.y1, name: b.name })) },
            mark: { type: 'rect', color: '#bbbbbb', opacity: 0.5 },
            encoding: {
                x: { field: 'x0', type: 'quantitative', scale: scale.x },
                x2: { field: 'x1' },
                y: { field: 'y0', type: 'quantitative', scale: scale.y },
                y2: { field: 'y1' },
            },
        });
    }
    const enc = (title: boolean) => ({
        x: { field: 'x', type: 'quantitative', title: title ? 'x (cm)' : null, scale: scale.x },
        y: { field: 'y', type: 'quantitative', title: title ? 'y (cm)' : null, scale: scale.y },
        color: { field: 'series', type: 'nominal', title: null, legend: { orient: 'bottom', columns: 3 } },
    });
    layers.push({
        transform: [{ filter: "datum.mark === 'line'" }],
        mark: { type: 'line', strokeWidth: 1, clip: true },
        encoding: { ...enc(true), order: { field: 't' } },
    });
    layers.push({
        transform: [{ filter: "datum.mark === 'point'" }],
        mark: { type: 'circle', size: 6, opacity: 0.7, clip: true },
        encoding: enc(true),
    });
    const lite = {
        $schema: 'https://vega.github.io/schema/vega-lite/v5.json',
        title: spec.title,
        width: 520,
        height: Math.round((520 * spec.height) / spec.width),
        data: { values },
        layer: layers,
        config: { font: 'DejaVu Sans', background: 'white' },
    };
    const compiled = vl.compile(lite).spec;
    const view = new vega.View(vega.parse(compiled), { renderer: 'none' });
    const svg: string = await view.toSVG();
    view.finalize();
    const { Resvg } = require('@resvg/resvg-js');
    const png: Buffer = new Resvg(svg, { fitTo: { mode: 'width', value: 1100 }, font: { loadSystemFonts: true } }).render().asPng();
    return { svg, png };
}

function round(v: number): number {
    return Math.round(v * 100) / 100;
}

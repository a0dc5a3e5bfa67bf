/**
 * What takes the space in a minified bundle: every byte of the generated file is attributed,
 * through the bundle's source map, to the source it came from (the paper's tree map, as a table).
 * Used by `bundle-size.spec.ts` and runnable on its own:
 *
 *     npx ts-node test/packaging/sizeReport.ts [packages/core/dist/web/openhps-core.min.js]
 */
import * as fs from 'fs';
import * as path from 'path';
import * as zlib from 'zlib';

/** Bytes of one group of sources in the minified file. */
export interface SizeGroup {
    /** `three`, `reflect-metadata`, `core/nodes`, ... */
    name: string;
    /** Minified bytes attributed to this group. */
    bytes: number;
    /** Share of the file. */
    percent: number;
}

/** The size of a bundle and what takes it. */
export interface SizeReport {
    file: string;
    /** Size of the minified file in bytes. */
    bytes: number;
    /** Size after gzip -9. */
    gzip: number;
    /** Groups, largest first; `(unmapped)` is the UMD wrapper, banner and glue. */
    groups: SizeGroup[];
    /** The 15 largest single source files. */
    files: SizeGroup[];
    /** Every source file in the bundle (from its source map). */
    sources: string[];
}

const B64 = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';
const B64_INDEX = new Map([...B64].map((c, i) => [c, i]));

/** Decode one line of source-map `mappings` into [generatedColumn, sourceIndex | -1] pairs. */
function decodeLine(line: string, state: { source: number }): Array<[number, number]> {
    const out: Array<[number, number]> = [];
    let column = 0;
    for (const segment of line.split(',')) {
        if (!segment) continue;
        const values: number[] = [];
        let value = 0;
        let shift = 0;
        for (const ch of segment) {
            const digit = B64_INDEX.get(ch)!;
            value += (digit & 31) << shift;
            if (digit & 32) shift += 5;
            else {
                values.push(value & 1 ? -(value >>> 1) : value >>> 1);
                value = 0;
                shift = 0;
            }
        }
        column += values[0];
        if (values.length >= 4) {
            state.source += values[1];
            out.push([column, state.source]);
        } else out.push([column, -1]);
    }
    return out;
}

/** The group of a source path: an npm package name, or `core/<folder>`. */
export function groupOf(source: string): string {
    const s = source.replace(/\\/g, '/');
    const nm = s.lastIndexOf('node_modules/');
    if (nm >= 0) {
        const parts = s.slice(nm + 13).split('/');
        return parts[0].startsWith('@') ? `${parts[0]}/${parts[1]}` : parts[0];
    }
    const src = s.lastIndexOf('src/');
    if (src >= 0) {
        const parts = s.slice(src + 4).split('/');
        return parts.length > 1 ? `core/${parts[0]}` : `core/${parts[0]}`;
    }
    return s.includes('openhps:') ? 'core/worker (browser stub)' : s;
}

/** Attribute the bytes of `file` (with `file.map` next to it) to its sources. */
export function sizeReport(file: string): SizeReport {
    const code = fs.readFileSync(file, 'utf8');
    const map = JSON.parse(fs.readFileSync(`${file}.map`, 'utf8')) as { sources: string[]; mappings: string };
    const perSource = new Map<number, number>();
    const lines = code.split('\n');
    const mapLines = map.mappings.split(';');
    const state = { source: 0 };
    const add = (source: number, n: number) => perSource.set(source, (perSource.get(source) ?? 0) + n);
    for (let i = 0; i < lines.length; i++) {
        const text = lines[i];
        const segments = i < mapLines.length ? decodeLine(mapLines[i], state) : [];
        // Byte lengths, not UTF-16 lengths.
        const bytesBetween = (a: number, b: number) => Buffer.byteLength(text.slice(a, b));
        if (segments.length === 0) add(-1, Buffer.byteLength(text));
        else {
            add(-1, bytesBetween(0, segments[0][0]));
            for (let k = 0; k < segments.length; k++) {
                const end = k + 1 < segments.length ? segments[k + 1][0] : text.length;
                add(segments[k][1], bytesBetween(segments[k][0], end));
            }
        }
        add(-1, i < lines.length - 1 ? 1 : 0); // the newline
    }
    const bytes = Buffer.byteLength(code);
    const groups = new Map<string, number>();
    const files: SizeGroup[] = [];
    for (const [source, n] of perSource) {
        const name = source < 0 ? '(unmapped)' : groupOf(map.sources[source]);
        groups.set(name, (groups.get(name) ?? 0) + n);
        if (source >= 0) files.push({ name: map.sources[source].replace(/^(\.\.\/)+/, ''), bytes: n, percent: 0 });
    }
    const pct = (n: number) => Math.round((1000 * n) / bytes) / 10;
    return {
        file,
        bytes,
        gzip: zlib.gzipSync(code, { level: 9 }).length,
        groups: [...groups].map(([name, n]) => ({ name, bytes: n, percent: pct(n) })).sort((a, b) => b.bytes - a.bytes),
        files: files
            .map((f) => ({ ...f, percent: pct(f.bytes) }))
            .sort((a, b) => b.bytes - a.bytes)
            .slice(0, 400),
        sources: map.sources.map((s) => s.replace(/^(\.\.\/)+/, '')),
    };
}

/** A plain-text table of a report. */
export function formatReport(r: SizeReport): string {
    const kb = (n: number) => `${(n / 1024).toFixed(1)} KB`;
    const rows = [`${path.basename(r.file)}: ${kb(r.bytes)} minified, ${kb(r.gzip)} gzip`, '', 'by package / core folder:'];
    for (const g of r.groups) rows.push(`  ${g.name.padEnd(28)} ${kb(g.bytes).padStart(9)}  ${g.percent.toFixed(1).padStart(5)} %`);
    rows.push('', 'largest files:');
    for (const f of r.files) rows.push(`  ${f.name.padEnd(60)} ${kb(f.bytes).padStart(9)}`);
    return rows.join('\n');
}

if (require.main === module) {
    const file = process.argv[2] ?? path.join(__dirname, '..', '..', 'packages', 'core', 'dist', 'web', 'openhps-core.min.js');
    console.log(formatReport(sizeReport(file)));
}

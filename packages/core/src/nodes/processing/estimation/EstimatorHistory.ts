import { FilterMeasurement } from './StateFilter';

/** A measurement as the estimator keeps it: the filter's form, its time and its arrival order. @internal */
export interface Measurement extends FilterMeasurement {
    t: number;
    seq: number;
}

/** One update of the history: the measurement and the state right after it. @internal */
export interface HistoryEntry {
    m: Measurement;
    t: number;
    x: number[];
    P: number[];
}

/*
 * The history of an object's updates is one flat array of numbers (cheap to copy and to store in
 * any NodeDataService driver): per update `t, seq, k, w, idx[k], z[k], R[k*k], threshold
 * (-1: Infinity), x[n], P[n*n]`, the state being the one after the update.
 */

/** The length of the entry at `off` of a history, for n state variables. @internal */
export function entryLength(h: number[], off: number, n: number): number {
    const k = h[off + 2];
    return 5 + 2 * k + k * k + n + n * n;
}

/** Append an update (the measurement and the state after it) to a history. @internal */
export function encodeEntry(h: number[], m: Measurement, s: { t: number; x: number[]; P: number[] }, n: number): void {
    const k = m.idx.length;
    h.push(s.t, m.seq, k, m.w);
    for (let i = 0; i < k; i++) h.push(m.idx[i]);
    for (let i = 0; i < k; i++) h.push(m.z[i]);
    for (let i = 0; i < k * k; i++) h.push(m.R[i]);
    h.push(m.threshold === Infinity ? -1 : m.threshold);
    for (let i = 0; i < n; i++) h.push(s.x[i]);
    for (let i = 0; i < n * n; i++) h.push(s.P[i]);
}

/**
 * What is wrong with a history read back from a NodeDataService for n state variables (every
 * entry must fit: `k` and `w` whole numbers with w <= k and 1 <= k <= n, state indices below n,
 * a rejection threshold above 0 or -1 for none), or undefined when it is well formed. A stored
 * history is untrusted: a wrong `k` would send the estimator's walks over it past its end or
 * into an endless loop. @internal
 */
export function historyProblem(h: unknown, n: number): string | undefined {
    if (!Array.isArray(h)) return 'the history is not an array';
    let o = 0;
    while (o < h.length) {
        const k = h[o + 2];
        const w = h[o + 3];
        if (!Number.isInteger(k) || k < 1 || k > n || !Number.isInteger(w) || w < 0 || w > k)
            return `the history entry at ${o} has k = ${k}, w = ${w}`;
        const end = o + entryLength(h, o, n);
        if (end > h.length) return `the history entry at ${o} ends past the history (${end} > ${h.length})`;
        for (let i = o; i < end; i++) if (typeof h[i] !== 'number') return `the history holds ${JSON.stringify(h[i])} at ${i}`;
        for (let i = o + 4; i < o + 4 + k; i++)
            if (!Number.isInteger(h[i]) || h[i] < 0 || h[i] >= n) return `the history entry at ${o} names state index ${h[i]}`;
        const threshold = h[o + 4 + 2 * k + k * k];
        if (threshold !== -1 && !(threshold > 0)) return `the history entry at ${o} has the rejection threshold ${threshold}`;
        o = end;
    }
    return undefined;
}

/** The entries of a history, oldest first. @internal */
export function decodeHistory(h: number[], n: number): HistoryEntry[] {
    const out: HistoryEntry[] = [];
    let o = 0;
    while (o < h.length) {
        const t = h[o];
        const seq = h[o + 1];
        const k = h[o + 2];
        const w = h[o + 3];
        let p = o + 4;
        const idx = h.slice(p, (p += k));
        const z = h.slice(p, (p += k));
        const R = h.slice(p, (p += k * k));
        const thr = h[p++];
        const x = h.slice(p, (p += n));
        const P = h.slice(p, (p += n * n));
        // the measurement's own time is the entry's time (the state is at it after the update)
        out.push({ m: { t, seq, w, idx, z, R, threshold: thr < 0 ? Infinity : thr }, t, x, P });
        o = p;
    }
    return out;
}

import { AbsolutePosition, LengthUnit } from '@openhps/core';
import { FlatSamples, SAMPLE_SIZE } from './protocol';

const METRES = new Map<LengthUnit, number>();

/** Metres per `unit` (cached: units are few and fixed). */
function toMetre(unit: LengthUnit): number {
    let k = METRES.get(unit);
    if (k === undefined) METRES.set(unit, (k = unit.convert(1, LengthUnit.METER)));
    return k;
}

/**
 * Write a position as a sample (see SAMPLE_FIELDS: metres, radians) into `out` at `offset`.
 * @param p the position (global space)
 * @param now the time to use when the position has no timestamp
 */
export function positionSample<A extends { [i: number]: number }>(p: AbsolutePosition, now: number, out: A, offset: number): A {
    const v = p.toVector3(LengthUnit.METER);
    const acc: any = p.accuracy;
    const k = toMetre(acc.unit instanceof LengthUnit ? acc.unit : p.unit);
    const q = p.orientation;
    out[offset] = p.hasTimestamp ? p.timestamp : now;
    out[offset + 1] = v.x;
    out[offset + 2] = v.y;
    out[offset + 3] = v.z;
    out[offset + 4] = (acc.x ?? acc.valueOf()) * k;
    out[offset + 5] = (acc.y ?? acc.valueOf()) * k;
    out[offset + 6] = q ? Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z)) : NaN;
    return out;
}

/** Trajectory positions as flat samples. */
export function toSamples(positions: AbsolutePosition[]): FlatSamples {
    const out: number[] = new Array(positions.length * SAMPLE_SIZE);
    for (let i = 0; i < positions.length; i++) positionSample(positions[i], 0, out, i * SAMPLE_SIZE);
    return out;
}

/** The samples with `start <= t <= end`. */
export function cut(samples: FlatSamples, start: number, end: number): FlatSamples {
    const out: number[] = [];
    for (let o = 0; o < samples.length; o += SAMPLE_SIZE) {
        const t = samples[o];
        if (t >= start && t <= end) for (let f = 0; f < SAMPLE_SIZE; f++) out.push(samples[o + f]);
    }
    return out;
}
/** Keep at most `points` samples of a flat array, evenly spread, the last one always. */
export function thin(samples: FlatSamples, points: number): FlatSamples {
    const n = samples.length / SAMPLE_SIZE;
    if (n <= points) return samples;
    const out: number[] = [];
    for (let k = 0; k < points; k++) {
        const s = points === 1 ? n - 1 : Math.round((k * (n - 1)) / (points - 1));
        for (let f = 0; f < SAMPLE_SIZE; f++) out.push(samples[s * SAMPLE_SIZE + f]);
    }
    return out;
}

/** Round samples for the page: 10 micrometres, 0.1 milliradian (a third of the JSON). Times stay exact. */
export function roundSamples(s: number[]): number[] {
    for (let o = 0; o < s.length; o += SAMPLE_SIZE) {
        for (let f = 1; f < 6; f++) s[o + f] = Math.round(s[o + f] * 1e5) / 1e5;
        s[o + 6] = Math.round(s[o + 6] * 1e4) / 1e4;
    }
    return s;
}

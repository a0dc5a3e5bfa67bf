import { Unit } from '../units';

/**
 * A fast deep copy that keeps classes: class instances are copied onto their own prototype
 * (no constructor runs), arrays, Maps, Sets, typed arrays and plain objects are copied, units
 * and functions are shared. Used to give every in-flight frame its own objects.
 * Objects that hold references to each other are copied once (the copy keeps the sharing).
 *
 * @example
 * ```ts
 * const copy = deepClone(object); // copy instanceof DataObject, copy.position !== object.position
 * ```
 */
export function deepClone<T>(value: T, seen?: Map<any, any>): T {
    if (value === null || typeof value !== 'object') return value;
    const v: any = value;
    if (v instanceof Unit) return value;
    if (seen) {
        const s = seen.get(v);
        if (s !== undefined) return s;
    }
    if (Array.isArray(v)) {
        // an array of numbers and other primitives (state vectors, histories): one native copy
        let flat = true;
        for (let i = 0; i < v.length; i++) {
            const x = v[i];
            if (x !== null && typeof x === 'object') {
                flat = false;
                break;
            }
        }
        const out = flat ? v.slice() : new Array(v.length);
        (seen ??= new Map()).set(v, out);
        if (!flat) for (let i = 0; i < v.length; i++) out[i] = deepClone(v[i], seen);
        return out as any;
    }
    if (ArrayBuffer.isView(v)) return (v as any).slice();
    if (v instanceof Map) {
        const out = new Map();
        (seen ??= new Map()).set(v, out);
        for (const [k, x] of v) out.set(k, deepClone(x, seen));
        return out as any;
    }
    if (v instanceof Set) {
        const out = new Set();
        (seen ??= new Map()).set(v, out);
        for (const x of v) out.add(deepClone(x, seen));
        return out as any;
    }
    if (v instanceof Date) return new Date(v.getTime()) as any;
    const out = Object.create(Object.getPrototypeOf(v));
    (seen ??= new Map()).set(v, out);
    for (const k in v) {
        if (!Object.prototype.hasOwnProperty.call(v, k)) continue;
        const x = v[k];
        out[k] = x !== null && typeof x === 'object' ? deepClone(x, seen) : x;
    }
    return out;
}

import { QueryError } from '../utils/errors';

/** A comparison on one field. */
export interface FieldQuery {
    $eq?: unknown;
    $ne?: unknown;
    $lt?: number | string;
    $lte?: number | string;
    $gt?: number | string;
    $gte?: number | string;
    $in?: unknown[];
    $nin?: unknown[];
    $exists?: boolean;
    /** An element of the array (or Map/Set values) matches: a query on the element's fields, or operators on the element. */
    $elemMatch?: FilterQuery | FieldQuery;
}

/**
 * A MongoDB-like filter: `{ "position.x": { $gt: 1 } }`, `{ uid: "a" }` (equality),
 * `{ uid: /^beacon-/ }` (a string matching a regular expression), `{ $or: [{...}, {...}] }`,
 * `{ $and: [...] }`, `{ _objects: { $elemMatch: { uid: "a" } } }` (some element of an array, Map
 * or Set matches). Dotted paths read nested properties (getters included).
 */
export type FilterQuery<T = any> = {
    [path: string]: unknown | FieldQuery;
} & { $and?: FilterQuery<T>[]; $or?: FilterQuery<T>[] };

const FIELD_OPS = new Set(['$eq', '$ne', '$lt', '$lte', '$gt', '$gte', '$in', '$nin', '$exists', '$elemMatch']);

/** Read a dotted path from an object (undefined when a step is missing). */
export function getPath(obj: any, path: string): unknown {
    if (path.indexOf('.') < 0) return obj == null ? undefined : obj[path];
    let v = obj;
    for (const p of path.split('.')) {
        if (v === null || v === undefined) return undefined;
        v = v[p];
    }
    return v;
}

function isOperatorObject(v: unknown): v is FieldQuery {
    if (v === null || typeof v !== 'object' || Array.isArray(v)) return false;
    const keys = Object.keys(v);
    return keys.length > 0 && keys.every((k) => k.startsWith('$'));
}

function equal(a: unknown, b: unknown): boolean {
    if (a === b) return true;
    if (a && b && typeof a === 'object' && typeof b === 'object') return JSON.stringify(a) === JSON.stringify(b);
    return false;
}

/** Order comparisons only between two numbers or two strings (as SQL databases do), never by coercion. */
function comparable(value: unknown, arg: unknown): boolean {
    const t = typeof value;
    return (t === 'number' || t === 'string') && t === typeof arg;
}

/** Deepest accepted nesting of `$and` / `$or` in a query; deeper is a QueryError. */
export const MAX_QUERY_DEPTH = 32;

/**
 * Check a query for unknown operators and bad shapes without running it. `$and`/`$or` may nest
 * {@link MAX_QUERY_DEPTH} levels deep (a deeper query, e.g. from the wire, is refused before any
 * recursion could overflow the stack).
 * @throws QueryError naming the operator or path
 */
export function validateQuery(query: FilterQuery, depth = 0): void {
    if (query === null || typeof query !== 'object' || Array.isArray(query)) throw new QueryError('A query must be an object');
    for (const [key, value] of Object.entries(query)) {
        if (key === '$and' || key === '$or') {
            if (!Array.isArray(value)) throw new QueryError(`${key} needs an array of queries`);
            if (depth >= MAX_QUERY_DEPTH) throw new QueryError(`${key} nests deeper than ${MAX_QUERY_DEPTH} levels`);
            for (const sub of value) validateQuery(sub, depth + 1);
        } else if (key.startsWith('$')) {
            throw new QueryError(`Unknown query operator "${key}"`);
        } else if (isOperatorObject(value)) {
            for (const [op, arg] of Object.entries(value)) {
                if (!FIELD_OPS.has(op)) throw new QueryError(`Unknown query operator "${op}" on "${key}"`);
                if ((op === '$in' || op === '$nin') && !Array.isArray(arg)) throw new QueryError(`${op} on "${key}" needs an array`);
                if (op === '$elemMatch') {
                    if (arg === null || typeof arg !== 'object' || Array.isArray(arg))
                        throw new QueryError(`$elemMatch on "${key}" needs a query object`);
                    validateQuery(isOperatorObject(arg) ? { element: arg } : (arg as FilterQuery));
                }
            }
        }
    }
}

/** Whether an object matches a (validated) query. */
export function matchesQuery(obj: unknown, query: FilterQuery): boolean {
    for (const key in query) {
        const cond = (query as any)[key];
        if (key === '$and') {
            if (!(cond as FilterQuery[]).every((q) => matchesQuery(obj, q))) return false;
            continue;
        }
        if (key === '$or') {
            if (!(cond as FilterQuery[]).some((q) => matchesQuery(obj, q))) return false;
            continue;
        }
        const value = getPath(obj, key);
        if (isOperatorObject(cond)) {
            for (const op in cond) {
                const arg = (cond as any)[op];
                switch (op) {
                    case '$eq':
                        if (!equal(value, arg)) return false;
                        break;
                    case '$ne':
                        if (equal(value, arg)) return false;
                        break;
                    case '$lt':
                        if (!(comparable(value, arg) && (value as any) < arg)) return false;
                        break;
                    case '$lte':
                        if (!(comparable(value, arg) && (value as any) <= arg)) return false;
                        break;
                    case '$gt':
                        if (!(comparable(value, arg) && (value as any) > arg)) return false;
                        break;
                    case '$gte':
                        if (!(comparable(value, arg) && (value as any) >= arg)) return false;
                        break;
                    case '$in':
                        if (!(arg as unknown[]).some((a) => equal(value, a))) return false;
                        break;
                    case '$nin':
                        if ((arg as unknown[]).some((a) => equal(value, a))) return false;
                        break;
                    case '$exists':
                        if ((value !== undefined) !== Boolean(arg)) return false;
                        break;
                    case '$elemMatch':
                        if (!elementMatches(value, arg)) return false;
                        break;
                    default:
                        throw new QueryError(`Unknown query operator "${op}" on "${key}"`);
                }
            }
        } else if (cond instanceof RegExp) {
            if (typeof value !== 'string') return false;
            cond.lastIndex = 0; // a /g or /y expression must not carry state from one object to the next
            const hit = cond.test(value);
            cond.lastIndex = 0;
            if (!hit) return false;
        } else if (!equal(value, cond)) {
            return false;
        }
    }
    return true;
}

/** Whether some element of an array, Map (its values) or Set matches `query`. */
function elementMatches(value: unknown, query: unknown): boolean {
    let elements: Iterable<unknown>;
    if (Array.isArray(value)) elements = value;
    else if (value instanceof Map) elements = value.values();
    else if (value instanceof Set) elements = value;
    else return false;
    const onElement = isOperatorObject(query);
    for (const e of elements) {
        if (onElement ? matchesQuery({ element: e }, { element: query }) : matchesQuery(e, query as FilterQuery)) return true;
    }
    return false;
}

import { DataSerializer, DeserializationError, errorFields, serializeError } from '@openhps/core';
import type { WireError } from './protocol';
import { RemoteBusyError, RemoteError, RemoteForbiddenError } from './errors';

/**
 * Encode a value for the wire: registered objects (frames, data objects, positions) become
 * DataSerializer documents with a `__type`; plain data is kept as it is.
 */
export function encodeValue(value: unknown): unknown {
    if (value === undefined || value === null) return value;
    if (value instanceof Error) return { __error: toWireError(value) };
    if (typeof value !== 'object') return value;
    if (Array.isArray(value)) return value.map(encodeValue);
    try {
        return DataSerializer.serialize(value);
    } catch {
        return JSON.parse(JSON.stringify(value));
    }
}

function hasType(v: unknown): boolean {
    return typeof v === 'object' && v !== null && !Array.isArray(v) && typeof (v as any).__type === 'string';
}

/** Keys never accepted from the wire, as in DataSerializer documents: they could reach a prototype. */
const FORBIDDEN_KEYS = new Set(['__proto__', 'constructor', 'prototype']);
/** Deepest accepted nesting of a plain value from the wire. */
const MAX_PLAIN_DEPTH = 64;

/** Throw a DeserializationError when a plain value has a forbidden key (or nests too deep). */
function checkPlain(value: unknown, path: string, depth: number): void {
    if (value === null || typeof value !== 'object') return;
    if (depth > MAX_PLAIN_DEPTH) throw new DeserializationError(`A plain value nests deeper than ${MAX_PLAIN_DEPTH} levels`, path);
    if (Array.isArray(value)) {
        for (let i = 0; i < value.length; i++) checkPlain(value[i], `${path}[${i}]`, depth + 1);
        return;
    }
    for (const key of Object.keys(value)) {
        if (FORBIDDEN_KEYS.has(key)) throw new DeserializationError(`Forbidden key "${key}"`, `${path}.${key}`);
        checkPlain((value as Record<string, unknown>)[key], `${path}.${key}`, depth + 1);
    }
}

/**
 * Decode a value from the wire (the inverse of {@link encodeValue}). Only registered classes are
 * constructed; an unknown `__type` throws a DeserializationError. Plain values pass the same
 * forbidden-key rule as serialised objects: a `__proto__`, `constructor` or `prototype` key
 * anywhere in them throws a DeserializationError naming its path.
 *
 * @example
 * ```ts
 * decodeValue(JSON.parse('{"__proto__": {"isAdmin": true}}')); // throws: Forbidden key "__proto__" at $.__proto__
 * ```
 */
export function decodeValue(value: unknown, path = '$'): unknown {
    if (value === undefined || value === null || typeof value !== 'object') return value;
    if (Array.isArray(value)) return value.map((v, i) => decodeValue(v, `${path}[${i}]`));
    const err = (value as any).__error;
    if (err && typeof err === 'object') return fromWireError(err);
    if (hasType(value)) return DataSerializer.deserialize(value);
    checkPlain(value, path, 0);
    return value;
}

/** An error as it crosses the link: class name and message only (core's `serializeError` without details). */
export function toWireError(e: unknown): WireError {
    if (e instanceof RemoteError && e.remoteName) return { name: e.remoteName, message: e.message };
    return serializeError(e, false); // a trust boundary: no stack, no internals
}

/** A {@link RemoteError} from an error that crossed the link. */
export function fromWireError(w: WireError): RemoteError {
    const { name, message } = errorFields(w);
    if (name === 'RemoteForbiddenError') return new RemoteForbiddenError(message, name);
    if (name === 'RemoteBusyError') return new RemoteBusyError(message, name);
    return new RemoteError(message, name);
}

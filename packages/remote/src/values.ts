import { DataSerializer } from '@openhps/core';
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

/**
 * Decode a value from the wire (the inverse of {@link encodeValue}). Only registered classes are
 * constructed; an unknown `__type` throws a DeserializationError.
 */
export function decodeValue(value: unknown): unknown {
    if (value === undefined || value === null || typeof value !== 'object') return value;
    if (Array.isArray(value)) return value.map(decodeValue);
    const err = (value as any).__error;
    if (err && typeof err === 'object') return fromWireError(err);
    if (hasType(value)) return DataSerializer.deserialize(value);
    return value;
}

/** An error as it crosses the link: class name and message only. */
export function toWireError(e: unknown): WireError {
    if (e instanceof RemoteError && e.remoteName) return { name: e.remoteName, message: e.message };
    if (e instanceof Error) return { name: e.name || 'Error', message: e.message };
    return { name: 'Error', message: String(e) };
}

/** A {@link RemoteError} from an error that crossed the link. */
export function fromWireError(w: WireError): RemoteError {
    const name = typeof w?.name === 'string' ? w.name.slice(0, 100) : 'Error';
    const message = typeof w?.message === 'string' ? w.message.slice(0, 10000) : 'unknown remote error';
    if (name === 'RemoteForbiddenError') return new RemoteForbiddenError(message, name);
    if (name === 'RemoteBusyError') return new RemoteBusyError(message, name);
    return new RemoteError(message, name);
}

/**
 * The wire protocol of `@openhps/remote`, shared by every transport. A message is one JSON
 * document (UTF-8 text). Its `kind` matches the MQTT topic it travels on
 * (`{prefix}/{uid}/{kind}`, responses on `{prefix}/{uid}/response/{endpointId}`).
 */

/** What a message is. */
export type MessageKind = 'push' | 'pull' | 'event' | 'service' | 'response';

/** Version of the wire protocol. */
export const PROTOCOL_VERSION = 1;

/** An error as it crosses the link (no stack: stacks stay where they happened). */
export interface WireError {
    /** The error's class name (`NodeError`, `RemoteError`, ...). */
    name: string;
    /** The message. */
    message: string;
}

/** A message between two endpoints. */
export interface RemoteMessage {
    /** Protocol version ({@link PROTOCOL_VERSION}). */
    v: number;
    /** What the message is. */
    kind: MessageKind;
    /** The node uid (or service name) the message is about. */
    uid: string;
    /** The sending endpoint's id (responses are addressed to it). */
    from: string;
    /** Request id: set on push, pull and service requests and echoed by their response. */
    id?: string;
    /** The addressed endpoint (responses only). */
    to?: string;
    /** push: the serialised frame (a DataSerializer document). */
    frame?: unknown;
    /** push: the frame's uid, for de-duplication without deserialising. */
    frameUID?: string;
    /** pull: the number of frames asked for. */
    count?: number;
    /** event: the event name (`completed`, `error`, or a service event such as `insert`). */
    event?: string;
    /** event: the payload (serialised when it is a registered object). */
    payload?: unknown;
    /** service: the method to call. */
    method?: string;
    /** service: the arguments (serialised values). */
    args?: unknown[];
    /** response: whether the request succeeded. */
    ok?: boolean;
    /** response: the result (serialised value). */
    result?: unknown;
    /** response: the error when `ok` is false. */
    error?: WireError;
}

const KINDS = new Set<MessageKind>(['push', 'pull', 'event', 'service', 'response']);

/** Longest accepted identifier (uid, service name, endpoint id, request id), in characters. */
export const MAX_IDENTIFIER_LENGTH = 256;

// topic syntax (`/`, MQTT wildcards `+ #`, `$` of broker system topics), NUL and every control
// character (C0, DEL, C1), and the Unicode line/paragraph separators
const FORBIDDEN_IDENTIFIER_CHARS = /[/+#$\u0000-\u001f\u007f-\u009f\u2028\u2029]/;

/**
 * Why a string cannot be an identifier on the wire (a node uid, service name, endpoint id or
 * request id), or undefined when it can. Identifiers become MQTT topic levels and socket.io
 * addresses, so they are data, never topic syntax: 1 to {@link MAX_IDENTIFIER_LENGTH} characters,
 * without `/ + # $`, NUL or control characters.
 *
 * @example
 * ```ts
 * identifierProblem('fusion'); // undefined
 * identifierProblem('#');      // 'contains "#"'
 * ```
 */
export function identifierProblem(value: unknown, maxLength = MAX_IDENTIFIER_LENGTH): string | undefined {
    if (typeof value !== 'string') return `is not a string (${value === null ? 'null' : typeof value})`;
    if (value.length === 0) return 'is empty';
    if (value.length > maxLength) return `is longer than ${maxLength} characters (${value.length})`;
    const bad = FORBIDDEN_IDENTIFIER_CHARS.exec(value);
    if (bad) {
        const c = bad[0];
        const shown =
            c.charCodeAt(0) < 0x20 || (c.charCodeAt(0) >= 0x7f && c.charCodeAt(0) <= 0x9f) || c.charCodeAt(0) > 0x2000
                ? `control character U+${c.charCodeAt(0).toString(16).toUpperCase().padStart(4, '0')}`
                : `"${c}"`;
        return `contains ${shown}`;
    }
    return undefined;
}

/**
 * Check that a parsed document is a well-formed message.
 * @returns the reason it is not, or undefined when it is
 */
export function validateMessage(m: unknown): string | undefined {
    if (typeof m !== 'object' || m === null || Array.isArray(m)) return 'not a JSON object';
    const msg = m as Record<string, unknown>;
    if (msg.v !== PROTOCOL_VERSION) return `unsupported protocol version ${JSON.stringify(msg.v)}`;
    if (typeof msg.kind !== 'string' || !KINDS.has(msg.kind as MessageKind)) return `unknown kind ${JSON.stringify(msg.kind)}`;
    let problem = identifierProblem(msg.uid);
    if (problem) return `uid ${problem}`;
    if ((problem = identifierProblem(msg.from))) return `sender (from) ${problem}`;
    if (msg.to !== undefined && (problem = identifierProblem(msg.to))) return `addressee (to) ${problem}`;
    if (msg.id !== undefined && (problem = identifierProblem(msg.id, 128))) return `request id ${problem}`;
    switch (msg.kind) {
        case 'push':
            if (typeof msg.id !== 'string') return 'push without a request id';
            if (typeof msg.frameUID !== 'string') return 'push without a frame uid';
            if (typeof msg.frame !== 'object' || msg.frame === null) return 'push without a frame';
            break;
        case 'pull':
            if (typeof msg.id !== 'string') return 'pull without a request id';
            if (msg.count !== undefined && typeof msg.count !== 'number') return 'invalid pull count';
            break;
        case 'service':
            if (typeof msg.id !== 'string') return 'service call without a request id';
            if (typeof msg.method !== 'string') return 'service call without a method';
            if (!Array.isArray(msg.args)) return 'service call without arguments';
            break;
        case 'event':
            if (typeof msg.event !== 'string') return 'event without a name';
            break;
        case 'response':
            if (typeof msg.id !== 'string') return 'response without a request id';
            if (typeof msg.ok !== 'boolean') return 'response without a status';
            if (msg.ok === false && (typeof msg.error !== 'object' || msg.error === null)) return 'failed response without an error';
            break;
    }
    return undefined;
}

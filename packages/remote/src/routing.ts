import { RemoteMessage, validateMessage } from './protocol';
import type { DropReason, MessageOrigin, MessageTopic } from './endpointTypes';

/**
 * Read an incoming payload and check its envelope before anything routes it: its size, its JSON,
 * the message's fields (`validateMessage`), and that it agrees with what the transport saw (the
 * MQTT topic's uid, kind and addressee; the sender the transport proved). A message that fails is
 * dropped with its reason; the endpoint's own messages, echoed by a broker, are ignored.
 * @param id the receiving endpoint's id
 * @param maxMessageSize the largest accepted payload in bytes
 * @param drop counts and logs a dropped message
 * @returns the message, or undefined when it was dropped or is the endpoint's own
 * @internal
 */
export function readEnvelope(
    data: string | Uint8Array,
    topic: MessageTopic | undefined,
    origin: MessageOrigin | undefined,
    id: string,
    maxMessageSize: number,
    drop: (reason: DropReason, detail: string) => void,
): RemoteMessage | undefined {
    const size = typeof data === 'string' ? Buffer.byteLength(data) : data.byteLength;
    if (size > maxMessageSize) {
        drop('oversize', `${size} bytes > ${maxMessageSize}${topic ? ` on ${topic.uid}/${topic.kind}` : ''}`);
        return undefined;
    }
    let msg: RemoteMessage;
    try {
        msg = JSON.parse(typeof data === 'string' ? data : Buffer.from(data.buffer, data.byteOffset, data.byteLength).toString('utf8'));
    } catch (e) {
        drop('malformed', `invalid JSON (${(e as Error).message})`);
        return undefined;
    }
    const invalid = validateMessage(msg);
    if (invalid) {
        drop('invalid', invalid);
        return undefined;
    }
    if (msg.from === id) return undefined; // our own message, echoed by a broker
    if (topic && (topic.uid !== msg.uid || topic.kind !== msg.kind)) {
        drop('invalid', `a ${msg.kind} message for ${msg.uid} on the topic of ${topic.uid}/${topic.kind}`);
        return undefined;
    }
    if (topic?.to !== undefined && topic.to !== msg.to) {
        drop('invalid', `a ${msg.kind} message to ${msg.to} on the topic of ${topic.to}`);
        return undefined;
    }
    if (origin && origin.sender !== msg.from) {
        drop('invalid', `a ${msg.kind} message that claims to be from ${msg.from} on the link of ${origin.sender}`);
        return undefined;
    }
    return msg;
}

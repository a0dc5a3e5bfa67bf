import { DataFrame, DataSerializer, DeserializationError } from '@openhps/core';
import type { RemoteMessage } from './protocol';
import type { RemoteNodeHandler, RequestHost } from './endpointTypes';
import type { DedupWindow } from './Deduplication';
import { toWireError } from './values';

/**
 * The nodes registered on an endpoint and the pushes and pulls it answers for them: a pushed
 * frame is deserialised (a registered DataFrame with the uid it claims, else it is dropped and
 * the push answered with a DeserializationError) and handled once per frame uid, however often
 * it is re-sent; every answer is remembered for duplicate requests.
 * @internal
 */
export class NodeServer {
    /** The registered nodes by uid. */
    public readonly nodes = new Map<string, RemoteNodeHandler>();

    /**
     * @param host the endpoint
     * @param dedup the endpoint's de-duplication window
     */
    constructor(
        private host: RequestHost,
        private dedup: DedupWindow,
    ) {}

    /**
     * Answer a push or pull for a registered node.
     * @returns the answer when the request ran here
     */
    public handle(msg: RemoteMessage): Promise<unknown> | undefined {
        const host = this.host;
        const node = this.nodes.get(msg.uid);
        if (!node) {
            host.drop('unknown-node', `${msg.kind} ${msg.id} for node ${msg.uid}`);
            return;
        }
        const requestKey = `${msg.from}/${msg.id}`;
        const seen = this.dedup.answer(requestKey);
        if (seen) {
            if (msg.kind === 'push') host.stats.duplicates++;
            host.respond(msg, seen);
            return undefined;
        }
        let answer: Promise<Partial<RemoteMessage>>;
        if (msg.kind === 'push') {
            const frameKey = `${msg.uid}/${msg.frameUID}`;
            let handled = this.dedup.frame(frameKey);
            if (handled) {
                host.stats.duplicates++;
            } else {
                let frame: DataFrame;
                try {
                    frame = DataSerializer.deserialize(msg.frame);
                    if (!(frame instanceof DataFrame))
                        throw new DeserializationError(`expected a DataFrame, got ${(frame as any)?.constructor?.name}`, '$');
                    if (frame.uid !== msg.frameUID)
                        throw new DeserializationError(`frame uid ${frame.uid} does not match ${msg.frameUID}`, '$.uid');
                } catch (e) {
                    host.drop('deserialize', `frame ${msg.frameUID} for node ${msg.uid}: ${(e as Error).message}`);
                    host.respond(
                        msg,
                        Promise.resolve({
                            ok: false,
                            error: {
                                name: 'DeserializationError',
                                message: `frame ${msg.frameUID} did not deserialise at the remote end: ${(e as Error).message}`,
                            },
                        }),
                    );
                    return;
                }
                handled = Promise.resolve().then(() => node.onRemotePush(frame, msg.from));
                handled.catch(() => undefined);
                this.dedup.rememberFrame(frameKey, handled);
            }
            answer = handled.then(
                () => ({ ok: true }),
                (e) => ({ ok: false, error: toWireError(e) }),
            );
        } else {
            answer = Promise.resolve()
                .then(() => node.onRemotePull(msg.count, msg.from))
                .then(
                    () => ({ ok: true }),
                    (e) => ({ ok: false, error: toWireError(e) }),
                );
        }
        this.dedup.rememberAnswer(requestKey, answer);
        host.respond(msg, answer);
        return answer;
    }
}

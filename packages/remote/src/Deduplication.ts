import type { RemoteMessage } from './protocol';

/** Sizes of the de-duplication window. @internal */
export interface DedupOptions {
    /** How many frame uids and request ids are remembered. */
    dedupWindow: number;
    /** Bytes (as JSON text) of results kept to answer duplicates. */
    dedupBytes: number;
}

/**
 * What an endpoint remembers to answer duplicates without running them twice: the handling of
 * each pushed frame (by node and frame uid) and the answer to each request (by sender and request
 * id), each bounded in number (`dedupWindow`); the results kept in answers are bounded in bytes
 * (`dedupBytes`): past it the oldest keep only their outcome, a RemoteError saying the request ran.
 * @internal
 */
export class DedupWindow {
    private frames = new Map<string, Promise<void>>();
    private requests = new Map<string, Promise<Partial<RemoteMessage>>>();
    /** Request keys whose remembered answer holds a result: its bytes and what the request was (its method, else its kind), oldest first. */
    private results = new Map<string, { bytes: number; what: string }>();
    private bytes = 0;

    /** @param options the bounds */
    constructor(private options: DedupOptions) {}

    /** The handling of a frame already pushed to a node, if remembered. */
    public frame(key: string): Promise<void> | undefined {
        return this.frames.get(key);
    }

    /** Remember the handling of a pushed frame. */
    public rememberFrame(key: string, handled: Promise<void>): void {
        this.remember(this.frames, key, handled);
    }

    /** Whether a request was answered (or is being answered) here. */
    public seen(key: string): boolean {
        return this.requests.has(key);
    }

    /** The answer to a request already received, if remembered. */
    public answer(key: string): Promise<Partial<RemoteMessage>> | undefined {
        return this.requests.get(key);
    }

    /** Remember the answer to a request. */
    public rememberAnswer(key: string, answer: Promise<Partial<RemoteMessage>>): void {
        this.remember(this.requests, key, answer);
    }

    /**
     * Count the bytes of a result that was sent as the answer remembered for `key`; past
     * `dedupBytes`, keep only the outcome of the oldest ones.
     */
    public countResult(key: string, answer: Promise<Partial<RemoteMessage>>, req: RemoteMessage, bytes: number): void {
        if (this.requests.get(key) !== answer) return;
        this.results.set(key, { bytes, what: req.method ?? req.kind });
        this.bytes += bytes;
        while (this.bytes > this.options.dedupBytes && this.results.size > 0) {
            const [oldest, { bytes: size, what }] = this.results.entries().next().value as [string, { bytes: number; what: string }];
            this.forgetResult(oldest);
            if (!this.requests.has(oldest)) continue;
            const outcome: Partial<RemoteMessage> = {
                ok: false,
                error: {
                    name: 'RemoteError',
                    message: `request ${oldest.slice(oldest.lastIndexOf('/') + 1)} (${what}) ran once here; its result (${size} bytes) is no longer kept for duplicates`,
                },
            };
            this.requests.set(oldest, Promise.resolve(outcome));
        }
    }

    /** Bytes of results kept for duplicate requests (at most about `dedupBytes`). */
    public get resultBytes(): number {
        return this.bytes;
    }

    private forgetResult(key: string): void {
        const kept = this.results.get(key);
        if (kept === undefined) return;
        this.results.delete(key);
        this.bytes -= kept.bytes;
    }

    private remember<V>(map: Map<string, V>, key: string, value: V): void {
        map.set(key, value);
        if (map.size > this.options.dedupWindow) {
            const oldest = map.keys().next().value as string;
            map.delete(oldest);
            if (map === (this.requests as Map<string, unknown>)) this.forgetResult(oldest);
        }
    }
}

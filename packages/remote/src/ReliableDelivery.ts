import { TimeService, TimeUnit } from '@openhps/core';
import type { RemoteMessage } from './protocol';
import { RemoteBusyError, RemoteClosedError, RemoteError, RemoteTimeoutError } from './errors';
import type { DropReason, RemoteStats } from './endpointTypes';
import { decodeValue, fromWireError } from './values';

/** What reliable delivery needs from its endpoint. @internal */
export interface DeliveryHost {
    readonly id: string;
    readonly stats: RemoteStats;
    /** Send a message once; returns the bytes sent. */
    send(msg: RemoteMessage): number;
    /** Count and log a dropped message. */
    drop(reason: DropReason, detail: string): void;
}

/** Timing and bounds of reliable delivery, in milliseconds. @internal */
export interface DeliveryOptions {
    ackTimeout: number;
    requestTimeout: number;
    maxPending: number;
}

interface Pending {
    msg: RemoteMessage;
    resolve: (result: unknown) => void;
    reject: (e: unknown) => void;
    /** The acknowledgement timer on the TimeService. */
    timer?: unknown;
    /** When the request times out, in the TimeService's unit. */
    deadline: number;
}

/**
 * The requests an endpoint sent and waits for: each is sent again after `ackTimeout` and after
 * every reconnection until `requestTimeout`, and settles with the first acceptable response (from
 * the addressed endpoint when it has one). Timers run on a TimeService, so a VirtualTimeService
 * drives re-sends and timeouts deterministically.
 * @internal
 */
export class ReliableDelivery {
    private pending = new Map<string, Pending>();
    private time: TimeService;
    private timeGiven: boolean;

    /**
     * @param host the endpoint
     * @param options timing and bounds
     * @param time the clock (default: a real-time clock until a model's is adopted)
     */
    constructor(
        private host: DeliveryHost,
        private options: DeliveryOptions,
        time?: TimeService,
    ) {
        this.timeGiven = time !== undefined;
        this.time = time ?? new TimeService();
    }

    /** The clock of acknowledgements, re-sends and deadlines. */
    public get timeService(): TimeService {
        return this.time;
    }

    /** Use `time` when no clock was given or adopted, while no request waits. */
    public adopt(time: TimeService | undefined): void {
        if (this.timeGiven || time === undefined || this.pending.size > 0) return;
        this.timeGiven = true;
        this.time = time;
    }

    /** Number of requests waiting for an acknowledgement. */
    public get size(): number {
        return this.pending.size;
    }

    /**
     * Send a request (with its id) and resolve with the decoded result of its response.
     * @throws {RemoteBusyError} (rejects) when `maxPending` requests already wait
     */
    public request(msg: RemoteMessage & { id: string }): Promise<unknown> {
        if (this.pending.size >= this.options.maxPending)
            return Promise.reject(
                new RemoteBusyError(
                    `${this.pending.size} requests of ${this.host.id} are waiting for their answers (maxPending ${this.options.maxPending}): ${msg.kind} to ${msg.uid} not sent`,
                ),
            );
        return new Promise((resolve, reject) => {
            const p: Pending = { msg, resolve, reject, deadline: this.time.now() + this.ms(this.options.requestTimeout) };
            this.pending.set(msg.id, p);
            this.transmit(p, false);
        });
    }

    /** Send every waiting request again (after a reconnection). */
    public resendAll(): void {
        for (const p of this.pending.values()) this.transmit(p, true);
    }

    /** Reject every waiting request with a RemoteClosedError (the endpoint closes). */
    public closeAll(): void {
        for (const [id, p] of this.pending) {
            if (p.timer !== undefined) this.time.clearTimeout(p.timer);
            this.pending.delete(id);
            p.reject(new RemoteClosedError(`Endpoint ${this.host.id} closed while waiting for ${p.msg.kind} ${id} to ${p.msg.uid}`));
        }
    }

    /** A response arrived: settle its request (late and unexpected responses are counted or dropped). */
    public onResponse(msg: RemoteMessage): void {
        const p = this.pending.get(msg.id!);
        if (!p) {
            this.host.stats.lateResponses++;
            return;
        }
        if (p.msg.to !== undefined && msg.from !== p.msg.to) {
            this.host.drop('unexpected-sender', `a response to ${p.msg.kind} ${msg.id} from ${msg.from}; the request went to ${p.msg.to}`);
            return;
        }
        this.pending.delete(msg.id!);
        if (p.timer !== undefined) this.time.clearTimeout(p.timer);
        if (!msg.ok) return p.reject(fromWireError(msg.error!));
        let result: unknown;
        try {
            result = decodeValue(msg.result);
        } catch (e) {
            this.host.drop('deserialize', `the result of ${p.msg.kind} ${msg.id}: ${(e as Error).message}`);
            p.reject(
                new RemoteError(
                    `The result of ${p.msg.method ?? p.msg.kind} did not deserialise: ${(e as Error).message}`,
                    'DeserializationError',
                    e,
                ),
            );
            return;
        }
        p.resolve(result);
    }

    /** Milliseconds (the unit of the options) in the TimeService's unit. */
    private ms(value: number): number {
        return this.time.toUnit(value, TimeUnit.MILLISECOND);
    }

    private transmit(p: Pending, retry: boolean): void {
        const time = this.time;
        if (p.timer !== undefined) time.clearTimeout(p.timer);
        if (retry) this.host.stats.retries++;
        this.host.send(p.msg);
        const wait = Math.min(this.ms(this.options.ackTimeout), Math.max(this.ms(1), p.deadline - time.now()));
        p.timer = time.setTimeout(() => {
            p.timer = undefined;
            if (!this.pending.has(p.msg.id!)) return;
            if (time.now() >= p.deadline) {
                this.pending.delete(p.msg.id!);
                p.reject(
                    new RemoteTimeoutError(
                        `No acknowledgement of ${p.msg.kind} ${p.msg.id} to ${p.msg.uid} within ${this.options.requestTimeout} ms`,
                    ),
                );
                return;
            }
            this.transmit(p, true);
        }, wait);
    }
}

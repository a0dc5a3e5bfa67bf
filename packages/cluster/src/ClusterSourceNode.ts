import type { Channel, ChannelModel, ConsumeMessage } from 'amqplib';
import {
    CompletedEvent,
    DataFrame,
    DataSerializer,
    DataService,
    NodeError,
    PullOptions,
    SourceNode,
    SourceNodeOptions,
    TimeUnit,
} from '@openhps/core';
import { AckBatcher } from './AckBatcher';
import { ClusterError } from './ClusterError';
import { FrameReceipt } from './FrameReceipt';
import { frameContext } from './frameContext';
import { ClusterTopology, ClusterTopologyOptions, connectAny, declareTopology, resolveTopology } from './topology';

/** Options of a {@link ClusterSourceNode}. */
export interface ClusterSourceNodeOptions extends SourceNodeOptions, ClusterTopologyOptions {
    /**
     * Unacknowledged frames the broker may hand this replica per partition (AMQP prefetch): the
     * bound on frames in process per partition (frames of one object wait for each other). Default 16.
     */
    prefetch?: number;
    /**
     * Attempts at a frame whose processing throws (or never completes) before it is dead-lettered
     * (to `${exchange}.dead`, counted in {@link ClusterSourceNode.deadLettered}). Deliveries that
     * ended with a dead replica count as attempts (the quorum queue's `x-delivery-count`). Default 3.
     */
    maxAttempts?: number;
    /** Milliseconds a frame may take to reach a sink before the attempt counts as failed. Default 30000. */
    completionTimeout?: number;
    /** First delay (ms) before reconnecting to a broker that went away; doubled up to 5000. Default 100. */
    reconnectDelay?: number;
    /** Socket options passed to amqplib (heartbeat, TLS). */
    socketOptions?: object;
    /**
     * This replica's share of the partitions when several start together: partitions `p` with
     * `p % count === index` are consumed at once, the others after {@link standbyDelay} (as a
     * standby that takes them over when their replica dies). Without it, the first replica to
     * connect becomes the active consumer of every partition. The broker does not rebalance
     * partitions to a replica that joins later.
     */
    replica?: { index: number; count: number };
    /** Milliseconds before the partitions outside this replica's share are consumed. Default 1000. */
    standbyDelay?: number;
    /** Start consuming when the model is ready. Default true; false: call {@link ClusterSourceNode.start}. */
    autoStart?: boolean;
}

/** The `deadletter` event of a {@link ClusterSourceNode}. */
export interface DeadLetterEvent {
    /** The frame uid (the message id when the message was not a frame). */
    frameUID?: string;
    /** The partition queue it came from. */
    queue: string;
    /** Attempts made (deliveries). */
    attempts: number;
    /** Why the last attempt failed. */
    error: unknown;
}

interface Waiter {
    resolve(): void;
    reject(e: unknown): void;
}

const noop = () => undefined;

/**
 * The source of a clustered model: it consumes every partition queue of the topology (see
 * {@link FramePublisher}); the broker gives each partition to one replica at a time
 * (single-active-consumer) and hands it to another when that replica dies. The frames of one
 * object are pushed one after the other (the next once a sink stored the previous), so each
 * object's frames are processed in the order they were published; frames of other objects in
 * the partition (up to `prefetch`) are processed meanwhile; a frame is acknowledged only after a sink of the model stored it (its
 * `completed` event), so a frame in process when its replica died is delivered again.
 *
 * - A redelivered frame that a {@link ClusterSinkNode} already stored (it has a
 *   {@link FrameReceipt}) is acknowledged without processing it again.
 * - A frame whose processing throws is retried in place up to `maxAttempts`, then dead-lettered
 *   and counted ({@link deadLettered}, the `deadletter` event): it never blocks its partition.
 * - A message that is not a frame is dead-lettered at once ({@link invalid}).
 * - Events: `consuming` (every partition has this replica as a consumer, active or standby),
 *   `deadletter` ({@link DeadLetterEvent}), `disconnected`, `reconnected`.
 * - When the broker goes away, unacknowledged frames stay with the broker and the source
 *   reconnects (with growing delays, on the model's TimeService).
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .addService(new ClusterNodeDataService(new PostgresDataServiceDriver(NodeData, { connection })))
 *   .addService(new DataService(new PostgresDataServiceDriver(FrameReceipt, { connection })))
 *   .from(new ClusterSourceNode({ url: 'amqp://127.0.0.1', partitions: 8 }))
 *   .via(new PositionKalmanFilterNode({ uid: 'kf' }))
 *   .to(new ClusterSinkNode());
 * ```
 */
export class ClusterSourceNode<Out extends DataFrame = DataFrame> extends SourceNode<Out> {
    declare public options: ClusterSourceNodeOptions;
    /** The topology, with defaults filled in. */
    public readonly topology: ClusterTopology;
    /** Frames acknowledged after a sink stored them. */
    public processed = 0;
    /** Redelivered frames acknowledged without processing (a sink had stored them). */
    public duplicates = 0;
    /** Frames dead-lettered after `maxAttempts`. */
    public deadLettered = 0;
    /** Messages dead-lettered because they were not frames. */
    public invalid = 0;
    /** Reconnections after the broker went away. */
    public reconnects = 0;
    /** `basic.ack` / `basic.nack` frames sent to the broker (frames stored together are acknowledged with one). */
    public acknowledgements = 0;
    private _connection?: ChannelModel;
    private _channel?: Channel;
    private _acks?: AckBatcher;
    private _closing = false;
    private _started = false;
    private _delay = 0;
    private _timer?: unknown;
    private readonly _waiters = new Map<string, Waiter>();
    private readonly _chains = new Map<string, Promise<void>>();
    private readonly _owned = new Set<string>();

    /** @throws ClusterError `INVALID_OPTIONS` */
    constructor(options: ClusterSourceNodeOptions) {
        super(undefined, options);
        this.topology = resolveTopology(options);
        const prefetch = options.prefetch ?? 16;
        if (!Number.isInteger(prefetch) || prefetch < 1)
            throw new ClusterError('INVALID_OPTIONS', `prefetch must be a positive integer, not ${prefetch}`);
        const share = options.replica;
        if (
            share !== undefined &&
            !(
                Number.isInteger(share.count) &&
                share.count >= 1 &&
                Number.isInteger(share.index) &&
                share.index >= 0 &&
                share.index < share.count
            )
        )
            throw new ClusterError(
                'INVALID_OPTIONS',
                `replica must be { index, count } with 0 <= index < count, not ${JSON.stringify(share)}`,
            );
        const attempts = options.maxAttempts ?? 3;
        if (!Number.isInteger(attempts) || attempts < 1)
            throw new ClusterError('INVALID_OPTIONS', `maxAttempts must be a positive integer, not ${attempts}`);
        this.on('completed', (e: CompletedEvent) => {
            const w = this._waiters.get(e?.frameUID);
            if (w) w.resolve();
        });
        this.on('build', () => this.connect());
        this.on('ready', () => {
            if (this.options.autoStart !== false) this.start();
        });
        this.on('destroy', () => this.close());
    }

    /** The partition queues this replica received frames from (those the broker gave it). */
    public get ownedPartitions(): string[] {
        return Array.from(this._owned).sort();
    }

    /** Frames received from the broker and not yet settled (in process, or waiting for the object's previous frame). */
    public get inProcess(): number {
        return this._acks?.unsettled ?? 0;
    }

    /** Whether the source has a channel to the broker. */
    public get connected(): boolean {
        return this._channel !== undefined;
    }

    /** Start consuming the partitions (done on the model's `ready` unless `autoStart` is false). Idempotent. */
    public start(): void {
        if (this._started) return;
        this._started = true;
        this.consume().catch((e) => this.lost(e));
    }

    /** A push-based source: pulls produce nothing. */
    public onPull(_options?: PullOptions): Promise<Out | undefined> {
        return Promise.resolve(undefined);
    }

    /**
     * An error of a frame this source is handling, from a node further down than its outlets, goes
     * to its attempt (retried or dead-lettered) and not to the model.
     */
    protected onUpstreamError(error: unknown): boolean {
        // (a listener of this node's `error` event, which runs first, would end the attempt, and the
        // frame would no longer count as handled here)
        const uid = error instanceof NodeError ? error.frameUID : undefined;
        const w = uid !== undefined ? this._waiters.get(uid) : undefined;
        if (!w) return false;
        w.reject(error);
        return true;
    }

    /** A downstream failure of a frame this source is handling goes to its attempt (retried or dead-lettered), not to the model. */
    protected onDownstreamError(error: unknown): void {
        const uid = error instanceof NodeError ? error.frameUID : undefined;
        const w = uid !== undefined ? this._waiters.get(uid) : undefined;
        if (w) w.reject(error);
        else super.onDownstreamError(error);
    }

    private async connect(): Promise<void> {
        const connection = await connectAny(this.topology.urls, { timeout: 5000, ...this.options.socketOptions });
        let channel: Channel;
        try {
            channel = await connection.createChannel();
            await declareTopology(channel, this.topology);
            await channel.prefetch(this.options.prefetch ?? 16, false);
        } catch (e) {
            await connection.close().catch(noop);
            throw e;
        }
        channel.on('error', noop);
        connection.on('close', () => {
            if (this._connection !== connection) return;
            this._connection = undefined;
            this._channel = undefined;
            this._owned.clear();
            if (!this._closing) this.lost(new ClusterError('CONNECTION', 'the broker closed the connection'));
        });
        this._connection = connection;
        this._channel = channel;
        this._acks = new AckBatcher(channel, () => this.acknowledgements++);
    }

    private async consume(): Promise<void> {
        const channel = this._channel;
        if (!channel) return;
        const share = this.options.replica;
        const mine = this.topology.queues.filter((_, p) => !share || p % share.count === share.index);
        const others = this.topology.queues.filter((q) => !mine.includes(q));
        for (const queue of mine) await this.consumeQueue(channel, queue);
        if (others.length === 0) return void this.emit('consuming', this.topology.queues);
        await new Promise<void>((resolve) => this.after(this.options.standbyDelay ?? 1000, resolve));
        if (this._channel !== channel) return;
        for (const queue of others) await this.consumeQueue(channel, queue);
        this.emit('consuming', this.topology.queues);
    }

    private async consumeQueue(channel: Channel, queue: string): Promise<void> {
        const acks = this._acks!;
        {
            await channel.consume(queue, (msg) => {
                if (msg === null) return; // cancelled by the broker (queue deleted)
                acks.delivered(msg);
                this._owned.add(queue);
                // one object's frames one after the other; other objects' frames of the partition meanwhile
                const key = msg.fields.routingKey;
                const previous = this._chains.get(key) ?? Promise.resolve();
                const next = previous
                    .then(() => this.handle(acks, queue, msg))
                    .catch((e) => this.emitUpstream('error', e))
                    .finally(() => {
                        if (this._chains.get(key) === next) this._chains.delete(key);
                    });
                this._chains.set(key, next);
            });
        }
    }

    /** The broker went away (or could not be reached): try again later. */
    private lost(error: unknown): void {
        if (this._closing || this._timer !== undefined) return;
        this.emit('disconnected', error);
        const base = this.options.reconnectDelay ?? 100;
        this._delay = this._delay === 0 ? base : Math.min(this._delay * 2, 5000);
        const retry = () => {
            this._timer = undefined;
            if (this._closing) return;
            // a broker that is still starting may take the connection but not answer: give up
            // on an attempt after 10 s (its connection is closed) and try again
            let settled = false;
            const watchdog = this.after(10000, () => {
                if (settled) return;
                settled = true;
                const c = this._connection;
                this._connection = undefined;
                this._channel = undefined;
                c?.close().catch(noop);
                this.lost(new ClusterError('CONNECTION', 'the broker did not answer within 10 s'));
            });
            this.connect()
                .then(() => this.consume())
                .then(() => {
                    if (settled) return;
                    settled = true;
                    this.cancel(watchdog);
                    this._delay = 0;
                    this.reconnects++;
                    this.emit('reconnected');
                })
                .catch((e) => {
                    if (settled) return;
                    settled = true;
                    this.cancel(watchdog);
                    this.lost(e);
                });
        };
        this._timer = this.after(this._delay, retry);
    }

    private async handle(acks: AckBatcher, queue: string, msg: ConsumeMessage): Promise<void> {
        // acknowledgements are batched per channel (at the end of the turn, in delivery order);
        // on a channel that is gone the broker has requeued the frame already
        const settle = (ack: boolean) => acks.settle(msg, ack);
        let frame: Out;
        try {
            frame = DataSerializer.parse(msg.content.toString('utf8')) as Out;
            if (!(frame instanceof DataFrame)) throw new Error(`a ${typeof frame} instead of a DataFrame`);
        } catch (e) {
            this.invalid++;
            settle(false);
            const error = new ClusterError(
                'INVALID_MESSAGE',
                `message ${msg.properties.messageId ?? '(no id)'} on ${queue} is not a frame: ${(e as Error).message}`,
                e,
            );
            this.emit('deadletter', { frameUID: msg.properties.messageId, queue, attempts: 1, error } as DeadLetterEvent);
            return;
        }
        const receipts = this.model?.findDataService<DataService<string, FrameReceipt>>(FrameReceipt);
        if (msg.fields.redelivered && receipts && (await receipts.findByUID(frame.uid))) {
            this.duplicates++;
            settle(true);
            return;
        }
        const before = Number(msg.properties.headers?.['x-delivery-count'] ?? 0) || 0;
        const max = this.options.maxAttempts ?? 3;
        let attempts = before;
        let error: unknown = new ClusterError('INVALID_MESSAGE', 'no attempt made');
        while (attempts < max) {
            attempts++;
            // a fresh copy for every attempt: a failed one may have changed the objects
            const copy = attempts === before + 1 ? frame : (DataSerializer.parse(msg.content.toString('utf8')) as Out);
            try {
                await this.runFrame(copy);
                this.processed++;
                settle(true);
                return;
            } catch (e) {
                error = e;
                if (this._closing) return;
            }
        }
        this.deadLettered++;
        settle(false);
        this.emit('deadletter', { frameUID: frame.uid, queue, attempts, error } as DeadLetterEvent);
    }

    /** Push one frame in its own frame context and wait until a sink stored it. */
    private runFrame(frame: Out): Promise<void> {
        return new Promise<void>((resolve, reject) => {
            const done = (e?: unknown) => {
                if (this._waiters.get(frame.uid) !== waiter) return;
                this._waiters.delete(frame.uid);
                this.cancel(timer);
                if (e === undefined) resolve();
                else reject(e);
            };
            const waiter: Waiter = { resolve: () => done(), reject: (e) => done(e ?? new Error('failed')) };
            this._waiters.set(frame.uid, waiter);
            const ms = this.options.completionTimeout ?? 30000;
            const timeout = () =>
                waiter.reject(new ClusterError('INVALID_MESSAGE', `frame ${frame.uid} did not reach a sink within ${ms} ms`));
            const timer = this.after(ms, timeout);
            frameContext.run({ frameUID: frame.uid, states: new Map(), written: new Set() }, () => {
                this.push(frame).catch((e) => waiter.reject(e));
            });
        });
    }

    /** Call `fn` after `ms` milliseconds of the model's time. */
    private after(ms: number, fn: () => void): unknown {
        const time = this.model?.timeService;
        return time ? time.setTimeout(fn, ms, TimeUnit.MILLISECOND) : setTimeout(fn, ms);
    }

    /** Cancel a call of {@link after}. */
    private cancel(handle: unknown): void {
        if (handle === undefined) return;
        const time = this.model?.timeService;
        if (time) time.clearTimeout(handle);
        else clearTimeout(handle as NodeJS.Timeout);
    }

    /**
     * Stop consuming and close the connection; frames a sink stored are acknowledged first (the
     * batch of this turn is sent now), unacknowledged ones go back to the broker.
     */
    public async close(): Promise<void> {
        this._closing = true;
        this.cancel(this._timer);
        this._timer = undefined;
        const c = this._connection;
        const channel = this._channel;
        this._connection = undefined;
        this._channel = undefined;
        // the acknowledgements settled in this turn would be sent at its end, after the connection is
        // gone: send them now, and close their channel before the connection (amqplib does not keep
        // the order of frames on different channels, so the connection's close could overtake them)
        if (channel) {
            this._acks?.flush();
            await channel.close().catch(noop);
        }
        for (const w of Array.from(this._waiters.values())) w.reject(new ClusterError('CLOSED', 'the source was closed'));
        if (c) await c.close().catch(noop);
    }
}

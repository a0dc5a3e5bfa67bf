import type { ChannelModel, ConfirmChannel } from 'amqplib';
import { DataFrame, DataSerializer, SinkNode, SinkNodeOptions, PushOptions } from '@openhps/core';
import { ClusterError } from './ClusterError';
import { ClusterTopology, ClusterTopologyOptions, connectAny, declareTopology, resolveTopology } from './topology';

/** Options of a {@link FramePublisher}. */
export interface FramePublisherOptions extends ClusterTopologyOptions {
    /** Socket options passed to amqplib (heartbeat, TLS). */
    socketOptions?: object;
}

/**
 * Publishes frames to the partitioned queues of a clustered model: each frame goes to the
 * consistent-hash exchange with its object's uid (the frame's source) as routing key, so all
 * frames of one object land in one partition, in the order they were published. Messages are
 * persistent and confirmed by the broker.
 *
 * @example
 * ```ts
 * const publisher = new FramePublisher({ url: 'amqp://127.0.0.1', partitions: 8 });
 * await publisher.connect();
 * await publisher.publish(new DataFrame(phone));  // resolves on the broker's confirm
 * await publisher.close();
 * ```
 */
export class FramePublisher {
    /** The topology, with defaults filled in. */
    public readonly topology: ClusterTopology;
    /** Frames confirmed by the broker. */
    public published = 0;
    private _connection?: ChannelModel;
    private _channel?: ConfirmChannel;
    private _closed = false;
    private _connecting?: Promise<void>;

    /** @throws ClusterError `INVALID_OPTIONS` */
    constructor(public readonly options: FramePublisherOptions) {
        this.topology = resolveTopology(options);
    }

    /**
     * The routing key of a frame: the uid of its source object.
     * @throws ClusterError `NO_OBJECT_UID` for a frame without a source object (or a source without uid)
     */
    public static routingKey(frame: DataFrame): string {
        if (!(frame instanceof DataFrame)) throw new ClusterError('NO_OBJECT_UID', `not a DataFrame: ${String(frame)}`);
        const uid = frame.source?.uid;
        if (typeof uid !== 'string' || uid.length === 0)
            throw new ClusterError('NO_OBJECT_UID', `frame ${frame.uid} has no source object uid to route it by (set frame.source)`);
        return uid;
    }

    /** Connect and declare the topology. Idempotent. @throws ClusterError `CONNECTION`, `TOPOLOGY` */
    public connect(): Promise<void> {
        if (this._closed) return Promise.reject(new ClusterError('CLOSED', 'the publisher was closed'));
        if (this._channel) return Promise.resolve();
        // concurrent publishes share one connection, so their order is kept
        this._connecting ??= this._connect().finally(() => (this._connecting = undefined));
        return this._connecting;
    }

    private async _connect(): Promise<void> {
        const connection = await connectAny(this.topology.urls, this.options.socketOptions);
        try {
            const channel = await connection.createConfirmChannel();
            await declareTopology(channel, this.topology);
            channel.on('error', () => undefined);
            connection.on('close', () => {
                this._channel = undefined;
                this._connection = undefined;
            });
            this._connection = connection;
            this._channel = channel;
        } catch (e) {
            await connection.close().catch(() => undefined);
            throw e;
        }
    }

    /**
     * Publish a frame; resolves when the broker has confirmed it (it is then on disk in its
     * partition). Frames of one object are delivered in the order of their publish calls.
     * @throws ClusterError `NO_OBJECT_UID` (synchronously checked, nothing is sent), `CONNECTION`
     */
    public async publish(frame: DataFrame): Promise<void> {
        const key = FramePublisher.routingKey(frame);
        if (this._closed) throw new ClusterError('CLOSED', 'the publisher was closed');
        if (!this._channel) await this.connect();
        const channel = this._channel!;
        const body = Buffer.from(DataSerializer.stringify(frame));
        await new Promise<void>((resolve, reject) => {
            channel.publish(
                this.topology.exchange,
                key,
                body,
                { persistent: true, messageId: frame.uid, contentType: 'application/json', headers: { 'x-openhps-object': key } },
                (err) =>
                    err
                        ? reject(
                              new ClusterError('CONNECTION', `the broker did not confirm frame ${frame.uid}: ${err.message ?? err}`, err),
                          )
                        : resolve(),
            );
        });
        this.published++;
    }

    /** Close the connection (after the pending confirms). */
    public async close(): Promise<void> {
        this._closed = true;
        const c = this._connection;
        this._channel = undefined;
        this._connection = undefined;
        if (c) await c.close().catch(() => undefined);
    }
}

/** Options of a {@link ClusterPublisherNode}. */
export interface ClusterPublisherNodeOptions extends SinkNodeOptions, FramePublisherOptions {}

/**
 * The end of a producer model that feeds a clustered model: every frame is published (see
 * {@link FramePublisher}) and `completed` is emitted once the broker confirmed it.
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .from(new CallbackSourceNode(() => new DataFrame(tag)))
 *   .to(new ClusterPublisherNode({ url: 'amqp://127.0.0.1', partitions: 8 }));
 * ```
 */
export class ClusterPublisherNode<In extends DataFrame = DataFrame> extends SinkNode<In> {
    /** The publisher. */
    public readonly publisher: FramePublisher;

    constructor(options: ClusterPublisherNodeOptions) {
        super({ persistence: false, ...options });
        this.publisher = new FramePublisher(options);
        this.on('build', () => this.publisher.connect());
        this.on('destroy', () => this.publisher.close());
    }

    /** Publish the frame(s). */
    public async onPush(frame: In | In[], _options?: PushOptions): Promise<void> {
        const frames = Array.isArray(frame) ? frame : [frame];
        await Promise.all(frames.map((f) => this.publisher.publish(f)));
    }
}

import type { Channel } from 'amqplib';
import { ClusterError } from './ClusterError';

/** Where the partitioned frames of one model live on the broker. */
export interface ClusterTopologyOptions {
    /** The broker, e.g. `amqp://guest:guest@127.0.0.1:5672` (a list: tried in turn, for a RabbitMQ cluster). */
    url: string | string[];
    /** The consistent-hash exchange frames are published to. Default `openhps.frames`. */
    exchange?: string;
    /**
     * Number of partition queues (P). Every replica consumes all of them and the broker gives each
     * to one replica at a time, so P bounds the useful number of replicas. Default 8. The publisher
     * and every replica must use the same P (a queue declared with other arguments is refused).
     */
    partitions?: number;
    /**
     * The kind of partition queue. `classic` (the default): durable classic queues, which recover
     * at once after a broker restart; a frame that kills its replica every time is redelivered to
     * the next replica without a broker-side count. `quorum`: replicated quorum queues (for a
     * RabbitMQ cluster), whose `x-delivery-count` counts such deliveries as attempts and whose
     * `x-delivery-limit` ({@link deliveryLimit}) dead-letters the frame. On RabbitMQ 3.10 a
     * single-node quorum queue killed with SIGKILL did not always accept consumers again within a
     * minute in our tests, hence the default.
     */
    queueType?: 'classic' | 'quorum';
    /**
     * Also take frames that devices publish over MQTT (RabbitMQ's `rabbitmq_mqtt` plugin) to
     * `<mqttTopic>/<object uid>`, e.g. `openhps/frames/phone-1`, the payload a serialised DataFrame
     * (`DataSerializer.stringify`): the exchange is bound to `amq.topic`, and the topic, one per
     * object, is the routing key that picks the partition. Default: no MQTT ingress.
     */
    mqttTopic?: string;
    /** Quorum queues: the broker dead-letters a frame delivered this many more times (`x-delivery-limit`). Default 10. */
    deliveryLimit?: number;
}

/** The names and arguments of a topology, with defaults filled in. */
export interface ClusterTopology {
    urls: string[];
    exchange: string;
    partitions: number;
    /** The partition queues, `${exchange}.p0`... */
    queues: string[];
    /** The exchange dead-lettered frames go to (fanout), `${exchange}.dead`. */
    deadExchange: string;
    /** The queue that keeps them, `${exchange}.dead`. */
    deadQueue: string;
    deliveryLimit: number;
    queueType: 'classic' | 'quorum';
    mqttTopic?: string;
}

/**
 * Fill in and check topology options.
 * @throws ClusterError `INVALID_OPTIONS`
 */
export function resolveTopology(options: ClusterTopologyOptions): ClusterTopology {
    if (options === undefined || options === null)
        throw new ClusterError('INVALID_OPTIONS', 'cluster options are required (at least a url)');
    const urls = Array.isArray(options.url) ? options.url : [options.url];
    if (urls.length === 0 || urls.some((u) => typeof u !== 'string' || !/^amqps?:\/\//.test(u)))
        throw new ClusterError(
            'INVALID_OPTIONS',
            `url must be an amqp:// or amqps:// url (or a list of them), not ${JSON.stringify(options.url)}`,
        );
    const exchange = options.exchange ?? 'openhps.frames';
    if (typeof exchange !== 'string' || exchange.length === 0 || exchange.length > 200)
        throw new ClusterError('INVALID_OPTIONS', `exchange must be a non-empty name, not ${JSON.stringify(exchange)}`);
    const partitions = options.partitions ?? 8;
    if (!Number.isInteger(partitions) || partitions < 1 || partitions > 1024)
        throw new ClusterError('INVALID_OPTIONS', `partitions must be an integer from 1 to 1024, not ${partitions}`);
    const deliveryLimit = options.deliveryLimit ?? 10;
    if (!Number.isInteger(deliveryLimit) || deliveryLimit < 1)
        throw new ClusterError('INVALID_OPTIONS', `deliveryLimit must be a positive integer, not ${deliveryLimit}`);
    const queueType = options.queueType ?? 'classic';
    if (queueType !== 'classic' && queueType !== 'quorum')
        throw new ClusterError('INVALID_OPTIONS', `queueType must be "classic" or "quorum", not ${JSON.stringify(queueType)}`);
    const mqttTopic = options.mqttTopic;
    if (mqttTopic !== undefined && (typeof mqttTopic !== 'string' || !/^[A-Za-z0-9_-]+(\/[A-Za-z0-9_-]+)*$/.test(mqttTopic)))
        throw new ClusterError(
            'INVALID_OPTIONS',
            `mqttTopic must be a topic without wildcards, like "openhps/frames", not ${JSON.stringify(mqttTopic)}`,
        );
    const queues = Array.from({ length: partitions }, (_, i) => `${exchange}.p${i}`);
    return {
        urls,
        exchange,
        partitions,
        queues,
        deadExchange: `${exchange}.dead`,
        deadQueue: `${exchange}.dead`,
        deliveryLimit,
        queueType,
        mqttTopic,
    };
}

/**
 * Declare the topology (idempotent; publisher and replicas all call it): the consistent-hash
 * exchange, P durable queues (classic or quorum) with single-active-consumer, each bound with weight 1, and
 * the dead-letter exchange and queue.
 * @throws ClusterError `TOPOLOGY` when the broker refuses (e.g. the plugin is not enabled)
 */
export async function declareTopology(channel: Channel, t: ClusterTopology): Promise<void> {
    try {
        // first: a broker without the plugin refuses it before anything else is declared
        await channel.assertExchange(t.exchange, 'x-consistent-hash', { durable: true });
        await channel.assertExchange(t.deadExchange, 'fanout', { durable: true });
        await channel.assertQueue(t.deadQueue, { durable: true, arguments: { 'x-queue-type': t.queueType } });
        await channel.bindQueue(t.deadQueue, t.deadExchange, '');
        for (const q of t.queues) {
            await channel.assertQueue(q, {
                durable: true,
                arguments: {
                    'x-queue-type': t.queueType,
                    'x-single-active-consumer': true,
                    ...(t.queueType === 'quorum' ? { 'x-delivery-limit': t.deliveryLimit } : {}),
                    'x-dead-letter-exchange': t.deadExchange,
                },
            });
            // the binding key of a consistent-hash exchange is the queue's weight
            await channel.bindQueue(q, t.exchange, '1');
        }
        if (t.mqttTopic !== undefined) {
            // RabbitMQ's MQTT plugin publishes to amq.topic with the topic's slashes as dots
            await channel.bindExchange(t.exchange, 'amq.topic', `${t.mqttTopic.replace(/\//g, '.')}.#`);
        }
    } catch (e) {
        const msg = (e as Error).message ?? String(e);
        const hint = /x-consistent-hash|invalid exchange type|command_invalid/i.test(msg)
            ? ' (is the rabbitmq_consistent_hash_exchange plugin enabled? rabbitmq-plugins enable rabbitmq_consistent_hash_exchange)'
            : '';
        throw new ClusterError('TOPOLOGY', `the broker refused the cluster topology: ${msg}${hint}`, e);
    }
}

/** Connect to the first url that answers. @throws ClusterError `CONNECTION` */
export async function connectAny(urls: string[], socketOptions?: object): Promise<import('amqplib').ChannelModel> {
    const amqp = await import('amqplib');
    let last: unknown;
    for (const url of urls) {
        try {
            const connection = await amqp.connect(url, socketOptions);
            // an error closes the connection; its owner reacts to 'close'
            connection.on('error', () => undefined);
            return connection;
        } catch (e) {
            last = e;
        }
    }
    throw new ClusterError(
        'CONNECTION',
        `cannot connect to ${urls.map((u) => u.replace(/:[^:@/]*@/, ':***@')).join(', ')}: ${(last as Error)?.message}`,
        last,
    );
}

import { expect } from 'chai';
import { ClusterError, declareTopology, resolveTopology } from '@openhps/cluster';

const invalid = (options: unknown, message: string) =>
    expect(() => resolveTopology(options as any))
        .to.throw(ClusterError, message)
        .with.property('code', 'INVALID_OPTIONS');

describe('cluster: resolveTopology (no broker)', () => {
    it('fills the defaults: exchange openhps.frames, 8 partitions, delivery limit 10, classic queues', () => {
        expect(resolveTopology({ url: 'amqps://h' })).to.deep.equal({
            urls: ['amqps://h'],
            exchange: 'openhps.frames',
            partitions: 8,
            queues: [0, 1, 2, 3, 4, 5, 6, 7].map((i) => `openhps.frames.p${i}`),
            deadExchange: 'openhps.frames.dead',
            deadQueue: 'openhps.frames.dead',
            deliveryLimit: 10,
            queueType: 'classic',
            mqttTopic: undefined,
        });
        const t = resolveTopology({
            url: ['amqp://a', 'amqp://b'],
            exchange: 'x',
            partitions: 1024,
            deliveryLimit: 1,
            queueType: 'quorum',
            mqttTopic: 'a/b_c-1',
        });
        expect([t.urls, t.partitions, t.queues.length, t.queues[1023], t.deliveryLimit, t.queueType, t.mqttTopic]).to.deep.equal([
            ['amqp://a', 'amqp://b'],
            1024,
            1024,
            'x.p1023',
            1,
            'quorum',
            'a/b_c-1',
        ]);
        expect(resolveTopology({ url: 'amqp://h', exchange: 'e'.repeat(200) }).exchange).to.have.length(200);
        // a topic of one level, and of three
        expect(resolveTopology({ url: 'amqp://h', mqttTopic: 'frames' }).mqttTopic).to.equal('frames');
        expect(resolveTopology({ url: 'amqp://h', mqttTopic: 'a/b/c' }).mqttTopic).to.equal('a/b/c');
    });

    it('names what is wrong', () => {
        invalid(undefined, 'cluster options are required (at least a url)');
        invalid(null, 'cluster options are required');
        invalid({ url: 'http://h' }, 'url must be an amqp:// or amqps:// url (or a list of them), not "http://h"');
        invalid({ url: ['amqp://a', 'x amqp://b'] }, 'not ["amqp://a","x amqp://b"]');
        invalid({ url: [7] }, 'not [7]');
        // an object that prints as an amqp url is not a url
        const printsAsUrl = { toString: () => 'amqp://h' };
        expect(() => resolveTopology({ url: [printsAsUrl] } as any)).to.throw(ClusterError, 'url must be an amqp:// or amqps:// url');
        invalid({ url: 'amqp://h', exchange: '' }, 'exchange must be a non-empty name, not ""');
        invalid({ url: 'amqp://h', exchange: 'e'.repeat(201) }, 'exchange must be a non-empty name');
        invalid({ url: 'amqp://h', exchange: 5 }, 'exchange must be a non-empty name, not 5');
        invalid({ url: 'amqp://h', partitions: 1025 }, 'partitions must be an integer from 1 to 1024, not 1025');
        invalid({ url: 'amqp://h', deliveryLimit: 0 }, 'deliveryLimit must be a positive integer, not 0');
        invalid({ url: 'amqp://h', deliveryLimit: 2.5 }, 'deliveryLimit must be a positive integer, not 2.5');
        invalid({ url: 'amqp://h', queueType: 'stream' }, 'queueType must be "classic" or "quorum", not "stream"');
        for (const topic of ['a/#', 'a/+', '/a', 'a/', 'a//b', 7]) {
            invalid(
                { url: 'amqp://h', mqttTopic: topic },
                `mqttTopic must be a topic without wildcards, like "openhps/frames", not ${JSON.stringify(topic)}`,
            );
        }
    });
});

/** A channel that records what is declared (in order) and can refuse a call. */
function recordingChannel(refuse?: { at: string; error: unknown }) {
    const calls: unknown[][] = [];
    const record =
        (name: string) =>
        async (...args: unknown[]) => {
            calls.push([name, ...args]);
            if (refuse && refuse.at === name) throw refuse.error;
            return {};
        };
    const channel = {
        assertExchange: record('assertExchange'),
        assertQueue: record('assertQueue'),
        bindQueue: record('bindQueue'),
        bindExchange: record('bindExchange'),
    };
    return { calls, channel: channel as any };
}

describe('cluster: declareTopology (a recording channel, no broker)', () => {
    it('declares the exchange, the dead-letter pair and every partition queue with its arguments, in this order', async () => {
        const { calls, channel } = recordingChannel();
        await declareTopology(channel, resolveTopology({ url: 'amqp://h', exchange: 'f', partitions: 2 }));
        const queue = {
            durable: true,
            arguments: { 'x-queue-type': 'classic', 'x-single-active-consumer': true, 'x-dead-letter-exchange': 'f.dead' },
        };
        expect(calls).to.deep.equal([
            ['assertExchange', 'f', 'x-consistent-hash', { durable: true }],
            ['assertExchange', 'f.dead', 'fanout', { durable: true }],
            ['assertQueue', 'f.dead', { durable: true, arguments: { 'x-queue-type': 'classic' } }],
            ['bindQueue', 'f.dead', 'f.dead', ''],
            ['assertQueue', 'f.p0', queue],
            ['bindQueue', 'f.p0', 'f', '1'],
            ['assertQueue', 'f.p1', queue],
            ['bindQueue', 'f.p1', 'f', '1'],
        ]);
    });

    it('quorum queues carry the delivery limit; an MQTT topic binds amq.topic with dots', async () => {
        const { calls, channel } = recordingChannel();
        await declareTopology(
            channel,
            resolveTopology({ url: 'amqp://h', exchange: 'f', partitions: 1, queueType: 'quorum', deliveryLimit: 3, mqttTopic: 'site/a' }),
        );
        expect(calls[4]).to.deep.equal([
            'assertQueue',
            'f.p0',
            {
                durable: true,
                arguments: {
                    'x-queue-type': 'quorum',
                    'x-single-active-consumer': true,
                    'x-delivery-limit': 3,
                    'x-dead-letter-exchange': 'f.dead',
                },
            },
        ]);
        expect(calls[calls.length - 1]).to.deep.equal(['bindExchange', 'f', 'amq.topic', 'site.a.#']);
    });

    it("a refusal is a TOPOLOGY ClusterError with the broker's message, and the plugin hint when the exchange type is unknown", async () => {
        const t = resolveTopology({ url: 'amqp://h', exchange: 'f', partitions: 1 });
        const refused = async (refuse: { at: string; error: unknown }) => {
            try {
                await declareTopology(recordingChannel(refuse).channel, t);
            } catch (e) {
                return e as ClusterError;
            }
            throw new Error('declareTopology did not throw');
        };
        const plugin = await refused({
            at: 'assertExchange',
            error: new Error("COMMAND_INVALID - invalid exchange type 'x-consistent-hash'"),
        });
        expect(plugin).to.be.instanceOf(ClusterError);
        expect(plugin.code).to.equal('TOPOLOGY');
        expect(plugin.message).to.equal(
            "the broker refused the cluster topology: COMMAND_INVALID - invalid exchange type 'x-consistent-hash'" +
                ' (is the rabbitmq_consistent_hash_exchange plugin enabled? rabbitmq-plugins enable rabbitmq_consistent_hash_exchange)',
        );
        const other = await refused({ at: 'bindQueue', error: new Error('PRECONDITION_FAILED - inequivalent arg') });
        expect(other.message).to.equal('the broker refused the cluster topology: PRECONDITION_FAILED - inequivalent arg');
        const notAnError = await refused({ at: 'assertQueue', error: 'channel closed' });
        expect(notAnError.message).to.equal('the broker refused the cluster topology: channel closed');
    });
});

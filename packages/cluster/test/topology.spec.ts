import { expect } from 'chai';
import { ClusterError, resolveTopology } from '@openhps/cluster';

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
    });

    it('names what is wrong', () => {
        invalid(undefined, 'cluster options are required (at least a url)');
        invalid(null, 'cluster options are required');
        invalid({ url: 'http://h' }, 'url must be an amqp:// or amqps:// url (or a list of them), not "http://h"');
        invalid({ url: ['amqp://a', 'x amqp://b'] }, 'not ["amqp://a","x amqp://b"]');
        invalid({ url: [7] }, 'not [7]');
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

import { expect } from 'chai';
import type { Channel, Message } from 'amqplib';
import { AckBatcher } from '../src/AckBatcher';

/** A channel that records what would be sent to the broker. */
function recordingChannel() {
    const sent: string[] = [];
    const channel = {
        ack: (m: Message, multiple?: boolean) => sent.push(`ack ${m.fields.deliveryTag}${multiple ? ' multiple' : ''}`),
        nack: (m: Message, multiple?: boolean, requeue?: boolean) =>
            sent.push(`nack ${m.fields.deliveryTag}${multiple ? ' multiple' : ''}${requeue === false ? '' : ' requeue'}`),
    } as unknown as Channel;
    return { sent, channel };
}

const msg = (tag: number) => ({ fields: { deliveryTag: tag }, properties: {}, content: Buffer.alloc(0) }) as unknown as Message;

describe('cluster: AckBatcher (acknowledgements per channel and turn)', () => {
    it('acknowledges the settled front with one ack (multiple) and nothing still in process', () => {
        const { sent, channel } = recordingChannel();
        const acks = new AckBatcher(channel);
        const m = [1, 2, 3, 4, 5].map(msg);
        m.forEach((x) => acks.delivered(x));
        acks.settle(m[1], true);
        acks.settle(m[0], true);
        acks.flush();
        expect(sent).to.deep.equal(['ack 2 multiple']);
        expect(acks.outstanding).to.equal(3);
        expect(acks.unsettled).to.equal(3);
        acks.settle(m[2], true);
        acks.settle(m[3], true);
        acks.settle(m[4], true);
        acks.flush();
        expect(sent).to.deep.equal(['ack 2 multiple', 'ack 5 multiple']);
        expect(acks.frames).to.equal(2);
        expect(acks.outstanding).to.equal(0);
    });

    it('settles a delivery behind one in process on its own at once, and never acknowledges the one in process', () => {
        const { sent, channel } = recordingChannel();
        const acks = new AckBatcher(channel);
        const m = [1, 2, 3, 4].map(msg);
        m.forEach((x) => acks.delivered(x));
        acks.settle(m[2], true);
        acks.settle(m[3], false);
        acks.flush();
        // 1 and 2 are in process: 3 acknowledged alone (not multiple, which would cover 1 and 2), 4 rejected alone
        expect(sent).to.deep.equal(['ack 3', 'nack 4']);
        expect(acks.unsettled).to.equal(2);
        acks.settle(m[0], true);
        acks.settle(m[1], true);
        acks.flush();
        expect(sent).to.deep.equal(['ack 3', 'nack 4', 'ack 2 multiple']);
        expect(acks.outstanding).to.equal(0);
    });

    it('keeps delivery order around a rejection in the front: acks before it, the nack, then the acks after it', () => {
        const { sent, channel } = recordingChannel();
        const acks = new AckBatcher(channel);
        const m = [7, 8, 9, 10].map(msg);
        m.forEach((x) => acks.delivered(x));
        acks.settle(m[0], true);
        acks.settle(m[1], true);
        acks.settle(m[2], false);
        acks.settle(m[3], true);
        acks.flush();
        expect(sent).to.deep.equal(['ack 8 multiple', 'nack 9', 'ack 10 multiple']);
    });

    it('sends at the end of the turn, once for everything settled in it; a second settle of a delivery is ignored', async () => {
        const { sent, channel } = recordingChannel();
        let frames = 0;
        const acks = new AckBatcher(channel, () => frames++);
        const m = [1, 2, 3].map(msg);
        m.forEach((x) => acks.delivered(x));
        m.forEach((x) => acks.settle(x, true));
        acks.settle(m[0], false);
        expect(sent).to.deep.equal([]);
        await new Promise((r) => setImmediate(r));
        expect(sent).to.deep.equal(['ack 3 multiple']);
        expect(frames).to.equal(1);
    });

    it('forgets its deliveries when the channel is gone (the broker requeued them)', () => {
        const channel = {
            ack: () => {
                throw new Error('Channel closed');
            },
            nack: () => undefined,
        } as unknown as Channel;
        const acks = new AckBatcher(channel);
        acks.delivered(msg(1));
        acks.settle(msg(1), true);
        acks.flush();
        expect(acks.outstanding).to.equal(0);
        expect(acks.unsettled).to.equal(0);
    });
});

import type { Channel, Message } from 'amqplib';

interface Delivery {
    msg: Message;
    /** undefined: in process; true: acknowledge; false: reject (dead-letter). */
    outcome?: boolean;
}

/**
 * Settles the deliveries of one AMQP channel with as few frames to the broker as possible,
 * without delaying any of them by more than one turn of the event loop.
 *
 * Delivery tags on a channel are consecutive, so the settled deliveries at the front of the
 * channel's delivery order are acknowledged together with one `basic.ack` (`multiple`), up to
 * the first one still in process. A delivery settled behind one in process is settled on its
 * own at once (a slow frame never holds back the others' acknowledgements, so it never uses up
 * the other partitions' prefetch). A rejected delivery is rejected on its own, in order.
 *
 * Nothing is acknowledged before {@link settle} is called for it: the at-least-once guarantee
 * (acknowledge only what a sink stored) is unchanged; only the number of protocol frames drops.
 *
 * @example
 * ```ts
 * const acks = new AckBatcher(channel);
 * channel.consume(queue, (msg) => { acks.delivered(msg); process(msg).then(() => acks.settle(msg, true)); });
 * ```
 * @internal
 */
export class AckBatcher {
    /** `basic.ack` / `basic.nack` frames sent (each may settle many deliveries). */
    public frames = 0;
    private readonly _order: Delivery[] = [];
    private readonly _byTag = new Map<number, Delivery>();
    private _scheduled = false;
    private _unsettled = 0;

    /**
     * @param channel the channel the deliveries came on
     * @param onFrame called for every `basic.ack` / `basic.nack` sent
     */
    constructor(
        private readonly channel: Channel,
        private readonly onFrame?: () => void,
    ) {}

    /** Deliveries not yet settled with the broker (including those settled in this turn). */
    public get outstanding(): number {
        return this._order.length;
    }

    /** Deliveries for which {@link settle} has not been called yet (in process). */
    public get unsettled(): number {
        return this._unsettled;
    }

    /** Record a delivery, in the order the channel delivered it. */
    public delivered(msg: Message): void {
        const d: Delivery = { msg };
        this._order.push(d);
        this._byTag.set(msg.fields.deliveryTag, d);
        this._unsettled++;
    }

    /** Acknowledge (`true`) or reject without requeueing (`false`) a delivery; sent at the end of this turn. */
    public settle(msg: Message, ack: boolean): void {
        const d = this._byTag.get(msg.fields.deliveryTag);
        if (!d || d.outcome !== undefined) return;
        d.outcome = ack;
        this._unsettled--;
        if (!this._scheduled) {
            this._scheduled = true;
            setImmediate(() => this.flush());
        }
    }

    /** Send what is settled now. */
    public flush(): void {
        this._scheduled = false;
        try {
            let i = 0;
            let lastAck: Message | undefined;
            for (; i < this._order.length; i++) {
                const d = this._order[i];
                if (d.outcome === undefined) break;
                if (d.outcome) {
                    lastAck = d.msg;
                } else {
                    if (lastAck) this.send(lastAck, true, true);
                    lastAck = undefined;
                    this.send(d.msg, false, false);
                }
                this._byTag.delete(d.msg.fields.deliveryTag);
            }
            if (lastAck) this.send(lastAck, true, true);
            this._order.splice(0, i);
            // settled behind one in process: each on its own
            for (let j = 1; j < this._order.length;) {
                const d = this._order[j];
                if (d.outcome === undefined) {
                    j++;
                    continue;
                }
                this.send(d.msg, d.outcome, false);
                this._byTag.delete(d.msg.fields.deliveryTag);
                this._order.splice(j, 1);
            }
        } catch {
            // the channel is gone: the broker has requeued what it had not been told about
            this._order.length = 0;
            this._byTag.clear();
            this._unsettled = 0;
        }
    }

    private send(msg: Message, ack: boolean, multiple: boolean): void {
        this.frames++;
        this.onFrame?.();
        if (ack) this.channel.ack(msg, multiple);
        else this.channel.nack(msg, false, false);
    }
}

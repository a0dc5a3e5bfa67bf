/**
 * Publishes the measurements of 50 phones (2000 frames) to the clustered model: each frame goes
 * to its phone's partition (the phone's uid is the routing key).
 */
import { Absolute2DPosition, Accuracy1D, DataFrame, DataObject, LengthUnit } from '@openhps/core';
import { FramePublisher } from '@openhps/cluster';

const url = process.env.AMQP_URL ?? 'amqp://guest:guest@127.0.0.1:5672';

async function main(): Promise<void> {
    const publisher = new FramePublisher({ url, exchange: 'example.cluster', partitions: 8 });
    await publisher.connect();
    for (let step = 0; step < 40; step++) {
        const frames: Promise<void>[] = [];
        for (let i = 0; i < 50; i++) {
            const phone = new DataObject(`phone-${i}`);
            const p = new Absolute2DPosition(i + Math.cos(step / 6) * 4, Math.sin(step / 4) * 3, LengthUnit.METER);
            p.timestamp = 1_000_000 + step * 100;
            p.accuracy = new Accuracy1D(1, LengthUnit.METER);
            phone.position = p;
            frames.push(publisher.publish(new DataFrame(phone)));
        }
        await Promise.all(frames); // confirmed by the broker
        await new Promise((r) => setTimeout(r, 50));
    }
    console.log(`producer: ${publisher.published} frames published`);
    await publisher.close();
}

main().catch((e) => {
    console.error(e);
    process.exit(1);
});

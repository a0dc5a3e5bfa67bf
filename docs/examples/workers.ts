// Trilateration on a pool of two worker threads; the main thread collects the results.
import { ModelBuilder, WorkerNode, DataFrame, DataObject, Absolute2DPosition, RelativeDistance, CallbackSinkNode } from '@openhps/core';

async function main(): Promise<void> {
    const results = new Map<string, number[]>();
    let allDone!: () => void;
    const done = new Promise<void>((resolve) => (allDone = resolve));
    const model = await ModelBuilder.create()
        .from()
        .via(
            new WorkerNode(
                (builder) => {
                    // evaluated inside each worker: require what you use
                    const { TrilaterationNode } = require('@openhps/core');
                    builder.via(new TrilaterationNode());
                },
                { poolSize: 2 },
            ),
        )
        .to(new CallbackSinkNode((frame: DataFrame) => {
            const v = frame.source.getPosition()!.toVector3();
            results.set(frame.source.uid, [v.x, v.y].map((c) => Math.round(c * 100) / 100));
            if (results.size === 4) allDone();
        }))
        .build();

    const beacons: [string, number, number][] = [['b1', 0, 0], ['b2', 10, 0], ['b3', 0, 10]];
    const phones: [string, number, number][] = [['phone-1', 3, 4], ['phone-2', 5, 5], ['phone-3', 1, 8], ['phone-4', 7, 2]];
    for (const [uid, px, py] of phones) {
        const phone = new DataObject(uid);
        const frame = new DataFrame(phone);
        for (const [beacon, x, y] of beacons) {
            frame.addObject(new DataObject(beacon).setPosition(new Absolute2DPosition(x, y)));
            phone.addRelativePosition(new RelativeDistance(beacon, Math.hypot(px - x, py - y)));
        }
        await model.push(frame);                      // resolves when a worker's graph accepted it
    }
    await done;
    for (const uid of [...results.keys()].sort()) console.log(uid, results.get(uid));
    await model.destroy();                            // ends the worker threads, so the process exits
}

main();

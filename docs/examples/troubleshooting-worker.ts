// A worker's builder function runs in another thread: it sees only what it requires itself.
import { ModelBuilder, WorkerNode, CallbackNode, DataFrame } from '@openhps/core';

const label = 'seen';                                            // a variable of the main thread

async function main(): Promise<void> {
    try {
        await ModelBuilder.create()
            .from()
            .via(new WorkerNode((builder) => {
                // CallbackNode and label are not defined in the worker: the build fails
                builder.via(new CallbackNode((frame: DataFrame) => void (frame.source.displayName = label)));
            }, { poolSize: 1, maxRestarts: 0, name: 'labeller' }))
            .to()
            .build();
    } catch (e) {
        console.log((e as Error).constructor.name, (e as Error).message.split('\n')[0]);
    }
}

main();

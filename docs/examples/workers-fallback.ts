// Where there are no worker threads, run the same node on the main thread.
import { ModelBuilder, WorkerNode, DataFrame, DataObject, CallbackSinkNode } from '@openhps/core';
import * as path from 'path';
import { HeavyNode } from './heavy-node';

async function main(): Promise<void> {
    // the graph file next to this one: heavy-graph.ts under ts-node, heavy-graph.js once compiled
    const graph = path.join(__dirname, 'heavy-graph' + path.extname(__filename));
    const heavy = WorkerNode.isSupported() ? new WorkerNode(graph, { poolSize: 2 }) : new HeavyNode();
    const model = await ModelBuilder.create()
        .from()
        .via(heavy)
        .to(new CallbackSinkNode((frame: DataFrame) => console.log(`${frame.source.uid}: ${frame.source.displayName}`)))
        .build();
    await model.push(new DataFrame(new DataObject('tag')));
    await model.whenIdle();
    await model.destroy();
}

main();

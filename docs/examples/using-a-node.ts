// Using the ShiftNode and the WalkSource of docs/writing-a-node.md in a model.
import { ModelBuilder, DataFrame, CallbackSinkNode } from '@openhps/core';
import { ShiftNode } from './shift-node';
import { WalkSource } from './walk-source';

async function main(): Promise<void> {
    const model = await ModelBuilder.create()
        .from(new WalkSource(3))
        .via(new ShiftNode(1))
        .to(new CallbackSinkNode((frame: DataFrame) => console.log(frame.source.getPosition()?.toVector3().toArray())))
        .build();
    for (let i = 0; i < 4; i++) await model.pull();  // the fourth pull finds no data
    await model.whenIdle();
    await model.destroy();
}

main();

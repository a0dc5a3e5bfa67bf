// A first model: frames pushed into the model's inlet reach a sink that prints their source's position.
import { ModelBuilder, DataFrame, DataObject, Absolute2DPosition, CallbackSinkNode } from '@openhps/core';

async function main(): Promise<void> {
    const model = await ModelBuilder.create()
        .from()                                                 // the model's inlet
        .to(new CallbackSinkNode((frame: DataFrame) => console.log(frame.source.uid, frame.source.getPosition()?.toVector3())))
        .build();

    const phone = new DataObject('phone');
    phone.setPosition(new Absolute2DPosition(1, 2));           // metres by default
    await model.push(new DataFrame(phone));                     // resolves when the first node after from() handled it
    await model.whenIdle();                                     // resolves when every node has
    await model.destroy();                                      // stops the model's timers: the process exits
}

main();

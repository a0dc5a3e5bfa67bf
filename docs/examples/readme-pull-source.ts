// A custom pull-based source: every pull of the model asks onPull() for a frame.
import { ModelBuilder, SourceNode, DataFrame, DataObject, Absolute2DPosition, CallbackSinkNode } from '@openhps/core';

export class PullBasedSource extends SourceNode<DataFrame> {
    private count = 0;

    public onPull(): Promise<DataFrame> {
        this.count++;
        const object = new DataObject('counter').setPosition(new Absolute2DPosition(this.count, 0));
        return Promise.resolve(new DataFrame(object));
    }
}

async function main(): Promise<void> {
    const model = await ModelBuilder.create()
        .from(new PullBasedSource())
        .to(new CallbackSinkNode((frame: DataFrame) => console.log('x =', frame.source.getPosition()?.toVector3().x)))
        .build();
    await model.pull();                           // pulls every source once
    await model.pull();
    await model.whenIdle();
    await model.destroy();
}

main();

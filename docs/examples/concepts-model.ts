// Building a model: a data service, a processing node between the inlet and the outlet.
import { ModelBuilder, ProcessingNode, DataFrame, DataObject, DataObjectService, MemoryDataService, Absolute2DPosition } from '@openhps/core';

/** Moves the frame's source one metre along x. */
class MyProcessingNode extends ProcessingNode<DataFrame> {
    public process(frame: DataFrame): DataFrame {
        const position = frame.source.getPosition();
        if (position) frame.source.setPosition(position.fromVector(position.toVector3().setX(position.toVector3().x + 1)));
        return frame;
    }
}

async function main(): Promise<void> {
    const model = await ModelBuilder.create()
        .addService(new DataObjectService(new MemoryDataService(DataObject)))
        .from()                       // the model's inlet: model.push() enters here
        .via(new MyProcessingNode())
        .to()                         // the model's outlet: a sink that stores objects
        .build();
    model.on('completed', (event: { frameUID: string; objectUIDs: string[] }) => console.log('completed:', event.objectUIDs));

    await model.push(new DataFrame(new DataObject('tag').setPosition(new Absolute2DPosition(2, 3))));
    await model.whenIdle();
    const tag = await model.getDataService(DataObject).findByUID('tag');
    console.log('stored tag at', tag?.getPosition()?.toVector3().toArray());
    await model.destroy();
}

main();

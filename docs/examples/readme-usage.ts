// The README's usage example: a node that sets a position, a sink that prints it.
import { ModelBuilder, GraphBuilder, DataFrame, DataObject, Absolute2DPosition,
         CallbackNode, CallbackSinkNode, Model } from '@openhps/core';

ModelBuilder.create()
    .addShape(GraphBuilder.create()
        .from()                                   // the model's inlet: model.push() enters here
        .via(new CallbackNode((frame: DataFrame) => {
            frame.source.setPosition(new Absolute2DPosition(1, 2));
        }))
        .to(new CallbackSinkNode((frame: DataFrame) => {
            console.log(frame.source.uid, frame.source.getPosition()?.toVector3());
        })))
    .build().then(async (model: Model) => {
        await model.push(new DataFrame(new DataObject('phone')));
        await model.whenIdle();                   // every node has handled it
        // the sink stored the object: its last known position is in the data object service
        const stored = await model.getDataService(DataObject).findByUID('phone');
        console.log('stored:', stored?.getPosition()?.toVector3().toArray());
        await model.destroy();                    // stop timers and services, so the process exits
    });

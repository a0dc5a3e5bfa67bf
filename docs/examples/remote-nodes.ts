// Two models linked over MQTT: the phone's frames arrive at the server. An in-process broker
// (EmbeddedBroker) stands in for Mosquitto, so this runs on its own.
import { ModelBuilder, DataFrame, DataObject, Absolute2DPosition, CallbackSinkNode, NodeError } from '@openhps/core';
import { EmbeddedBroker, MQTTClient, RemoteSinkNode, RemoteSourceNode, RemoteError } from '@openhps/remote';

async function main(): Promise<void> {
    const broker = await EmbeddedBroker.start({ port: 0 });    // a free port; broker.url is mqtt://127.0.0.1:PORT

    // server: the frames arrive here
    const serverLink = new MQTTClient({ url: broker.url });
    const server = await ModelBuilder.create()
        .from(new RemoteSourceNode({ uid: 'fusion', transport: serverLink }))
        .to(new CallbackSinkNode((frame: DataFrame) => {
            if (!frame.source.getPosition()) throw new Error(`${frame.source.uid} has no position`);
            console.log('server got', frame.source.uid, frame.source.getPosition()!.toVector3().toArray());
        }, { uid: 'server-sink' }))
        .build();

    // phone: frames leave here
    const phoneLink = new MQTTClient({ url: broker.url });
    const phone = await ModelBuilder.create().from().to(new RemoteSinkNode({ uid: 'fusion', transport: phoneLink })).build();

    await phone.push(new DataFrame(new DataObject('phone').setPosition(new Absolute2DPosition(1, 2))));
    console.log('acknowledged');                               // the push resolved: the server handled the frame
    try {
        const frame = new DataFrame(new DataObject('lost'));
        frame.uid = 'frame-2';
        await phone.push(frame);
    } catch (e) {
        // the local push rejects with a NodeError (the RemoteSinkNode's) whose cause is the RemoteError
        const cause = (e as NodeError).cause;
        console.log(e instanceof NodeError, cause instanceof RemoteError, (cause as RemoteError).message);
    }

    await phone.destroy();
    await server.destroy();
    await phoneLink.close();                                   // close the links, then the broker: the process exits
    await serverLink.close();
    await broker.close();
}

main();

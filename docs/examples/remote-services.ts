// A data service of one model used from another: the server exposes its objects, the phone reads them.
import { ModelBuilder, DataObject, Absolute2DPosition } from '@openhps/core';
import { EmbeddedBroker, MQTTClient, RemoteService } from '@openhps/remote';

async function main(): Promise<void> {
    const broker = await EmbeddedBroker.start({ port: 0 });
    const serverLink = new MQTTClient({ url: broker.url });
    const phoneLink = new MQTTClient({ url: broker.url });
    const server = await ModelBuilder.create().from().to().build();

    await serverLink.exposeService(server.getDataService(DataObject)); // on the server: read-only
    // on the phone: answers and events are accepted from the server's endpoint only
    const objects = new RemoteService<DataObject>(phoneLink, 'DataObjectService', { endpoint: serverLink.id });
    const inserted = new Promise<void>((resolve) => {
        objects.on('insert', (uid: string, object: DataObject) => {
            console.log('insert event:', uid, object.getPosition()?.toVector3().toArray());
            resolve();
        });
    });
    await objects.findAll();                                                        // the link is up

    await server.getDataService(DataObject).insert('tag', new DataObject('tag').setPosition(new Absolute2DPosition(4, 2)));
    await inserted;
    const tag = await objects.findByUID('tag');                                     // a real DataObject
    console.log('findByUID:', tag instanceof DataObject, tag?.getPosition()?.toVector3().toArray());

    await server.destroy();
    await phoneLink.close();
    await serverLink.close();
    await broker.close();
}

main();

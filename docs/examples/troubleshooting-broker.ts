// An MQTT broker that does not answer: connect() rejects with a RemoteError that names the url.
import { MQTTClient, RemoteError } from '@openhps/remote';

async function main(): Promise<void> {
    const link = new MQTTClient({ url: 'mqtt://127.0.0.1:1', connectTimeout: 2000 }); // nothing listens on port 1
    try {
        await link.connect();
    } catch (e) {
        console.log(e instanceof RemoteError, (e as Error).message);
    } finally {
        await link.close();                                 // release the link whatever happened
    }
}

main();

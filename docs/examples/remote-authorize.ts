// socket.io with a token per endpoint, and an authorize hook: everyone reads, only the editor writes.
import * as http from 'http';
import { AddressInfo } from 'net';
import { ModelBuilder, DataObject } from '@openhps/core';
import { SocketServer, SocketClient, RemoteService, READ_SERVICE_METHODS } from '@openhps/remote';

async function main(): Promise<void> {
    const tokens = new Map([['t-editor', 'editor'], ['t-viewer', 'viewer']]); // token -> endpoint id
    const server = http.createServer();
    await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', () => resolve()));
    const url = `http://127.0.0.1:${(server.address() as AddressInfo).port}`;
    const model = await ModelBuilder.create().from().to().build();
    const objects = model.getDataService(DataObject);

    const link = new SocketServer({
        server,
        auth: (token, endpoint) => (token !== undefined && tokens.get(token) === endpoint ? `user:${endpoint}` : false), // a token, an endpoint
        authorize: (ctx) => ctx.method === undefined || READ_SERVICE_METHODS.includes(ctx.method) || ctx.identity === 'user:editor',
    });
    await link.exposeService(objects, { allowWrites: true });

    const editor = new SocketClient({ url, id: 'editor', token: 't-editor' });
    const viewer = new SocketClient({ url, id: 'viewer', token: 't-viewer' });
    await editor.connect();
    await viewer.connect();
    const asEditor = new RemoteService<DataObject>(editor, 'DataObjectService', { endpoint: link.id });
    const asViewer = new RemoteService<DataObject>(viewer, 'DataObjectService', { endpoint: link.id });

    await asEditor.insert('tag', new DataObject('tag'));
    console.log('editor inserted; viewer counts', await asViewer.count());
    try {
        await asViewer.deleteAll();
    } catch (e) {
        console.log('viewer deleteAll:', (e as Error).name);
    }
    console.log('objects left:', await objects.count());

    await viewer.close();
    await editor.close();
    await link.close();
    await model.destroy();
    await new Promise((resolve) => server.close(resolve));
}

main();

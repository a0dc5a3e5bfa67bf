// The remote model of the two-process tests, run in a child process (see remote.spec.ts).
// Control messages arrive over the IPC channel: emit, pull, stats, stop.
import * as http from 'http';
import { AddressInfo } from 'net';
import { CallbackNode, CallbackSourceNode, DataFrame, DataObject, DataObjectService, MemoryDataService, ModelBuilder } from '@openhps/core';
import { MQTTClient, RemoteEndpoint, RemoteSinkNode, RemoteSourceNode, SocketServer } from '../src';

const config = JSON.parse(process.argv[2]);

async function main(): Promise<void> {
    const warnings: string[] = [];
    const logger = (_level: string, message: string) => warnings.push(message);
    let transport: RemoteEndpoint;
    let server: http.Server | undefined;
    if (config.transport === 'mqtt') {
        transport = new MQTTClient({
            url: config.url,
            prefix: config.prefix,
            ackTimeout: 1000,
            maxMessageSize: 64 * 1024,
            logger,
            reconnectPeriod: 100,
        });
    } else {
        server = http.createServer();
        await new Promise<void>((r) => server!.listen(0, '127.0.0.1', () => r()));
        transport = new SocketServer({ server, auth: config.token, ackTimeout: 1000, maxMessageSize: 64 * 1024, logger });
    }
    const objects = new DataObjectService(new MemoryDataService(DataObject));
    let pulled = 0;
    const completed: string[] = [];
    const errors: string[] = [];
    const model = await ModelBuilder.create()
        .addService(objects)
        .from(new RemoteSourceNode({ uid: 'in', transport }))
        .via(
            new CallbackNode((frame) => {
                if (frame.source!.displayName === 'boom') throw new Error('boom at the remote end');
                frame.source!.displayName = `${frame.source!.displayName} (fused)`;
            }),
        )
        .to()
        .from(new CallbackSourceNode(() => new DataFrame(new DataObject(`b-pulled-${++pulled}`, 'from b')), { uid: 'b-source' }))
        .to(new RemoteSinkNode({ uid: 'out', transport }))
        .build();
    model.on('completed', (e: any) => completed.push(e.frameUID));
    model.on('error', (e: any) => errors.push(String(e?.message ?? e)));
    await transport.exposeService(objects, { allowWrites: true });
    const port = server ? (server.address() as AddressInfo).port : undefined;
    process.on('message', async (m: any) => {
        try {
            if (m.cmd === 'emit') {
                const frame = new DataFrame(new DataObject(m.uid, m.name ?? 'from b'));
                await model.findNodeByUID('b-source')!.push(frame);
                process.send!({ id: m.id, ok: true, frameUID: frame.uid });
            } else if (m.cmd === 'pull') {
                await model.findNodeByUID('in')!.pull();
                const stored = await objects.findByUID(m.uid);
                process.send!({ id: m.id, ok: true, stored: stored?.displayName });
            } else if (m.cmd === 'waitCompleted') {
                if (!completed.includes(m.frameUID)) {
                    await new Promise<void>((resolve) => {
                        const listener = (e: any) => {
                            if (e.frameUID !== m.frameUID) return;
                            model.off('completed', listener);
                            resolve();
                        };
                        model.on('completed', listener);
                    });
                }
                process.send!({ id: m.id, ok: true });
            } else if (m.cmd === 'stats') {
                process.send!({
                    id: m.id,
                    ok: true,
                    stats: transport.stats,
                    completed,
                    errors,
                    warnings,
                    refused: (transport as any).refused,
                });
            } else if (m.cmd === 'stop') {
                await model.destroy();
                await transport.close();
                server?.close();
                process.send!({ id: m.id, ok: true }, () => process.exit(0));
            }
        } catch (e) {
            process.send!({ id: m.id, ok: false, error: (e as Error).message });
        }
    });
    process.send!({ ready: true, port });
}

main().catch((e) => {
    console.error(e);
    process.exit(1);
});

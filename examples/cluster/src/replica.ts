/**
 * One replica of the clustered model. Start as many as you like, on any machine that reaches the
 * broker and the database:
 *
 *   AMQP_URL=amqp://... PG_URL=postgres://... REPLICA=0/2 node -r ../ts-node-swc.js src/replica.ts
 */
import { DataObject, DataObjectService, DataService, ModelBuilder, NodeData, PositionKalmanFilterNode } from '@openhps/core';
import { PostgresDataServiceDriver } from '@openhps/storage';
import { ClusterNodeDataService, ClusterSinkNode, ClusterSourceNode, FrameReceipt } from '@openhps/cluster';

const url = process.env.AMQP_URL ?? 'amqp://guest:guest@127.0.0.1:5672';
const connection = process.env.PG_URL ?? 'postgres://postgres@127.0.0.1:5432/test';
const [index, count] = (process.env.REPLICA ?? '0/1').split('/').map(Number);
const shared = { connection, schema: 'example_cluster' };

ModelBuilder.create()
    // the state all replicas share: per-object filter state, the objects, the receipts of stored frames
    .addService(new ClusterNodeDataService(new PostgresDataServiceDriver(NodeData, shared)))
    .addService(new DataObjectService(new PostgresDataServiceDriver(DataObject, shared)))
    .addService(new DataService(new PostgresDataServiceDriver(FrameReceipt, shared)))
    .from(new ClusterSourceNode({ url, exchange: 'example.cluster', partitions: 8, replica: { index, count }, standbyDelay: 3000 }))
    // a fixed uid: every replica keeps (and finds) this filter's state under the same key
    .via(new PositionKalmanFilterNode({ uid: 'kf', processNoise: 0.3 }))
    .to(
        new ClusterSinkNode({
            receipt: (frame) => ({ x: frame.source.position!.toVector3().x, replica: `${index}/${count}` }),
        }),
    )
    .build()
    .then((model) => {
        const source = model.findAllNodes(ClusterSourceNode)[0];
        source.on('deadletter', (e) => console.log(`replica ${index}: dead-lettered frame ${e.frameUID} after ${e.attempts} attempts`));
        console.log(`replica ${index}/${count} ready (pid ${process.pid})`);
        setInterval(() => process.send?.({ index, processed: source.processed, owned: source.ownedPartitions }), 250).unref();
        process.on('disconnect', () => process.exit(0));
        process.on('SIGTERM', () => model.destroy().then(() => process.exit(0)));
    })
    .catch((e) => {
        console.error(e);
        process.exit(1);
    });

// One replica of a clustered model: start the same program on as many processes and machines as
// you like; they share the partitions of the broker and the state of the database.
import { DataObject, DataObjectService, DataService, ModelBuilder, NodeData, PositionKalmanFilterNode } from '@openhps/core';
import { PostgresDataServiceDriver } from '@openhps/storage';
import { ClusterNodeDataService, ClusterSinkNode, ClusterSourceNode, FrameReceipt } from '@openhps/cluster';

const shared = { connection: process.env.PG_URL ?? 'postgres://postgres@127.0.0.1:5432/test', schema: 'tracking' };
const [index, count] = (process.env.REPLICA ?? '0/1').split('/').map(Number);

ModelBuilder.create()
    .addService(new ClusterNodeDataService(new PostgresDataServiceDriver(NodeData, shared))) // filter state
    .addService(new DataObjectService(new PostgresDataServiceDriver(DataObject, shared))) // objects
    .addService(new DataService(new PostgresDataServiceDriver(FrameReceipt, shared))) // stored frames
    .from(new ClusterSourceNode({ url: 'amqp://guest:guest@127.0.0.1:5672', partitions: 8, replica: { index, count } }))
    .via(new PositionKalmanFilterNode({ uid: 'kf' })) // a fixed uid: the same state key in every replica
    .to(new ClusterSinkNode())
    .build()
    .then((model) => model.on('error', (e) => console.error(e)));

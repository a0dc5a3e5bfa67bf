// The public API of @openhps/cluster, listed by name: a new export is added here on purpose.
// Internals (marked internal in their doc comments) are left out, as they are of the declarations.
export { ClusterError } from './ClusterError';
export type { ClusterErrorCode } from './ClusterError';
export { connectAny, declareTopology, resolveTopology } from './topology';
export type { ClusterTopology, ClusterTopologyOptions } from './topology';
export { frameContext } from './frameContext';
export type { FrameContext } from './frameContext';
export { FrameReceipt } from './FrameReceipt';
export { ClusterPublisherNode, FramePublisher } from './FramePublisher';
export type { ClusterPublisherNodeOptions, FramePublisherOptions } from './FramePublisher';
export { ClusterSourceNode } from './ClusterSourceNode';
export type { ClusterSourceNodeOptions, DeadLetterEvent } from './ClusterSourceNode';
export { ClusterSinkNode } from './ClusterSinkNode';
export type { ClusterSinkNodeOptions } from './ClusterSinkNode';
export { ClusterNodeDataService } from './ClusterNodeDataService';
export { RedisDataServiceDriver } from './RedisDataServiceDriver';
export type { RedisDriverOptions } from './RedisDataServiceDriver';

// A graph file for a WorkerNode: its default export is the shape each worker builds.
import { GraphBuilder } from '@openhps/core';
import { HeavyNode } from './heavy-node';

export default GraphBuilder.create().from().via(new HeavyNode()).to();

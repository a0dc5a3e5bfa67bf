import { ProcessingNode, DataFrame } from '@openhps/core';
import { threadId } from 'worker_threads';

/** A node worth running on worker threads; here it only records the thread that ran it. */
export class HeavyNode extends ProcessingNode<DataFrame> {
    public process(frame: DataFrame): DataFrame {
        frame.source.displayName = threadId === 0 ? 'main thread' : 'a worker thread';
        return frame;
    }
}

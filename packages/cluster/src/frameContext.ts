import { AsyncLocalStorage } from 'async_hooks';

/** What the cluster source knows about the frame a piece of work belongs to. */
export interface FrameContext {
    /** The uid of the frame being processed. */
    frameUID: string;
    /** Node data records read while processing it (see ClusterNodeDataService). */
    states: Map<string, unknown>;
    /** Node data keys this run of the frame wrote. */
    written: Set<string>;
}

/**
 * The frame the current asynchronous work belongs to: the {@link ClusterSourceNode} runs each
 * frame's push inside it, so services reached while the model processes that frame (any await
 * depth) can tell which frame they serve.
 */
export const frameContext = new AsyncLocalStorage<FrameContext>();

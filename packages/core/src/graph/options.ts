/** Options carried with a push through the graph. */
export interface PushOptions {
    /** The uid of the node that pushed the frame to the receiving node (set by the graph). */
    sourceNode?: string;
    /** Alias of sourceNode, as upstream OpenHPS calls it. */
    lastNode?: string;
    [key: string]: any;
}

/** Options of a pull request. */
export interface PullOptions {
    /** The uid of the node that forwarded the pull (set by the graph). */
    requestedNode?: string;
    /** Number of frames asked for: a source calls its `onPull` up to this many times. Default 1. */
    count?: number;
    /** `model.pull({ sourceNode })`: pull only the node with this uid (or name). */
    sourceNode?: string;
    [key: string]: any;
}

/** What a node does with a push when `concurrency` pushes are already being handled. */
export type OverflowPolicy = 'queue' | 'drop-oldest' | 'drop-newest' | 'reject';

/** Options every node accepts. */
export interface NodeOptions {
    /** Unique identifier; default a random UUID. */
    uid?: string;
    /** Name, used by `from("name")`/`via("name")`; default the uid. */
    name?: string;
    /**
     * How many pushes the node handles at the same time. Default Infinity (no limit). Set 1 for
     * strictly sequential handling.
     */
    concurrency?: number;
    /** Maximum number of pushes waiting when `concurrency` is reached. Default 1000. */
    queueSize?: number;
    /**
     * What happens to a push that finds the queue full. Default `drop-oldest`: the freshest sensor
     * data wins (the paper's producer priority). `queue` never drops (unbounded), `drop-newest`
     * drops the incoming frame, `reject` rejects the push with a BackpressureError.
     * Dropped frames are announced with a `drop` event on the node.
     */
    overflow?: OverflowPolicy;
    /** Whether this node may drop, delay or hold frames, so that it can break a cycle. */
    breaksCycles?: boolean;
}

/** The `completed` event: a sink stored the objects of a frame. */
export interface CompletedEvent {
    frameUID: string;
    objectUIDs: string[];
}

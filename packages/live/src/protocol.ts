/**
 * The messages between a {@link LiveServer} and its page, over socket.io. Lengths are metres in
 * the model's global space, times are the model's TimeService timestamps (its unit, milliseconds
 * by default), durations of processing are wall-clock milliseconds.
 *
 * Server to page: `model` (on connect and when a model is attached), `update` (about 20 times a
 * second, acknowledged by the page: at most a few are in flight per page), `ended` (the model was
 * destroyed; the page replays), `live:error` (a message of the page was refused; the server then
 * closes the connection). Page to server: `select` and `replay`, both answered through their
 * socket.io acknowledgement. Nothing else is accepted.
 */

/** Version of this protocol, sent in every `model` message. */
export const PROTOCOL_VERSION = 1;

/** The samples of a track: a flat array of {@link SAMPLE_FIELDS} per sample. */
export type FlatSamples = number[];

/**
 * What each sample holds, in order: time, x, y, z (m), accuracy along x and y (m, a circle when
 * equal; NaN when unknown), yaw (rad, counter-clockwise from +X; NaN without an orientation).
 */
export const SAMPLE_FIELDS = ['t', 'x', 'y', 'z', 'ax', 'ay', 'yaw'] as const;
/** Number of numbers per sample. */
export const SAMPLE_SIZE = SAMPLE_FIELDS.length;

/** Kinds of node, for drawing. */
export type NodeKind = 'source' | 'processing' | 'sink' | 'name' | 'worker' | 'remote';

/** A node of the drawn graph. */
export interface GraphNodeInfo {
    uid: string;
    /** The builder's name (the uid when none was given). */
    name: string;
    /** What the page shows: the name, or the class name for a node without one. */
    label: string;
    /** Class name (`VelocityProcessingNode`, ...). */
    type: string;
    kind: NodeKind;
    /** Layout: centre and size, in graph units (px at scale 1). */
    x: number;
    y: number;
    width: number;
    height: number;
}

/** An edge of the drawn graph: indices into the node list and the routed polyline. */
export interface GraphEdgeInfo {
    from: number;
    to: number;
    points: [number, number][];
}

/** The graph's structure and layout. */
export interface GraphInfo {
    nodes: GraphNodeInfo[];
    edges: GraphEdgeInfo[];
    width: number;
    height: number;
}

/** A track: the positions of one object as they left one node (its producing source). */
export interface TrackInfo {
    /** Index used in updates. */
    id: number;
    /** The node the positions came through (a source of the fusion, or a sink). */
    source: string;
    sourceUID: string;
    object: string;
    objectName?: string;
    /** Whether this is a sink's output (the model's result). */
    output: boolean;
}

/** What the floor plan shows. */
export interface FloorInfo {
    /** Bounds in global metres; absent: fitted to the data. */
    bounds?: { minX: number; minY: number; maxX: number; maxY: number };
    /** URL of the floor image on this server. */
    image?: string;
    /** The image's reference space (maps global coordinates to image pixels), serialised with DataSerializer. */
    space?: unknown;
}

/** Sent on connect and when a model is attached. */
export interface ModelMessage {
    version: number;
    name: string;
    uid: string;
    state: 'running' | 'ended';
    /** Unit of timestamps (`millisecond`, ...). */
    timeUnit: string;
    /** Model time at attachment and now. */
    start: number;
    now: number;
    graph: GraphInfo;
    floor: FloorInfo;
    tracks: TrackInfo[];
    /** Names of the counters in `update.nodes` rows, in order. */
    counters: readonly string[];
    /** The server's bounds, for the page to respect. */
    limits: { updateHz: number; trailPoints: number };
}

/** Counters of a node in an update row, in order. */
export const NODE_COUNTERS = ['in', 'out', 'inRate', 'outRate', 'queue', 'drops', 'errors', 'lastMs'] as const;

/** About 20 times a second. */
export interface UpdateMessage {
    /** 1, 2, 3, ... for the updates this page got, without gaps (a gap is a lost update). */
    seq: number;
    now: number;
    state: 'running' | 'ended';
    /** One row of {@link NODE_COUNTERS} per graph node, in graph order. */
    nodes: number[][];
    /** Frames through each graph edge, in graph order. */
    edges: number[];
    /** Tracks seen since the last `model`/`update`. */
    newTracks?: TrackInfo[];
    /** New samples: [track id, samples skipped before these, ...flat samples]. */
    samples: [number, number, FlatSamples][];
    /** The last frame through the selected node, when it changed. */
    frame?: FrameMessage;
}

/** The last frame through a node. */
export interface FrameMessage {
    node: string;
    /** Frames through the node so far (identifies this one). */
    count: number;
    /** Model time when it went through. */
    t: number;
    /** The frame serialised with DataSerializer (a JSON string), when it fit. */
    json?: string;
    /** Why there is no JSON (too large, not serialisable). */
    error?: string;
}

/** Answer to `replay`. */
export interface ReplayAnswer {
    ok: true;
    start: number;
    end: number;
    /** Whether the fused tracks come from the model's TrajectoryService. */
    fromTrajectoryService: boolean;
    tracks: { id: number; samples: FlatSamples }[];
}

/** Answer to a request that failed. */
export interface ErrorAnswer {
    ok: false;
    error: string;
}

// The public API of @openhps/live, listed by name: a new export is added here on purpose.
// Internals (marked internal in their doc comments) are left out, as they are of the declarations.
export { LiveServer } from './LiveServer';
export type { FloorPlan, LiveServerOptions } from './LiveServerOptions';
export { ModelMonitor } from './ModelMonitor';
export type { ModelMonitorOptions } from './ModelMonitor';
export { NodeStatistics } from './NodeStatistics';
export { TrackStore } from './TrackStore';
export { GraphLayout } from './GraphLayout';
export { PageChannel } from './PageChannel';
export type { PageChannelLimits, TickShared } from './PageChannel';
export { MAX_REPLAY_POINTS, PageMessages } from './PageMessages';
export type { PageRequest, ReplayRequest, SelectRequest } from './PageMessages';
export { AccessControl, TOKEN_COOKIE, isLoopback } from './AccessControl';
export { boundedJSON } from './boundedJSON';
export { cut, positionSample, roundSamples, thin, toSamples } from './samples';
export { LiveConfigError, LiveError, LivePortInUseError, PageMessageError } from './errors';
export { NODE_COUNTERS, PROTOCOL_VERSION, SAMPLE_FIELDS, SAMPLE_SIZE } from './protocol';
export type {
    ErrorAnswer,
    FlatSamples,
    FloorInfo,
    FrameMessage,
    GraphEdgeInfo,
    GraphInfo,
    GraphNodeInfo,
    ModelMessage,
    NodeKind,
    ReplayAnswer,
    TrackInfo,
    UpdateMessage,
} from './protocol';

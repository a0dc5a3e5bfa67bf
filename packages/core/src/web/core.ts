/**
 * Entry of the browser bundle `dist/web/openhps-core.min.js` (global `OpenHPS`): everything of
 * the package index except the RF positioning algorithms and their linear algebra, which are the
 * add-on bundle `openhps-core-rf.min.js` (see ./rf.ts). Node.js and bundlers that tree-shake use
 * the package index, which has both.
 * @module
 */
import 'reflect-metadata';
export * from '../utils';
export * from '../units';
// the math, without fitSimilarity2D (used by calibration: the upstream add-on)
export * from '../math/Vector2';
export * from '../math/Vector3';
export * from '../math/Vector4';
export * from '../math/Matrix3';
export * from '../math/Matrix4';
export * from '../math/Quaternion';
export * from '../math/Euler';
export * from '../math/AxisAngle';
export * from '../math/averageQuaternions';
// (internal) the one Jacobi eigen-solver, which the RF add-on's DenseMatrix shares with averageQuaternions
export { jacobiEigenInPlace } from '../math/jacobiEigen';
export * from '../serialization';
// the services, without CalibrationService and LocationBasedService (the upstream add-on)
export * from '../services/Service';
export * from '../services/TimeService';
export * from '../services/VirtualTimeService';
export * from '../services/Query';
export * from '../services/DataServiceDriver';
export * from '../services/MemoryDataService';
export * from '../services/DataService';
export * from '../services/DataObjectService';
export * from '../services/DataFrameService';
export * from '../services/NodeData';
export * from '../services/NodeDataService';
export * from '../services/TrajectoryService';
// the data model, without the IMU sensor objects of data/object/sensors (the fusion add-on)
import '../data/registerMath';
export * from '../data/values';
// the positions, without Pose (the upstream add-on), RelativeAngle (angle of arrival: the RF add-on,
// with TriangulationNode) and RelativeVelocity (the fusion add-on)
export * from '../data/position/AbsolutePosition';
export * from '../data/position/Absolute2DPosition';
export * from '../data/position/Absolute3DPosition';
export * from '../data/position/GeographicalPosition';
export * from '../data/position/RelativePosition';
export * from '../data/position/RelativeDistance';
export * from '../data/position/RelativeRSSI';
export * from '../data/position/Relative2DPosition';
export * from '../data/position/Relative3DPosition';
export * from '../data/position/RelativeOrientation';
export * from '../data/object/DataObject';
export * from '../data/object/SensorObject';
// the spaces, without PerspectivePlaneSpace (the fusion add-on)
export * from '../data/space/ReferenceSpace';
export * from '../data/DataFrame';
export * from '../graph';
// the class of an edge, for the upstream add-on's `addEdge(new Edge(from, to))`
export { Edge } from '../graph/Edge';
// the nodes, without the EMA, low-/high-pass and Kalman filters, AccuracyModifierNode,
// VelocityCalculationNode and AccelerationProcessingNode (the fusion add-on) and
// CalibrationNode, HistorySourceNode and LoggingSinkNode (the upstream add-on)
export * from '../nodes/SourceNode';
export * from '../nodes/ProcessingNode';
export * from '../nodes/ObjectProcessingNode';
export * from '../nodes/SinkNode';
export * from '../nodes/CallbackNode';
export * from '../nodes/PlaceholderNode';
export * from '../nodes/sources/CallbackSourceNode';
export * from '../nodes/sources/ListSourceNode';
export * from '../nodes/sinks/CallbackSinkNode';
export * from '../nodes/sinks/OutletNode';
export * from '../nodes/shapes';
export * from '../nodes/processing/VelocityProcessingNode';
export * from '../nodes/processing/filters/PropertyFilterNode';
export * from '../nodes/processing/filters/SMAFilterNode';
export * from '../model';
// the worker's public names; the worker-side time service, data-service driver and service proxy
// are in the worker add-on, which runs them
export * from '../worker/WorkerNode';
export * from '../worker/WorkerNodeOptions';
export * from '../worker/WorkerError';
export * from '../worker/WorkerNotSupportedError';

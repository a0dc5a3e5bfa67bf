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
export * from '../data/position';
export * from '../data/object/DataObject';
export * from '../data/object/SensorObject';
export * from '../data/object/DataObjectBinding';
export * from '../data/space';
export * from '../data/DataFrame';
export * from '../graph';
// the nodes, without the EMA, low-/high-pass and Kalman filters, AccuracyModifierNode,
// VelocityCalculationNode and AccelerationProcessingNode (the fusion add-on) and
// CalibrationNode (the upstream add-on)
export * from '../nodes/SourceNode';
export * from '../nodes/ProcessingNode';
export * from '../nodes/ObjectProcessingNode';
export * from '../nodes/SinkNode';
export * from '../nodes/CallbackNode';
export * from '../nodes/PlaceholderNode';
export * from '../nodes/sources/CallbackSourceNode';
export * from '../nodes/sources/ListSourceNode';
export * from '../nodes/sinks/CallbackSinkNode';
export * from '../nodes/sinks/LoggingSinkNode';
export * from '../nodes/sinks/OutletNode';
export * from '../nodes/shapes';
export * from '../nodes/processing/VelocityProcessingNode';
export * from '../nodes/processing/filters/PropertyFilterNode';
export * from '../nodes/processing/filters/SMAFilterNode';
export * from '../model';
export * from '../worker';

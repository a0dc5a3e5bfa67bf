// The public API of @openhps/core, listed by name: a new export is added here on purpose.
// Internals (marked internal in their doc comments) are left out, as they are of the declarations.
import 'reflect-metadata';
export { OpenHPSError } from './utils/OpenHPSError';
export {
    BackpressureError,
    DestroyedError,
    GraphValidationError,
    InvalidFrameError,
    InvalidValueError,
    NodeError,
    PositionUnavailableError,
    QueryError,
    ServiceNotFoundError,
    UnknownSourceError,
} from './utils/errors';
export { EventEmitter } from './utils/EventEmitter';
export type { Listener } from './utils/EventEmitter';
export { generateUUID } from './utils/uuid';
export { deepClone } from './utils/deepClone';
export { nextMacrotask, onNextMacrotask } from './utils/macrotask';
export { UnitError } from './units/UnitError';
export { UnitPrefix } from './units/UnitPrefix';
export type { UnitPrefixType } from './units/UnitPrefix';
export type { ResolvedUnitDefinition, UnitDefinition } from './units/UnitDefinition';
export type { DerivedUnitSwapOptions, UnitOptions } from './units/UnitOptions';
export { Unit } from './units/Unit';
export { DerivedUnit } from './units/DerivedUnit';
export type { DerivedUnitComponent } from './units/DerivedUnit';
export { LengthUnit } from './units/LengthUnit';
export { AngleUnit } from './units/AngleUnit';
export { TimeUnit } from './units/TimeUnit';
export { TemperatureUnit } from './units/TemperatureUnit';
export { PressureUnit } from './units/PressureUnit';
export { MagnetismUnit } from './units/MagnetismUnit';
export { LinearVelocityUnit } from './units/LinearVelocityUnit';
export { AngularVelocityUnit } from './units/AngularVelocityUnit';
export { AccelerationUnit } from './units/AccelerationUnit';
export { UnitValue } from './units/UnitValue';
export { Vector2 } from './math/Vector2';
export { Vector3 } from './math/Vector3';
export { Vector4 } from './math/Vector4';
export { Matrix3 } from './math/Matrix3';
export { Matrix4 } from './math/Matrix4';
export { Quaternion } from './math/Quaternion';
export type { XYZ } from './math/Quaternion';
export { Euler } from './math/Euler';
export type { EulerOrder } from './math/Euler';
export { AxisAngle } from './math/AxisAngle';
export { averageQuaternions } from './math/averageQuaternions';
export { fitSimilarity2D } from './math/fitSimilarity2D';
export type { Similarity2D } from './math/fitSimilarity2D';
export { DenseMatrix } from './math/linalg/DenseMatrix';
export { LevenbergMarquardt } from './math/linalg/LevenbergMarquardt';
export type {
    JacobianFunction,
    LevenbergMarquardtOptions,
    LevenbergMarquardtResult,
    ResidualFunction,
} from './math/linalg/LevenbergMarquardt';
export { DataSerializer } from './serialization/DataSerializer';
export type { Serialized, TypeRegistration } from './serialization/DataSerializer';
export { DeserializationError } from './serialization/DeserializationError';
export { SerializationError } from './serialization/SerializationError';
export {
    SerializableArrayMember,
    SerializableMapMember,
    SerializableMember,
    SerializableObject,
    SerializableSetMember,
} from './serialization/decorators';
export type { SerializableMemberOptions, SerializableObjectOptions } from './serialization/decorators';
export { typeRegistry } from './serialization/metadata';
export type { ClassMetadata, Constructor, MemberMetadata, TypeReference, TypeRegistry } from './serialization/metadata';
export { Service } from './services/Service';
export { TimeService } from './services/TimeService';
export type { Clock, Scheduler, TimeServiceOptions } from './services/TimeService';
export { VirtualTimeService } from './services/VirtualTimeService';
export type { ActivityTracker, VirtualTimeServiceOptions } from './services/VirtualTimeService';
export { MAX_QUERY_DEPTH, getPath, matchesQuery, validateQuery } from './services/Query';
export type { FieldQuery, FilterQuery } from './services/Query';
export { DataServiceDriver } from './services/DataServiceDriver';
export type { FindOptions, DataServiceOptions } from './services/DataServiceDriver';
export { MemoryDataService } from './services/MemoryDataService';
export { DataService } from './services/DataService';
export { DataObjectService } from './services/DataObjectService';
export { DataFrameService } from './services/DataFrameService';
// adds insertFrame and findByDataObject to DataFrameService (upstream 1.x)
import './services/DataFrameQueries';
export { KeyValueDataService } from './services/KeyValueDataService';
export { NodeData } from './services/NodeData';
export { NodeDataService } from './services/NodeDataService';
export { TrajectoryEntry, TrajectoryService } from './services/TrajectoryService';
export type { TrajectoryServiceOptions } from './services/TrajectoryService';
export { CalibrationData, CalibrationService } from './services/CalibrationService';
export { LocationBasedService } from './services/LocationBasedService';
export type { PositionCallback, PositionOptions, WatchOptions } from './services/LocationBasedService';
export {
    READ_SERVICE_METHODS,
    ServiceCallForbiddenError,
    ServiceExposure,
    WRITE_SERVICE_METHODS,
    deserializeError,
    errorFields,
    publicServiceMethods,
    serializeError,
} from './services/ServiceCall';
export type { SerializedError, ServiceExposureOptions } from './services/ServiceCall';
// registers the math classes with the serialiser (a side effect of the data model)
import './data/registerMath';
export { Orientation } from './data/values/Orientation';
export type { EulerComponents, YawPitchRoll } from './data/values/Orientation';
export { LinearVelocity } from './data/values/LinearVelocity';
export { AngularVelocity } from './data/values/AngularVelocity';
export { Velocity } from './data/values/Velocity';
export { Accuracy } from './data/values/Accuracy';
export { Accuracy1D, meanScale } from './data/values/Accuracy1D';
export { Accuracy2D } from './data/values/Accuracy2D';
export { Accuracy3D } from './data/values/Accuracy3D';
export { Acceleration } from './data/values/Acceleration';
export { SensorValue } from './data/values/SensorValue';
export { Magnetism } from './data/values/Magnetism';
export { AbsolutePosition } from './data/position/AbsolutePosition';
export { Absolute2DPosition } from './data/position/Absolute2DPosition';
export { Absolute3DPosition } from './data/position/Absolute3DPosition';
export {
    EARTH_MEAN_RADIUS,
    GeographicalPosition,
    WGS84_A,
    WGS84_B,
    WGS84_E2,
    WGS84_F,
    ecefToGeodetic,
    geodeticToECEF,
} from './data/position/GeographicalPosition';
export type { CoordinateSystem } from './data/position/GeographicalPosition';
export { RelativePosition } from './data/position/RelativePosition';
export type { ReferenceObject } from './data/position/RelativePosition';
export { RelativeDistance } from './data/position/RelativeDistance';
export { RelativeRSSI } from './data/position/RelativeRSSI';
export { RelativeAngle } from './data/position/RelativeAngle';
export { RelativeVelocity } from './data/position/RelativeVelocity';
export { Relative2DPosition } from './data/position/Relative2DPosition';
export { Relative3DPosition } from './data/position/Relative3DPosition';
export { RelativeOrientation } from './data/position/RelativeOrientation';
export { Pose } from './data/position/Pose';
export { DataObject } from './data/object/DataObject';
export { SensorObject } from './data/object/SensorObject';
export {
    AbsoluteOrientationSensor,
    Accelerometer,
    GravitySensor,
    Gyroscope,
    LinearAccelerationSensor,
    LinearVelocitySensor,
    Magnetometer,
    OrientationSensor,
    RelativeOrientationSensor,
} from './data/object/sensors';
export { DataObjectBinding } from './data/object/DataObjectBinding';
export { ReferenceSpace } from './data/space/ReferenceSpace';
export type { TransformOptions } from './data/space/ReferenceSpace';
export { PerspectivePlaneSpace } from './data/space/PerspectivePlaneSpace';
export type { PerspectivePlaneOptions } from './data/space/PerspectivePlaneSpace';
export { DataFrame } from './data/DataFrame';
export { Node } from './graph/Node';
export type { CompletedEvent, NodeOptions, OverflowPolicy, PullOptions, PushOptions } from './graph/options';
export { PushPromise, whenCompleted } from './graph/completion';
export { SourceNode } from './nodes/SourceNode';
export type { SourceNodeOptions } from './nodes/SourceNode';
export { ProcessingNode } from './nodes/ProcessingNode';
export { ObjectProcessingNode } from './nodes/ObjectProcessingNode';
export type { ObjectProcessingNodeOptions } from './nodes/ObjectProcessingNode';
export { SinkNode } from './nodes/SinkNode';
export type { SinkNodeOptions } from './nodes/SinkNode';
export { CallbackNode } from './nodes/CallbackNode';
export { PlaceholderNode } from './nodes/PlaceholderNode';
export { CallbackSourceNode } from './nodes/sources/CallbackSourceNode';
export { ListSourceNode } from './nodes/sources/ListSourceNode';
export { HistorySourceNode } from './nodes/sources/HistorySourceNode';
export type { HistoryPullOptions } from './nodes/sources/HistorySourceNode';
export { CallbackSinkNode } from './nodes/sinks/CallbackSinkNode';
export type { CallbackSinkNodeOptions } from './nodes/sinks/CallbackSinkNode';
export { LoggingSinkNode } from './nodes/sinks/LoggingSinkNode';
export { FrameFilterNode } from './nodes/shapes/FrameFilterNode';
export { ObjectFilterNode } from './nodes/shapes/ObjectFilterNode';
export { CloneNode } from './nodes/shapes/CloneNode';
export type { CloneOptions } from './nodes/shapes/CloneNode';
export { FrameChunkNode } from './nodes/shapes/FrameChunkNode';
export { FrameFlattenNode } from './nodes/shapes/FrameFlattenNode';
export { MemoryBufferNode } from './nodes/shapes/MemoryBufferNode';
export type { MemoryBufferOptions } from './nodes/shapes/MemoryBufferNode';
export { DebounceNode } from './nodes/shapes/DebounceNode';
export type { DebounceOptions } from './nodes/shapes/DebounceNode';
export { ThrottleNode } from './nodes/shapes/ThrottleNode';
export type { ThrottleOptions } from './nodes/shapes/ThrottleNode';
export { DelayNode } from './nodes/shapes/DelayNode';
export { SampleNode } from './nodes/shapes/SampleNode';
export { TimedPull, TimedPullNode } from './nodes/shapes/TimedPullNode';
export type { TimedPullOptions } from './nodes/shapes/TimedPullNode';
export { BalanceNode } from './nodes/shapes/BalanceNode';
export { BroadcastNode } from './nodes/shapes/BroadcastNode';
export { TimeSyncNode } from './nodes/shapes/TimeSyncNode';
export type { TimeSyncOptions } from './nodes/shapes/TimeSyncNode';
export { ReferenceSpaceConversionNode } from './nodes/shapes/ReferenceSpaceConversionNode';
export type { ReferenceSpaceConversionOptions } from './nodes/shapes/ReferenceSpaceConversionNode';
export { UnitConversionNode } from './nodes/shapes/UnitConversionNode';
export { MergeNode } from './nodes/shapes/MergeNode';
export type { MergeOptions } from './nodes/shapes/MergeNode';
export { mostAccurate, newest, weightedAverage } from './nodes/shapes/MergeStrategy';
export type { MergeContext, MergeStrategy } from './nodes/shapes/MergeStrategy';
export { VelocityProcessingNode } from './nodes/processing/VelocityProcessingNode';
export type { VelocityProcessingOptions } from './nodes/processing/VelocityProcessingNode';
export { VelocityCalculationNode } from './nodes/processing/VelocityCalculationNode';
export type { VelocityCalculationOptions } from './nodes/processing/VelocityCalculationNode';
export { AccuracyModifierNode } from './nodes/processing/AccuracyModifierNode';
export type { AccuracyModifierOptions } from './nodes/processing/AccuracyModifierNode';
export { PropertyFilterNode } from './nodes/processing/filters/PropertyFilterNode';
export type { PropertyModifier, PropertySelector } from './nodes/processing/filters/PropertyFilterNode';
export { SMAFilterNode } from './nodes/processing/filters/SMAFilterNode';
export type { SMAFilterOptions } from './nodes/processing/filters/SMAFilterNode';
export { EMAFilterNode } from './nodes/processing/filters/EMAFilterNode';
export type { EMAFilterOptions } from './nodes/processing/filters/EMAFilterNode';
export { LPFilterNode } from './nodes/processing/filters/LPFilterNode';
export type { FrequencyFilterOptions } from './nodes/processing/filters/LPFilterNode';
export { HPFilterNode } from './nodes/processing/filters/HPFilterNode';
export { KalmanFilterNode } from './nodes/processing/filters/KalmanFilterNode';
export type { KalmanFilterOptions } from './nodes/processing/filters/KalmanFilterNode';
export { PositionKalmanFilterNode } from './nodes/processing/filters/PositionKalmanFilterNode';
export type { PositionKalmanFilterOptions } from './nodes/processing/filters/PositionKalmanFilterNode';
export { RelativePositionFilter } from './nodes/processing/filters/RelativePositionFilter';
export type { RelativePositionFilterOptions } from './nodes/processing/filters/RelativePositionFilter';
export { AccelerationProcessingNode } from './nodes/processing/AccelerationProcessingNode';
export type { AccelerationProcessingOptions } from './nodes/processing/AccelerationProcessingNode';
export { CalibrationNode } from './nodes/processing/CalibrationNode';
export type { CalibrationNodeOptions } from './nodes/processing/CalibrationNode';
export { RelativePositionProcessing } from './nodes/processing/rf/RelativePositionProcessing';
export type { RelativePositionProcessingOptions } from './nodes/processing/rf/RelativePositionProcessing';
export { LocalCoordinateFrame } from './nodes/processing/rf/LocalCoordinateFrame';
export { Multilateration } from './nodes/processing/rf/Multilateration';
export type { LocalPoint, NonlinearMultilaterationOptions, RangeMeasurement, SolutionSurface } from './nodes/processing/rf/Multilateration';
export { MultilaterationFallback } from './nodes/processing/rf/MultilaterationFallback';
export type {
    FallbackRangeMeasurement,
    MultilaterationFallbackKind,
    MultilaterationFallbackSolution,
} from './nodes/processing/rf/MultilaterationFallback';
export { MultilaterationNode } from './nodes/processing/rf/MultilaterationNode';
export type { MultilaterationOptions } from './nodes/processing/rf/MultilaterationOptions';
export { TrilaterationNode } from './nodes/processing/rf/TrilaterationNode';
export { Triangulation } from './nodes/processing/rf/Triangulation';
export type { BearingMeasurement, Pose2D } from './nodes/processing/rf/Triangulation';
export { TriangulationNode } from './nodes/processing/rf/TriangulationNode';
export type { TriangulationOptions } from './nodes/processing/rf/TriangulationNode';
export { RelativeRSSIProcessing } from './nodes/processing/rf/RelativeRSSIProcessing';
export type { PathLossModel, RelativeRSSIProcessingOptions } from './nodes/processing/rf/RelativeRSSIProcessing';
export { Fingerprint } from './nodes/processing/rf/Fingerprint';
export { FingerprintService } from './nodes/processing/rf/FingerprintService';
export type { FeatureDistance, FingerprintNeighbour, NearestFingerprintOptions } from './nodes/processing/rf/FingerprintService';
export { FingerprintingNode } from './nodes/processing/rf/FingerprintingNode';
export type { FingerprintingOptions } from './nodes/processing/rf/FingerprintingNode';
export { CellIdentificationNode } from './nodes/processing/rf/CellIdentificationNode';
export type { CellIdentificationOptions } from './nodes/processing/rf/CellIdentificationNode';
export { PathLossCalibration } from './nodes/processing/rf/PathLossCalibration';
export type { PathLossFitOptions, ReferencePathLossModel } from './nodes/processing/rf/PathLossCalibration';
export { ANGLE_VARIABLES, STATE_VARIABLES, wrapAngle } from './nodes/processing/estimation/StateVariable';
export type { StateVariable } from './nodes/processing/estimation/StateVariable';
export { DEFAULT_PROCESS_NOISE, MotionModel } from './nodes/processing/estimation/MotionModel';
export type { MotionModelOptions } from './nodes/processing/estimation/MotionModel';
export { MotionModel2D } from './nodes/processing/estimation/MotionModel2D';
export type { MotionModel2DOptions } from './nodes/processing/estimation/MotionModel2D';
export { MotionModel3D, rotationZYX } from './nodes/processing/estimation/MotionModel3D';
export type { MotionModel3DOptions } from './nodes/processing/estimation/MotionModel3D';
export type { EstimatorInput, EstimatorControl } from './nodes/processing/estimation/EstimatorInput';
export { StateEstimationNode } from './nodes/processing/estimation/StateEstimationNode';
export type { EstimatorDrop, StateEstimationOptions } from './nodes/processing/estimation/StateEstimationNode';
export type { UnscentedOptions } from './nodes/processing/estimation/UnscentedKalmanFilter';
// adds the builder method .estimate() to GraphShapeBuilder
import './nodes/processing/estimation/estimateShape';
export { Model, defaultLogger } from './model/Model';
export type { LogLevel, Logger } from './model/Model';
export { GraphBuilder } from './model/GraphBuilder';
export { GraphShapeBuilder } from './model/GraphShapeBuilder';
export { ModelBuilder } from './model/ModelBuilder';
export { WorkerNode } from './worker/WorkerNode';
export type {
    WorkerBuilderFunction,
    WorkerInfo,
    WorkerMethod,
    WorkerNodeOptions,
    WorkerOverflowPolicy,
    WorkerState,
} from './worker/WorkerNodeOptions';
export { WorkerError } from './worker/WorkerError';
export { WorkerNotSupportedError } from './worker/WorkerNotSupportedError';
export { WorkerTimeService } from './worker/WorkerTimeService';
export { WorkerDataServiceDriver } from './worker/WorkerDataServiceDriver';
export { ServiceProxy } from './worker/ServiceProxy';
export { CHANGELOG_METADATA_KEY, ChangeLog, createChangeLog, getChangeLog } from './data/object/ChangeLog';
export type { Change } from './data/object/ChangeLog';
export { GCS } from './data/position/GCS';
export { Humidity, Pressure, Temperature } from './data/values/scalars';
export { DataSerializerUtils, mergeOptions } from './serialization/DataSerializerUtils';
export type { MemberMetadataView, ObjectMetadata, TypeDescriptor } from './serialization/DataSerializerUtils';
export {
    BuilderGraph,
    DataServiceProxy,
    Edge,
    FrameCloneNode,
    FrameDelayNode,
    FrameMergeNode,
    MemoryQueryEvaluator,
    MergeShape,
    MissingFunctionError,
    ModelSerializer,
    ObjectMergeNode,
    PropertyFilterProcessingNode,
    RelativeAngularVelocity,
    RelativeLinearVelocity,
    SerializableMemberFunction,
    SourceMergeNode,
    Trajectory,
    UUID,
    cloneDeep,
} from './compat';
export type {
    DataSerializerMetadataStatics,
    MergeShapeOptions,
    ModelDeserializationOptions,
    SerializedModel,
    SerializedNode,
} from './compat';
export { RemoteNode, RemoteNodeNotFoundError, RemoteService, RemoteServiceProxy, RemoteSinkNode, RemoteSourceNode } from './compat';
export { HAVERSINE, EUCLIDEAN, MANHATTAN, CHEBYSHEV, CANBERRA } from './compat';
export type { DistanceFn } from './compat';
export { ActuatorObject, ActuatableObject } from './compat';
export type { ActuatorCallback } from './compat';
export type {
    RemoteNodeOptions,
    RemotePullOptions,
    RemotePushOptions,
    RemoteServiceClass,
    RemoteServiceOptions,
    RemoteSinkNodeOptions,
    RemoteSourceNodeOptions,
} from './compat';

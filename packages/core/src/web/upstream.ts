/**
 * Entry of the browser add-on bundle `dist/web/openhps-core-upstream.min.js`: the upstream 1.x
 * features that stand on their own (change logs, `object.bind(service)`, geographic coordinate systems, scalar sensor
 * readings, Pose), the serialisation registry's introspection (DataSerializerUtils), calibration (CalibrationService, CalibrationNode, fitSimilarity2D), HistorySourceNode,
 * DataFrameService.insertFrame/findByDataObject, the LocationBasedService, KeyValueDataService, RSSI path-loss calibration, the deprecated upstream names and upstream's remote transport layer (the compat module) and the service-call
 * rules (`ServiceExposure`, READ_/WRITE_SERVICE_METHODS, error serialisation: the worker add-on
 * carries its own copy). Loaded after
 * `openhps-core.min.js`, it adds its classes to the same `OpenHPS` global. Node.js and bundlers
 * use the package index, which has everything.
 *
 * @example
 * ```html
 * <script src="openhps-core.min.js"></script>
 * <script src="openhps-core-upstream.min.js"></script>
 * <script>OpenHPS.GCS.WGS84.convert({ x: 4.39, y: 50.82 }, OpenHPS.GCS.EPSG3857);</script>
 * ```
 * @module
 */
export * from '../data/object/ChangeLog';
export * from '../data/object/DataObjectBinding';
export * from '../data/position/GCS';
export * from '../data/values/scalars';
export * from '../data/position/Pose';
export * from '../serialization/DataSerializerUtils';
export * from '../compat';
export * from '../services/CalibrationService';
export * from '../services/LocationBasedService';
export * from '../nodes/processing/CalibrationNode';
export * from '../nodes/sources/HistorySourceNode';
// the console sink: upstream's debugging node, here to keep the core bundle within its 150 KB
export * from '../nodes/sinks/LoggingSinkNode';
export * from '../services/DataFrameQueries';
export * from '../math/fitSimilarity2D';
export * from '../nodes/processing/rf/PathLossCalibration';
export * from '../services/ServiceCall';
export * from '../services/KeyValueDataService';

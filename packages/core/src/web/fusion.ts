/**
 * Entry of the browser add-on bundle `dist/web/openhps-core-fusion.min.js`: the state estimator
 * (StateEstimationNode, its motion models and the `.estimate()` builder method) and the linear
 * algebra it uses, the signal filters but the SMA (EMA, low- and high-pass, Kalman), the relative
 * velocity measurement (RelativeVelocity),
 * AccuracyModifierNode, the velocity and acceleration processing of IMU data and the IMU sensor
 * objects (Accelerometer, Gyroscope, Magnetometer, orientation and velocity sensors), the calibrated
 * camera's PerspectivePlaneSpace: what fuses
 * and filters measurements, kept out of the core bundle to hold its size budget. Loaded after `openhps-core.min.js`, it adds its classes to the same `OpenHPS`
 * global and uses that bundle's classes, registry and units.
 *
 * @example
 * ```html
 * <script src="openhps-core.min.js"></script>
 * <script src="openhps-core-fusion.min.js"></script>
 * <script>const node = new OpenHPS.StateEstimationNode({ inputs: [{ source: 'gps', measure: ['x', 'y'] }] });</script>
 * ```
 * @module
 */
export * from '../nodes/processing/estimation';
export * from '../data/position/RelativeVelocity';
export * from '../nodes/processing/filters/EMAFilterNode';
export * from '../nodes/processing/filters/LPFilterNode';
export * from '../nodes/processing/filters/HPFilterNode';
export * from '../nodes/processing/filters/KalmanFilterNode';
export * from '../nodes/processing/filters/PositionKalmanFilterNode';
export * from '../nodes/processing/filters/RelativePositionFilter';
export * from '../nodes/processing/VelocityCalculationNode';
export * from '../nodes/processing/AccuracyModifierNode';
export * from '../nodes/processing/AccelerationProcessingNode';
export * from '../data/object/sensors';
export * from '../data/space/PerspectivePlaneSpace';

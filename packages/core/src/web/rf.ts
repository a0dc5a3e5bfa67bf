/**
 * Entry of the browser add-on bundle `dist/web/openhps-core-rf.min.js`: the RF positioning
 * algorithms (multilateration, triangulation, RSSI ranging, fingerprinting, cell identification),
 * the linear algebra they use and the angle-of-arrival measurement (RelativeAngle). Loaded after `openhps-core.min.js`, it adds its classes to the
 * same `OpenHPS` global and uses that bundle's classes, registry and units.
 *
 * @example
 * ```html
 * <script src="openhps-core.min.js"></script>
 * <script src="openhps-core-rf.min.js"></script>
 * <script>const node = new OpenHPS.MultilaterationNode();</script>
 * ```
 * @module
 */
export * from '../nodes/processing/rf';
export * from '../math/linalg';
// angle-of-arrival measurements, which TriangulationNode positions from
export * from '../data/position/RelativeAngle';

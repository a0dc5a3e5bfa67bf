/**
 * Entry of the browser add-on bundle `dist/web/openhps-core-fusion.min.js`: the state estimator
 * (StateEstimationNode, its motion models and the `.estimate()` builder method) and the linear
 * algebra it uses. Loaded after `openhps-core.min.js`, it adds its classes to the same `OpenHPS`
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

import { GraphShapeBuilder } from '../../../model/GraphShapeBuilder';
import type { GraphBuilder } from '../../../model/GraphBuilder';
import { StateEstimationNode, StateEstimationOptions } from './StateEstimationNode';

declare module '../../../model/GraphShapeBuilder' {
    // the type parameters must match the class's to merge with it
    // eslint-disable-next-line @typescript-eslint/no-unused-vars
    interface GraphShapeBuilder<Builder extends GraphBuilder<any, any> = GraphBuilder<any, any>> {
        /**
         * Fuse the frames of the nodes before this one with a state estimator (an extended Kalman
         * filter per object, inputs configured per source). See {@link StateEstimationNode}.
         * Part of the package index; in the browser, of the fusion add-on bundle
         * (`openhps-core-fusion.min.js`), which adds this method when it loads.
         *
         * @example
         * ```ts
         * .from('video', 'odometry')
         * .estimate({ inputs: [{ source: 'video', measure: ['x', 'y'] }, { source: 'odometry', measure: ['x', 'y'], differential: true }] })
         * ```
         */
        estimate(options: StateEstimationOptions): this;
    }
}

GraphShapeBuilder.prototype.estimate = function (this: GraphShapeBuilder<any>, options: StateEstimationOptions) {
    return this.via(new StateEstimationNode(options));
};

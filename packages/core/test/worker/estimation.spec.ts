import { expect } from 'chai';
import {
    ModelBuilder,
    WorkerNode,
    GraphShapeBuilder,
    DataFrame,
    DataObject,
    VirtualTimeService,
    Absolute2DPosition,
    NodeData,
    NodeDataService,
    StateEstimationNode,
} from '../../src';
import { collector } from './helpers';

function frame(t: number, x: number): DataFrame {
    const p = new Absolute2DPosition(x, 0.1 * x);
    p.timestamp = t;
    p.accuracy = 0.05;
    const f = new DataFrame(new DataObject('obj').setPosition(p));
    f.createdTimestamp = t;
    return f;
}

const XS = [0, 0.06, 0.09, 0.16, 0.19, 0.26, 0.3, 0.34];

/** The state estimator inside a WorkerNode keeps its state in the main thread's NodeDataService. */
describe('StateEstimationNode in a WorkerNode', function () {
    this.timeout(60_000);

    it("gives the same state as on the main thread, kept in the main model's NodeDataService", async () => {
        // on the main thread
        const time1 = new VirtualTimeService();
        const main = await ModelBuilder.create()
            .addService(time1)
            .from()
            .via(new StateEstimationNode({ uid: 'estimator', inputs: [{ source: () => true, measure: ['x', 'y'] }] }))
            .to()
            .build();
        for (let i = 0; i < XS.length; i++) {
            time1.setTime(i * 100);
            await main.push(frame(i * 100, XS[i]));
            await main.whenIdle();
        }
        const expected = await main.findDataService<NodeDataService>(NodeData)!.findData('estimator', 'obj');
        await main.destroy();

        // in a worker (the node's uid is fixed, so every worker's copy is the same node in the data service)
        const time2 = new VirtualTimeService();
        const { sink, frames } = collector(XS.length);
        const model = await ModelBuilder.create()
            .addService(time2)
            .from()
            .via(
                new WorkerNode(
                    (builder: GraphShapeBuilder) => {
                        const { StateEstimationNode: Estimator } = require('@openhps/core');
                        builder.via(new Estimator({ uid: 'estimator', inputs: [{ source: () => true, measure: ['x', 'y'] }] }));
                    },
                    { poolSize: 1 },
                ),
            )
            .to(sink)
            .build();
        for (let i = 0; i < XS.length; i++) {
            time2.setTime(i * 100);
            await model.push(frame(i * 100, XS[i]));
            await model.whenIdle();
        }
        expect(frames).to.have.length(XS.length);
        const stored = await model.findDataService<NodeDataService>(NodeData)!.findData('estimator', 'obj');
        expect(stored).to.deep.equal(expected);
        const last = frames[frames.length - 1].source!.position as Absolute2DPosition;
        expect(last.x).to.equal(expected.x[0]);
        await model.destroy();
    });
});

import { expect } from 'chai';
import {
    WorkerNode,
    DataFrame,
    DataObject,
    Absolute2DPosition,
    ReferenceSpace,
    InvalidValueError,
    WorkerError,
    GraphValidationError,
    ModelBuilder,
    Model,
} from '../../src';
import { workerModel } from './helpers';
import { ScaleNode } from './fixtures/ScaleNode';

function frameAt(uid: string, x: number): DataFrame {
    const object = new DataObject(uid);
    object.setPosition(new Absolute2DPosition(x, 1));
    return new DataFrame(object);
}

describe('WorkerNode with a node instance (its class from options.imports) and invokeMethod', () => {
    it('runs a copy of the node in every worker: its data properties cross, its class comes from imports', async () => {
        const node = new ScaleNode(3, 'tripled');
        node.offset = new Absolute2DPosition(10, 0);
        const worker = new WorkerNode(node, { poolSize: 2, imports: ['./fixtures/ScaleNode'] });
        expect(worker.kind).to.equal('node');
        const { model, done } = await workerModel(worker, { count: 4 });
        for (const [i, x] of [1, 2, 3, 4].entries()) await model.push(frameAt(`o${i}`, x));
        const out = await done;
        const xs = out.map((f) => (f.source!.getPosition() as Absolute2DPosition).x).sort((a, b) => a - b);
        expect(xs).to.deep.equal([13, 16, 19, 22]);
        for (const f of out) expect(f.source!.displayName).to.match(/^tripled on thread [1-9]\d*$/); // not the main thread (0)
        await model.destroy();
    });

    it('imports that do not export the class, or no imports at all, are InvalidValueErrors', async () => {
        expect(() => new WorkerNode(new ScaleNode(), { poolSize: 1 })).to.throw(InvalidValueError, /needs options.imports/);
        expect(() => new WorkerNode(new ScaleNode(), { poolSize: 1, imports: ['./fixtures/nothing-here'] })).to.throw(
            InvalidValueError,
            /cannot find the module ".\/fixtures\/nothing-here"/,
        );
        const error = await ModelBuilder.create()
            .from()
            .via(new WorkerNode(new ScaleNode(), { poolSize: 1, imports: ['./fixtures/graph.js'] }))
            .to()
            .build()
            .then(
                () => undefined,
                (e) => e,
            );
        expect(error).to.be.instanceOf(GraphValidationError);
        expect(error.message).to.match(/no module of imports \(.*graph\.js\) exports a Node subclass named ScaleNode/);
    });

    it('invokeMethod runs a function of options.methods in a worker with its model; arguments and results are serialised', async () => {
        const worker = new WorkerNode(new ScaleNode(2), {
            poolSize: 1,
            imports: ['./fixtures/ScaleNode'],
            methods: [
                { name: 'space', handler: (model: Model) => model.referenceSpace },
                {
                    name: 'isMaxim', // handlers use what they require, not the spec's imports
                    handler: (_model: Model, object: DataObject) =>
                        object instanceof require('@openhps/core').DataObject && object.uid === 'maxim',
                },
                { name: 'sum', handler: async (_model: Model, a: number, b: number) => a + b },
                { name: 'thread', handler: () => require('worker_threads').threadId },
                {
                    name: 'fail',
                    handler: () => {
                        throw new RangeError('deliberate');
                    },
                },
            ],
        });
        const { model } = await workerModel(worker);
        expect(await worker.invokeMethod('space')).to.be.instanceOf(ReferenceSpace);
        expect(await worker.invokeMethod('isMaxim', new DataObject('maxim'))).to.equal(true);
        expect(await worker.invokeMethod('isMaxim', new DataObject('other'))).to.equal(false);
        expect(await worker.invokeMethod('sum', 2, 40)).to.equal(42);
        expect(await worker.invokeMethod('thread')).to.equal(worker.workers[0].threadId);
        const failed = await worker.invokeMethod('fail').then(
            () => undefined,
            (e) => e,
        );
        expect(failed).to.be.instanceOf(WorkerError);
        expect(failed.remoteName).to.equal('RangeError');
        expect(failed.message).to.match(/deliberate/);
        await expect(worker.invokeMethod('nope')).to.be.rejectedWith(InvalidValueError, /has no method "nope"/);
        await model.destroy();
        await expect(worker.invokeMethod('sum', 1, 1)).to.be.rejectedWith(WorkerError, /No worker .* is running/);
    });

    it('methods must be named functions; a graph file can also be given as options.worker (upstream 1.x)', () => {
        expect(() => new WorkerNode(new ScaleNode(), { imports: ['./fixtures/ScaleNode'], methods: [{ name: 'x' } as any] })).to.throw(
            InvalidValueError,
            /a name and a handler function/,
        );
        const fromOption = new WorkerNode(undefined, { worker: 'fixtures/graph.js', poolSize: 1 });
        expect(fromOption.kind).to.equal('file');
        expect(fromOption.worker).to.match(/fixtures[\\/]graph\.js$/);
    });
});

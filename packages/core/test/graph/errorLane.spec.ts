import { expect } from 'chai';
import { ModelBuilder, DataFrame, DataObject, SinkNode, CallbackNode, NodeError, ListSourceNode, BackpressureError } from '../../src';

class FailingSink extends SinkNode<DataFrame> {
    public onPush(): void {
        throw new Error('disk full');
    }
}

describe("the error lane: an error reaches the model's error event exactly once", () => {
    it('from().to(failingSink): the push rejects and the model emits the error once', async () => {
        const model = await ModelBuilder.create().from().to(new FailingSink()).build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        await expect(model.push(new DataFrame(new DataObject('a')))).to.be.rejectedWith(NodeError, /disk full/);
        await model.whenIdle();
        expect(errors).to.have.length(1);
        expect((errors[0] as NodeError).message).to.contain('disk full');
        await model.destroy();
    });

    it('from().via(node).to(failingSink): the push resolves (the node handled it) and the model emits once', async () => {
        const model = await ModelBuilder.create()
            .from()
            .via(new CallbackNode(() => undefined))
            .to(new FailingSink())
            .build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        await model.push(new DataFrame(new DataObject('a')));
        await model.whenIdle();
        expect(errors).to.have.length(1);
        await model.destroy();
    });

    it('a push into the failing node that nobody awaits still reaches the model, once', async () => {
        const sink = new FailingSink();
        const model = await ModelBuilder.create()
            .from()
            .via(new CallbackNode(() => undefined))
            .to(sink)
            .build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        void sink.push(new DataFrame(new DataObject('a')));
        void model.push(new DataFrame(new DataObject('b')));
        await model.whenIdle();
        expect(errors).to.have.length(2);
        expect(errors.every((e) => e instanceof NodeError && /disk full/.test(e.message))).to.equal(true);
        await model.destroy();
    });

    it('the first node after from() fails: the push rejects with its NodeError, the model emits once', async () => {
        const failing = new CallbackNode(() => {
            throw new Error('bad frame');
        });
        const model = await ModelBuilder.create()
            .from()
            .via(failing)
            .via(new CallbackNode(() => undefined))
            .to()
            .build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        await expect(model.push(new DataFrame(new DataObject('a')))).to.be.rejectedWith(NodeError, /bad frame/);
        await model.whenIdle();
        expect(errors).to.have.length(1);
        await model.destroy();
    });

    it('a source pulled by the model whose push fails downstream: one error event, on the source and the model', async () => {
        const source = new ListSourceNode([new DataFrame(new DataObject('a'))]);
        const model = await ModelBuilder.create().from(source).to(new FailingSink()).build();
        const errors: unknown[] = [];
        const atSource: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        source.on('error', (e) => atSource.push(e));
        await model.pull();
        await model.whenIdle();
        expect(errors).to.have.length(1);
        expect(atSource).to.have.length(1);
        await model.destroy();
    });

    it('a source whose onPull throws: the pull rejects, and the model emits the error once', async () => {
        const source = new ListSourceNode([]);
        source.onPull = () => Promise.reject(new Error('device gone'));
        const model = await ModelBuilder.create().from(source).to().build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        await expect(source.pull()).to.be.rejectedWith(/device gone/);
        void source.pull();
        await model.whenIdle();
        expect(errors).to.have.length(2);
        expect(errors.every((e) => /device gone/.test((e as Error).message))).to.equal(true);
        await model.destroy();
    });

    it('an error that the nodes before it wrap (a full queue, rejected) is still one event per rejected push', async () => {
        let release!: () => void;
        const gate = new Promise<void>((r) => (release = r));
        const slow = new CallbackNode(() => gate, undefined, { concurrency: 1, queueSize: 0, overflow: 'reject' });
        const model = await ModelBuilder.create().from().via(slow).to().build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        const pushes = ['a', 'b', 'c'].map((uid) =>
            model.push(new DataFrame(new DataObject(uid))).then(
                () => 'ok',
                (e) => e,
            ),
        );
        const rejected = await Promise.all(pushes.slice(1)); // rejected while the first is still held
        release();
        const results = [await pushes[0], ...rejected];
        expect(results[0]).to.equal('ok');
        expect(results.slice(1).map((r) => (r as NodeError).cause)).to.satisfy((c: unknown[]) =>
            c.every((e) => e instanceof BackpressureError),
        );
        expect(errors).to.have.length(2);
        await model.destroy();
    });
});

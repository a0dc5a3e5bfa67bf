import { expect } from 'chai';
import { CallbackNode, CallbackSinkNode, DataFrame, DataObject, Model, ModelBuilder, Node, NodeError } from '../../src';

/** Upstream 1.x's node form: the constructor registers the push handler with on('push'). */
class ScaleNode extends Node<DataFrame, DataFrame> {
    public calls = 0;

    constructor(private factor: number) {
        super();
        this.on('push', this.onPush.bind(this));
    }

    public onPush(frame: DataFrame): Promise<void> {
        return new Promise((resolve) => {
            this.calls++;
            frame.source!.displayName = String(Number(frame.source!.displayName) * this.factor);
            this.outlets.forEach((outlet) => outlet.push(frame));
            resolve();
        });
    }
}

/** Upstream's failing node: its handler's promise rejects. */
class FailingNode extends Node<DataFrame, DataFrame> {
    constructor() {
        super();
        this.on('push', () => Promise.reject(new Error('sensor offline')));
    }
}

/** A node that reads its model through upstream's `this.graph`. */
class GraphNode extends Node<DataFrame, DataFrame> {
    public seen?: Model;

    constructor() {
        super();
        this.on('push', (frame: DataFrame) => {
            this.seen = this.graph;
            return Promise.all(this.outlets.map((o) => o.push(frame)));
        });
    }
}

describe('Node: upstream 1.x push handlers (this.on("push")) and this.graph', () => {
    it('a constructor-registered push listener handles the push: each frame reaches the sink once, scaled', async () => {
        const out: string[] = [];
        const scale = new ScaleNode(2.5);
        const model = await ModelBuilder.create()
            .from()
            .via(scale)
            .to(new CallbackSinkNode((f: DataFrame) => void out.push(f.source!.displayName!)))
            .build();
        const observed: string[] = [];
        scale.on('push', (f: DataFrame) => observed.push(f.source!.displayName!)); // after build: an observer only
        for (const v of ['4', '10', '-1.2']) await model.push(new DataFrame(new DataObject('o', v)));
        expect(out).to.deep.equal(['10', '25', '-3']);
        expect(scale.calls).to.equal(3);
        expect(observed).to.deep.equal(['4', '10', '-1.2']);
        await model.emitAsync('destroy');
    });

    it('a plain pass-through subclass without push listeners still forwards, and observers attached after build do not stop it', async () => {
        class Pass extends Node<DataFrame, DataFrame> {}
        const out: string[] = [];
        const pass = new Pass();
        const model = await ModelBuilder.create()
            .from()
            .via(pass)
            .to(new CallbackSinkNode((f: DataFrame) => void out.push(f.source!.displayName!)))
            .build();
        let seen = 0;
        pass.on('push', () => seen++);
        await model.push(new DataFrame(new DataObject('o', '7')));
        expect(out).to.deep.equal(['7']);
        expect(seen).to.equal(1);
        await model.emitAsync('destroy');
    });

    it("a rejected handler promise rejects the push with a NodeError that keeps the handler's message", async () => {
        const failing = new FailingNode();
        const model = await ModelBuilder.create().from().via(failing).to().build();
        const errors: unknown[] = [];
        model.on('error', (e: unknown) => errors.push(e));
        let error: any;
        await failing.push(new DataFrame(new DataObject('o'))).catch((e) => (error = e));
        expect(error).to.be.instanceOf(NodeError);
        expect(error.message).to.contain('sensor offline');
        expect(errors).to.deep.equal([error]); // reported once, as the model's error event
        await model.emitAsync('destroy');
    });

    it('this.graph is the model the node belongs to (undefined before build)', async () => {
        const node = new GraphNode();
        expect(node.graph).to.equal(undefined);
        const model = await ModelBuilder.create().from().via(node).to().build();
        expect(node.graph).to.equal(model);
        expect(node.graph).to.equal(node.model);
        await model.push(new DataFrame(new DataObject('o')));
        expect(node.seen).to.equal(model);
        await model.emitAsync('destroy');
    });
    it('a plain Node (not a subclass) keeps forwarding: push listeners added before the build only observe', async () => {
        const out: string[] = [];
        const plain = new Node<DataFrame, DataFrame>();
        const observed: string[] = [];
        plain.on('push', (f: DataFrame) => void observed.push(f.source!.uid));
        const model = await ModelBuilder.create()
            .from()
            .via(plain)
            .to(new CallbackSinkNode((f: DataFrame) => void out.push(f.source!.uid)))
            .build();
        await model.push(new DataFrame(new DataObject('p')));
        await model.whenIdle();
        expect(out).to.deep.equal(['p']);
        expect(observed).to.deep.equal(['p']);
        await model.emitAsync('destroy');
    });

    it('the push handlers are taken once: setting the model again does not turn later observers into handlers', async () => {
        const out: string[] = [];
        const scale = new ScaleNode(3);
        const model = await ModelBuilder.create()
            .from()
            .via(scale)
            .to(new CallbackSinkNode((f: DataFrame) => void out.push(f.source!.displayName!)))
            .build();
        const observed: string[] = [];
        scale.on('push', (f: DataFrame) => void observed.push(f.source!.displayName!));
        scale.model = model;
        await model.push(new DataFrame(new DataObject('o', '2')));
        await model.whenIdle();
        expect(out).to.deep.equal(['6']);
        expect(observed).to.deep.equal(['2']);
        expect(scale.calls).to.equal(1);
        await model.emitAsync('destroy');
    });

    it('setting no model takes no handlers: a push listener added before the build is still one', async () => {
        const out: string[] = [];
        const scale = new ScaleNode(2);
        scale.model = undefined;
        let second = 0;
        scale.on('push', () => void second++); // before the build: also a handler
        const model = await ModelBuilder.create()
            .from()
            .via(scale)
            .to(new CallbackSinkNode((f: DataFrame) => void out.push(f.source!.displayName!)))
            .build();
        scale.on('push', () => void second++); // after the build: an observer
        expect(scale.listenerCount('push')).to.equal(1);
        await model.push(new DataFrame(new DataObject('o', '5')));
        await model.whenIdle();
        expect(out).to.deep.equal(['10']);
        expect(second).to.equal(2);
        await model.emitAsync('destroy');
    });
    it('a node with its own handlePush keeps push listeners added before the build as observers', async () => {
        const out: string[] = [];
        const node = new CallbackNode((f: DataFrame) => {
            f.source!.displayName = 'seen';
        });
        const observed: string[] = [];
        node.on('push', (f: DataFrame) => void observed.push(f.source!.uid));
        const model = await ModelBuilder.create()
            .from()
            .via(node)
            .to(new CallbackSinkNode((f: DataFrame) => void out.push(f.source!.displayName!)))
            .build();
        await model.push(new DataFrame(new DataObject('c')));
        await model.whenIdle();
        expect(observed).to.deep.equal(['c']);
        expect(out).to.deep.equal(['seen']);
        await model.emitAsync('destroy');
    });
});

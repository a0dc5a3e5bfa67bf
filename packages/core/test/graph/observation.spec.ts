import { expect } from 'chai';
import { ModelBuilder, DataFrame, DataObject, CallbackNode, CallbackSinkNode, Node, NodeError, ProcessingNode } from '../../src';

/**
 * The wall clock the nodes read (`performance.now()`), set by the test: a processing step that
 * takes `ms` advances it by exactly that, so the durations are exact however busy the machine is.
 */
const wall = {
    now: 1000,
    original: performance.now,
    install(): void {
        performance.now = () => wall.now;
    },
    uninstall(): void {
        performance.now = wall.original;
    },
};

class SlowNode extends ProcessingNode<DataFrame> {
    public process(frame: DataFrame): DataFrame {
        wall.now += 5;
        return frame;
    }
}

describe('node observation events (handled, output)', () => {
    it('handled: once per handled push, with its wall-clock duration and the error that rejected it', async () => {
        const slow = new SlowNode({ name: 'slow' });
        const failing = new CallbackNode<DataFrame>(
            (frame) => {
                wall.now += 0.25;
                if (frame.source!.uid === 'bad') throw new Error('no fix');
                return frame;
            },
            undefined,
            { name: 'failing' },
        );
        const model = await ModelBuilder.create()
            .from()
            .via(slow)
            .via(failing)
            .to(new CallbackSinkNode(() => undefined))
            .build();
        model.on('error', () => undefined);
        const handled: { node: string; ms: number; error?: unknown }[] = [];
        for (const n of [slow, failing])
            n.on('handled', (_f: DataFrame, ms: number, error?: unknown) => handled.push({ node: n.name, ms, error }));
        wall.install();
        try {
            await model.push(new DataFrame(new DataObject('good')));
            await model.push(new DataFrame(new DataObject('bad')));
            await model.whenIdle();
        } finally {
            wall.uninstall();
        }
        expect(handled.map((h) => h.node)).to.deep.equal(['slow', 'failing', 'slow', 'failing']);
        // the slow node's 5 ms do not count for the node after it (0.25 ms); a node's time holds its
        // push to the next node, which resolves once that node has handled the frame (5 + 0.25)
        expect(handled.map((h) => h.ms)).to.deep.equal([5.25, 0.25, 5.25, 0.25]);
        expect(handled[1].error).to.equal(undefined);
        expect(handled[3].error).to.be.instanceOf(NodeError);
        expect((handled[3].error as NodeError).message).to.contain('no fix');
        await model.destroy();
    });

    it('output: every frame a node pushes into an outlet, with the node it goes to (a frame per outlet)', async () => {
        const a = new CallbackSinkNode(() => undefined, { name: 'a' });
        const b = new CallbackSinkNode(() => undefined, { name: 'b' });
        const split = new Node({ name: 'split' });
        const drop = new CallbackNode<DataFrame>((f) => (f.source!.uid === 'keep' ? f : null), undefined, { name: 'drop' });
        const model = await ModelBuilder.create().from().via(drop).via(split).to(a, b).build();
        const out: string[] = [];
        const listen = (n: Node<any, any>) =>
            n.on('output', (f: DataFrame, to: Node<any, any>) => out.push(`${n.name}>${to.name}:${f.source!.uid}`));
        listen(drop);
        listen(split);
        await model.push(new DataFrame(new DataObject('keep')));
        await model.push(new DataFrame(new DataObject('lose')));
        await model.whenIdle();
        expect(out).to.deep.equal(['drop>split:keep', 'split>a:keep', 'split>b:keep']);
        await model.destroy();
    });

    it('costs no clock read and no emit while nobody listens', async () => {
        const nodes = [new CallbackNode<DataFrame>((f) => f), new CallbackNode<DataFrame>((f) => f)];
        const model = await ModelBuilder.create()
            .from()
            .via(...nodes)
            .to(new CallbackSinkNode(() => undefined))
            .build();
        const emitted: string[] = [];
        for (const n of nodes) {
            const emit = n.emit.bind(n);
            n.emit = (event: string | symbol, ...args: any[]) => {
                emitted.push(String(event));
                return emit(event, ...args);
            };
        }
        const now = performance.now;
        let reads = 0;
        performance.now = () => {
            reads++;
            return now.call(performance);
        };
        try {
            for (let i = 0; i < 10; i++) await model.push(new DataFrame(new DataObject(`o${i}`)));
            await model.whenIdle();
        } finally {
            performance.now = now;
        }
        expect(reads).to.equal(0);
        expect(emitted.filter((e) => e === 'handled' || e === 'output')).to.deep.equal([]);
        await model.destroy();
    });
});

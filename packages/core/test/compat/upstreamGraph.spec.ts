import { expect } from 'chai';
import {
    CallbackNode,
    CallbackSinkNode,
    DataFrame,
    Edge,
    GraphBuilder,
    GraphValidationError,
    InvalidValueError,
    ModelBuilder,
    PlaceholderNode,
} from '../../src';

/** A node that records the uids of the frames it sees under a label. */
const tap = (seen: string[], label: string) =>
    new CallbackNode((frame: DataFrame) => {
        seen.push(`${label}:${frame.uid}`);
    });

describe('upstream 1.x graph drawing (issue 21)', () => {
    it('builder.graph pushes before build(): the shape is built once, and build() resolves that model', async () => {
        const seen: string[] = [];
        const builder = GraphBuilder.create().from().via(tap(seen, 'a')).to();
        const frame = new DataFrame();
        await builder.graph.push(frame);
        expect(seen).to.deep.equal([`a:${frame.uid}`]);
        expect(builder.graph).to.equal(builder.graph);
        const model = await builder.graph.model();
        expect(await builder.build()).to.equal(model);
        expect(model.isBuilt).to.equal(true);
        await model.destroy();
    });

    it("a ModelBuilder's graph is its own model, with its services", async () => {
        const seen: string[] = [];
        const builder = ModelBuilder.create().withName('m').from().via(tap(seen, 'm')).to();
        const frame = new DataFrame();
        await builder.graph.push(frame);
        const model = await builder.build();
        expect(model.name).to.equal('m');
        expect(await builder.graph.model()).to.equal(model);
        expect(seen).to.deep.equal([`m:${frame.uid}`]);
        await model.destroy();
    });

    it('a graph whose build fails rejects its push with the GraphValidationError, logged once', async () => {
        const logged: string[] = [];
        const builder = ModelBuilder.create()
            .withLogger((level, message) => void logged.push(`${level}:${message}`))
            .from()
            .to('nowhere');
        const e = await builder.graph.push(new DataFrame()).then(
            () => undefined,
            (err) => err,
        );
        expect(e).to.be.instanceOf(GraphValidationError);
        expect(e.message).to.equal('"nowhere" is used as a node name but nothing follows it and no node has that name');
        await builder.graph.push(new DataFrame()).catch(() => undefined);
        expect(logged).to.deep.equal([`error:builder.graph failed to build: ${e.message}`]);
    });

    it('an unbuilt GraphBuilder is a node in via(), to() and from(): its shape runs in the flow', async () => {
        const seen: string[] = [];
        const inner = () => GraphBuilder.create().from().via(tap(seen, 'inner')).to();
        const frames: string[] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(tap(seen, 'before'))
            .via(inner())
            .via(tap(seen, 'after'))
            .to(new CallbackSinkNode((f: DataFrame) => void frames.push(f.uid)))
            .build();
        const frame = new DataFrame();
        await model.push(frame).completed();
        expect(seen).to.deep.equal([`before:${frame.uid}`, `inner:${frame.uid}`, `after:${frame.uid}`]);
        expect(frames).to.deep.equal([frame.uid]);
        // the inlet, three taps, the sink, and the shape's two pass-through ends
        expect(model.nodes.length).to.equal(7);
        await model.destroy();

        const seen2: string[] = [];
        const started = await ModelBuilder.create()
            .addShape(GraphBuilder.create().from(inner()).via(tap(seen2, 'tail')).to())
            .build();
        const f2 = new DataFrame();
        await started.push(f2).completed();
        expect(seen.slice(3)).to.deep.equal([`inner:${f2.uid}`]);
        expect(seen2).to.deep.equal([`tail:${f2.uid}`]);
        await started.destroy();

        const self = GraphBuilder.create();
        expect(() => self.from().via(self)).to.throw(GraphValidationError, 'A GraphBuilder cannot be a node of itself');
    });

    it('addEdge(new Edge(a, b)) connects two nodes; model.edges lists the edges between its nodes', async () => {
        const a = new PlaceholderNode('1');
        const b = new PlaceholderNode('2');
        const graph = await GraphBuilder.create().addNode(a).addNode(b).addEdge(new Edge(a, b)).build();
        expect(a.outputNodes).to.deep.equal([b]);
        expect(graph.nodes.length).to.equal(2);
        expect(graph.edges.map((e) => [e.inputNode.name, e.outputNode.name])).to.deep.equal([['1', '2']]);
        await graph.destroy();
        expect(() => GraphBuilder.create().addEdge({} as Edge)).to.throw(
            InvalidValueError,
            'addEdge needs an Edge between two nodes (new Edge(from, to)), got [object Object]',
        );
    });
});

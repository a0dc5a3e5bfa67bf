import { expect } from 'chai';
import {
    Absolute2DPosition,
    CallbackNode,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    DeserializationError,
    InvalidValueError,
    MissingFunctionError,
    Model,
    ModelBuilder,
    ModelSerializer,
    Node,
    NodeError,
    ProcessingNode,
    SerializationError,
} from '../../src';

/** A node with data of its own (a number, a plain object, a registered object) and a method. */
class ScaleNode extends ProcessingNode<DataFrame> {
    public factor = 1;
    public labels: Record<string, string> = {};
    public origin = new Absolute2DPosition(0, 0);

    public process(frame: DataFrame): DataFrame {
        const p = frame.source.position as Absolute2DPosition;
        frame.source.setPosition(new Absolute2DPosition(p.x * this.factor, p.y * this.factor));
        return frame;
    }
}

/**
 * A node class that cannot be created without arguments, under a name no earlier run used: the
 * node registry is process-wide, and Stryker runs the specs again in the same process.
 */
let classes = 0;
function needsArgsClass() {
    class NeedsArgsNode extends ProcessingNode<DataFrame> {
        constructor(public readonly required: { n: number }) {
            super();
            if (!required) throw new Error('required');
        }

        public process(frame: DataFrame): DataFrame {
            return frame;
        }
    }
    Object.defineProperty(NeedsArgsNode, 'name', { value: `NeedsArgsNode${++classes}` });
    return NeedsArgsNode;
}

async function sampleModel(): Promise<{ model: Model; cb: CallbackNode; scale: ScaleNode; out: DataFrame[] }> {
    const out: DataFrame[] = [];
    const cb = new CallbackNode((frame: DataFrame) => {
        frame.source.displayName = 'seen';
    });
    const scale = new ScaleNode({ name: 'scale', concurrency: 2 });
    scale.factor = 3;
    scale.labels = { unit: 'm' };
    scale.origin = new Absolute2DPosition(1, 2);
    const model = await ModelBuilder.create()
        .withName('sample')
        .from()
        .via(cb)
        .via(scale)
        .to(new CallbackSinkNode((f: DataFrame) => void out.push(f), { uid: 'end' }))
        .build();
    return { model, cb, scale, out };
}

describe('ModelSerializer (upstream 1.x, issue 21)', () => {
    it('writes the graph as class names, uids, names, options, data and edges, never code', async () => {
        const { model, cb, scale } = await sampleModel();
        const json = ModelSerializer.serialize(model);
        expect(json.uid).to.equal(model.uid);
        expect(json.name).to.equal('sample');
        expect(json.nodes.map((n) => n.type).sort()).to.deep.equal(['CallbackNode', 'CallbackSinkNode', 'PlaceholderNode', 'ScaleNode']);
        expect(json.edges.length).to.equal(model.edges.length);
        expect(json.edges.length).to.equal(3);
        const inlet = json.nodes.find((n) => n.uid === json.inlet)!;
        expect([inlet.type, inlet.name]).to.deep.equal(['PlaceholderNode', '__inlet__']);
        expect(json.nodes.find((n) => n.uid === cb.uid)!.functions).to.deep.equal(['pushCallback']);
        expect(json.nodes.find((n) => n.uid === 'end')!.functions).to.deep.equal(['callback']);
        const s = json.nodes.find((n) => n.uid === scale.uid)!;
        expect([s.name, s.options, s.functions]).to.deep.equal(['scale', { concurrency: 2 }, []]);
        expect(s.data.factor).to.deep.equal({ value: 3 });
        expect(s.data.labels).to.deep.equal({ value: { unit: 'm' } });
        expect((s.data.origin.object as any).__type).to.equal('Absolute2DPosition');
        expect(JSON.stringify(json)).to.not.contain('seen'); // the callback's source is not written
        await model.destroy();
    });

    it('reads it back: same uid, nodes, edges and data; the functions given back by node uid', async () => {
        const { model, cb, scale } = await sampleModel();
        const text = JSON.stringify(ModelSerializer.serialize(model));
        const out: DataFrame[] = [];
        const copy = ModelSerializer.deserialize(text, {
            callbacks: {
                [cb.uid]: (frame: DataFrame) => void (frame.source.displayName = 'again'),
                end: { callback: (f: DataFrame) => void out.push(f) },
            },
        });
        // at once, before its build finished
        expect(copy.isBuilt).to.equal(false);
        expect([copy.uid, copy.name, copy.nodes.length, copy.edges.length]).to.deep.equal([model.uid, 'sample', 4, 3]);
        const object = new DataObject('o');
        object.setPosition(new Absolute2DPosition(1, 1));
        expect(Object.getOwnPropertyNames(copy)).to.include.members(['push', 'pull']); // the waiting push and pull of this instance
        await copy.push(new DataFrame(object)).completed(); // waits for the build
        expect(copy.isBuilt).to.equal(true);
        expect(Object.getOwnPropertyNames(copy).filter((k) => k === 'push' || k === 'pull')).to.deep.equal([]);
        expect(out.length).to.equal(1);
        expect(out[0].source.displayName).to.equal('again');
        expect((out[0].source.position as Absolute2DPosition).toVector3().toArray()).to.deep.equal([3, 3, 0]);
        const s = copy.findNodeByUID(scale.uid) as ScaleNode;
        expect(s).to.be.instanceOf(ScaleNode);
        expect(s).to.not.equal(scale);
        expect([s.name, s.factor, s.labels, s.options.concurrency]).to.deep.equal(['scale', 3, { unit: 'm' }, 2]);
        expect(s.origin).to.be.instanceOf(Absolute2DPosition);
        expect([s.origin.x, s.origin.y]).to.deep.equal([1, 2]);
        expect(await ModelSerializer.whenBuilt(copy)).to.equal(copy);
        await Promise.all([model.destroy(), copy.destroy()]);
    });

    it('a function not given back fails the push with a MissingFunctionError naming the node and the remedy', async () => {
        const { model, cb } = await sampleModel();
        const copy = ModelSerializer.deserialize(ModelSerializer.serialize(model));
        const errors: unknown[] = [];
        copy.on('error', (e) => void errors.push(e));
        const e = await copy.push(new DataFrame(new DataObject('o'))).then(
            () => undefined,
            (err) => err,
        );
        expect(e).to.be.instanceOf(NodeError);
        expect(e.nodeUID).to.equal(cb.uid);
        expect(e.cause).to.be.instanceOf(MissingFunctionError);
        expect([e.cause.nodeUID, e.cause.property]).to.deep.equal([cb.uid, 'pushCallback']);
        expect(e.cause.message).to.equal(
            `Node "${cb.uid}" (CallbackNode ${cb.uid}) was deserialised without its function pushCallback: functions are not serialised; ` +
                `give it back with ModelSerializer.deserialize(json, { callbacks: { "${cb.uid}": { "pushCallback": fn } } })`,
        );
        expect(errors).to.deep.equal([e]);
        await Promise.all([model.destroy(), copy.destroy()]);
    });

    it('rejects documents of the wrong shape, with forbidden keys, unknown types or stray callbacks', async () => {
        const { model, scale } = await sampleModel();
        const json = ModelSerializer.serialize(model);
        const i = json.nodes.findIndex((n) => n.uid === scale.uid);
        const variant = (change: (doc: any) => void) => {
            const doc = JSON.parse(JSON.stringify(json));
            change(doc);
            return doc;
        };
        const fails = (doc: any, type: Function, message: string, options?: any) =>
            expect(() => ModelSerializer.deserialize(doc, options)).to.throw(type as any, message);
        fails('{', DeserializationError, 'Not JSON');
        fails([], DeserializationError, 'A model document is an object at $');
        fails(
            variant((d) => delete d.uid),
            DeserializationError,
            'A model needs its uid (a string) at $.uid',
        );
        fails(
            variant((d) => (d.nodes[i].type = 'Evil')),
            DeserializationError,
            `Unknown node type "Evil": register the class with ModelSerializer.registerNode(Evil) at $.nodes[${i}].type`,
        );
        fails(
            variant((d) => (d.nodes[i].data = JSON.parse('{"__proto__": {"value": 1}}'))),
            DeserializationError,
            `"__proto__" is not a data property of a node at $.nodes[${i}].data.__proto__`,
        );
        fails(
            variant((d) => (d.nodes[i].data.outlets = { value: [] })),
            DeserializationError,
            `"outlets" is not a data property of a node at $.nodes[${i}].data.outlets`,
        );
        fails(
            variant((d) => (d.nodes[i].data.labels = { value: JSON.parse('{"a": {"constructor": 1}}') })),
            DeserializationError,
            `Forbidden key "constructor" at $.nodes[${i}].data.labels.value.a.constructor`,
        );
        fails(
            variant((d) => (d.edges[0].to = 'nobody')),
            DeserializationError,
            'An edge connects the uids of two nodes of the document at $.edges[0]',
        );
        fails(json, InvalidValueError, 'callbacks["typo"]: the document has no node with that uid', {
            callbacks: { typo: () => undefined },
        });
        await model.destroy();
    });

    it('registerNode needs a class name (a minified class has none); the built-in nodes are registered under theirs', async () => {
        const nameless = (() => class extends CallbackNode<DataFrame> {})();
        expect(nameless.name).to.equal('');
        expect(() => ModelSerializer.registerNode(nameless)).to.throw(InvalidValueError, /has no name \(minified\?\): give one/);
        expect(() => ModelSerializer.registerNode(nameless, undefined, `NamedLater${++classes}`)).to.not.throw();
        const model = await ModelBuilder.create().from().via(new CallbackNode()).to(new CallbackSinkNode()).build();
        const types = ModelSerializer.serialize(model).nodes.map((n: any) => n.type);
        expect(types).to.include.members(['CallbackNode', 'CallbackSinkNode']);
        await model.destroy();
    });

    it('registerNode: factories for classes that need arguments, one class per name; models are not nested', async () => {
        const NeedsArgsNode = needsArgsClass();
        const name = NeedsArgsNode.name;
        const node = new NeedsArgsNode({ n: 1 });
        const model = await ModelBuilder.create().from().via(node).to().build();
        const json = ModelSerializer.serialize(model); // registers NeedsArgsNode with new NeedsArgsNode()
        expect(() => ModelSerializer.deserialize(json)).to.throw(
            DeserializationError,
            `Node type "${name}" cannot be created without arguments: register it with a factory, ModelSerializer.registerNode(${name}, () => new ${name}(...))`,
        );
        ModelSerializer.registerNode(NeedsArgsNode, () => new NeedsArgsNode({ n: 0 }));
        const copy = ModelSerializer.deserialize(json);
        const restored = copy.findNodeByUID(node.uid) as InstanceType<typeof NeedsArgsNode>;
        expect(restored).to.be.instanceOf(NeedsArgsNode);
        expect(restored.required).to.deep.equal({ n: 1 }); // the data of the serialised node
        await ModelSerializer.whenBuilt(copy);

        class Other extends Node {}
        Object.defineProperty(Other, 'name', { value: name });
        expect(() => ModelSerializer.registerNode(Other)).to.throw(
            SerializationError,
            `Two different node classes are registered as "${name}"`,
        );
        expect(() => ModelSerializer.registerNode(Object as any)).to.throw(InvalidValueError);

        const outer = await ModelBuilder.create().from().via(model).to().build();
        expect(() => ModelSerializer.serialize(outer)).to.throw(
            SerializationError,
            `Node "${model.name}" is a model: nested models are not serialised`,
        );
        await Promise.all([outer.destroy(), copy.destroy()]);
    });
});

import { expect } from 'chai';
import {
    CallbackNode,
    CallbackSinkNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    DataObjectService,
    DeserializationError,
    GraphValidationError,
    InvalidFrameError,
    InvalidValueError,
    MemoryDataService,
    MissingFunctionError,
    Model,
    ModelBuilder,
    ModelSerializer,
    NodeData,
    NodeDataService,
    ProcessingNode,
    ReferenceSpace,
    DataService,
    SerializationError,
    Service,
    TimeService,
    VirtualTimeService,
} from '../../src';
import { nextMacrotask } from '../../src/utils/macrotask';

/** An object nested `levels` deep ({ a: { a: ... 1 } }), or an array nested so ([[... 1]]). */
const nested = (levels: number, array = false): unknown => {
    let value: unknown = 1;
    for (let i = 0; i < levels; i++) value = array ? [value] : { a: value };
    return value;
};

/** A function, and its source text as the class's default of a property. */
const lookalikeFunction = () => 1;

/** A node with data properties of every kind the serializer tells apart. */
class KindsNode extends ProcessingNode<DataFrame> {
    public text = 'a';
    public flag = false;
    public nothing: null = null;
    public unset: undefined = undefined;
    public infinite = Infinity;
    public list: unknown[] = [1, 'b', { c: 2 }];
    public bare: Record<string, number> = Object.assign(Object.create(null), { n: 1 });
    public badList: unknown[] = [1, new Map()];
    public badObject: Record<string, unknown> = { ok: 1, bad: new Map() };
    public cache = new Map<string, number>();
    public deepest = nested(33);
    public tooDeep = nested(34);
    public deepestList = nested(33, true);
    public tooDeepList = nested(34, true);
    /** A function every instance has (the class's own): not listed, not needed back. */
    public double = (x: number) => 2 * x;
    /** A string the class gives, replaced by a function of that very text on one node. */
    public lookalike: unknown = String(lookalikeFunction);

    public process(frame: DataFrame): DataFrame {
        return frame;
    }
}

/** A node whose class gives it a default objectFilter option. */
class DefaultFilterNode extends ProcessingNode<DataFrame> {
    constructor(options: Record<string, unknown> = {}) {
        super({ objectFilter: () => true, ...options } as any);
    }

    public process(frame: DataFrame): DataFrame {
        return frame;
    }
}

/** A node that fails to build when its `fail` data says so (with an Error, or with a string). */
class FragileNode extends ProcessingNode<DataFrame> {
    public fail: 'error' | 'string' | 'nothing' | 'no' = 'no';
    public built = 0;
    public ready = 0;

    constructor() {
        super();
        this.on('build', () => {
            this.built++;
            if (this.fail === 'error') throw new Error('no device');
            if (this.fail === 'string') throw 'no device (a string)';
            if (this.fail === 'nothing') throw undefined;
        });
        this.on('ready', () => void this.ready++);
    }

    public process(frame: DataFrame): DataFrame {
        return frame;
    }
}

/** A node class that needs arguments, under a name of its own per call (the registry is process-wide). */
let classes = 0;
function needsArgsClass() {
    class NeedsArgs extends ProcessingNode<DataFrame> {
        constructor(public readonly required: number) {
            super();
            if (required === undefined) throw new Error('required');
        }

        public process(frame: DataFrame): DataFrame {
            return frame;
        }
    }
    Object.defineProperty(NeedsArgs, 'name', { value: `DocNeedsArgs${++classes}` });
    return NeedsArgs;
}

/** A hand-written document: an inlet placeholder, a callback node and a sink (two functions to give). */
function document(): any {
    return {
        uid: 'doc',
        name: 'written',
        inlet: 'in',
        nodes: [
            { type: 'PlaceholderNode', uid: 'in', name: '__inlet__', options: {}, data: {}, functions: [] },
            { type: 'CallbackNode', uid: 'cb', options: {}, data: {}, functions: ['pushCallback'] },
            { type: 'CallbackSinkNode', uid: 'end', options: {}, data: {}, functions: ['callback'] },
        ],
        edges: [
            { from: 'in', to: 'cb' },
            { from: 'cb', to: 'end' },
        ],
    };
}

const rejection = (p: Promise<unknown>) =>
    p.then(
        () => undefined,
        (e) => e,
    );

describe('ModelSerializer documents (upstream 1.x): what is written, what is read, what is refused', () => {
    const models: Model[] = [];
    afterEach(async () => {
        for (const m of models.splice(0)) await m.destroy().catch(() => undefined);
    });
    const keep = <M extends Model>(m: M): M => {
        models.push(m);
        return m;
    };

    it('writes plain data (to 33 levels), skips run-time state, non-finite numbers and the functions its class gives', async () => {
        const node = new KindsNode({ uid: 'kinds' });
        node.lookalike = lookalikeFunction;
        const model = keep(await ModelBuilder.create().from().via(node).to().build());
        const doc = ModelSerializer.serialize(model).nodes.find((n) => n.uid === 'kinds')!;
        expect(Object.keys(doc.data).sort()).to.deep.equal(['bare', 'deepest', 'deepestList', 'flag', 'list', 'nothing', 'text', 'unset']);
        expect(doc.data.text).to.deep.equal({ value: 'a' });
        expect(doc.data.flag).to.deep.equal({ value: false });
        expect(doc.data.nothing).to.deep.equal({ value: null });
        expect(doc.data.unset).to.deep.equal({ value: undefined });
        expect(doc.data.list).to.deep.equal({ value: [1, 'b', { c: 2 }] });
        expect({ ...(doc.data.bare.value as object) }).to.deep.equal({ n: 1 });
        expect(doc.data.deepest.value).to.deep.equal(nested(33));
        // the class's arrow function is not the user's; a function where the class has a string is
        expect(doc.functions).to.deep.equal(['lookalike']);
        expect(doc).to.not.have.property('name'); // no name was given
        expect(doc.options).to.deep.equal({}); // the uid is the document's own field
    });

    it('function options: the user\'s are listed and given back by "options.<name>", the class\'s default is not', async () => {
        const mine = (o: DataObject) => o.uid === 'a';
        const given = new DefaultFilterNode({ uid: 'given', objectFilter: mine, note: undefined, unit: new Map(), size: 3 });
        const standard = new DefaultFilterNode({ uid: 'standard' });
        const model = keep(await ModelBuilder.create().from().via(given).via(standard).to().build());
        const json = ModelSerializer.serialize(model);
        const doc = (uid: string) => json.nodes.find((n) => n.uid === uid)!;
        expect([doc('given').functions, doc('given').options]).to.deep.equal([['options.objectFilter'], { size: 3 }]);
        expect([doc('standard').functions, doc('standard').options]).to.deep.equal([[], {}]);

        const again = (o: DataObject) => o.uid === 'b';
        const copy = keep(ModelSerializer.deserialize(json, { callbacks: { given: { 'options.objectFilter': again } } }));
        const restored = copy.findNodeByUID('given')!;
        expect((restored.options as any).objectFilter).to.equal(again);
        expect((restored.options as any).size).to.equal(3);
        expect(String((copy.findNodeByUID('standard')!.options as any).objectFilter)).to.equal(String((standard.options as any).objectFilter));
        // without it, the option is a stand-in that names the node and the option
        const bare = keep(ModelSerializer.deserialize(json));
        expect(() => (bare.findNodeByUID('given')!.options as any).objectFilter(new DataObject('a'))).to.throw(
            MissingFunctionError,
            'without its function options.objectFilter',
        );
    });

    it('a class registered under another name is written under it; one that needs arguments is refused at its type', async () => {
        class Renamed extends ProcessingNode<DataFrame> {
            public process(frame: DataFrame): DataFrame {
                return frame;
            }
        }
        const alias = `RenamedAlias${++classes}`;
        ModelSerializer.registerNode(Renamed, undefined, alias);
        const NeedsArgs = needsArgsClass();
        const model = keep(await ModelBuilder.create().from().via(new Renamed()).via(new NeedsArgs(1)).to().build());
        const json = ModelSerializer.serialize(model);
        expect(json.nodes.map((n) => n.type)).to.include.members([alias, NeedsArgs.name]);
        const i = json.nodes.findIndex((n) => n.type === NeedsArgs.name);
        expect(() => ModelSerializer.deserialize(json)).to.throw(
            DeserializationError,
            new RegExp(`\\(\\.\\.\\.\\)\\) at \\$\\.nodes\\[${i}\\]\\.type$`),
        );
    });

    it('every function of a node that needs arguments is listed (no instance of its class to compare with)', async () => {
        const NeedsArgs = needsArgsClass();
        const node = new NeedsArgs(1);
        (node as any).handler = () => 2;
        (node as any).options.objectFilter = () => true;
        const model = keep(await ModelBuilder.create().from().via(node).to().build());
        const doc = ModelSerializer.serialize(model).nodes.find((n) => n.uid === node.uid)!;
        expect(doc.functions.sort()).to.deep.equal(['handler', 'options.objectFilter']);
        expect(doc.data.required).to.deep.equal({ value: 1 });
    });

    it('a round trip keeps the document: names, inlet, options and data, and the copy has the same own properties', async () => {
        const cb = new CallbackNode((f: DataFrame) => void f.uid, undefined, { name: 'step' } as any);
        const sink = new CallbackSinkNode((f) => void f.uid, { uid: 'end' });
        const model = keep(await ModelBuilder.create().from().via(cb).to(sink).build());
        const json = ModelSerializer.serialize(model);
        expect(json).to.not.have.property('name'); // the model has none
        const callbacks = { [cb.uid]: (cb as any).pushCallback, end: (sink as any).callback };
        const copy = keep(ModelSerializer.deserialize(JSON.parse(JSON.stringify(json)), { callbacks }));
        expect(ModelSerializer.serialize(copy)).to.deep.equal(json);
        expect(copy.hasName).to.equal(false);
        await ModelSerializer.whenBuilt(copy);
        const restored = copy.findNodeByUID(cb.uid)!;
        expect(Object.keys(restored).sort()).to.deep.equal(Object.keys(cb).sort());
        expect(copy.findNodeByUID('end')!.hasName).to.equal(false);
        expect(restored.model).to.equal(copy);
    });

    it('a model that starts from a source has no inlet; its copy has none either and pulls before it is built', async () => {
        const source = new CallbackSourceNode(() => new DataFrame(new DataObject('s')), { uid: 'src' });
        const model = keep(
            await ModelBuilder.create()
                .from(source)
                .to(new CallbackSinkNode((f) => void f.uid, { uid: 'end' }))
                .build(),
        );
        const json = ModelSerializer.serialize(model);
        expect(json).to.not.have.property('inlet');
        const out: DataFrame[] = [];
        const copy = keep(
            ModelSerializer.deserialize(json, {
                callbacks: { src: () => new DataFrame(new DataObject('pulled')), end: (f: DataFrame) => void out.push(f) },
            }),
        );
        expect(copy.isBuilt).to.equal(false);
        await copy.pull();
        await copy.whenIdle();
        expect(out.map((f) => f.source!.uid)).to.deep.equal(['pulled']);
        expect(ModelSerializer.serialize(copy)).to.not.have.property('inlet');
    });

    it('a push before the build rejects as a built model does for what is not a frame', async () => {
        const copy = keep(ModelSerializer.deserialize(document(), { callbacks: { cb: () => undefined, end: () => undefined } }));
        expect(copy.isBuilt).to.equal(false);
        const e = await rejection(copy.push(undefined as any));
        expect(e).to.be.instanceOf(InvalidFrameError);
        await ModelSerializer.whenBuilt(copy);
        expect((await rejection(copy.push(undefined as any))).constructor).to.equal(InvalidFrameError);
    });

    it('a push made before the build, of a model destroyed before the frame completes, rejects naming the model', async () => {
        const copy = keep(
            ModelSerializer.deserialize(document(), { callbacks: { cb: () => new Promise(() => undefined), end: () => undefined } }),
        );
        const frame = new DataFrame();
        const completed = rejection(copy.push(frame).completed());
        await ModelSerializer.whenBuilt(copy);
        await copy.destroy();
        expect((await completed).message).to.equal(`The model was destroyed before frame ${frame.uid} completed`);
    });

    it('the waiting push and pull are own methods that can be replaced, like those of any model', async () => {
        const copy = keep(ModelSerializer.deserialize(document(), { callbacks: { cb: () => undefined, end: () => undefined } }));
        const calls: string[] = [];
        const push = copy.push;
        const pull = copy.pull;
        copy.push = ((frame: DataFrame) => {
            calls.push('push');
            return push(frame);
        }) as any;
        copy.pull = ((options?: any) => {
            calls.push('pull');
            return pull(options);
        }) as any;
        await copy.push(new DataFrame()).completed();
        await copy.pull();
        expect(calls).to.deep.equal(['push', 'pull']);
    });

    describe('callbacks', () => {
        it('a uid that is a name of Object.prototype ("constructor", "toString") gets no callback from it', async () => {
            const doc = document();
            doc.nodes[1].uid = 'constructor';
            doc.edges[0].to = 'constructor';
            doc.edges[1].from = 'constructor';
            const copy = keep(ModelSerializer.deserialize(doc, { callbacks: { end: () => undefined } }));
            copy.on('error', () => undefined);
            const e = await rejection(copy.push(new DataFrame()));
            expect(e?.cause).to.be.instanceOf(MissingFunctionError);
            expect(e.cause.nodeUID).to.equal('constructor');
        });

        it('one function for a node with two is refused; so is a callback that is not a function, or a number for a node', async () => {
            const doc = document();
            doc.nodes[1].functions = ['pushCallback', 'pullCallback'];
            expect(() => ModelSerializer.deserialize(doc, { callbacks: { cb: () => undefined } })).to.throw(
                InvalidValueError,
                'Node "cb" had 2 functions (pushCallback, pullCallback): give callbacks["cb"] as an object by property',
            );
            expect(() => ModelSerializer.deserialize(doc, { callbacks: { cb: { pushCallback: 42 } as any } })).to.throw(
                InvalidValueError,
                'callbacks["cb"]["pushCallback"] must be a function, got 42',
            );
            expect(() => ModelSerializer.deserialize(doc, { callbacks: { cb: 42 as any } })).to.throw(
                InvalidValueError,
                'callbacks["cb"] must be a function or an object of functions by property, got 42',
            );
            expect(() => ModelSerializer.deserialize(doc, { callbacks: { cb: null as any } })).to.throw(InvalidValueError, 'got null');
            const pushes: string[] = [];
            const copy = keep(
                ModelSerializer.deserialize(doc, {
                    callbacks: { cb: { pushCallback: () => void pushes.push('mine') }, end: () => undefined },
                }),
            );
            await copy.push(new DataFrame()).completed();
            expect(pushes).to.deep.equal(['mine']);
            expect(() => (copy.findNodeByUID('cb') as any).pullCallback()).to.throw(MissingFunctionError, 'pullCallback');
        });

        it('a callback for a function the document does not list is refused (it would be dropped)', () => {
            const doc = document();
            expect(() => ModelSerializer.deserialize(doc, { callbacks: { in: () => undefined } })).to.throw(
                InvalidValueError,
                'callbacks["in"]: node "__inlet__" has no function to give back in the document',
            );
            expect(() =>
                ModelSerializer.deserialize(doc, { callbacks: { cb: { pushCallback: () => undefined, pullCalback: () => undefined } } }),
            ).to.throw(
                InvalidValueError,
                'callbacks["cb"]["pullCalback"]: node "cb" has no such function in the document (its functions: pushCallback)',
            );
            expect(() => ModelSerializer.deserialize(doc, { callbacks: { in: { callback: () => undefined } } })).to.throw(
                InvalidValueError,
                '(its functions: none)',
            );
            doc.nodes[1].functions = ['pushCallback', 'pullCallback'];
            expect(() => ModelSerializer.deserialize(doc, { callbacks: { cb: { pushCalback: () => undefined } } })).to.throw(
                InvalidValueError,
                '(its functions: pushCallback, pullCallback)',
            );
        });

        it('a node without options or data is read; null values in them are read as null', async () => {
            const doc = document();
            delete doc.nodes[2].options;
            delete doc.nodes[2].data;
            doc.nodes[1].options = { note: null };
            doc.nodes[1].data = { last: { value: null } };
            const copy = keep(ModelSerializer.deserialize(doc, { callbacks: { cb: () => undefined, end: () => undefined } }));
            const cb = copy.findNodeByUID('cb') as any;
            expect([cb.options.note, cb.last]).to.deep.equal([null, null]);
            expect(Object.keys(copy.findNodeByUID('end')!.options)).to.deep.equal(['uid']); // no name key for a node without one
        });

        it('a document without a functions list gives the node none to fill', async () => {
            const doc = document();
            delete doc.nodes[1].functions;
            const copy = keep(ModelSerializer.deserialize(doc, { callbacks: { end: () => undefined } }));
            const cb = copy.findNodeByUID('cb')!;
            expect(Object.keys(cb).sort()).to.deep.equal(Object.keys(new CallbackNode()).sort());
            await copy.push(new DataFrame()).completed(); // the class's own pass-through callback
        });
    });

    describe('documents that are refused', () => {
        const fails = (change: (doc: any) => void, type: Function, message: string) => {
            const doc = document();
            change(doc);
            expect(() => ModelSerializer.deserialize(doc, { callbacks: { cb: () => undefined, end: () => undefined } })).to.throw(
                type as any,
                message,
            );
        };

        it('the model: not JSON, not an object, a name, nodes or edges of the wrong type, an unknown inlet, a node uid twice', () => {
            expect(() => ModelSerializer.deserialize('{')).to.throw(DeserializationError, / at \$$/);
            for (const doc of [null, 42, 'null', '"text"']) {
                expect(() => ModelSerializer.deserialize(doc as any)).to.throw(DeserializationError, 'A model document is an object at $');
            }
            fails((d) => (d.name = 7), DeserializationError, 'A name is a string at $.name');
            fails((d) => (d.nodes = {}), DeserializationError, 'nodes must be an array at $.nodes');
            fails((d) => (d.edges = 'in->cb'), DeserializationError, 'edges must be an array at $.edges');
            fails((d) => (d.inlet = 'nobody'), DeserializationError, 'The inlet is the uid of a node of the document at $.inlet');
            fails((d) => (d.nodes[2].uid = 'cb'), DeserializationError, 'Two nodes have the uid "cb" at $.nodes[2].uid');
            fails((d) => (d.edges[1] = null), DeserializationError, 'An edge connects the uids of two nodes of the document at $.edges[1]');
        });

        it('a node: not an object, without type or uid, a name, options or data of the wrong type, bad functions', () => {
            for (const node of [null, 'cb', ['cb']]) {
                fails((d) => (d.nodes[1] = node), DeserializationError, 'A node must be an object at $.nodes[1]');
            }
            fails((d) => delete d.nodes[1].type, DeserializationError, 'A node needs its type (a string) at $.nodes[1].type');
            fails((d) => (d.nodes[1].uid = 5), DeserializationError, 'A node needs its uid (a string) at $.nodes[1].uid');
            fails((d) => (d.nodes[1].name = 5), DeserializationError, 'A name is a string at $.nodes[1].name');
            for (const options of [null, 'x', []]) {
                fails((d) => (d.nodes[1].options = options), DeserializationError, 'options must be an object at $.nodes[1].options');
            }
            fails((d) => (d.nodes[1].data = []), DeserializationError, 'data must be an object at $.nodes[1].data');
            fails(
                (d) => (d.nodes[1].functions = 'pushCallback'),
                DeserializationError,
                'functions must be an array of property names at $.nodes[1].functions',
            );
            fails((d) => (d.nodes[1].functions = [1]), DeserializationError, 'functions must be an array of property names');
            for (const key of ['outlets', 'constructor']) {
                fails(
                    (d) => (d.nodes[1].functions = [key]),
                    DeserializationError,
                    `"${key}" is not a function property of a node at $.nodes[1].functions`,
                );
            }
        });

        it('options and data: forbidden keys (also inside arrays), machinery, nesting deeper than 33 levels, items that are not { value } or { object }', () => {
            fails(
                (d) => (d.nodes[1].options = { note: 'x', constructor: 1 }),
                DeserializationError,
                'Forbidden key "constructor" at $.nodes[1].options.constructor',
            );
            fails(
                (d) => (d.nodes[1].data.list = { value: [1, JSON.parse('{"__proto__": 1}')] }),
                DeserializationError,
                'Forbidden key "__proto__" at $.nodes[1].data.list.value[1].__proto__',
            );
            for (const key of ['options', '_model', '_pushHandlers']) {
                fails(
                    (d) => (d.nodes[1].data[key] = { value: 1 }),
                    DeserializationError,
                    `"${key}" is not a data property of a node at $.nodes[1].data.${key}`,
                );
            }
            for (const item of [null, 5]) {
                fails(
                    (d) => (d.nodes[1].data.x = item),
                    DeserializationError,
                    'A data property is { value } or { object } at $.nodes[1].data.x',
                );
            }
            fails((d) => (d.nodes[1].data.x = { value: nested(34) }), DeserializationError, 'Nested too deeply');
            fails((d) => (d.nodes[1].data.x = { value: nested(34, true) }), DeserializationError, 'Nested too deeply');
            fails((d) => (d.nodes[1].options = { x: nested(33) }), DeserializationError, 'Nested too deeply at $.nodes[1].options.x');
            // the deepest that is read
            const doc = document();
            doc.nodes[1].data.x = { value: nested(33) };
            doc.nodes[1].data.y = { value: nested(33, true) };
            doc.nodes[1].options = { label: 'text', x: nested(32) };
            const copy = keep(ModelSerializer.deserialize(doc, { callbacks: { cb: () => undefined, end: () => undefined } }));
            const cb = copy.findNodeByUID('cb') as any;
            expect([cb.x, cb.y, cb.options.label, cb.options.x]).to.deep.equal([nested(33), nested(33, true), 'text', nested(32)]);
        });

        it('a graph that cannot run is a GraphValidationError, and the nodes made for it are unlinked again', () => {
            const NeedsArgs = needsArgsClass();
            const made: ProcessingNode<DataFrame>[] = [];
            ModelSerializer.registerNode(NeedsArgs, () => {
                const n = new NeedsArgs(0);
                made.push(n);
                return n;
            });
            const doc = document();
            doc.nodes.push({ type: NeedsArgs.name, uid: 'x', options: {}, data: {}, functions: [] });
            doc.edges.push({ from: 'cb', to: 'x' }, { from: 'x', to: 'cb' });
            expect(() => ModelSerializer.deserialize(doc, { callbacks: { cb: () => undefined, end: () => undefined } })).to.throw(
                GraphValidationError,
                'Endless loop',
            );
            expect(made.map((n) => n.outlets.length)).to.deep.equal([0]);
        });
    });

    describe('registerNode and serialize refuse what they cannot use', () => {
        it('registerNode: not a class, a name that is not a string; serialize: not a model', () => {
            expect(() => ModelSerializer.registerNode(null as any)).to.throw(InvalidValueError, 'needs a Node class, got null');
            expect(() => ModelSerializer.registerNode(42 as any)).to.throw(InvalidValueError, 'needs a Node class, got 42');
            expect(() => ModelSerializer.registerNode(KindsNode, undefined, 42 as any)).to.throw(
                InvalidValueError,
                'the class has no name',
            );
            expect(() => ModelSerializer.serialize({ nodes: [] } as any)).to.throw(
                SerializationError,
                'ModelSerializer.serialize needs a Model, got [object Object]',
            );
        });
    });

    describe('the build of a deserialised model', () => {
        /** A service that counts its builds. */
        class CountingService extends Service {
            public builds = 0;
            constructor() {
                super();
                this.on('build', () => void this.builds++);
            }
        }
        class CountingTime extends TimeService {
            public builds = 0;
            constructor() {
                super();
                this.on('build', () => void this.builds++);
            }
        }

        it("services: the given ones once each (the caller's list untouched), a default for each kind not given", async () => {
            const objects = new DataObjectService(new MemoryDataService(DataObject));
            const counting = new CountingService();
            const time = new CountingTime();
            const services = [objects, counting, time];
            const copy = keep(
                ModelSerializer.deserialize(document(), { services, callbacks: { cb: () => undefined, end: () => undefined } }),
            );
            expect(services).to.deep.equal([objects, counting, time]);
            await ModelSerializer.whenBuilt(copy);
            expect([counting.builds, time.builds]).to.deep.equal([1, 1]);
            expect(copy.findAllDataServices(DataObject)).to.deep.equal([objects]);
            expect(copy.findAllServices(TimeService)).to.deep.equal([time]);
            expect(copy.timeService).to.equal(time);
            const kinds = (m: Model) => m.findAllServices().map((s: any) => [s.constructor.name, s.dataType?.name]);
            expect(kinds(copy)).to.deep.equal([
                ['DataObjectService', 'DataObject'],
                ['CountingService', undefined],
                ['CountingTime', undefined],
                ['DataService', 'ReferenceSpace'],
                ['NodeDataService', 'NodeData'],
            ]);
            expect((await copy.findDataService(ReferenceSpace)!.findByUID(copy.referenceSpace.uid))!.uid).to.equal(copy.referenceSpace.uid);
            // the defaults of kinds that were given are not added
            const nodeData = new NodeDataService();
            const spaces = new DataService<string, ReferenceSpace>(new MemoryDataService(ReferenceSpace));
            const second = keep(
                ModelSerializer.deserialize(document(), {
                    services: [nodeData, spaces],
                    callbacks: { cb: () => undefined, end: () => undefined },
                }),
            );
            expect(second.findAllServices().filter((x: any) => x.dataType === ReferenceSpace)).to.deep.equal([spaces]);
            expect(second.findAllDataServices(NodeData)).to.deep.equal([nodeData]);
            expect(kinds(second)).to.deep.equal([
                ['NodeDataService', 'NodeData'],
                ['DataService', 'ReferenceSpace'],
                ['DataObjectService', 'DataObject'],
                ['TimeService', undefined],
            ]);
        });

        it('nodes build once and are ready once, then the model is ready', async () => {
            const doc = document();
            ModelSerializer.registerNode(FragileNode);
            doc.nodes.push({ type: 'FragileNode', uid: 'f', options: {}, data: {}, functions: [] });
            doc.edges.push({ from: 'cb', to: 'f' });
            const copy = keep(ModelSerializer.deserialize(doc, { callbacks: { cb: () => undefined, end: () => undefined } }));
            const ready = new Promise<void>((resolve) => copy.once('ready', resolve));
            await ModelSerializer.whenBuilt(copy);
            await ready;
            const f = copy.findNodeByUID('f') as FragileNode;
            expect([f.built, f.ready]).to.deep.equal([1, 1]);
        });

        it('a node that fails to build: the model is destroyed, told through its logger, and whenBuilt rejects', async () => {
            ModelSerializer.registerNode(FragileNode);
            for (const fail of ['error', 'string', 'nothing'] as const) {
                const doc = document();
                doc.nodes.push({
                    type: 'FragileNode',
                    uid: 'f',
                    name: 'fragile',
                    options: {},
                    data: { fail: { value: fail } },
                    functions: [],
                });
                doc.edges.push({ from: 'cb', to: 'f' });
                const copy = keep(ModelSerializer.deserialize(doc, { callbacks: { cb: () => undefined, end: () => undefined } }));
                const logs: unknown[][] = [];
                copy.logger = (level: string, message: string) => void logs.push([level, message]);
                const e = await rejection(ModelSerializer.whenBuilt(copy));
                await Promise.resolve();
                expect(copy.isDestroyed).to.equal(true);
                if (fail === 'error') {
                    expect(e).to.be.instanceOf(GraphValidationError);
                    expect(e.message).to.equal('Node "fragile" failed to build: no device');
                    expect(logs).to.deep.equal([
                        ['error', 'The deserialised model "written" failed to build: Node "fragile" failed to build: no device'],
                    ]);
                } else if (fail === 'string') {
                    expect(e).to.equal('no device (a string)');
                    expect(logs).to.deep.equal([['error', 'The deserialised model "written" failed to build: no device (a string)']]);
                } else {
                    expect(e).to.equal(undefined);
                    expect(logs).to.deep.equal([['error', 'The deserialised model "written" failed to build: undefined']]);
                }
                expect(Object.getOwnPropertyNames(copy)).to.not.include('push');
            }
        });

        it('a VirtualTimeService tracks the model: whenIdle waits for its pushes', async () => {
            const time = new VirtualTimeService();
            const out: DataFrame[] = [];
            const slow = async () => {
                for (let i = 0; i < 5; i++) await new Promise((resolve) => setImmediate(resolve));
            };
            const copy = keep(
                ModelSerializer.deserialize(document(), {
                    services: [time],
                    callbacks: { cb: slow, end: (f: DataFrame) => void out.push(f) },
                }),
            );
            await ModelSerializer.whenBuilt(copy);
            copy.push(new DataFrame());
            await time.whenIdle();
            expect(out).to.have.length(1);
        });

        it('a destroyed model is no longer tracked: a push it left unfinished does not hold whenIdle', async () => {
            const time = new VirtualTimeService();
            let release!: () => void;
            const hang = () => new Promise<void>((resolve) => (release = resolve));
            const copy = keep(ModelSerializer.deserialize(document(), { services: [time], callbacks: { cb: hang, end: () => undefined } }));
            await ModelSerializer.whenBuilt(copy);
            const pushed = copy.push(new DataFrame()).catch(() => undefined);
            await nextMacrotask();
            await copy.destroy();
            expect(copy.pendingCount()).to.be.above(0); // destroy does not wait for the push: its work is still counted
            // untracked, whenIdle resolves after one macrotask; still tracked, it would wait for the push
            const turns = async () => {
                for (let i = 0; i < 3; i++) await nextMacrotask();
                return 'waiting';
            };
            try {
                expect(await Promise.race([time.whenIdle().then(() => 'idle'), turns()])).to.equal('idle');
            } finally {
                release(); // the push ends (rejected by the destroyed sink), so nothing is left waiting
                await pushed;
            }
        });
    });
});

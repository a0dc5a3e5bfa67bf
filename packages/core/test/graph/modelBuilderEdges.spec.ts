import { expect } from 'chai';
import {
    Accelerometer,
    CallbackNode,
    CallbackSinkNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    DataObjectService,
    DataService,
    GraphBuilder,
    GraphValidationError,
    InvalidFrameError,
    InvalidValueError,
    KeyValueDataService,
    LengthUnit,
    MemoryDataService,
    Model,
    ModelBuilder,
    NodeDataService,
    ReferenceSpace,
    ReferenceSpaceConversionNode,
    SerializableObject,
    ServiceNotFoundError,
    TimeService,
    VirtualTimeService,
    defaultLogger,
} from '../../src';
import { nextMacrotask } from '../../src/utils/macrotask';

/** Registered under the name 'EdgeSpecPlainName', which is the class name of the next class. */
@SerializableObject({ name: 'EdgeSpecPlainName' })
class RegisteredUnderAnotherName {}
/** Not registered; its class name is the name the class above is registered under. */
class EdgeSpecPlainName {}

async function rejection(p: Promise<unknown>): Promise<Error> {
    return p.then(
        () => expect.fail('resolved'),
        (e) => e,
    );
}

const named = (name: string, options: Record<string, unknown> = {}) => new CallbackNode(undefined, undefined, { name, ...options });

describe('ModelBuilder: graph checks with their messages', () => {
    it('a node of another built model is refused', async () => {
        const a = named('a');
        const first = await ModelBuilder.create().from().via(a).to().build();
        const e = await rejection(ModelBuilder.create().from().via(a).to().build());
        expect(e).to.be.instanceOf(GraphValidationError);
        expect(e.message).to.equal('Node "a" already belongs to another model');
        await first.destroy();
    });

    it('two different nodes of one name are refused; one node used twice is fine', async () => {
        const e = await rejection(ModelBuilder.create().from().via(named('x')).to().from().via(named('x')).to().build());
        expect(e).to.be.instanceOf(GraphValidationError);
        expect(e.message).to.equal('Two different nodes are named "x"');
        const x = named('x');
        const model = await ModelBuilder.create().from().via(x).to().from('x').to().build();
        expect(model.findAllNodes(CallbackNode)).to.deep.equal([x]);
        await model.destroy();
    });

    it('a node connected to itself is refused; an edge drawn twice is one edge', async () => {
        const a = named('a');
        const e = await rejection(ModelBuilder.create().from(a).to(a).build());
        expect(e).to.be.instanceOf(GraphValidationError);
        expect(e.message).to.equal('Node "a" is connected to itself');
        const b = named('b');
        const c = named('c');
        const model = await ModelBuilder.create().from().via(b).via(c).to().from(b).to(c).build();
        expect(b.outlets.length).to.equal(1);
        expect(c.inlets.length).to.equal(1);
        await model.destroy();
    });

    it('a name that leads nowhere is refused, listing the named nodes; the failed graph is unwired', async () => {
        const a = named('a');
        const b = named('b');
        const e = await rejection(ModelBuilder.create().from().via(a).via(b).to('nowhere').build());
        expect(e).to.be.instanceOf(GraphValidationError);
        expect(e.message).to.equal(
            '"nowhere" is used as a node name but nothing follows it and no node has that name (named nodes: "a", "b")',
        );
        expect(a.outlets.length).to.equal(0);
        expect(b.inlets.length).to.equal(0);
        // the nodes can go into another model
        const model = await ModelBuilder.create().from().via(a).via(b).to().build();
        expect(a.outlets.length).to.equal(1);
        await model.destroy();
        const e2 = await rejection(ModelBuilder.create().from().via(new CallbackNode()).to('nowhere').build());
        expect(e2.message).to.equal('"nowhere" is used as a node name but nothing follows it and no node has that name');
    });

    it('a cycle needs a node that breaks it', async () => {
        const a = named('a');
        const b = named('b');
        const e = await rejection(ModelBuilder.create().from().via(a).via(b).to().from(b).to(a).build());
        expect(e).to.be.instanceOf(GraphValidationError);
        // Tarjan's pop order: b, then a
        expect(e.message).to.equal(
            'Endless loop: the cycle "b" -> "a" has no node that can drop, delay or hold frames ' +
                '(add a debounce, filter, throttle, buffer or a merge with minCount)',
        );
        const c = named('c', { breaksCycles: true });
        const d = named('d');
        const model = await ModelBuilder.create().from().via(c).via(d).to().from(d).to(c).build();
        expect(c.inlets.length).to.equal(2);
        await model.destroy();
    });

    it('a longer cycle is found behind a branch, and only its members are named', async () => {
        // in -> p -> q -> r -> q (q, r loop), p -> out
        const p = named('p');
        const q = named('q');
        const r = named('r');
        const e = await rejection(ModelBuilder.create().from().via(p).to().from(p).via(q).via(r).to(q).build());
        expect(e.message).to.match(/^Endless loop: the cycle "r" -> "q" has no node/);
    });
});

describe('ModelBuilder: services, options and events', () => {
    it('adds the default services only where none was given', async () => {
        const time = new VirtualTimeService();
        const spaces = new DataService<string, ReferenceSpace>(new MemoryDataService(ReferenceSpace));
        const nodeData = new NodeDataService();
        const model = await ModelBuilder.create()
            .addService(time, spaces, nodeData, undefined as any)
            .build();
        expect(model.findAllServices(TimeService)).to.deep.equal([time]);
        expect(model.findAllServices(DataService).filter((d) => d.dataType === ReferenceSpace)).to.deep.equal([spaces]);
        expect(model.findAllServices(NodeDataService)).to.deep.equal([nodeData]);
        expect(model.findAllServices(DataObjectService).length).to.equal(1);
        expect(model.services.length).to.equal(4);
        expect(model.services.every((s) => s !== undefined)).to.equal(true);
        await model.destroy();
    });

    it('one builder built twice gives two models with their own default services', async () => {
        const builder = ModelBuilder.create();
        const one = await builder.build();
        const two = await builder.build();
        expect(one.findDataService(DataObject)).to.not.equal(two.findDataService(DataObject));
        expect(one.timeService).to.not.equal(two.timeService);
        expect(two.services.length).to.equal(4);
        await one.destroy();
        await two.destroy();
    });

    it('names the model, keeps the default logger unless given one, and takes a given global space', async () => {
        const space = new ReferenceSpace(undefined, 'site');
        const model = await ModelBuilder.create().withName('my model').withReferenceSpace(space).build();
        expect(model.name).to.equal('my model');
        expect(model.logger).to.equal(defaultLogger);
        expect(model.referenceSpace).to.equal(space);
        expect((await model.findDataService(ReferenceSpace)!.findByUID('site'))!.uid).to.equal('site');
        await model.destroy();
    });

    it("builds the time service first, once, then the others; a virtual clock waits for the model's work until it is destroyed", async () => {
        const order: string[] = [];
        const time = new VirtualTimeService();
        time.on('build', () => {
            order.push('time');
        });
        const kv = new KeyValueDataService('settings');
        kv.on('build', () => {
            order.push(`kv at ${time.now()}`);
        });
        const model = await ModelBuilder.create().addService(kv, time).build();
        expect(order).to.deep.equal(['time', 'kv at 0']);

        const release = model.hold();
        let idle = false;
        time.whenIdle().then(() => (idle = true));
        for (let i = 0; i < 3; i++) await nextMacrotask();
        expect(idle).to.equal(false);
        release();
        for (let i = 0; i < 3; i++) await nextMacrotask();
        expect(idle).to.equal(true);

        model.hold(); // never released: once destroyed, the model is no longer waited for
        await model.destroy();
        await time.whenIdle();
    });

    it("a node's failed build: an Error is wrapped with the node's name, anything else is the rejection itself", async () => {
        const failing = (reason: unknown) => {
            const n = named('bad');
            n.on('build', () => {
                throw reason;
            });
            return n;
        };
        const cause = new Error('no device');
        const e = await rejection(ModelBuilder.create().from().via(failing(cause)).to().build());
        expect(e).to.be.instanceOf(GraphValidationError);
        expect(e.message).to.equal('Node "bad" failed to build: no device');
        expect((e as GraphValidationError).cause).to.equal(cause);
        const text = await rejection(ModelBuilder.create().from().via(failing('just text')).to().build());
        expect(text).to.equal('just text');
    });

    it('emits ready on every node and then on the model', async () => {
        const seen: string[] = [];
        const n = named('n');
        n.on('ready', () => seen.push('node'));
        n.on('build', () => {
            n.model!.on('ready', () => seen.push('model'));
        });
        const model = await ModelBuilder.create().from().via(n).to().build();
        expect(seen).to.deep.equal(['node', 'model']);
        expect(model.isBuilt).to.equal(true);
        expect(new Model().isBuilt).to.equal(false);
        await model.destroy();
    });

    it('an empty model passes pushes on; a model with only unconnected nodes pushes into them', async () => {
        const empty = await ModelBuilder.create().build();
        expect(empty.nodes.map((n) => n.name).sort()).to.deep.equal(['__inlet__', '__outlet__']);
        await empty.push(new DataFrame(new DataObject('a')));
        await empty.whenIdle();
        expect((await empty.findDataService(DataObject)!.findByUID('a'))!.uid).to.equal('a');
        await empty.destroy();

        const got: string[] = [];
        const alone = new CallbackSinkNode((f: DataFrame) => {
            got.push(f.source!.uid);
        });
        const model = await ModelBuilder.create().addNode(alone).build();
        await model.push(new DataFrame(new DataObject('b')));
        await model.whenIdle();
        expect(got).to.deep.equal(['b']);
        await model.destroy();
    });

    it('addShape takes a node too', async () => {
        const got: string[] = [];
        const sink = new CallbackSinkNode(
            (f: DataFrame) => {
                got.push(f.source!.uid);
            },
            { name: 'sink' },
        );
        const model = await ModelBuilder.create().addShape(sink).addShape(GraphBuilder.create().from().to('sink')).build();
        await model.push(new DataFrame(new DataObject('c')));
        await model.whenIdle();
        expect(got).to.deep.equal(['c']);
        await model.destroy();
    });

    it('only prebuild and postbuild can be listened to', () => {
        expect(() => ModelBuilder.create().on('ready' as any, () => undefined)).to.throw(
            InvalidValueError,
            "ModelBuilder has the events 'prebuild' and 'postbuild', not 'ready'",
        );
    });
});

describe('Model: lookups, pulls, events and destroy', () => {
    it('finds nodes by uid and name; nodes and services are copies', async () => {
        const a = named('a');
        const model = await ModelBuilder.create().from().via(a).to().build();
        expect(model.findNodeByUID(a.uid)).to.equal(a);
        expect(model.findNodeByUID('nope')).to.equal(undefined);
        expect(model.findNodeByName('a')).to.equal(a);
        const nodes = model.nodes;
        nodes.length = 0;
        expect(model.nodes.length).to.equal(3);
        const services = model.services;
        services.length = 0;
        expect(model.services.length).to.equal(4);
        expect(new Model().nodes).to.deep.equal([]);
        await model.destroy();
    });

    it('findService by name or uid; findDataService by uid, registered type name, class name, instance, and the data service class', async () => {
        class Unregistered {}
        const kv = new KeyValueDataService('settings');
        const own = new DataService(new MemoryDataService(Unregistered));
        const model = await ModelBuilder.create().addService(kv, own).build();
        const objects = model.findDataService(DataObject)!;
        expect(model.findService('KeyValueDataService')).to.equal(kv);
        expect(model.findService(objects.uid)).to.equal(objects);
        expect(model.findService('nothing')).to.equal(undefined);
        expect(model.findDataService('settings')).to.equal(kv);
        expect(model.findDataService('DataObject')).to.equal(objects);
        expect(model.findDataService('Unregistered')).to.equal(own);
        expect(model.findDataService(new Unregistered())).to.equal(own);
        // a registered subclass without a service of its own: its superclass's
        expect(model.findDataService('Accelerometer')).to.equal(objects);
        expect(model.findDataService(Accelerometer)).to.equal(objects);
        expect(model.findDataService('NoSuchType')).to.equal(undefined);
        expect(model.findDataService(null as any)).to.equal(undefined);
        expect(model.findDataService(DataService)).to.equal(model.findAllServices(DataService)[0]);
        expect(model.findDataService(DataObjectService)).to.equal(objects);
        expect(model.findDataSerice(DataObject)).to.equal(objects);
        await model.destroy();
    });

    it('findDataService by name: a registered type name comes before a later service whose class has that name', async () => {
        const registered = new DataService(new MemoryDataService(RegisteredUnderAnotherName));
        const namesake = new DataService(new MemoryDataService(EdgeSpecPlainName));
        const model = await ModelBuilder.create().addService(registered, namesake).build();
        expect(model.findDataService('EdgeSpecPlainName')).to.equal(registered);
        expect(model.findDataService('RegisteredUnderAnotherName')).to.equal(registered); // its class name
        await model.destroy();
    });

    it('getDataService names the type it has no service for', async () => {
        class Lonely {}
        const model = await ModelBuilder.create().build();
        expect(() => model.getDataService(Lonely)).to.throw(
            ServiceNotFoundError,
            'No data service stores Lonely (add one with ModelBuilder.addService)',
        );
        expect(() => model.getDataService(new Lonely())).to.throw(ServiceNotFoundError, 'No data service stores Lonely (');
        expect(() => model.getDataService('Lonely')).to.throw(ServiceNotFoundError, 'No data service stores Lonely (');
        expect(() => model.getDataService(Object.create(null))).to.throw(ServiceNotFoundError, 'No data service stores undefined (');
        await model.destroy();
    });

    it('findAllDataServices: the same type and priority keep the order they were added in', async () => {
        const s = [1, 2, 3].map(() => new DataObjectService());
        const model = await ModelBuilder.create()
            .addService(...s)
            .build();
        expect(model.findAllDataServices(DataObject)).to.deep.equal(s);
        await model.destroy();
    });

    it('pull({ sourceNode }) pulls that node only, by uid or name; an unknown one is refused', async () => {
        const pulled: string[] = [];
        const source = (name: string) =>
            new CallbackSourceNode(
                () => {
                    pulled.push(name);
                    return undefined;
                },
                { name },
            );
        const s1 = source('s1');
        const model = await ModelBuilder.create().from(s1).to().from(source('s2')).to().build();
        await model.pull({ sourceNode: 's2' });
        await model.pull({ sourceNode: s1.uid });
        expect(pulled).to.deep.equal(['s2', 's1']);
        const e = await rejection(model.pull({ sourceNode: 'nope' }));
        expect(e).to.be.instanceOf(InvalidValueError);
        expect(e.message).to.equal('No node "nope" to pull');
        await model.pull();
        expect(pulled.slice(2).sort()).to.deep.equal(['s1', 's2']);
        await model.destroy();
    });

    it('a pull reaches a source once, also through a buffer', async () => {
        let pulls = 0;
        const model = await ModelBuilder.create()
            .from(
                new CallbackSourceNode(() => {
                    pulls++;
                    return new DataFrame(new DataObject(`f${pulls}`));
                }),
            )
            .buffer()
            .to()
            .build();
        await model.pull();
        await model.whenIdle();
        expect(pulls).to.equal(1);
        await model.destroy();
    });

    it('an error nobody listens to is logged at the top level; with a listener it is not', async () => {
        const logged: unknown[][] = [];
        const model = await ModelBuilder.create()
            .withLogger((level, message, data) => void logged.push([level, message, data]))
            .from()
            .via(
                new CallbackNode(
                    () => {
                        throw new Error('boom');
                    },
                    undefined,
                    { uid: 'bad' },
                ),
            )
            .to()
            .build();
        const frame = new DataFrame(new DataObject('a'));
        await model.push(frame).catch(() => undefined);
        await model.whenIdle();
        const errors = logged.filter((l) => l[0] === 'error');
        expect(errors.length).to.equal(1);
        expect(errors[0][1]).to.equal(`Node "bad" failed on frame ${frame.uid}: boom`);
        expect(errors[0][2]).to.be.instanceOf(Error);
        const seen: unknown[] = [];
        model.on('error', (e: unknown) => seen.push(e));
        await model.push(new DataFrame(new DataObject('b'))).catch(() => undefined);
        await model.whenIdle();
        expect(seen.length).to.equal(1);
        expect(logged.filter((l) => l[0] === 'error').length).to.equal(1);
        await model.destroy();
    });

    it('destroy runs once: a second destroy does not destroy the services again', async () => {
        let destroyed = 0;
        const kv = new KeyValueDataService('kv');
        kv.on('destroy', () => {
            destroyed++;
        });
        const model = await ModelBuilder.create().addService(kv).build();
        await model.destroy();
        await model.destroy();
        expect(destroyed).to.equal(1);
    });

    it('storeObject stores in the object type service, and does nothing for a type without one', async () => {
        const model = await ModelBuilder.create().build();
        await model.storeObject(new DataObject('o'));
        expect((await model.findDataService(DataObject)!.findByUID('o'))!.uid).to.equal('o');
        await model.storeObject(Object.create(null));
        await model.destroy();
    });

    it('hold() counts once however often it is released; the idle hook runs when the count falls to zero', () => {
        const model = new Model();
        let idle = 0;
        model._onIdle = () => idle++;
        const r1 = model.hold();
        const r2 = model.hold();
        expect(model.pendingCount()).to.equal(2);
        r1();
        r1();
        expect(model.pendingCount()).to.equal(1);
        expect(idle).to.equal(0);
        r2();
        expect(model.pendingCount()).to.equal(0);
        expect(idle).to.equal(1);
        model._workStarted();
        model._workStarted();
        model._workEnded();
        expect(idle).to.equal(1);
        model._workEnded();
        expect(idle).to.equal(2);
    });
});

describe('defaultLogger', () => {
    it('writes errors and warnings to the console with a prefix, nothing else', () => {
        const calls: unknown[][] = [];
        const { error, warn, log, info, debug } = console;
        console.error = (...a: unknown[]) => void calls.push(['error', ...a]);
        console.warn = (...a: unknown[]) => void calls.push(['warn', ...a]);
        console.log = console.info = console.debug = (...a: unknown[]) => void calls.push(['other', ...a]);
        try {
            const data = { k: 1 };
            defaultLogger('error', 'bad', data);
            defaultLogger('warn', 'careful');
            defaultLogger('error', 'no data');
            defaultLogger('info', 'fyi');
            defaultLogger('debug', 'details');
            expect(calls).to.deep.equal([
                ['error', '[openhps] bad', data],
                ['warn', '[openhps] careful', ''],
                ['error', '[openhps] no data', ''],
            ]);
        } finally {
            Object.assign(console, { error, warn, log, info, debug });
        }
    });
});

describe('GraphShapeBuilder shortcuts', () => {
    it('each shortcut puts its node into the flow, in order', async () => {
        const space = new ReferenceSpace(undefined, 'room');
        const a = named('a');
        const b = named('b');
        const builder = ModelBuilder.create();
        builder
            .from()
            .via() // nothing: the flow goes on from the inlet
            .merge()
            .debounce(10)
            .clone()
            .filter(() => true)
            .filterObjects(() => true)
            .chunk(2)
            .flatten()
            .throttle(10)
            .timedPull(10)
            .sample(10)
            .timeSync()
            .convertFromSpace(space)
            .convertToSpace(space)
            .convertUnit(LengthUnit.CENTIMETER)
            .balance(a)
            .broadcast(b)
            .to();
        const model = await builder.build();
        // walk the single path from the inlet
        const names: string[] = [];
        let node = model.findNodeByName('__inlet__')!;
        while (node.outlets.length > 0) {
            node = node.outlets[0].outputNode;
            names.push(node.constructor.name);
        }
        expect(names).to.deep.equal([
            'MergeNode',
            'DebounceNode',
            'CloneNode',
            'FrameFilterNode',
            'ObjectFilterNode',
            'FrameChunkNode',
            'FrameFlattenNode',
            'ThrottleNode',
            'TimedPullNode',
            'SampleNode',
            'TimeSyncNode',
            'ReferenceSpaceConversionNode',
            'ReferenceSpaceConversionNode',
            'UnitConversionNode',
            'BalanceNode',
            'CallbackNode',
            'BroadcastNode',
            'CallbackNode',
            'OutletNode',
        ]);
        const conversions = model.findAllNodes(ReferenceSpaceConversionNode);
        expect(conversions.map((n) => n.options.direction)).to.deep.equal(['from', 'to']);
        await model.destroy();
    });
});

describe('Model and ModelBuilder: entries, nesting, pull options and cycle search', () => {
    it('without from(), a push enters only the nodes nothing feeds; with every node fed it is refused', async () => {
        const got: string[] = [];
        const a = named('a');
        const sink = new CallbackSinkNode((f: DataFrame) => {
            got.push(f.source!.uid);
        });
        const model = await ModelBuilder.create().from(a).to(sink).build();
        expect(model.findNodeByName('__inlet__')).to.equal(undefined);
        await model.push(new DataFrame(new DataObject('x')));
        await model.whenIdle();
        expect(got).to.deep.equal(['x']);
        await model.destroy();

        const c = named('c', { breaksCycles: true });
        const d = named('d');
        const loop = await ModelBuilder.create().from(c).to(d).from(d).to(c).build();
        const frame = new DataFrame(new DataObject('y'));
        const e = await rejection(loop.push(frame));
        // the model, as a node, wraps what its push threw
        expect(e.message).to.equal(
            `Node "${loop.name}" failed on frame ${frame.uid}: This model has no inlet: start a shape with from() to push into the model`,
        );
        expect((e as any).cause).to.be.instanceOf(InvalidFrameError);
        await loop.destroy();
    });

    it('a model drawn from names only gets no inlet of its own', async () => {
        const model = await ModelBuilder.create().from('x').to().build();
        expect(model.findNodeByName('__inlet__')).to.equal(undefined);
        expect(model.nodes.length).to.equal(2);
        await model.destroy();
    });

    it("an unnamed node and a node named after that node's uid can be in one model", async () => {
        const u = new CallbackNode();
        const v = named(u.uid);
        const model = await ModelBuilder.create().from().via(u).to().from().via(v).to().build();
        expect(model.findNodeByName(u.uid)).to.equal(u); // the uid is the unnamed node's name
        await model.destroy();
    });

    it('a cycle behind a branch that leaves it first is still found', async () => {
        // q's first outlet leads out of the loop (s -> out), its second into it (r -> q)
        const p = named('p');
        const q = named('q');
        const r = named('r');
        const s = named('s');
        const e = await rejection(ModelBuilder.create().from().via(p).via(q).via(s).to().from(q).via(r).to(q).build());
        expect(e).to.be.instanceOf(GraphValidationError);
        expect(e.message).to.match(/^Endless loop: the cycle "r" -> "q" has no node/);
    });

    it('pull({ sourceNode }) passes the other options on (count)', async () => {
        let pulls = 0;
        const source = new CallbackSourceNode(
            () => {
                pulls++;
                return new DataFrame(new DataObject(`p${pulls}`));
            },
            { name: 's' },
        );
        const model = await ModelBuilder.create().from(source).to().build();
        await model.pull({ sourceNode: 's', count: 3 });
        expect(pulls).to.equal(3);
        await model.destroy();
    });

    it('an empty buffer passes a pull upstream, and the source is still pulled once', async () => {
        let pulls = 0;
        const model = await ModelBuilder.create()
            .from(
                new CallbackSourceNode(() => {
                    pulls++;
                    return undefined;
                }),
            )
            .buffer()
            .to()
            .build();
        await model.pull();
        await model.whenIdle();
        expect(pulls).to.equal(1);
        await model.destroy();
    });

    it('completed events are not logged; errors of a nested model reach the outer one, which logs them', async () => {
        const logged: unknown[][] = [];
        const log = (level: string, message: string) => void logged.push([level, message]);
        const plain = await ModelBuilder.create().withLogger(log).build();
        await plain.push(new DataFrame(new DataObject('ok')));
        await plain.whenIdle();
        expect(logged).to.deep.equal([]);
        await plain.destroy();

        const innerLogged: unknown[][] = [];
        const inner = await ModelBuilder.create()
            .withLogger((level, message) => void innerLogged.push([level, message]))
            .from()
            .via(
                new CallbackNode(
                    () => {
                        throw new Error('deep');
                    },
                    undefined,
                    { uid: 'deep-node' },
                ),
            )
            .to()
            .build();
        const outer = await ModelBuilder.create().withLogger(log).from().via(inner).to().build();
        const seen: Error[] = [];
        const frame = new DataFrame(new DataObject('n'));
        await outer.push(frame).catch(() => undefined);
        await outer.whenIdle();
        expect(innerLogged).to.deep.equal([]);
        expect(logged).to.deep.equal([['error', `Node "deep-node" failed on frame ${frame.uid}: deep`]]);
        outer.on('error', (e: Error) => seen.push(e));
        await outer.push(new DataFrame(new DataObject('m'))).catch(() => undefined);
        await outer.whenIdle();
        expect(seen.length).to.equal(1);
        expect(logged.length).to.equal(1);
        await outer.destroy();
    });

    it('completed() of a push rejects when the model is destroyed first, naming the model', async () => {
        let release: () => void = () => undefined;
        const model = await ModelBuilder.create()
            .from()
            .via(new CallbackNode(() => new Promise<void>((r) => (release = r))))
            .to()
            .build();
        const frame = new DataFrame(new DataObject('slow'));
        const pushed = model.push(frame);
        const completed = rejection(pushed.completed());
        await nextMacrotask();
        await model.destroy();
        const e = await completed;
        expect(e.message).to.equal(`The model was destroyed before frame ${frame.uid} completed`);
        release();
        await pushed.catch(() => undefined);
    });

    it('findDataService of a primitive is undefined, even with a service for its wrapper class', async () => {
        const model = await ModelBuilder.create()
            .addService(new KeyValueDataService<number>('counts', new MemoryDataService<string, number>(Number as any)))
            .build();
        expect(model.findDataService(5 as any)).to.equal(undefined);
        expect(model.findDataService('counts')!.uid).to.equal('counts');
        await model.destroy();
    });
});

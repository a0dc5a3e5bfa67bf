import { expect } from 'chai';
import { Absolute2DPosition, DataObject, DataSerializer, InvalidValueError, Node } from '../../src';
import { decode, encode, wireOptions } from '../../src/worker/protocol';
import { describeNode, nodeFromDescription } from '../../src/worker/nodeInstances';
import { describe as describeValue, evaluate, rewireEnds } from '../../src/worker/workerGraph';
import { INLET, OUTLET } from '../../src/model/refs';
import { ScaleNode } from './fixtures/ScaleNode';

// The parts of src/worker that are plain functions, tested on the main thread without worker
// threads: how values and push options cross the thread boundary (protocol.ts), how a node
// instance is described and made again (nodeInstances.ts), and how a worker evaluates a builder
// function and rewires its graph's ends (workerGraph.ts, which runs only in workers otherwise).

/** `{ a: { a: ... {} } }`: `levels` objects inside the outer one (the innermost at depth `levels`). */
function nested(levels: number): Record<string, unknown> {
    let value: Record<string, unknown> = {};
    for (let i = 0; i < levels; i++) value = { a: value };
    return value;
}

describe('worker wire format: encode, decode and wireOptions (protocol.ts)', () => {
    it('encodes undefined, primitives and null, arrays, errors, registered objects and other objects by kind', () => {
        expect(encode(undefined)).to.deep.equal({ k: 3 });
        expect(encode(null)).to.deep.equal({ k: 0, v: null });
        expect(encode(5)).to.deep.equal({ k: 0, v: 5 });
        expect(encode('five')).to.deep.equal({ k: 0, v: 'five' });
        expect(encode(false)).to.deep.equal({ k: 0, v: false });
        expect(encode([1, undefined, [null]])).to.deep.equal({
            k: 2,
            v: [{ k: 0, v: 1 }, { k: 3 }, { k: 2, v: [{ k: 0, v: null }] }],
        });
        const error = new TypeError('bad frame');
        expect(encode(error)).to.deep.equal({ k: 4, v: { name: 'TypeError', message: 'bad frame', stack: error.stack } });
        const object = new DataObject('o1', 'first');
        expect(encode(object)).to.deep.equal({ k: 1, v: DataSerializer.serialize(object) });
        // a plain object (not registered) is structured-cloned as it is: the same reference here
        const plain = { x: 1 };
        const encoded = encode(plain) as { k: number; v: unknown };
        expect(encoded.k).to.equal(0);
        expect(encoded.v).to.equal(plain);
        // an object whose class is not registered either (a Map): cloned as it is
        const map = new Map([['a', 1]]);
        expect((encode(map) as { v: unknown }).v).to.equal(map);
    });

    it('decodes every kind back: a registered object to its class, an error to an Error with its name, message and stack', () => {
        expect(decode({ k: 3 })).to.equal(undefined);
        expect(decode({ k: 0, v: 7 })).to.equal(7);
        // a structured clone is given back as it is, even when it looks like a DataSerializer document
        const cloned = { __type: 'DataObject', uid: 'u' };
        expect(decode({ k: 0, v: cloned })).to.equal(cloned);
        const values = decode(encode([2, undefined, 'x']));
        expect(values).to.deep.equal([2, undefined, 'x']);
        const object = decode(encode(new DataObject('o1', 'first')));
        expect(object).to.be.instanceOf(DataObject);
        expect(object.uid).to.equal('o1');
        expect(object.displayName).to.equal('first');
        const position = decode(encode(new Absolute2DPosition(3, 4)));
        expect(position).to.be.instanceOf(Absolute2DPosition);
        expect([position.x, position.y]).to.deep.equal([3, 4]);
        const error = decode({ k: 4, v: { name: 'RangeError', message: 'too far', stack: 'RangeError: too far\n    at here' } });
        expect(error).to.be.instanceOf(Error);
        expect([error.name, error.message, error.stack]).to.deep.equal(['RangeError', 'too far', 'RangeError: too far\n    at here']);
        // an unknown kind decodes to undefined (nothing a worker sends)
        expect(decode({ k: 9 } as any)).to.equal(undefined);
    });

    it('wireOptions keeps the primitive options that are not the graph internals, and gives undefined when none is left', () => {
        expect(wireOptions(undefined)).to.equal(undefined);
        expect(wireOptions({})).to.equal(undefined);
        expect(wireOptions({ sourceNode: 'a', lastNode: 'b', requestedNode: 'c', _seen: 1, object: {}, missing: undefined })).to.equal(
            undefined,
        );
        expect(
            wireOptions({
                sourceNode: 'a',
                lastNode: 'b',
                requestedNode: 'c',
                _seen: 1,
                name: 'push',
                count: 2,
                zero: 0,
                strict: false,
                empty: '',
                none: null,
                last_: 3, // ends with "_": kept (only a leading "_" marks an internal)
                object: { a: 1 },
                list: [1],
                missing: undefined,
                callback: () => 1,
            }),
        ).to.deep.equal({ name: 'push', count: 2, zero: 0, strict: false, empty: '', none: null, last_: 3 });
    });
});

describe('worker node instances: describeNode and nodeFromDescription (nodeInstances.ts)', () => {
    it("describes a node's own data (primitives, plain data, registered objects) and leaves out functions and the node's machinery", () => {
        const node = new ScaleNode(3, 'tripled');
        node.offset = new Absolute2DPosition(10, 0);
        const extra = node as any;
        extra.plain = { a: [1, 'b', null, { c: true }], d: undefined };
        extra.bare = Object.create(null);
        extra.bare.x = 1;
        extra.positions = [new Absolute2DPosition(1, 2), new Absolute2DPosition(3, 4)];
        extra.deep = nested(32); // the innermost object at depth 32: crosses
        extra.tooDeep = nested(33); // at depth 33: does not
        const cycle: Record<string, unknown> = {};
        cycle.self = cycle;
        extra.cycle = cycle; // stopped by the depth bound
        extra.map = new Map(); // not a plain object, not registered
        extra.mixed = [1, () => 2]; // an array with a function
        extra.cycleInArray = [cycle];
        extra.handler = () => 1;
        const description = describeNode(node, ['/abs/ScaleNode.js']);
        expect(description.imports).to.deep.equal(['/abs/ScaleNode.js']);
        expect(description.className).to.equal('ScaleNode');
        expect(Object.keys(description.state).sort()).to.deep.equal(['bare', 'deep', 'factor', 'label', 'offset', 'plain', 'positions']);
        expect(description.state.factor).to.deep.equal({ k: 0, v: 3 });
        expect(description.state.label).to.deep.equal({ k: 0, v: 'tripled' });
        expect(description.state.offset).to.deep.equal({ k: 1, v: DataSerializer.serialize(node.offset) });
        expect(description.state.positions).to.deep.equal({
            k: 2,
            v: [
                { k: 1, v: DataSerializer.serialize(extra.positions[0]) },
                { k: 1, v: DataSerializer.serialize(extra.positions[1]) },
            ],
        });
        // none of a plain Node's own properties (uid, name, listeners, ...) is described
        for (const key of Object.keys(new Node())) expect(description.state).to.not.have.property(key);
    });

    it('an array that contains itself does not cross (it made describeNode overflow the stack), nor data nested deeper than 32', () => {
        const node = new ScaleNode(2) as any;
        const loop: unknown[] = [];
        loop.push(loop);
        node.loop = loop;
        const pair: unknown[] = [[]];
        (pair[0] as unknown[]).push(pair); // two arrays that contain each other
        node.pair = pair;
        node.lists = [[1], [[2]]]; // arrays of arrays cross
        // an object holding arrays: 33 levels (the innermost at depth 33) do not cross, 32 do
        const list = (levels: number): unknown[] => {
            let value: unknown[] = [];
            for (let i = 1; i < levels; i++) value = [value];
            return value;
        };
        node.deepList = { a: list(32) };
        node.tooDeepList = { a: list(33) };
        // arrays around a registered object (not plain data): 32 arrays cross, 33 do not
        const around = (levels: number): unknown[] => {
            let value: unknown[] = [new Absolute2DPosition(1, 2)];
            for (let i = 1; i < levels; i++) value = [value];
            return value;
        };
        node.positions = around(32);
        node.tooDeepPositions = around(33);
        // a function is not data, even one without a prototype (Object.values of it would be empty)
        const bare = (): number => 1;
        Object.setPrototypeOf(bare, null);
        node.bareFunction = bare;
        const description = describeNode(node, ['/abs/ScaleNode.js']);
        expect(Object.keys(description.state).sort()).to.deep.equal(['deepList', 'factor', 'label', 'lists', 'positions']);
        expect(decode(description.state.lists)).to.deep.equal([[1], [[2]]]);
    });

    it('a node of Node itself or of an unnamed class cannot be described', () => {
        expect(() => describeNode(new Node(), [])).to.throw(
            InvalidValueError,
            'WorkerNode: a node instance must be of a named subclass of Node',
        );
        expect(() => describeNode(new (class extends Node<any, any> {})(), [])).to.throw(InvalidValueError, /named subclass of Node/);
    });

    it('makes the node again from the first module that exports its class: as a named export, a default export or the module itself', () => {
        const description = describeNode(Object.assign(new ScaleNode(3, 'tripled'), { offset: new Absolute2DPosition(10, 0) }), [
            '/none.js',
            '/other.js',
            '/scale.js',
            '/later.js',
        ]);
        const loaded: string[] = [];
        const modules: Record<string, unknown> = { '/other.js': { Other: ScaleNode }, '/scale.js': { ScaleNode }, '/later.js': {} };
        const node = nodeFromDescription(description, (file) => (loaded.push(file), modules[file])) as ScaleNode;
        expect(loaded).to.deep.equal(['/none.js', '/other.js', '/scale.js']); // stops at the first module with the class
        expect(node).to.be.instanceOf(ScaleNode);
        expect([node.factor, node.label]).to.deep.equal([3, 'tripled']);
        expect(node.offset).to.be.instanceOf(Absolute2DPosition);
        expect(node.offset!.x).to.equal(10);
        expect(node.uid).to.not.equal(undefined);
        const fromDefault = nodeFromDescription({ ...description, imports: ['/d.js'] }, () => ({ default: ScaleNode })) as ScaleNode;
        expect(fromDefault).to.be.instanceOf(ScaleNode);
        expect(fromDefault.factor).to.equal(3);
        const fromModule = nodeFromDescription({ ...description, imports: ['/m.js'] }, () => ScaleNode as unknown) as ScaleNode;
        expect(fromModule).to.be.instanceOf(ScaleNode);
        expect(fromModule.label).to.equal('tripled');
    });

    it('no module exporting a Node subclass of that name is an InvalidValueError naming the imports', () => {
        const description = { imports: ['/a.js', '/b.js'], className: 'ScaleNode', state: {} };
        const message = 'WorkerNode: no module of imports (/a.js, /b.js) exports a Node subclass named ScaleNode';
        expect(() => nodeFromDescription(description, () => undefined)).to.throw(InvalidValueError, message);
        expect(() => nodeFromDescription(description, () => ({ ScaleNode: 'not a class' }))).to.throw(InvalidValueError, message);
        // a function of that name that is not a Node subclass
        function ScaleNodeLike(): void {
            return undefined;
        }
        Object.defineProperty(ScaleNodeLike, 'name', { value: 'ScaleNode' });
        expect(() => nodeFromDescription(description, () => ({ ScaleNode: ScaleNodeLike }))).to.throw(InvalidValueError, message);
        // a Node subclass exported under that name whose own name differs
        class Other extends Node<any, any> {}
        expect(() => nodeFromDescription(description, () => ({ ScaleNode: Other }))).to.throw(InvalidValueError, message);
    });
});

describe('worker graph: rewireEnds, evaluate and describe (workerGraph.ts)', () => {
    it("rewireEnds replaces the model's inlet and outlet by the worker's in a shape and the shapes added to it", () => {
        const inlet = { uid: 'inlet' } as any;
        const outlet = { uid: 'outlet' } as any;
        const node = { uid: 'n' } as any;
        const inner = { _edges: [[INLET, OUTLET]], _shapes: [] as any[] };
        const outer = {
            _edges: [
                [INLET, 'a'],
                ['a', node],
                [node, OUTLET],
            ],
            _shapes: [inner],
        };
        rewireEnds(outer as any, inlet, outlet);
        expect(outer._edges).to.deep.equal([
            [inlet, 'a'],
            ['a', node],
            [node, outlet],
        ]);
        expect(outer._edges[0][0]).to.equal(inlet);
        expect(outer._edges[2][1]).to.equal(outlet);
        expect(inner._edges[0][0]).to.equal(inlet);
        expect(inner._edges[0][1]).to.equal(outlet);
    });

    it("evaluate gives the builder the environment's require, __filename, __dirname and path", () => {
        const pathModule = { sep: '/' };
        const env = { require: (id: string) => (id === 'path' ? pathModule : `module ${id}`), dirname: '/caller' };
        const fn = evaluate(
            '(builder, modelBuilder, args) => [require("x"), __filename, __dirname, path, args * 2]',
            '/caller/file.ts',
            env,
        );
        expect(fn(undefined as any, undefined as any, 21)).to.deep.equal(['module x', '/caller/file.ts', '/caller', pathModule, 42]);
        expect((fn(undefined as any, undefined as any, 1) as unknown[])[3]).to.equal(pathModule);
        // where require('path') throws (browsers), path is undefined
        const browser = {
            require: (id: string): unknown => {
                throw new Error(`no ${id}`);
            },
            dirname: '/',
        };
        expect(evaluate('() => typeof path', 'page.js', browser)(undefined as any, undefined as any)).to.equal('undefined');
    });

    it('evaluate accepts method shorthand, rethrows what the source throws, and rejects sources that are not functions', () => {
        const env = { require: (): unknown => undefined, dirname: '/' };
        expect(evaluate('build(builder, m, args) { return args + 1; }', 'f.js', env)(undefined as any, undefined as any, 1)).to.equal(2);
        expect(() => evaluate('(() => { throw new RangeError("while loading"); })()', 'f.js', env)).to.throw(RangeError, 'while loading');
        let syntax = '';
        try {
            new Function('return (=>);');
        } catch (e) {
            syntax = (e as Error).message;
        }
        expect(syntax).to.not.equal('');
        expect(() => evaluate('=>', 'f.js', env)).to.throw(
            InvalidValueError,
            `The WorkerNode builder function could not be evaluated in the worker: ${syntax}\n=>`,
        );
        expect(() => evaluate('42', 'f.js', env)).to.throw(InvalidValueError, 'The WorkerNode builder is not a function: 42');
        expect(() => evaluate('a: 1', 'f.js', env)).to.throw(InvalidValueError, 'The WorkerNode builder is not a function: a: 1');
    });

    it('describe names a value for error messages: null, undefined, the class of an object, or its type', () => {
        expect(describeValue(null)).to.equal('null');
        expect(describeValue(undefined)).to.equal('undefined');
        expect(describeValue(new Map())).to.equal('a Map');
        expect(describeValue({})).to.equal('a Object');
        expect(describeValue(Object.create(null))).to.equal('a object');
        expect(describeValue(5)).to.equal('a number');
        expect(describeValue('x')).to.equal('a string');
        expect(describeValue(() => 1)).to.equal('a function');
    });
});

import { expect } from 'chai';
import {
    Absolute2DPosition,
    DataSerializer,
    DataSerializerUtils,
    DeserializationError,
    SerializationError,
    LengthUnit,
    SerializableMember,
    SerializableObject,
    SerializableSetMember,
    SerializableArrayMember,
    SerializableMapMember,
    mergeOptions,
} from '../../src';
import { freshName } from './helpers';

/** The DeserializationError of `fn`, with its message and JSON path. */
function refusal(fn: () => unknown): { message: string; path: string } {
    let error: unknown;
    try {
        fn();
    } catch (e) {
        error = e;
    }
    expect(error, 'a DeserializationError').to.be.instanceOf(DeserializationError);
    const e = error as DeserializationError;
    return { message: e.message, path: e.path };
}

@SerializableObject({ name: 'DocSpecBytes' })
class Bytes {
    @SerializableMember({ type: Float32Array })
    public samples?: Float32Array;
    @SerializableMember({ type: Object })
    public anything?: unknown;
}

@SerializableObject({ name: 'DocSpecMembers' })
class Members {
    @SerializableMember({ type: Number })
    public n?: number | null;
    @SerializableMember({ type: String })
    public s?: string | null;
    @SerializableMember({ type: LengthUnit })
    public unit?: LengthUnit;
    @SerializableSetMember(Absolute2DPosition)
    public points?: Set<Absolute2DPosition>;
    @SerializableArrayMember(Number)
    public list?: number[];
    @SerializableMapMember(String, Number)
    public table?: Map<string, number>;
    @SerializableMember({ type: Absolute2DPosition })
    public at?: Absolute2DPosition;
}

@SerializableObject({ name: 'DocSpecRenamedClass' })
class Renamed {
    @SerializableMember({ type: Number })
    public v?: number;
}

/** Written as a bare number by its registration. */
class Meters {
    constructor(public m = 0) {}
}
DataSerializer.registerType(Meters, { name: 'DocSpecMeters', serializer: (x) => x.m, deserializer: (j) => new Meters(j) });

/** Written as an object by its registration. */
class Temperature {
    constructor(public c = 0) {}
}
DataSerializer.registerType(Temperature, {
    name: 'DocSpecTemperature',
    serializer: (t) => ({ c: t.c }),
    deserializer: (j) => new Temperature(j.c),
});

@SerializableObject({ name: 'DocSpecMore' })
class More {
    @SerializableMember({ type: Renamed })
    public renamed?: Renamed;
    @SerializableMember({ type: Meters })
    public length?: Meters;
    @SerializableMember({ type: Object })
    public next?: unknown;
    @SerializableMember({ type: Temperature })
    public temperature?: Temperature;
}

/** Written as null, read as undefined. */
class Void {}
DataSerializer.registerType(Void, { name: 'DocSpecVoid', serializer: () => null, deserializer: () => undefined });

/** A member of type Array, registered in code. */
class Loose {
    public items?: unknown[];
}
DataSerializer.registerType(Loose, { name: 'DocSpecLoose', members: { items: Array } });

describe('DataSerializer documents in detail', () => {
    it('typed arrays: base64 where the type is declared, { __bytes, __array } where it is not, exact values back', () => {
        const b = new Bytes();
        b.samples = new Float32Array([1.5, -2, 0.25]);
        b.anything = new Uint16Array([1, 65535]);
        const json: any = DataSerializer.serialize(b);
        expect(json.samples).to.equal(Buffer.from(b.samples.buffer).toString('base64'));
        expect(json.anything).to.eql({
            __bytes: Buffer.from(new Uint16Array([1, 65535]).buffer).toString('base64'),
            __array: 'Uint16Array',
        });
        const back = DataSerializer.deserialize<Bytes>(JSON.parse(JSON.stringify(json)));
        expect(Array.from(back.samples!)).to.eql([1.5, -2, 0.25]);
        expect(back.anything).to.be.instanceOf(Uint16Array);
        expect(Array.from(back.anything as Uint16Array)).to.eql([1, 65535]);
        // the declared member also reads the object form
        const objectForm = DataSerializer.deserialize<Bytes>({
            __type: 'DocSpecBytes',
            samples: { __bytes: json.samples, __array: 'Float32Array' },
        });
        expect(Array.from(objectForm.samples!)).to.eql([1.5, -2, 0.25]);
    });

    it('typed arrays without Buffer (the browser path) give the same base64 and bytes', () => {
        const buffer = globalThis.Buffer;
        const b = new Bytes();
        b.samples = new Float32Array([3.5, 1e-3]);
        const withBuffer = DataSerializer.serialize(b) as any;
        let without: any;
        let back: Bytes;
        (globalThis as any).Buffer = undefined;
        try {
            without = DataSerializer.serialize(b);
            back = DataSerializer.deserialize<Bytes>(without);
        } finally {
            (globalThis as any).Buffer = buffer;
        }
        expect(without.samples).to.equal(withBuffer.samples);
        expect(Array.from(back!.samples!)).to.eql(Array.from(b.samples));
    });

    it('refuses bytes that are not base64 text or not a whole number of elements', () => {
        expect(refusal(() => DataSerializer.deserialize({ __type: 'DocSpecBytes', samples: 5 }))).to.eql({
            message: 'Expected base64 bytes for Float32Array at $.samples',
            path: '$.samples',
        });
        const threeBytes = Buffer.from([1, 2, 3]).toString('base64');
        expect(refusal(() => DataSerializer.deserialize({ __type: 'DocSpecBytes', samples: threeBytes })).message).to.equal(
            'Byte length 3 is not a multiple of 4 at $.samples',
        );
    });

    it('names the member and path of wrong values', () => {
        const cases: [unknown, string][] = [
            [{ __type: 'DocSpecMembers', n: null }, 'Expected a number, got null at $.n'],
            [{ __type: 'DocSpecMembers', n: [1] }, 'Expected a number, got array at $.n'],
            [{ __type: 'DocSpecMembers', s: 5 }, 'Expected a string, got number at $.s'],
            [{ __type: 'DocSpecMembers', unit: 'meter' }, 'Expected a unit { name } at $.unit'],
            [{ __type: 'DocSpecMembers', points: {} }, 'Expected an array, got object at $.points'],
            [
                { __type: 'DocSpecMembers', points: [{ x: 1, y: 1 }, 5] },
                'Expected an object of type Absolute2DPosition, got number at $.points[1]',
            ],
            [{ __type: 'DocSpecMembers', list: 'a' }, 'Expected an array, got string at $.list'],
            [{ __type: 'DocSpecMembers', table: [] }, 'Expected an object, got array at $.table'],
            [{ __type: 'DocSpecMembers', at: [1, 2] }, 'Expected an object of type Absolute2DPosition, got array at $.at'],
            [{ __type: 5 }, '__type must be a string at $.__type'],
            [
                { __type: 'DocSpecBytes', anything: [{ a: 1 }, { __type: 'NoSuchType' }] },
                'Unknown type "NoSuchType" at $.anything[1].__type',
            ],
            [{ __type: 'DocSpecMembers', table: JSON.parse('{"__proto__": 1}') }, 'Forbidden key "__proto__" at $.table.__proto__'],
            [
                { __type: 'DocSpecBytes', anything: JSON.parse('{"a": {"__proto__": 1}}') },
                'Forbidden key "__proto__" at $.anything.a.__proto__',
            ],
        ];
        for (const [json, message] of cases) expect(refusal(() => DataSerializer.deserialize(json)).message, message).to.equal(message);
        expect(refusal(() => DataSerializer.parse('{"__type":"DocSpecMembers","n":1e400}')).message).to.equal(
            'Expected a finite number, got Infinity at $.n',
        );
    });

    it('null stays null for other members; an undefined array entry is absent; an explicit __type of the declared class is accepted', () => {
        const m = DataSerializer.deserialize<Members>({
            __type: 'DocSpecMembers',
            s: null,
            list: [1, undefined, 3],
            at: { __type: 'Absolute2DPosition', x: 1, y: 2 },
        });
        expect(m.s).to.equal(null);
        expect(m.list).to.eql([1, 3]);
        expect([m.at!.x, m.at!.y]).to.eql([1, 2]);
    });

    it('plain data keeps its primitives and arrays; units in undeclared places are read by their __type', () => {
        const b = DataSerializer.deserialize<Bytes>({
            __type: 'DocSpecBytes',
            anything: { n: 1, s: 'x', list: [true, null, { u: { name: 'centimeter', __type: 'LengthUnit' } }] },
        });
        expect(b.anything).to.eql({ n: 1, s: 'x', list: [true, null, { u: LengthUnit.CENTIMETER }] });
        expect((b.anything as any).list[2].u).to.equal(LengthUnit.CENTIMETER);
    });

    it('members of a declared class are written without __type, in sets too; a subclass keeps its __type', () => {
        const m = new Members();
        m.points = new Set([new Absolute2DPosition(1, 2)]);
        m.table = new Map([['a', 1]]);
        const json: any = DataSerializer.serialize(m);
        expect(json.points).to.have.length(1);
        expect(json.points[0].__type).to.equal(undefined);
        expect(json.table).to.eql({ a: 1 });
        const back = DataSerializer.deserialize<Members>(json);
        expect([...back.points!][0]).to.be.instanceOf(Absolute2DPosition);
        expect(back.table!.get('a')).to.equal(1);
    });

    it('custom class and member serialisers get a fallback that writes and reads registered values', () => {
        class Wrapper {
            constructor(public inner?: Absolute2DPosition) {}
        }
        const wrapper = freshName('DocSpecWrapper');
        DataSerializer.registerType(Wrapper, {
            name: wrapper,
            serializer: (w, { fallback }) => ({ inner: fallback(w.inner, Absolute2DPosition), loose: fallback(w.inner) }),
            deserializer: (json, { fallback }) => new Wrapper(fallback(json.inner, Absolute2DPosition)),
        });
        const json: any = DataSerializer.serialize(new Wrapper(new Absolute2DPosition(3, 4)));
        expect(json.__type).to.equal(wrapper);
        expect(json.inner.__type).to.equal(undefined); // declared: no __type
        expect(json.loose.__type).to.equal('Absolute2DPosition');
        const back = DataSerializer.deserialize<Wrapper>(json);
        expect(back).to.be.instanceOf(Wrapper);
        expect([back.inner!.x, back.inner!.y]).to.eql([3, 4]);

        class Listed {
            constructor(public values: number[] = []) {}
        }
        DataSerializer.registerType(Listed, {
            name: freshName('DocSpecListed'),
            serializer: (l) => l.values,
            deserializer: (j) => new Listed(j),
        });
        expect(DataSerializer.serialize(new Listed([1, 2]))).to.eql([1, 2]); // an array result gets no __type

        class Liar {}
        const liar = freshName('DocSpecLiar');
        DataSerializer.registerType(Liar, { name: liar, serializer: () => ({}), deserializer: () => ({ not: 'a Liar' }) as any });
        expect(refusal(() => DataSerializer.deserialize({ __type: liar }))).to.eql({
            message: `Deserializer of ${liar} returned another type at $`,
            path: '$',
        });
        class Nothing {}
        const nothing = freshName('DocSpecNothing');
        DataSerializer.registerType(Nothing, { name: nothing, serializer: () => ({}), deserializer: () => null });
        expect(DataSerializer.deserialize({ __type: nothing })).to.equal(null);
    });

    it('a member serialiser gets the fallback too', () => {
        @SerializableObject({ name: freshName('DocSpecMemberFallback') })
        class Holder {
            @SerializableMember({
                serializer: (v, { fallback }) => ({ wrapped: fallback(v, Absolute2DPosition) }),
                deserializer: (j, { fallback }) => fallback(j.wrapped, Absolute2DPosition),
            })
            public at?: Absolute2DPosition;
        }
        const h = new Holder();
        h.at = new Absolute2DPosition(5, 6);
        const json: any = DataSerializer.serialize(h);
        expect(json.at.wrapped.__type).to.equal(undefined);
        expect(json.at.wrapped.x).to.equal(5);
        const back = DataSerializer.deserialize<Holder>(json);
        expect(back.at).to.be.instanceOf(Absolute2DPosition);
        expect(back.at!.y).to.equal(6);
    });

    it('unregisterType takes only that class out of the name lookup; typeName and isRegistered', () => {
        // two copies of one module (CJS and ESM) give classes with the same text: they may share a name
        const copy = () => class {};
        const First = copy();
        const Second = copy();
        const shared = freshName('DocSpecShared');
        DataSerializer.registerType(First, { name: shared });
        DataSerializer.registerType(Second, { name: shared }); // the name stays First's
        expect(DataSerializer.findTypeByName(shared)).to.equal(First);
        DataSerializer.unregisterType(Second);
        expect(DataSerializer.findTypeByName(shared)).to.equal(First);
        DataSerializer.unregisterType(First);
        expect(DataSerializer.findTypeByName(shared)).to.equal(undefined);
        expect(refusal(() => DataSerializer.deserialize({ __type: shared })).message).to.equal(`Unknown type "${shared}" at $.__type`);
        expect(DataSerializer.isRegistered(First)).to.equal(true);
        DataSerializer.unregisterType(class Unknown {}); // ignored
        class Never {}
        expect(DataSerializer.typeName(Never)).to.equal(undefined);
        expect(DataSerializer.isRegistered(Never)).to.equal(false);
        expect(DataSerializer.typeName(Absolute2DPosition)).to.equal('Absolute2DPosition');
        expect(() => DataSerializer.registerType(class Other {}, { name: 'Absolute2DPosition' })).to.throw(
            SerializationError,
            'Serializable type name "Absolute2DPosition" is already registered by another class',
        );
    });

    it('registering a class again under a new name moves it; without a name it keeps its own', () => {
        class Moving {}
        const [before, after] = [freshName('DocSpecOld'), freshName('DocSpecNew')];
        DataSerializer.registerType(Moving, { name: before });
        DataSerializer.registerType(Moving, { name: after });
        expect(DataSerializer.findTypeByName(before)).to.equal(undefined);
        expect(DataSerializer.findTypeByName(after)).to.equal(Moving);
        DataSerializer.registerType(Moving);
        expect(DataSerializer.typeName(Moving)).to.equal(after);
        expect(DataSerializer.findTypeByName(after)).to.equal(Moving);
        expect(DataSerializer.serialize(new Moving())).to.eql({ __type: after });
        expect(DataSerializer.deserialize(DataSerializer.serialize(new Moving()))).to.be.instanceOf(Moving);
    });

    it('inferred Array, Map and Set members are collections; a member may be renamed', () => {
        const name = freshName('DocSpecInferred');
        @SerializableObject({ name })
        class Inferred {
            @SerializableMember()
            public list: number[] = [];
            @SerializableMember()
            public map: Map<string, number> = new Map();
            @SerializableMember()
            public set: Set<string> = new Set();
            @SerializableMember(Number, { name: 'renamed' })
            public value = 0;
        }
        const i = new Inferred();
        i.list = [1, 2];
        i.map = new Map([['k', 3]]);
        i.set = new Set(['a', 'b']);
        i.value = 7;
        const json: any = DataSerializer.serialize(i);
        expect(json).to.eql({ list: [1, 2], map: { k: 3 }, set: ['a', 'b'], renamed: 7, __type: name });
        const back = DataSerializer.deserialize<Inferred>(json);
        expect(back.map).to.be.instanceOf(Map);
        expect(back.set).to.be.instanceOf(Set);
        expect([back.list, [...back.set], back.map.get('k'), back.value]).to.eql([[1, 2], ['a', 'b'], 3, 7]);
        expect(refusal(() => DataSerializer.deserialize({ __type: name, list: 5 })).message).to.equal(
            'Expected an array, got number at $.list',
        );
        expect(refusal(() => DataSerializer.deserialize({ __type: name, set: 'a' })).message).to.equal(
            'Expected an array, got string at $.set',
        );
        expect(refusal(() => DataSerializer.deserialize({ __type: name, map: [] })).message).to.equal(
            'Expected an object, got array at $.map',
        );
        expect(refusal(() => DataSerializer.deserialize({ __type: name, renamed: null })).message).to.equal(
            'Expected a number, got null at $.renamed',
        );
        const opts = DataSerializerUtils.getMetadata(Inferred)!.dataMembers;
        expect((opts.get('set')!.type() as any).ctor).to.equal(Set);
        expect((opts.get('map')!.type() as any).ctor).to.equal(Map);
        expect((opts.get('map')!.type() as any).keyType.ctor).to.equal(String);
        expect(DataSerializerUtils.getMemberOptions(Inferred, 'renamed')).to.eql({ name: 'renamed' });
        expect(DataSerializerUtils.getMemberOptions(i, 'value')).to.eql({ name: 'renamed' });
        expect(DataSerializerUtils.getMemberOptions(class Plain {}, 'x')).to.equal(undefined);
        expect(DataSerializerUtils.getOwnMetadata(null)).to.equal(undefined);
        expect(DataSerializerUtils.getMetadata(undefined)).to.equal(undefined);
    });

    it('mergeOptions skips prototype keys, concatenates arrays (a single value too) and merges plain objects', () => {
        const merged = mergeOptions(
            { list: 'a', nested: { keep: 1, over: 1 }, plain: 1 },
            JSON.parse('{"list": ["b", "a"], "nested": {"over": 2}, "__proto__": {"polluted": true}, "constructor": 1, "prototype": 2}'),
        );
        expect(merged).to.eql({ list: ['b', 'a'], nested: { keep: 1, over: 2 }, plain: 1 });
        expect(Object.getPrototypeOf(merged)).to.equal(Object.prototype);
        expect(({} as any).polluted).to.equal(undefined);
        expect(mergeOptions({}, { list: ['x'] })).to.eql({ list: ['x'] });
    });
});

describe('DataSerializer documents: more values and refusals', () => {
    it('a cycle through registered objects is a SerializationError naming the class', () => {
        const m = new More();
        m.next = { back: m };
        expect(() => DataSerializer.serialize(m))
            .to.throw(SerializationError)
            .with.property('message', 'Cycle detected while serialising DocSpecMore');
    });

    it('registered values where no type is declared carry their __type: a custom-serialised object, a unit', () => {
        const b = new Bytes();
        b.anything = new Temperature(21.5);
        const json: any = DataSerializer.serialize(b);
        expect(json.anything).to.eql({ c: 21.5, __type: 'DocSpecTemperature' });
        const back = DataSerializer.deserialize<Bytes>(json);
        expect(back.anything).to.be.instanceOf(Temperature);
        expect((back.anything as Temperature).c).to.equal(21.5);

        b.anything = LengthUnit.CENTIMETER;
        expect((DataSerializer.serialize(b) as any).anything).to.eql({ name: 'centimeter', __type: 'Unit' });
        expect(DataSerializer.serialize(LengthUnit.METER)).to.eql({ name: 'meter', __type: 'Unit' });
        const m = new Members();
        m.unit = LengthUnit.METER;
        expect((DataSerializer.serialize(m) as any).unit).to.eql({ name: 'meter' });
    });

    it('a class its registration writes as a number is read back from the number', () => {
        const m = new More();
        m.length = new Meters(2.5);
        const json: any = DataSerializer.serialize(m);
        expect(json).to.eql({ length: 2.5, __type: 'DocSpecMore' });
        const back = DataSerializer.deserialize<More>(json);
        expect(back.length).to.be.instanceOf(Meters);
        expect(back.length!.m).to.equal(2.5);
    });

    it("a custom serialiser's primitive or null result is the document, without __type", () => {
        expect(DataSerializer.serialize(new Meters(2.5))).to.equal(2.5);
        expect(DataSerializer.serialize(new Void())).to.equal(null);
        expect(DataSerializer.deserialize({ __type: 'DocSpecVoid' })).to.equal(undefined);
    });

    it('null members are written as null, undefined array entries as undefined, symbols are left out', () => {
        const m = new Members();
        m.list = [1, undefined as any];
        m.table = null as any;
        expect(DataSerializer.serialize(m)).to.eql({ list: [1, undefined], table: null, __type: 'DocSpecMembers' });
        const b = new Bytes();
        b.anything = { s: Symbol('s'), n: 1 };
        expect((DataSerializer.serialize(b) as any).anything).to.eql({ n: 1 });
    });

    it('null for a collection member stays null', () => {
        const m = DataSerializer.deserialize<Members>({ __type: 'DocSpecMembers', list: null, points: null, table: null });
        expect([m.list, m.points, m.table]).to.eql([null, null, null]);
    });

    it('a member of type Array takes any array and nothing else', () => {
        const l = DataSerializer.deserialize<Loose>({ __type: 'DocSpecLoose', items: [1, 'a', null] });
        expect(l.items).to.eql([1, 'a', null]);
        expect(refusal(() => DataSerializer.deserialize({ __type: 'DocSpecLoose', items: 5 })).message).to.equal(
            'Expected an object of type Array, got number at $.items',
        );
    });

    it('in plain data only { __bytes: <string>, __array: <a typed array name> } is bytes', () => {
        const read = (anything: unknown) => DataSerializer.deserialize<Bytes>({ __type: 'DocSpecBytes', anything }).anything;
        expect(read({ __bytes: 5, __array: 'Uint8Array' })).to.eql({ __bytes: 5, __array: 'Uint8Array' });
        expect(read({ __bytes: 'AQI=', __array: ['Uint8Array'] })).to.eql({ __bytes: 'AQI=', __array: ['Uint8Array'] });
        expect(read({ __bytes: 'AQI=', __array: 'Uint9Array' })).to.eql({ __bytes: 'AQI=', __array: 'Uint9Array' });
        const bytes = read({ __bytes: 'AQI=', __array: 'Uint8Array' });
        expect(bytes).to.be.instanceOf(Uint8Array);
        expect(Array.from(bytes as Uint8Array)).to.eql([1, 2]);
    });

    it('where Object is declared, any registered class is accepted, also one whose prototype does not inherit from Object.prototype', () => {
        function Bare(this: any): void {}
        Bare.prototype = Object.create(null);
        const name = freshName('DocSpecBare');
        DataSerializer.registerType(Bare as any, { name, members: { v: Number } });
        try {
            const m = DataSerializer.deserialize<More>({ __type: 'DocSpecMore', next: { __type: name, v: 4 } });
            expect(Object.getPrototypeOf(m.next)).to.equal(Bare.prototype);
            expect((m.next as any).v).to.equal(4);
        } finally {
            // out of the name lookup again: the fuzz spec writes documents of every known type
            // and expects objects whose prototype names a registered constructor
            DataSerializer.unregisterType(Bare);
        }
    });

    it('bytes are base64 text (padding optional), in Node as without Buffer (the browser path)', () => {
        const buffer = globalThis.Buffer;
        const read = (): unknown[] => [
            refusal(() => DataSerializer.deserialize({ __type: 'DocSpecBytes', samples: '!!!!' })).message,
            refusal(() => DataSerializer.deserialize({ __type: 'DocSpecBytes', anything: { __bytes: 'A', __array: 'Uint8Array' } }))
                .message,
            Array.from(
                DataSerializer.deserialize<Bytes>({ __type: 'DocSpecBytes', anything: { __bytes: 'AQI', __array: 'Uint8Array' } })
                    .anything as Uint8Array,
            ),
        ];
        const expected = ['Invalid base64 text at $.samples', 'Invalid base64 text at $.anything', [1, 2]];
        expect(read()).to.eql(expected);
        (globalThis as any).Buffer = undefined;
        let without: unknown[];
        try {
            without = read();
        } finally {
            (globalThis as any).Buffer = buffer;
        }
        expect(without).to.eql(expected);
    });

    it('more refusals, each with its message and path', () => {
        const cases: [unknown, string][] = [
            [{ __type: 'DocSpecMembers', list: [1, null] }, 'Expected a number, got null at $.list[1]'],
            [{ __type: 'DocSpecBytes', samples: {} }, 'Expected base64 bytes for Float32Array at $.samples'],
            // an in-memory document: a function is not bytes, whatever its properties
            [
                { __type: 'DocSpecBytes', samples: Object.assign(() => 0, { __bytes: 'AAAAAA==' }) },
                'Expected base64 bytes for Float32Array at $.samples',
            ],
            // the registered name, not the class name
            [{ __type: 'DocSpecMore', renamed: 5 }, 'Expected an object of type DocSpecRenamedClass, got number at $.renamed'],
            // a function named like a unit is no unit
            [{ __type: 'DocSpecMembers', unit: function meter() {} }, 'Expected a unit { name } at $.unit'],
            // a class with its own deserializer is checked for forbidden keys first
            [
                { __type: 'DocSpecMore', temperature: JSON.parse('{"c": 1, "__proto__": {"x": 1}}') },
                'Forbidden key "__proto__" at $.temperature.__proto__',
            ],
            [{ __type: 'DocSpecMembers', table: 5 }, 'Expected an object, got number at $.table'],
            [{ __type: 'DocSpecMembers', table: { a: 'x' } }, 'Expected a number, got string at $.table.a'],
        ];
        for (const [json, message] of cases) expect(refusal(() => DataSerializer.deserialize(json)).message, message).to.equal(message);
        class NotRegistered {}
        expect(refusal(() => DataSerializer.deserialize({ v: 1 }, NotRegistered))).to.eql({
            message: 'Type NotRegistered is not registered as serialisable at $',
            path: '$',
        });
    });
});

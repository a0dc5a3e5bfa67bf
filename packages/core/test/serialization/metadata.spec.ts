import { expect } from 'chai';
import {
    DataSerializer,
    DataSerializerUtils,
    DeserializationError,
    SerializableArrayMember,
    SerializableMapMember,
    SerializableMember,
    SerializableObject,
    SerializableSetMember,
    mergeOptions,
    typeRegistry,
} from '../../src';
import { freshName } from './helpers';

// The registry behind the decorators (src/serialization/metadata.ts) and its introspection
// (DataSerializerUtils): decorating a member or a class again, inheritance through unregistered
// classes, registrations in code. Classes are declared inside the tests, under fresh names, so
// that every run of a test decorates its own classes (see freshName).

/** The message of the DeserializationError that `fn` throws. */
function refusal(fn: () => unknown): string {
    try {
        fn();
    } catch (e) {
        expect(e, 'a DeserializationError').to.be.instanceOf(DeserializationError);
        return (e as Error).message;
    }
    return 'accepted';
}

describe('serialisation registry: decorating again', () => {
    it('a member of the same class decorated again (the first member and a later one) adds its options and keeps its type and serialisers', () => {
        const name = freshName('MetaSpecAgain');
        @SerializableObject({ name })
        class Again {
            @SerializableMember({ serializer: (v: number) => v * 10, deserializer: (j: number) => j / 10, rdf: { predicate: ['a:first'] } })
            public first?: number;
            @SerializableArrayMember(Number, { rdf: { predicate: ['a:list'] } })
            public list?: number[];
        }
        SerializableMember({ rdf: { predicate: ['b:first'] }, label: 'First' })(Again.prototype, 'first');
        SerializableMember({ rdf: { predicate: ['b:list'] } })(Again.prototype, 'list');

        const members = DataSerializerUtils.getMetadata(Again)!.dataMembers;
        expect([...members.keys()]).to.eql(['first', 'list']);
        expect(members.get('first')!.options.rdf).to.eql({ predicate: ['b:first', 'a:first'] });
        expect(members.get('first')!.options.label).to.equal('First');
        expect(members.get('list')!.options).to.eql({ rdf: { predicate: ['b:list', 'a:list'] } });
        expect(members.get('list')!.type()).to.eql({ ctor: Array, elementType: { ctor: Number } });

        const a = new Again();
        a.first = 1.5;
        a.list = [2];
        const json = DataSerializer.serialize(a);
        expect(json).to.eql({ first: 15, list: [2], __type: name });
        const back = DataSerializer.deserialize<Again>(json);
        expect([back.first, back.list]).to.eql([1.5, [2]]);
        expect(refusal(() => DataSerializer.deserialize({ __type: name, list: ['x'] }))).to.equal(
            'Expected a number, got string at $.list[0]',
        );
        // the class is registered: its members are its own, none waits for a class decorator
        expect(typeRegistry().pending.has(Again)).to.equal(false);
    });

    it('decorated again with a type, a member takes that type; with a name, it takes that JSON key', () => {
        const name = freshName('MetaSpecRetype');
        @SerializableObject({ name })
        class Retype {
            @SerializableMember()
            public code?: number;
            @SerializableMember()
            public label?: string;
        }
        SerializableMember(String)(Retype.prototype, 'code');
        SerializableMember({ name: 'l' })(Retype.prototype, 'label');
        const r = DataSerializer.deserialize<Retype>({ __type: name, code: 'A7', l: 'x' });
        expect([r.code, r.label]).to.eql(['A7', 'x']);
        expect(DataSerializer.serialize(r)).to.eql({ code: 'A7', l: 'x', __type: name });
        expect(refusal(() => DataSerializer.deserialize({ __type: name, code: 7 }))).to.equal('Expected a string, got number at $.code');
    });

    it("a subclass that decorates an inherited member again adds its own options; the parent's later options still reach it", () => {
        const parentName = freshName('MetaSpecParent');
        @SerializableObject({ name: parentName })
        class Parent {
            @SerializableMember({ rdf: { predicate: 'p:v1' } })
            public value?: number;
        }
        @SerializableObject({ name: freshName('MetaSpecChild') })
        class Child extends Parent {}
        SerializableMember({ label: 'child' })(Child.prototype, 'value');
        SerializableMember({ rdf: { predicate: 'p:v2' } })(Parent.prototype, 'value');
        expect(DataSerializerUtils.getMemberOptions(Parent, 'value')).to.eql({ rdf: { predicate: 'p:v2' } });
        expect(DataSerializerUtils.getMemberOptions(Child, 'value')).to.eql({ rdf: { predicate: 'p:v2' }, label: 'child' });
        expect(refusal(() => DataSerializer.deserialize({ value: 'x' }, Child))).to.equal('Expected a number, got string at $.value');
    });
});

describe('serialisation registry: classes', () => {
    it('members declared on an unregistered class in between are inherited; class options merge over the registered ones', () => {
        const top = freshName('MetaSpecTop');
        const bottom = freshName('MetaSpecBottom');
        @SerializableObject({ name: top, rdf: { type: ['t:Top'] } })
        class Top {
            @SerializableMember()
            public a?: number;
        }
        class Middle extends Top {
            @SerializableMember()
            public b?: string;
        }
        class Empty extends Middle {}
        @SerializableObject({ name: bottom, rdf: { type: ['t:Bottom'] } })
        class Bottom extends Empty {
            @SerializableMember()
            public c?: boolean;
        }
        const x = new Bottom();
        x.a = 1;
        x.b = 'two';
        x.c = true;
        expect(DataSerializer.serialize(x)).to.eql({ a: 1, b: 'two', c: true, __type: bottom });
        expect(refusal(() => DataSerializer.deserialize({ __type: bottom, b: 5 }))).to.equal('Expected a string, got number at $.b');

        const meta = DataSerializerUtils.getMetadata(Bottom)!;
        expect([...meta.dataMembers.keys()]).to.eql(['a', 'b', 'c']);
        expect(meta.options).to.eql({ name: bottom, rdf: { type: ['t:Bottom', 't:Top'] } });
        expect(DataSerializerUtils.getOwnMetadata(Bottom)!.name).to.equal(bottom);
        expect(DataSerializerUtils.getOwnMetadata(Middle)).to.equal(undefined);
        expect(DataSerializerUtils.getMetadata(Middle)!.name).to.equal(top);
        expect(DataSerializerUtils.getRootMetadata(Bottom)!.name).to.equal(top);
    });

    it('a registration without a name takes the class name, without members has none, without options has empty options', () => {
        const Nameless = class MetaSpecNameless {
            public v = 0;
        };
        DataSerializer.registerType(Nameless);
        expect(DataSerializer.typeName(Nameless)).to.equal('MetaSpecNameless');
        const meta = DataSerializerUtils.getMetadata(Nameless)!;
        expect(meta.dataMembers.size).to.equal(0);
        expect(meta.options).to.eql({});
        expect(typeRegistry().byCtor.get(Nameless)!.options).to.equal(undefined);
    });

    it('a class decorated again keeps its name and initializer and adds its options', () => {
        const name = freshName('MetaSpecInit');
        let made = 0;
        const initializer = (): Init => {
            made++;
            return new Init(7);
        };
        @SerializableObject({ name, initializer, rdf: { type: ['i:One'] } })
        class Init {
            @SerializableMember()
            public v?: number;
            constructor(public seed?: number) {}
        }
        SerializableObject({ rdf: { type: ['i:Two'] } })(Init);
        const back = DataSerializer.deserialize<Init>({ __type: name, v: 3 });
        expect([back.seed, back.v, made]).to.eql([7, 3, 1]);
        const meta = DataSerializerUtils.getMetadata(Init)!;
        expect(meta.name).to.equal(name);
        expect(meta.initializerCallback).to.equal(initializer);
        expect(meta.options).to.eql({ name, initializer, rdf: { type: ['i:Two', 'i:One'] } });
    });

    it('a copy of a class under its name (a second copy of a module) moved to another name leaves the first name with the first class', () => {
        const shared = freshName('MetaSpecShared');
        const moved = freshName('MetaSpecMoved');
        const copy = () =>
            class {
                public v?: number;
            };
        const First = copy();
        const Second = copy();
        DataSerializer.registerType(First, { name: shared });
        DataSerializer.registerType(Second, { name: shared });
        DataSerializer.registerType(Second, { name: moved });
        expect(DataSerializer.findTypeByName(shared)).to.equal(First);
        expect(DataSerializer.findTypeByName(moved)).to.equal(Second);
    });

    it('the registry is created on first use and shared through globalThis under Symbol.for("@openhps/core/serialization.registry")', () => {
        const key = Symbol.for('@openhps/core/serialization.registry');
        const g = globalThis as any;
        const current = g[key];
        expect(typeRegistry()).to.equal(current);
        delete g[key];
        try {
            const created = typeRegistry();
            expect(g[key]).to.equal(created);
            expect([created.byName.size, created.byCtor.size, created.pending.size]).to.eql([0, 0, 0]);
            expect(typeRegistry()).to.equal(created);
        } finally {
            g[key] = current;
        }
        expect(typeRegistry()).to.equal(current);
    });

    it('a constructor without Function.prototype in its chain (Object.setPrototypeOf(F, null)) registers, serialises and is looked up', () => {
        function Bare(this: any): void {
            this.v = 1;
        }
        Object.setPrototypeOf(Bare, null);
        const name = freshName('MetaSpecBare');
        DataSerializer.registerType(Bare as any, { name, members: { v: Number } });
        expect(DataSerializer.serialize(new (Bare as any)())).to.eql({ v: 1, __type: name });
        expect(DataSerializerUtils.getMetadata(Bare)!.name).to.equal(name);
        expect(DataSerializerUtils.getRootMetadata(Bare)!.name).to.equal(name);
        function Loose(): void {}
        Object.setPrototypeOf(Loose, null);
        expect(DataSerializerUtils.getMetadata(Loose)).to.equal(undefined);
        expect(DataSerializer.serialize(new (Loose as any)())).to.eql({});
        expect(refusal(() => DataSerializer.deserialize({ __type: name, v: 'x' }))).to.equal('Expected a number, got string at $.v');
        expect(DataSerializerUtils.getRootMetadata(Loose)).to.equal(undefined);
        // an object whose "constructor" is not a function (a parsed document)
        expect(DataSerializerUtils.getMetadata(JSON.parse('{"constructor": {}}'))).to.equal(undefined);
    });
});

describe('DataSerializerUtils', () => {
    it('an undecorated subclass has the metadata of its ancestor but none of its own; members and types as declared', () => {
        const name = freshName('MetaSpecUtils');
        @SerializableObject({ name })
        class Owned {
            @SerializableMember()
            public id?: string;
            @SerializableSetMember(Number)
            public tags?: Set<number>;
            @SerializableMapMember(Number, String)
            public names?: Map<number, string>;
            @SerializableMember({ type: () => Owned })
            public next?: Owned;
            @SerializableSetMember(String, { name: 'l' })
            public labels?: Set<string>;
            @SerializableArrayMember(Number, { name: 'vs' })
            public values?: number[];
        }
        class Sub extends Owned {}
        expect(DataSerializerUtils.getMetadata(Sub)!.name).to.equal(name);
        expect(DataSerializerUtils.getMetadata(new Sub())!.classType).to.equal(Owned);
        expect(DataSerializerUtils.getOwnMetadata(Sub)).to.equal(undefined);
        expect(DataSerializerUtils.getOwnMetadata(new Owned())!.name).to.equal(name);
        expect(DataSerializerUtils.getMemberOptions(Owned, 'missing')).to.equal(undefined);
        expect(DataSerializerUtils.getIdentifierMemberOptions(Owned)).to.equal(undefined);
        const members = DataSerializerUtils.getMetadata(Owned)!.dataMembers;
        expect(members.get('tags')!.type()).to.eql({ ctor: Set, elementType: { ctor: Number } });
        expect(members.get('names')!.type()).to.eql({ ctor: Map, keyType: { ctor: Number }, valueType: { ctor: String } });
        expect(members.get('next')!.type()).to.eql({ ctor: Owned });
        expect(members.get('l')!.key).to.equal('labels');

        const o = DataSerializer.deserialize<Owned>({ __type: name, names: { '1': 'one' }, next: { id: 'b' }, l: ['x'], vs: [2] });
        expect(o.names!.get(1)).to.equal('one');
        expect(o.next).to.be.instanceOf(Owned);
        expect(o.next!.id).to.equal('b');
        expect([...o.labels!]).to.eql(['x']);
        expect(o.values).to.eql([2]);
        expect(DataSerializer.serialize(o)).to.eql({ names: { '1': 'one' }, next: { id: 'b' }, l: ['x'], vs: [2], __type: name });
    });

    it('members registered in code: a type, or member metadata with a JSON key (key or name), a kind and options', () => {
        class Coded {
            public a?: number;
            public b?: number;
            public c?: number;
            public list?: number[];
        }
        const name = freshName('MetaSpecCoded');
        DataSerializer.registerType(Coded, {
            name,
            members: {
                a: Number,
                b: { type: Number, key: 'bk' },
                c: { type: Number, name: 'cn', rdf: 'ex:c' },
                list: { kind: 'array', type: Number },
            },
        });
        const x = DataSerializer.deserialize<Coded>({ __type: name, a: 1, bk: 2, cn: 3, list: [4] });
        expect([x.a, x.b, x.c, x.list]).to.eql([1, 2, 3, [4]]);
        expect(DataSerializer.serialize(x)).to.eql({ a: 1, bk: 2, cn: 3, list: [4], __type: name });
        expect(DataSerializerUtils.getMemberOptions(Coded, 'c')).to.eql({ rdf: 'ex:c' });
        expect(refusal(() => DataSerializer.deserialize({ __type: name, a: 'x' }))).to.equal('Expected a number, got string at $.a');
        expect(refusal(() => DataSerializer.deserialize({ __type: name, a: null }))).to.equal('Expected a number, got null at $.a');
        expect(refusal(() => DataSerializer.deserialize({ __type: name, list: ['x'] }))).to.equal(
            'Expected a number, got string at $.list[0]',
        );
    });

    it('a member registered in code without a type is of type Object', () => {
        class Untyped {}
        DataSerializer.registerType(Untyped, { name: freshName('MetaSpecUntyped'), members: { anything: {} } });
        expect(DataSerializerUtils.getMetadata(Untyped)!.dataMembers.get('anything')!.type()).to.eql({ ctor: Object });
    });

    it('mergeOptions: null replaces and is replaced, an instance is kept as it is, a single target value follows the source array', () => {
        const when = new Date(0);
        const merged = mergeOptions({ a: { x: 1 }, b: null, list: 'a', when: { y: 1 } }, { a: null, b: { z: 2 }, list: ['b'], when });
        expect(merged).to.eql({ a: null, b: { z: 2 }, list: ['b', 'a'], when });
        expect(merged.when).to.equal(when);
    });
});

import { expect } from 'chai';
import {
    DataFrame,
    DataObject,
    LengthUnit,
    NodeData,
    SerializableArrayMember,
    SerializableMember,
    SerializableObject,
    TrajectoryEntry,
    Unit,
} from '@openhps/core';
import { DocumentPathResolver, StorageError } from '../src';
import { defaultIndexes } from '../src/internal/defaultIndexes';
import { defaultTableName, indexName, quoteIdentifier, shortHash } from '../src/internal/naming';
import { hasRegistry, isRegisteredClass, membersOf, resolveType, withSubclasses } from '../src/internal/serializationMetadata';
import { sortInProcess } from '../src/internal/sortInProcess';
import { TestRecord } from './shared/TestRecord';

// The classes are made once, when the file loads: the registry keeps a class for the whole
// process, and Stryker runs these specs again in it.

/** A class without a decorator: its members stay in core's `pending` list. */
class PendingBase {
    @SerializableMember({ type: Number })
    public p?: number;
}

@SerializableObject({ name: 'StorageInternalsFromPending' })
class FromPending extends PendingBase {
    @SerializableMember({ type: String })
    public q?: string;
}

@SerializableObject({ name: 'StorageInternalsBase' })
class IBase {
    @SerializableMember({ type: Number })
    public a?: number;
    @SerializableMember({ type: String, name: 'bKey' })
    public b?: string;
}

@SerializableObject({ name: 'StorageInternalsSub' })
class ISub extends IBase {
    @SerializableMember({ type: String })
    public c?: string;
    // declared again without a name: the subclass stores it under "b"
    @SerializableMember({ type: String })
    public b?: string;
}

/** Accessors of every kind next to their members. */
@SerializableObject({ name: 'StorageInternalsAccessors' })
class Accessors {
    @SerializableMember({ type: Number, name: 'plain' })
    public _plain?: number;
    @SerializableMember({ type: Number, name: 'withDefault' })
    public _withDefault?: number;
    @SerializableMember({ type: Number, name: 'computed' })
    public _computed?: number;
    @SerializableMember({ type: Number, name: 'copied' })
    public _copied?: number;
    @SerializableMember({ type: Number, name: 'throws' })
    public _throws?: number;
    @SerializableMember({ type: Number, name: 'tidied' })
    public _tidied?: number;
    @SerializableMember({ type: Number, name: 'noAccessor' })
    public _noAccessor?: number;
    @SerializableMember({ type: Number, name: 'method' })
    public _method?: number;
    /** plain data, an array of plain data, a unit, a unit's base class, a class that is not registered */
    @SerializableMember({ type: Object })
    public data?: any;
    @SerializableArrayMember(Object)
    public list?: any[];
    @SerializableMember({ type: LengthUnit })
    public unit?: LengthUnit;
    @SerializableMember({ type: Unit })
    public baseUnit?: Unit;
    @SerializableMember({ type: PendingBase })
    public pending?: PendingBase;
    @SerializableMember({ type: Boolean })
    public flag?: boolean;
    @SerializableMember({ type: String })
    public text?: string;
    @SerializableMember({ type: () => IBase })
    public thunked?: IBase;

    public get plain(): number | undefined {
        return this._plain;
    }
    public get withDefault(): number {
        return this._withDefault ?? 1;
    }
    public get computed(): number {
        return 7;
    }
    /** undefined stays undefined, anything else is a copy */
    public get copied(): string | undefined {
        return this._copied === undefined ? undefined : String(this._copied);
    }
    public get throws(): number | undefined {
        if (!(this instanceof Accessors) || !Object.prototype.hasOwnProperty.call(this, '_computed')) throw new Error('not constructed');
        return this._throws;
    }
    /** returns the field unchanged, after writing it back (a getter that normalises in place) */
    public get tidied(): number | undefined {
        this._tidied = this._tidied ?? undefined;
        return this._tidied;
    }
    public method(): number | undefined {
        return this._method;
    }
    public get notAMember(): number {
        return 1;
    }

    constructor() {
        this._computed = undefined;
    }
}

/** A subclass: the accessors are inherited from its base's prototype. */
@SerializableObject({ name: 'StorageInternalsAccessorsSub' })
class AccessorsSub extends Accessors {}

/** Three subclasses of one base that disagree about members the base does not have. */
@SerializableObject({ name: 'StorageInternalsFamily' })
class Family {
    @SerializableMember({ type: String })
    public uid?: string;
}
@SerializableObject({ name: 'StorageInternalsFamilyA' })
class FamilyA extends Family {
    @SerializableMember({ type: Number, name: 'c1' })
    public c?: number;
    @SerializableMember({ type: Number })
    public d?: number;
    @SerializableMember({ type: Number })
    public onlyA?: number;
    public get g(): number {
        return 1;
    }
}
@SerializableObject({ name: 'StorageInternalsFamilyB' })
class FamilyB extends Family {
    @SerializableMember({ type: Number, name: 'c2' })
    public c?: number;
    @SerializableMember({ type: Object })
    public d?: any;
    @SerializableMember({ type: Number })
    public g?: number;
}

/** A member decorated by hand, without a type (no design metadata either): plain data. */
class Loose {
    public loose?: any;
}
SerializableMember()(Loose.prototype, 'loose');
SerializableObject({ name: 'StorageInternalsLoose' })(Loose);

const REGISTRY_KEY = Symbol.for('@openhps/core/serialization.registry');

/** Run `fn` with core's registry replaced by `value` (restored afterwards). */
function withRegistry<T>(value: unknown, fn: () => T): T {
    const g = globalThis as any;
    const saved = g[REGISTRY_KEY];
    g[REGISTRY_KEY] = value;
    try {
        return fn();
    } finally {
        g[REGISTRY_KEY] = saved;
    }
}

function named(name: string | undefined): Function {
    const f = function () {};
    Object.defineProperty(f, 'name', { value: name });
    return f;
}

describe('storage internals: naming', () => {
    it('defaultTableName: the registered type name in snake case, else the class name', () => {
        expect(defaultTableName(DataObject)).to.equal('data_object');
        expect(defaultTableName(TestRecord)).to.equal('storage_test_record'); // registered as StorageTestRecord
        expect(defaultTableName(named('HTTPServer'))).to.equal('http_server');
        expect(defaultTableName(named('ABCDef'))).to.equal('abc_def');
        expect(defaultTableName(named('Vec3D'))).to.equal('vec3_d');
        expect(defaultTableName(named('Foo$$Bar'))).to.equal('foo_bar');
        expect(defaultTableName(named('Foo$Bar'))).to.equal('foo_bar');
        expect(defaultTableName(named('__Foo__'))).to.equal('foo');
        expect(defaultTableName(named('$$'))).to.equal('document');
        expect(defaultTableName(named(''))).to.equal('document');
        expect(defaultTableName(named(undefined))).to.equal('document');
    });

    it('quoteIdentifier: letters, digits and _ (not first a digit), 1 to 63 characters', () => {
        expect(quoteIdentifier('a')).to.equal('"a"');
        expect(quoteIdentifier('_x9')).to.equal('"_x9"');
        expect(quoteIdentifier('a'.repeat(63))).to.equal(`"${'a'.repeat(63)}"`);
        for (const bad of ['', '1abc', '-abc', 'abc-', 'a b', 'a"b', 'a'.repeat(64), 'é']) {
            expect(() => quoteIdentifier(bad), bad)
                .to.throw(StorageError, `Invalid table name ${JSON.stringify(bad)}: use letters, digits and _ (at most 63)`)
                .with.property('code', 'SCHEMA');
        }
        expect(() => quoteIdentifier(12 as any)).to.throw(StorageError, 'Invalid table name 12:');
        expect(() => quoteIdentifier(undefined as any, 'schema')).to.throw(StorageError, 'Invalid schema name undefined:');
        expect(() => quoteIdentifier('1x', 'index')).to.throw(StorageError, 'Invalid index name "1x":');
    });

    it('shortHash: FNV-1a (32 bits) in base 36', () => {
        // the published FNV-1a test vectors
        expect(shortHash('')).to.equal((0x811c9dc5).toString(36));
        expect(shortHash('a')).to.equal((0xe40c292c).toString(36));
        expect(shortHash('foobar')).to.equal((0xbf9cf968).toString(36));
        expect(shortHash('foobar')).to.equal('1h5yxyg');
    });

    it('indexName: <table>_<keys>_<hash of the keys>, at most 62 characters', () => {
        expect(indexName('data_object', [['position', 'timestamp']])).to.equal('data_object_position_timestamp_1fzqfxc');
        expect(indexName('traj', [['objectUID'], ['timestamp']])).to.equal('traj_objectUID__timestamp_eopk3c');
        expect(indexName('t', [['a$b', 'c']])).to.equal('t_a_b_c_1i7bxcr');
        const long = indexName('t', [['x'.repeat(70)]]);
        expect(long).to.equal(`t_${'x'.repeat(53)}_6pglpp`);
        expect(long).to.have.length(62);
    });
});

describe('storage internals: default indexes and the in-process sort', () => {
    it('defaultIndexes: the paths core queries, per data type and its subclasses', () => {
        class MyObject extends DataObject {}
        class MyFrame extends DataFrame {}
        class MyEntry extends TrajectoryEntry {}
        class MyNodeData extends NodeData {}
        expect(defaultIndexes(DataObject)).to.deep.equal(['displayName', 'parentUID', 'position.timestamp']);
        expect(defaultIndexes(MyObject)).to.deep.equal(['displayName', 'parentUID', 'position.timestamp']);
        expect(defaultIndexes(DataFrame)).to.deep.equal(['createdTimestamp']);
        expect(defaultIndexes(MyFrame)).to.deep.equal(['createdTimestamp']);
        expect(defaultIndexes(TrajectoryEntry)).to.deep.equal([['objectUID', 'timestamp']]);
        expect(defaultIndexes(MyEntry)).to.deep.equal([['objectUID', 'timestamp']]);
        expect(defaultIndexes(NodeData)).to.deep.equal(['nodeUID']);
        expect(defaultIndexes(MyNodeData)).to.deep.equal(['nodeUID']);
        expect(defaultIndexes(TestRecord)).to.deep.equal([]);
    });

    it('sortInProcess: a stable sort on several keys that leaves its input as it was', () => {
        const values = [
            { k: 2, j: 'b', id: 1 },
            { k: 1, j: 'z', id: 2 },
            { k: 2, j: 'a', id: 3 },
            { k: 1, j: 'z', id: 4 },
        ];
        expect(sortInProcess(values, [['k', 1], ['j', -1]]).map((v) => v.id)).to.deep.equal([2, 4, 1, 3]);
        expect(values.map((v) => v.id)).to.deep.equal([1, 2, 3, 4]);
    });
});

describe('storage internals: reading core serialisation registry', () => {
    it('membersOf: inherited members first, a subclass declaration replaces its base one, pending members count', () => {
        expect(membersOf(IBase).map((m) => [m.prop, m.key])).to.deep.equal([
            ['a', 'a'],
            ['b', 'bKey'],
        ]);
        expect(membersOf(ISub).map((m) => [m.prop, m.key])).to.deep.equal([
            ['a', 'a'],
            ['b', 'b'],
            ['c', 'c'],
        ]);
        expect(membersOf(FromPending).map((m) => m.prop)).to.deep.equal(['p', 'q']);
        expect(membersOf(class {})).to.deep.equal([]);
        // a constructor whose prototype chain was cut ends the walk at null
        const cut = function () {};
        Object.setPrototypeOf(cut, null);
        expect(membersOf(cut)).to.deep.equal([]);
    });

    it('withSubclasses: the class first, then its registered subclasses', () => {
        expect(withSubclasses(IBase)).to.deep.equal([IBase, ISub]);
        expect(withSubclasses(ISub)).to.deep.equal([ISub]);
        expect(withSubclasses(Family)).to.deep.equal([Family, FamilyA, FamilyB]);
    });

    it('isRegisteredClass and resolveType', () => {
        expect(hasRegistry()).to.equal(true);
        expect(isRegisteredClass(IBase)).to.equal(true);
        expect(isRegisteredClass(PendingBase)).to.equal(false);
        expect(resolveType(undefined)).to.equal(undefined);
        expect(resolveType(Number)).to.equal(Number);
        expect(resolveType(IBase)).to.equal(IBase);
        expect(resolveType(() => IBase)).to.equal(IBase);
    });

    it('without a readable registry: nothing is registered, paths are taken literally unless _-prefixed', () => {
        const broken = [undefined, { byCtor: new Map() }, { pending: new Map() }, { byCtor: {}, pending: new Map() }, { byCtor: new Map(), pending: {} }];
        for (const reg of broken) {
            withRegistry(reg, () => {
                expect(hasRegistry(), JSON.stringify(reg)).to.equal(false);
                expect(isRegisteredClass(DataObject)).to.equal(false);
                expect(membersOf(DataObject)).to.deep.equal([]);
                expect(withSubclasses(IBase)).to.deep.equal([IBase]);
                const r = new DocumentPathResolver(DataObject);
                expect(r.resolve('position.x')).to.deep.equal(['position', 'x']);
                expect(r.resolve('a_.b_')).to.deep.equal(['a_', 'b_']);
                expect(r.resolve('position._x')).to.equal(undefined);
                expect(r.resolve('_position.x')).to.equal(undefined);
                expect(r.resolve('a.b-c')).to.equal(undefined);
            });
        }
        expect(hasRegistry()).to.equal(true);
    });
});

describe('DocumentPathResolver (a fresh resolver per test: it caches its answers)', () => {
    it('members by property name, by key through an accessor that returns the field, inherited accessors', () => {
        for (const type of [Accessors, AccessorsSub]) {
            const r = new DocumentPathResolver(type);
            expect(r.resolve('_plain'), type.name).to.deep.equal(['plain']);
            expect(r.resolve('plain')).to.deep.equal(['plain']);
            expect(r.resolve('_withDefault')).to.deep.equal(['withDefault']);
            expect(r.resolve('tidied')).to.deep.equal(['tidied']);
            expect(r.resolve('flag')).to.deep.equal(['flag']);
            expect(r.resolve('text')).to.deep.equal(['text']);
        }
    });

    it('accessors and keys the live object shows differently stay in process', () => {
        const r = new DocumentPathResolver(Accessors);
        expect(r.resolve('withDefault')).to.equal(undefined); // a default for a missing field
        expect(r.resolve('computed')).to.equal(undefined); // ignores its field
        expect(r.resolve('copied')).to.equal(undefined); // undefined for undefined, but a copy otherwise
        expect(r.resolve('throws')).to.equal(undefined); // throws on a bare instance
        expect(r.resolve('noAccessor')).to.equal(undefined); // a key without an accessor: the live object has no such property
        expect(r.resolve('method')).to.equal(undefined);
        expect(r.resolve('notAMember')).to.equal(undefined);
        expect(r.resolve('nonexistent')).to.equal(undefined);
        expect(r.resolve('constructor')).to.equal(undefined);
    });

    it('below a member: plain data literally, a unit only by its name, scalars and arrays end the path', () => {
        const r = new DocumentPathResolver(Accessors);
        expect(r.resolve('data.a.b')).to.deep.equal(['data', 'a', 'b']);
        expect(r.resolve('data.x_')).to.deep.equal(['data', 'x_']);
        expect(r.resolve('data._x')).to.equal(undefined);
        expect(r.resolve('loose')).to.equal(undefined); // not a member of Accessors
        expect(r.resolve('unit.name')).to.deep.equal(['unit', 'name']);
        expect(r.resolve('unit._name')).to.equal(undefined);
        expect(r.resolve('unit.x')).to.equal(undefined);
        expect(r.resolve('unit.name.length')).to.equal(undefined);
        expect(r.resolve('baseUnit.name')).to.deep.equal(['baseUnit', 'name']);
        expect(r.resolve('baseUnit._name')).to.equal(undefined);
        expect(r.resolve('flag.x')).to.equal(undefined);
        expect(r.resolve('text.length')).to.equal(undefined);
        expect(r.resolve('text.name')).to.equal(undefined); // a string has no stored name, as a unit has
        expect(r.resolve('flag.name')).to.equal(undefined);
        expect(r.resolve('_plain.x')).to.equal(undefined);
        expect(r.resolve('list')).to.deep.equal(['list']);
        expect(r.resolve('list.x')).to.equal(undefined);
        expect(r.resolve('pending')).to.deep.equal(['pending']);
        expect(r.resolve('pending.p')).to.equal(undefined); // PendingBase is not registered
        expect(r.resolve('thunked.a')).to.deep.equal(['thunked', 'a']);
        expect(r.resolve('thunked.b')).to.equal(undefined); // bKey in IBase, b in ISub
        expect(r.resolve('thunked.bKey')).to.equal(undefined);
        expect(new DocumentPathResolver(Loose).resolve('loose.a.b')).to.deep.equal(['loose', 'a', 'b']);
        expect(new DocumentPathResolver(LengthUnit).resolve('name')).to.deep.equal(['name']);
    });

    it('a class that is not registered is plain data; odd characters are never resolved', () => {
        const plain = new DocumentPathResolver(class Unregistered {});
        expect(plain.resolve('a.b')).to.deep.equal(['a', 'b']);
        expect(plain.resolve('a._b')).to.equal(undefined);
        const records = new DocumentPathResolver(TestRecord);
        expect(records.resolve('data.b-c')).to.equal(undefined);
        expect(records.resolve("uid') OR 1=1 --")).to.equal(undefined);
        expect(records.resolve('data.0')).to.equal(undefined);
        expect(records.resolve('n.x')).to.equal(undefined);
        expect(records.resolve('name')).to.deep.equal(['name']);
        expect(records.resolve('tags')).to.deep.equal(['tags']);
        expect(records.resolve('tags.length')).to.equal(undefined);
    });

    it('a data object: the position getter, the renamed member, its unit', () => {
        const r = new DocumentPathResolver(DataObject);
        expect(r.resolve('position.x')).to.deep.equal(['position', 'x']);
        expect(r.resolve('_position.x')).to.deep.equal(['position', 'x']);
        expect(r.resolve('position.unit.name')).to.deep.equal(['position', 'unit', 'name']);
        expect(r.resolve('position.unit._name')).to.equal(undefined);
        expect(r.resolve('relativeObjectUIDs')).to.equal(undefined);
        expect(r.resolve('position.accuracy.value')).to.equal(undefined);
    });

    it('subclasses: a member only one has resolves; members the subclasses disagree on do not', () => {
        const r = new DocumentPathResolver(Family);
        expect(r.resolve('uid')).to.deep.equal(['uid']);
        expect(r.resolve('onlyA')).to.deep.equal(['onlyA']);
        expect(r.resolve('c')).to.equal(undefined); // keys c1 and c2
        expect(r.resolve('d')).to.equal(undefined); // a number in one, plain data in the other
        expect(r.resolve('g')).to.equal(undefined); // a computed getter in one, a member in the other
        expect(new DocumentPathResolver(FamilyB).resolve('g')).to.deep.equal(['g']);
        expect(new DocumentPathResolver(FamilyA).resolve('c')).to.deep.equal(['c1']);
        expect(new DocumentPathResolver(FamilyB).resolve('d.x')).to.deep.equal(['d', 'x']);
    });

    it('answers a path again from its cache, and the same way', () => {
        const r = new DocumentPathResolver(DataObject);
        const first = r.resolve('position.x');
        expect(r.resolve('position.x')).to.equal(first);
        for (let i = 0; i < 1100; i++) expect(r.resolve(`displayName${i}`)).to.equal(undefined);
        expect(r.resolve('position.x')).to.deep.equal(['position', 'x']);
    });
});

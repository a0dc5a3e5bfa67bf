import { expect } from 'chai';
import {
    DataSerializer,
    DeserializationError,
    SerializableObject,
    SerializableMember,
    SerializableArrayMember,
    LengthUnit,
    AngleUnit,
    Unit,
    DataObject,
    SerializationError,
} from '../../src';

@SerializableObject({ name: 'MemberTypesProbe' })
class Probe {
    @SerializableMember() flag?: boolean;
    @SerializableMember() label?: string;
    @SerializableMember() count?: number;
    @SerializableMember() length?: LengthUnit;
    @SerializableMember() object?: DataObject;
    @SerializableArrayMember(Number) values?: number[];
}

/** The error a document gives, as `path: message`. */
function problem(doc: unknown): string {
    try {
        DataSerializer.deserialize(doc as any, Probe);
    } catch (e) {
        expect(e).to.be.instanceOf(DeserializationError);
        return `${(e as DeserializationError).path}: ${(e as Error).message}`;
    }
    return 'accepted';
}

describe('DataSerializer: a document member of the wrong JSON type is a DeserializationError at its path', () => {
    const base = { __type: 'MemberTypesProbe' };

    it('booleans, strings and numbers are exactly those JSON types', () => {
        expect(problem({ ...base, flag: 'true' })).to.equal('$.flag: Expected a boolean, got string at $.flag');
        expect(problem({ ...base, flag: 1 })).to.equal('$.flag: Expected a boolean, got number at $.flag');
        expect(problem({ ...base, label: 5 })).to.equal('$.label: Expected a string, got number at $.label');
        expect(problem({ ...base, label: ['a'] })).to.equal('$.label: Expected a string, got array at $.label');
        expect(problem({ ...base, count: '5' })).to.equal('$.count: Expected a number, got string at $.count');
        expect(problem({ ...base, count: null })).to.equal('$.count: Expected a number, got null at $.count');
        const ok = DataSerializer.deserialize<Probe>({ ...base, flag: false, label: '', count: 0 } as any, Probe);
        expect([ok.flag, ok.label, ok.count]).to.deep.equal([false, '', 0]);
    });

    it('a unit member takes { name } of a registered unit of its kind', () => {
        expect(problem({ ...base, length: 'meter' })).to.equal('$.length: Expected a unit { name } at $.length');
        expect(problem({ ...base, length: { name: 3 } })).to.equal('$.length: Expected a unit { name } at $.length');
        expect(problem({ ...base, length: { name: 'parsec-ish' } })).to.equal('$.length: Unknown unit "parsec-ish" at $.length');
        expect(problem({ ...base, length: { name: AngleUnit.DEGREE.name } })).to.match(/^\$\.length: Unit "degree" is not a /);
        const ok = DataSerializer.deserialize<Probe>({ ...base, length: { name: 'centimeter' } } as any, Probe);
        expect(ok.length).to.equal(LengthUnit.CENTIMETER);
        expect(ok.length).to.be.instanceOf(Unit);
    });

    it('an object member is an object of its class, not a scalar or an array', () => {
        expect(problem({ ...base, object: 'abc' })).to.equal('$.object: Expected an object of type DataObject, got string at $.object');
        expect(problem({ ...base, object: [] })).to.equal('$.object: Expected an object of type DataObject, got array at $.object');
        expect(problem({ ...base, values: [1, 'x'] })).to.equal('$.values[1]: Expected a number, got string at $.values[1]');
        const ok = DataSerializer.deserialize<Probe>({ ...base, values: [1, 2] } as any, Probe);
        expect(ok.values).to.deep.equal([1, 2]);
    });
});

@SerializableObject({ name: 'PlainDataProbe' })
class PlainProbe {
    @SerializableMember() extra?: any;
    @SerializableArrayMember(DataObject) objects?: DataObject[];
}

@SerializableObject({ name: 'ProbeSubObject' })
class SubObject extends DataObject {}

describe('DataSerializer: plain data in an untyped member, and elements of a typed array', () => {
    it('Maps become objects, Sets arrays, Dates ISO strings, bigints strings; functions are left out', () => {
        const p = new PlainProbe();
        const when = new Date(Date.UTC(2026, 11, 21, 3, 0, 0));
        p.extra = {
            m: new Map<string, unknown>([
                ['a', 1],
                ['b', new Set([2, 3])],
            ]),
            when,
            big: BigInt(12),
            f: () => 1,
            n: null,
        };
        const json = DataSerializer.serialize(p) as any;
        expect(json).to.deep.equal({
            __type: 'PlainDataProbe',
            extra: { m: { a: 1, b: [2, 3] }, when: '2026-12-21T03:00:00.000Z', big: '12', n: null },
        });
    });

    it('a cycle in plain data is a SerializationError; the same object twice is not a cycle', () => {
        const p = new PlainProbe();
        const shared = { x: 1 };
        p.extra = { a: shared, b: shared, list: [shared, shared] };
        expect((DataSerializer.serialize(p) as any).extra).to.deep.equal({ a: { x: 1 }, b: { x: 1 }, list: [{ x: 1 }, { x: 1 }] });
        const cyclic: any = { name: 'loop' };
        cyclic.self = { back: cyclic };
        p.extra = cyclic;
        expect(() => DataSerializer.serialize(p)).to.throw(SerializationError, 'Cycle detected while serialising plain data');
    });

    it('elements of the declared class carry no __type, those of a subclass do', () => {
        const p = new PlainProbe();
        p.objects = [new DataObject('plain'), new SubObject('sub')];
        const json = DataSerializer.serialize(p) as any;
        expect(json.objects[0].__type).to.equal(undefined);
        expect(json.objects[0].uid).to.equal('plain');
        expect(json.objects[1].__type).to.equal('ProbeSubObject');
        const back = DataSerializer.deserialize<PlainProbe>(json);
        expect(back.objects![0]).to.be.instanceOf(DataObject).and.not.instanceOf(SubObject);
        expect(back.objects![1]).to.be.instanceOf(SubObject);
    });
});

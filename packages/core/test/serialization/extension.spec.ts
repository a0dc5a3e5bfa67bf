import { expect } from 'chai';
import {
    DataSerializer,
    DataSerializerUtils,
    DeserializationError,
    SerializableMember,
    SerializableArrayMember,
    SerializableMemberFunction,
    SerializableObject,
    SerializationError,
} from '../../src';
import { freshName } from './helpers';

// The serialisation-extension API that modules such as an RDF mapper use: merged decorator
// options, introspection, custom (de)serialisers, unregistering, clashing names.

@SerializableObject({ name: 'ExtSensor', rdf: { type: ['sosa:Sensor'], prefix: 'ex' } })
class ExtSensor {
    @SerializableMember({ rdf: { predicate: ['rdfs:label'] }, primaryKey: true })
    label!: string;
    @SerializableArrayMember(Number)
    readings!: number[];
}

@SerializableObject({ name: 'ExtThermometer', rdf: { type: ['ssn:Thermometer'] } })
class ExtThermometer extends ExtSensor {
    @SerializableMember(Number)
    offset!: number;
}

class Celsius {
    constructor(public degrees: number) {}
}
DataSerializer.registerType(Celsius, {
    name: 'ExtCelsius',
    serializer: (c) => ({ c: c.degrees }),
    deserializer: (json) => new Celsius(json.c),
});

@SerializableObject({ name: 'ExtReading' })
class ExtReading {
    @SerializableMember(Celsius)
    temperature!: Celsius;
    @SerializableMember({ type: Date, serializer: (d: Date) => d.getTime(), deserializer: (ms: number) => new Date(ms) })
    at!: Date;
}

describe('serialisation extension API', () => {
    it('merges class options over the class chain: arrays concatenate (own first), nested objects merge, values override', () => {
        const meta = DataSerializerUtils.getMetadata(ExtThermometer)!;
        expect(meta.name).to.equal('ExtThermometer');
        expect(meta.options.rdf.type).to.deep.equal(['ssn:Thermometer', 'sosa:Sensor']);
        expect(meta.options.rdf.prefix).to.equal('ex');
        expect(DataSerializerUtils.getMetadata(new ExtSensor())!.options.rdf.type).to.deep.equal(['sosa:Sensor']);
        expect(DataSerializerUtils.getRootMetadata(ExtThermometer)!.classType).to.equal(ExtSensor);
        expect(Array.from(DataSerializerUtils.getRootMetadata(ExtThermometer)!.knownTypes)).to.have.members([ExtSensor, ExtThermometer]);
    });

    it('lists members with their merged options and types; a later decoration adds options and keeps the type', () => {
        SerializableMember({ rdf: { predicate: ['schema:name'] } })(ExtThermometer.prototype, 'label');
        const sensor = DataSerializerUtils.getMetadata(ExtSensor)!;
        const thermo = DataSerializerUtils.getMetadata(ExtThermometer)!;
        expect(sensor.dataMembers.get('label')!.options.rdf.predicate).to.deep.equal(['rdfs:label']);
        expect(thermo.dataMembers.get('label')!.options.rdf.predicate).to.deep.equal(['schema:name', 'rdfs:label']);
        expect(thermo.dataMembers.get('label')!.options.primaryKey).to.equal(true);
        expect(thermo.dataMembers.get('readings')!.type()).to.deep.equal({ ctor: Array, elementType: { ctor: Number } });
        expect(thermo.dataMembers.get('offset')!.type().ctor).to.equal(Number);
        expect(DataSerializerUtils.getIdentifierMemberOptions(ExtSensor)!.primaryKey).to.equal(true);
        expect(DataSerializerUtils.getOwnMetadata(class Unregistered {})).to.equal(undefined);
        // the later decoration changed options, not data: the array member still round-trips as numbers
        const t = new ExtThermometer();
        t.label = 't1';
        t.readings = [20.5, 21];
        t.offset = -0.25;
        const copy = DataSerializer.deserialize<ExtThermometer>(DataSerializer.serialize(t));
        expect(copy).to.be.instanceOf(ExtThermometer);
        expect(copy.readings).to.deep.equal([20.5, 21]);
        expect(copy.offset).to.equal(-0.25);
    });

    it('uses a registered serializer/deserializer at the top level and inside members, and member-level ones', () => {
        const r = new ExtReading();
        r.temperature = new Celsius(21.5);
        r.at = new Date(1700000000000);
        const json = DataSerializer.serialize(r);
        expect(json).to.deep.equal({ temperature: { c: 21.5 }, at: 1700000000000, __type: 'ExtReading' });
        expect(DataSerializer.serialize(new Celsius(-3))).to.deep.equal({ c: -3, __type: 'ExtCelsius' });
        const copy = DataSerializer.deserialize<ExtReading>(json);
        expect(copy.temperature).to.be.instanceOf(Celsius);
        expect(copy.temperature.degrees).to.equal(21.5);
        expect(copy.at.getTime()).to.equal(1700000000000);
        expect(DataSerializer.deserialize<Celsius>({ c: 4, __type: 'ExtCelsius' }).degrees).to.equal(4);
    });

    it('a custom deserializer that returns another class is a DeserializationError; forbidden keys are still rejected', () => {
        class Bad {}
        const bad = freshName('ExtBad');
        DataSerializer.registerType(Bad, { name: bad, deserializer: () => ({ not: 'a Bad' }) as any });
        expect(() => DataSerializer.deserialize({ __type: bad })).to.throw(DeserializationError, /returned another type/);
        expect(() => DataSerializer.deserialize(JSON.parse('{"__type":"ExtCelsius","c":1,"__proto__":{"x":1}}'))).to.throw(
            DeserializationError,
            /Forbidden key/,
        );
    });

    it('unregisterType takes a class out of the name lookup: its documents are rejected, its instances still serialise', () => {
        const s = new ExtSensor();
        s.label = 'a';
        DataSerializer.unregisterType(ExtSensor);
        try {
            expect(DataSerializer.findTypeByName('ExtSensor')).to.equal(undefined);
            const json = DataSerializer.serialize(s);
            expect(json).to.deep.equal({ label: 'a', __type: 'ExtSensor' });
            expect(() => DataSerializer.deserialize(json)).to.throw(DeserializationError, /Unknown type "ExtSensor"/);
            DataSerializer.unregisterType(ExtSensor); // twice is harmless
        } finally {
            DataSerializer.registerType(ExtSensor);
        }
        expect(DataSerializer.findTypeByName('ExtSensor')).to.equal(ExtSensor);
        expect(DataSerializer.deserialize<ExtSensor>({ label: 'b', __type: 'ExtSensor' }).label).to.equal('b');
    });

    it('a second, different class under a taken name is a SerializationError at registration', () => {
        expect(() => {
            @SerializableObject({ name: 'ExtSensor' })
            class Other {
                @SerializableMember(Number) a!: number;
            }
            return Other;
        }).to.throw(SerializationError, /"ExtSensor" is already registered by another class/);
        expect(DataSerializer.findTypeByName('ExtSensor')).to.equal(ExtSensor);
    });

    it('an undecorated subclass is written as its registered ancestor; undeclared properties are not data', () => {
        class Plain extends ExtSensor {
            username = 'secret';
        }
        const p = new Plain();
        p.label = 'x';
        expect(DataSerializer.serialize(p)).to.deep.equal({ label: 'x', __type: 'ExtSensor' });
    });

    it('a number member holding something else is a SerializationError', () => {
        const t = new ExtThermometer();
        (t as any).offset = { not: 'a number' };
        expect(() => DataSerializer.serialize(t)).to.throw(SerializationError, /offset: expected a number/);
    });

    it('clone copies through the serialised form, also as a super class', () => {
        const t = new ExtThermometer();
        t.label = 'c';
        t.offset = 1.5;
        const asSensor = DataSerializer.clone(t, ExtSensor);
        expect(asSensor.constructor).to.equal(ExtSensor);
        expect(asSensor.label).to.equal('c');
        expect((asSensor as any).offset).to.equal(undefined);
        expect(DataSerializer.clone(t)).to.deep.equal(t);
    });

    it('SerializableMemberFunction: a function is never read from a document; the object keeps its class function', () => {
        const name = freshName('ExtRule');
        @SerializableObject({ name })
        class Rule {
            @SerializableMemberFunction()
            test = (x: number): boolean => x > 2;
        }
        const json = DataSerializer.serialize(new Rule());
        expect(json).to.deep.equal({ __type: name });
        expect(DataSerializer.deserialize<Rule>(json).test(3)).to.equal(true);
        let evaluated = false;
        (globalThis as any).__extSpecEvaluated = () => (evaluated = true);
        expect(() => DataSerializer.deserialize({ __type: name, test: '(() => globalThis.__extSpecEvaluated())()' })).to.throw(
            DeserializationError,
        );
        expect(evaluated).to.equal(false);
        delete (globalThis as any).__extSpecEvaluated;
    });
});

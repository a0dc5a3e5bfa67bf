import { expect } from 'chai';
import { DataSerializer, SerializableObject, SerializableMember, SerializationError, OpenHPSError } from '../../src';

@SerializableObject({ name: 'DecoratorsSpecPair' })
class Pair {
    @SerializableMember(String)
    public first!: string;
    @SerializableMember(String)
    public second!: string;
    @SerializableMember(Number, { name: 'v' })
    public value!: number;
}

describe('@SerializableMember decorator arguments', () => {
    it('a constructor argument is the member type, not its JSON key: two String members round-trip', () => {
        const pair = new Pair();
        pair.first = 'one';
        pair.second = 'two';
        pair.value = 3;
        const json = DataSerializer.serialize(pair) as Record<string, unknown>;
        expect(json).to.deep.equal({ first: 'one', second: 'two', v: 3, __type: 'DecoratorsSpecPair' });
        const back = DataSerializer.deserialize<Pair>(json);
        expect(back).to.be.instanceOf(Pair);
        expect([back.first, back.second, back.value]).to.deep.equal(['one', 'two', 3]);
    });

    it('two members of one class with the same JSON key are a SerializationError at decoration time', () => {
        const declare = () => {
            class Clash {
                @SerializableMember({ name: 'k' })
                public a!: string;
                @SerializableMember({ name: 'k' })
                public b!: string;
            }
            return Clash;
        };
        expect(declare).to.throw(SerializationError, /Clash\.b and Clash\.a have one JSON key "k"/);
        expect(declare).to.throw(OpenHPSError);
    });

    it("a subclass member that takes an inherited member's JSON key is an error too", () => {
        class Base {
            @SerializableMember(String)
            public label!: string;
        }
        const declare = () => {
            class Child extends Base {
                @SerializableMember({ type: String, name: 'label' })
                public other!: string;
            }
            return Child;
        };
        expect(declare).to.throw(SerializationError, /JSON key "label"/);
    });
});

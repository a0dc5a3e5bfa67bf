import { expect } from 'chai';
import {
    DataSerializer,
    DataObject,
    DataFrame,
    Absolute2DPosition,
    Absolute3DPosition,
    LengthUnit,
    LinearVelocity,
    AngularVelocity,
    Orientation,
    DeserializationError,
    SerializableObject,
    SerializableMember,
    SerializableArrayMember,
    SerializableMapMember,
    SerializableSetMember,
    RelativeDistance,
    ReferenceSpace,
    GeographicalPosition,
    Accuracy2D,
    SensorObject,
} from '../../src';
import { freshName } from './helpers';

// the paper's listing "Serialised DataObject", verbatim
const PAPER_JSON = `{
	"createdTimestamp":1606501972983302,
	"uid":"8865727c-7c98-4a8d-a33c-506d2650e59d",
	"position":{
		"x":-4.07093248547983,
		"y":55.59130128032057,
		"timestamp":1606502001594449,
		"velocity":{
			"linear":{
				"x":-0.27608249684331726,
				"y":0.3606549076013354,
				"z":0.013291033512841348
			},
			"angular":{
				"x":-3.9937982517329886,
				"y":0.2311694373502423,
				"z":-0.5070813464456928
			}
		},
		"orientation":{
			"x":-0.09754179767548248,
			"y":0.15388368786071302,
			"z":0.04266920115206052,
			"w":0.9823363719162936
		},
		"unit":{
			"name":"centimeter"
		},
		"referenceSpaceUID":"5582d63d-c7af-4624-9fed-6ce0d9036f62",
		"accuracyUnit":{
			"name":"meter"
		},
		"__type":"Absolute2DPosition"
	},
	"relativePositions":[],
	"__type":"DataObject"
}`;

@SerializableObject({ name: 'TestBeacon' })
class TestBeacon extends DataObject {
    @SerializableMember()
    public txPower!: number;
    @SerializableArrayMember(Number)
    public history: number[] = [];
    @SerializableMapMember(String, Absolute3DPosition)
    public anchors: Map<string, Absolute3DPosition> = new Map();
    @SerializableSetMember(String)
    public tags: Set<string> = new Set();
    @SerializableMember()
    public calibrated!: boolean;
}

describe('DataSerializer', () => {
    it("reads the paper's serialised DataObject and writes it back with the same keys", () => {
        const object = DataSerializer.parse<DataObject>(PAPER_JSON);
        expect(object).to.be.instanceOf(DataObject);
        expect(object.uid).to.equal('8865727c-7c98-4a8d-a33c-506d2650e59d');
        const p = object.position as Absolute2DPosition;
        expect(p).to.be.instanceOf(Absolute2DPosition);
        expect(p.x).to.equal(-4.07093248547983);
        expect(p.unit).to.equal(LengthUnit.CENTIMETER);
        expect(p.accuracyUnit).to.equal(LengthUnit.METER);
        expect(p.velocity.linear).to.be.instanceOf(LinearVelocity);
        expect(p.velocity.angular).to.be.instanceOf(AngularVelocity);
        expect(p.velocity.angular.z).to.equal(-0.5070813464456928);
        expect(p.orientation).to.be.instanceOf(Orientation);
        expect(p.orientation!.w).to.equal(0.9823363719162936);
        expect(p.timestamp).to.equal(1606502001594449);

        const json = DataSerializer.serialize(object);
        const paper = JSON.parse(PAPER_JSON);
        const keys = (o: any): string[] => Object.keys(o).sort();
        for (const k of keys(paper)) expect(json, `key ${k}`).to.have.property(k);
        for (const k of keys(paper.position)) expect(json.position, `position.${k}`).to.have.property(k);
        expect(json.__type).to.equal('DataObject');
        expect(json.position.__type).to.equal('Absolute2DPosition');
        expect(json.position.unit).to.deep.equal({ name: 'centimeter' });
        expect(json.position.accuracyUnit).to.deep.equal({ name: 'meter' });
        expect(json.position.velocity).to.deep.equal(paper.position.velocity);
        expect(json.position.orientation).to.deep.equal(paper.position.orientation);
        expect(json.relativePositions).to.deep.equal([]);
        // only the polymorphic objects carry __type, as in the paper
        expect(json.position.velocity).to.not.have.property('__type');
    });

    it('round-trips a frame with source, objects, relative positions, spaces and custom classes', () => {
        const source = new SensorObject('phone', undefined, 50);
        const pos = new Absolute3DPosition(1, 2, 3, LengthUnit.CENTIMETER);
        pos.accuracy = new Accuracy2D(2, 3, LengthUnit.CENTIMETER);
        pos.orientation = Orientation.fromEuler({ yaw: 30, pitch: 10, roll: 5, unit: undefined });
        source.setPosition(pos);
        source.addRelativePosition(new RelativeDistance('b1', 2.5));
        const beacon = new TestBeacon('b1');
        beacon.txPower = -59;
        beacon.history = [1, 2, 3];
        beacon.anchors.set('a', new Absolute3DPosition(4, 5, 6));
        beacon.tags.add('ble');
        beacon.calibrated = true;
        beacon.setPosition(new GeographicalPosition(50.8, 4.3, 12));
        const frame = new DataFrame(source).addObject(beacon).addObject(new ReferenceSpace(undefined, 'room').translation(1, 2, 3));
        const copy = DataSerializer.parse<DataFrame>(DataSerializer.stringify(frame));
        expect(copy).to.be.instanceOf(DataFrame);
        expect(copy.uid).to.equal(frame.uid);
        expect(copy.source).to.be.instanceOf(SensorObject);
        expect((copy.source as SensorObject).frequency).to.equal(50);
        const p = copy.source!.position as Absolute3DPosition;
        expect(p.toVector3().toArray()).to.deep.equal([1, 2, 3]);
        expect(p.accuracy).to.be.instanceOf(Accuracy2D);
        expect((p.accuracy as Accuracy2D).y).to.equal(3);
        expect(p.orientation!.toArray()).to.deep.equal(pos.orientation!.toArray());
        expect(copy.source!.getRelativePositions('b1')[0]).to.be.instanceOf(RelativeDistance);
        const b = copy.getObjectByUID<TestBeacon>('b1')!;
        expect(b).to.be.instanceOf(TestBeacon);
        expect(b.txPower).to.equal(-59);
        expect(b.history).to.deep.equal([1, 2, 3]);
        expect(b.anchors.get('a')).to.be.instanceOf(Absolute3DPosition);
        expect(b.anchors.get('a')!.z).to.equal(6);
        expect(b.tags.has('ble')).to.equal(true);
        expect(b.calibrated).to.equal(true);
        expect((b.position as GeographicalPosition).altitude).to.equal(12);
        const room = copy.getObjectByUID<ReferenceSpace>('room')!;
        expect(room).to.be.instanceOf(ReferenceSpace);
        expect(room.translationVector.toArray()).to.deep.equal([1, 2, 3]);
    });

    it('round-trips arrays of frames and typed byte arrays exactly', () => {
        @SerializableObject({ name: freshName('TestImageFrame') })
        class TestImageFrame extends DataFrame {
            @SerializableMember({ type: Uint8Array })
            public image!: Uint8Array;
        }
        const f = new TestImageFrame(new DataObject('cam'));
        f.image = new Uint8Array(256).map((_, i) => i);
        const [copy] = DataSerializer.deserialize<TestImageFrame[]>(DataSerializer.serialize([f]) as any);
        expect(copy).to.be.instanceOf(TestImageFrame);
        expect(Array.from(copy.image)).to.deep.equal(Array.from(f.image));
    });

    describe('untrusted input', () => {
        const base = () => JSON.parse(PAPER_JSON);

        it('rejects an unknown __type and names the path', () => {
            const doc = base();
            doc.position.__type = 'EvilPosition';
            expect(() => DataSerializer.deserialize(doc)).to.throw(
                DeserializationError,
                /Unknown type "EvilPosition" at \$\.position\.__type/,
            );
        });

        it('rejects a registered type where it does not fit the declared type', () => {
            const doc = base();
            doc.position.__type = 'DataFrame';
            expect(() => DataSerializer.deserialize(doc)).to.throw(DeserializationError, /not a AbsolutePosition at \$\.position/);
        });

        it('rejects __proto__, constructor and prototype keys without touching Object.prototype', () => {
            for (const key of ['__proto__', 'constructor', 'prototype']) {
                const text = PAPER_JSON.replace('"relativePositions":[]', `"relativePositions":[], "${key}": {"polluted": true}`);
                expect(() => DataSerializer.parse(text)).to.throw(
                    DeserializationError,
                    new RegExp(`Forbidden key "${key}" at \\$\\.${key}`),
                );
            }
            const nested = PAPER_JSON.replace('"x":-4.07093248547983', '"x":-4.07093248547983, "__proto__": {"polluted": true}');
            expect(() => DataSerializer.parse(nested)).to.throw(DeserializationError, /\$\.position\.__proto__/);
            expect(({} as any).polluted).to.equal(undefined);
        });

        it('rejects a member of the wrong type with its path', () => {
            const doc = base();
            doc.position.velocity.linear.y = 'fast';
            expect(() => DataSerializer.deserialize(doc)).to.throw(
                DeserializationError,
                /Expected a number, got string at \$\.position\.velocity\.linear\.y/,
            );
            const doc2 = base();
            doc2.relativePositions = {};
            expect(() => DataSerializer.deserialize(doc2)).to.throw(
                DeserializationError,
                /Expected an array, got object at \$\.relativePositions/,
            );
        });

        it('rejects an unknown unit and a truncated document', () => {
            const doc = base();
            doc.position.unit = { name: 'furlong-per-fortnight' };
            expect(() => DataSerializer.deserialize(doc)).to.throw(DeserializationError, /Unknown unit/);
            expect(() => DataSerializer.parse(PAPER_JSON.slice(0, 200))).to.throw(DeserializationError, /Invalid JSON \(.*\) at \$/);
        });

        it('needs a __type or an expected type at the top level', () => {
            const doc = base();
            delete doc.__type;
            expect(() => DataSerializer.deserialize(doc)).to.throw(DeserializationError, /no __type/);
            expect(DataSerializer.deserialize(doc, DataObject)).to.be.instanceOf(DataObject);
        });
    });
});

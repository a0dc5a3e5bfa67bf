import { expect } from 'chai';
import {
    AbsolutePosition,
    Absolute2DPosition,
    Absolute3DPosition,
    AccuracyModifierNode,
    AngleUnit,
    AngularVelocity,
    DataObject,
    DataSerializer,
    DeserializationError,
    InvalidValueError,
    LengthUnit,
    LinearVelocity,
    ReferenceSpace,
    RelativeAngle,
    RelativeDistance,
    TimeService,
    TimeUnit,
} from '../../src';

describe('inputs that used to be ignored silently are supported or a typed error', () => {
    it('new RelativeDistance(dataObject, d) refers to the object by its uid', () => {
        const beacon = new DataObject('beacon-a');
        const rel = new RelativeDistance(beacon, 2.5);
        expect(rel.referenceObjectUID).to.equal('beacon-a');
        expect(new RelativeAngle(beacon, 1).referenceObjectUID).to.equal('beacon-a');
        const json = DataSerializer.serialize(rel) as Record<string, unknown>;
        expect(json.referenceObjectUID).to.equal('beacon-a');
        expect(() => new RelativeDistance(42 as any, 1)).to.throw(InvalidValueError, /Not a reference object or uid/);
    });

    it('position.linearVelocity and angularVelocity are accessors of velocity.linear/angular, serialised with it', () => {
        const p = new Absolute2DPosition(1, 2);
        p.linearVelocity = new LinearVelocity(0.5, 0.25, 0);
        p.angularVelocity = new AngularVelocity(0, 0, 0.1);
        expect(p.velocity.linear.toArray()).to.deep.equal([0.5, 0.25, 0]);
        expect(p.linearVelocity).to.equal(p.velocity.linear);
        const back = DataSerializer.deserialize<Absolute2DPosition>(DataSerializer.serialize(p));
        expect(back.velocity.linear.toArray()).to.deep.equal([0.5, 0.25, 0]);
        expect(back.angularVelocity.z).to.equal(0.1);
        expect(Object.keys(DataSerializer.serialize(p) as object)).to.not.include('linearVelocity');
        expect(() => ((p as any).linearVelocity = { x: 1, y: 0, z: 0 })).to.throw(InvalidValueError, /LinearVelocity/);
    });

    it('ReferenceSpace.rotation({ yaw, pitch, roll, unit }) is a rotation, not NaN', () => {
        const space = new ReferenceSpace().rotation({ yaw: 90, unit: AngleUnit.DEGREE });
        const q = space.rotationQuaternion;
        expect([q.x, q.y, q.z, q.w].every(Number.isFinite)).to.equal(true);
        expect(q.z).to.be.closeTo(Math.SQRT1_2, 1e-12);
        expect(q.w).to.be.closeTo(Math.SQRT1_2, 1e-12);
        const same = new ReferenceSpace().rotation(0, 0, Math.PI / 2).rotationQuaternion;
        expect(q.angleTo(same)).to.be.below(1e-12);
        // a yaw of 90 degrees maps global (1, 0, 0) to (0, 1, 0) in the space
        const inSpace = space.transform(new Absolute3DPosition(1, 0, 0));
        expect(inSpace.x).to.be.closeTo(0, 1e-12);
        expect(inSpace.y).to.be.closeTo(1, 1e-12);
        expect(() => new ReferenceSpace().rotation({ yaw: 'left' } as any)).to.throw(InvalidValueError, /yaw/);
        expect(() => new ReferenceSpace().rotation({ heading: 90 } as any)).to.throw(InvalidValueError, /"heading"/);
        expect(() => new ReferenceSpace().rotation(NaN, 0, 0)).to.throw(InvalidValueError);
    });

    it('new TimeService(fn) uses the clock function (and a unit), as upstream does', () => {
        let t = 1000;
        const time = new TimeService(() => t, TimeUnit.MICROSECOND);
        expect(time.now()).to.equal(1000);
        t = 2500;
        expect(time.now()).to.equal(2500);
        expect(time.unit).to.equal(TimeUnit.MICROSECOND);
        expect(new TimeService(() => 7).unit).to.equal(TimeUnit.MILLISECOND);
        expect(() => new TimeService({ clock: 5 as any })).to.throw(InvalidValueError, /clock/);
    });

    it('AccuracyModifierNode rejects option names it does not know and values that are not numbers', () => {
        expect(() => new AccuracyModifierNode({ valeu: 5 } as any)).to.throw(InvalidValueError, /unknown option "valeu"/);
        expect(() => new AccuracyModifierNode({ factor: '2' as any })).to.throw(InvalidValueError, /invalid factor 2/);
        expect(() => new AccuracyModifierNode({ min: 3, max: 1 })).to.throw(InvalidValueError, /min > max/);
        const node = new AccuracyModifierNode({ value: 5, unit: LengthUnit.CENTIMETER, name: 'acc' });
        const object = new DataObject('a');
        object.setPosition(new Absolute2DPosition(1, 1));
        node.processObject(object);
        expect(object.position!.accuracy.valueIn(LengthUnit.METER)).to.be.closeTo(0.05, 1e-15);
    });

    it('the deserialiser rejects 1e400 (Infinity) and null for number members, naming the path', () => {
        const json = DataSerializer.serialize(new Absolute2DPosition(1, 2)) as Record<string, unknown>;
        const infinite = JSON.parse(JSON.stringify(json).replace('"x":1', '"x":1e400'));
        expect(infinite.x).to.equal(Infinity);
        expect(() => DataSerializer.deserialize(infinite)).to.throw(DeserializationError, /finite number, got Infinity at \$\.x$/);
        expect(() => DataSerializer.deserialize({ ...json, y: null })).to.throw(DeserializationError, /number, got null/);
        expect(() => DataSerializer.deserialize({ ...json, timestamp: null })).to.throw(DeserializationError);
        const ok = DataSerializer.deserialize<AbsolutePosition>(json);
        expect(ok.toVector3().toArray()).to.deep.equal([1, 2, 0]);
    });
});

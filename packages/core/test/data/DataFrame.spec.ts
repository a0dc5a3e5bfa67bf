import { expect } from 'chai';
import {
    Absolute2DPosition,
    DataFrame,
    DataObject,
    InvalidValueError,
    RelativeDistance,
    RelativeAngle,
    AngleUnit,
    LengthUnit,
    SensorObject,
    VirtualTimeService,
} from '../../src';

describe('DataFrame and DataObject', () => {
    it('a frame holds its source among its objects; objects are found, replaced and removed by uid', () => {
        const phone = new DataObject('phone');
        const frame = new DataFrame(phone);
        expect(frame.source).to.equal(phone);
        expect(frame.getObjects()).to.deep.equal([phone]);
        const beacon = new SensorObject('beacon');
        frame.addObject(beacon).addObject(new DataObject('tag'));
        expect(frame.objectCount).to.equal(3);
        expect(frame.getObjects(SensorObject).map((o) => o.uid)).to.deep.equal(['beacon']);
        expect(frame.getObjectByUID('tag')!.uid).to.equal('tag');
        expect([frame.hasObject('tag'), frame.hasObject(beacon), frame.hasObject('nope')]).to.deep.equal([true, true, false]);
        const other = new DataObject('tag', 'replaced');
        frame.addObject(other);
        expect(frame.objectCount).to.equal(3);
        expect(frame.getObjectByUID('tag')).to.equal(other);
        frame.removeObject(beacon).removeObject('tag');
        expect(frame.getObjects().map((o) => o.uid)).to.deep.equal(['phone']);
        frame.removeObject('phone'); // removing the source clears it
        expect(frame.source).to.equal(undefined);
        expect(frame.objectCount).to.equal(0);
        const f2 = new DataFrame(phone);
        f2.source = undefined; // the object stays, it is no longer the source
        expect([f2.source, f2.objectCount]).to.deep.equal([undefined, 1]);
        expect(new DataFrame().source).to.equal(undefined);
    });

    it('a frame clone keeps uid and timestamp and copies the objects', () => {
        const frame = new DataFrame(new DataObject('phone').setPosition(new Absolute2DPosition(1, 2)));
        frame.createdTimestamp = 42;
        const copy = frame.clone();
        expect([copy.uid, copy.createdTimestamp]).to.deep.equal([frame.uid, 42]);
        expect(copy.source).to.not.equal(frame.source);
        expect(copy.source!.uid).to.equal('phone');
        (copy.source!.getPosition() as Absolute2DPosition).x = 9;
        expect((frame.source!.getPosition() as Absolute2DPosition).x).to.equal(1);
    });

    it('relative positions: one per kind and reference object, found, filtered and removed', () => {
        const o = new DataObject('phone', 'Phone');
        expect(o.displayName).to.equal('Phone');
        o.addRelativePosition(new RelativeDistance('a', 3, LengthUnit.METER));
        o.addRelativePosition(new RelativeAngle('a', 45, AngleUnit.DEGREE));
        o.addRelativePosition(new RelativeDistance('b', 4, LengthUnit.METER));
        o.addRelativePosition(new RelativeDistance('a', 5, LengthUnit.METER)); // replaces the first distance to a
        expect(o.getRelativePositions()).to.have.length(3);
        expect(o.getRelativePositions('a').map((r) => r.constructor.name)).to.deep.equal(['RelativeDistance', 'RelativeAngle']);
        expect(o.getRelativePosition('a', RelativeDistance)!.referenceValue).to.equal(5);
        expect(o.getRelativePosition('a')).to.be.instanceOf(RelativeDistance);
        expect(o.getRelativePosition('c')).to.equal(undefined);
        expect(o.relativeObjectUIDs).to.deep.equal(['a', 'b']);
        o.removeRelativePositions('a', RelativeAngle);
        expect(o.getRelativePositions('a').map((r) => r.constructor.name)).to.deep.equal(['RelativeDistance']);
        o.removeRelativePositions('a');
        expect(o.relativeObjectUIDs).to.deep.equal(['b']);
        const list = o.getRelativePositions();
        list.pop();
        expect(o.getRelativePositions()).to.have.length(1); // a copy
    });

    it('positions are validated: NaN is an InvalidValueError, undefined clears the position property', () => {
        const o = new DataObject('x');
        expect(() => o.setPosition(new Absolute2DPosition(NaN, 0))).to.throw(InvalidValueError);
        expect(() => o.setPosition(undefined as any)).to.throw(InvalidValueError, 'setPosition() needs a position');
        expect(() => (o.position = new Absolute2DPosition(0, Infinity))).to.throw(InvalidValueError);
        expect(o.position).to.equal(undefined);
        o.position = new Absolute2DPosition(1, 1);
        o.position = undefined;
        expect(o.getPosition()).to.equal(undefined);
        const clone = new DataObject('c').setPosition(new Absolute2DPosition(2, 3)).clone();
        expect(clone).to.be.instanceOf(DataObject);
        expect(clone.uid).to.equal('c');
    });
    it('stamp gives every missing timestamp (object, position, relative positions) the time and keeps the given ones', () => {
        // made outside any model: nothing has a timestamp yet
        const time = new VirtualTimeService({ start: 1500 });
        const noCreated = new DataObject('a');
        const stamped = new Absolute2DPosition(0, 0);
        stamped.timestamp = 7;
        noCreated.setPosition(stamped);
        const onlyRelative = new DataObject('b');
        onlyRelative.createdTimestamp = 3;
        const relative = new RelativeDistance('a', 2);
        onlyRelative.addRelativePosition(relative);
        const frame = new DataFrame();
        frame.addObject(noCreated).addObject(onlyRelative);
        frame.stamp(time);
        expect(frame.createdTimestamp).to.equal(1500);
        expect(noCreated.createdTimestamp).to.equal(1500);
        expect(stamped.timestamp).to.equal(7);
        expect(onlyRelative.createdTimestamp).to.equal(3);
        expect(relative.timestamp).to.equal(1500);
    });

    it('addObject and addSensor name what they were given instead', () => {
        const frame = new DataFrame();
        expect(() => frame.addObject(null as any)).to.throw(InvalidValueError, 'DataFrame.addObject needs a DataObject, got null');
        expect(() => frame.addObject('phone' as any)).to.throw(InvalidValueError, 'DataFrame.addObject needs a DataObject, got string');
        expect(() => frame.addSensor(new DataObject('x') as any)).to.throw(
            InvalidValueError,
            'DataFrame.addSensor needs a SensorObject, got DataObject',
        );
        expect(() => frame.addSensor(undefined as any)).to.throw(
            InvalidValueError,
            'DataFrame.addSensor needs a SensorObject, got undefined',
        );
        expect(frame.objectCount).to.equal(0);
    });

    it('removing the source clears it for good, also when an object with its uid is added later', () => {
        const frame = new DataFrame(new DataObject('phone'));
        frame.removeObject('phone');
        expect(frame.hasSource()).to.equal(false);
        frame.addObject(new DataObject('phone'));
        expect(frame.hasSource()).to.equal(false);
        expect(frame.source).to.equal(undefined);
    });
});

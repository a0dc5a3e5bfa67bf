import { expect } from 'chai';
import { Absolute2DPosition, Absolute3DPosition, Accuracy2D, AngleUnit, LengthUnit, LinearVelocity } from '../../src';

describe('AbsolutePosition.convertTo and hasAccuracy', () => {
    it('converts the coordinates and a length accuracy in place and returns the position', () => {
        const p = new Absolute2DPosition(150, 20, LengthUnit.CENTIMETER).setAccuracy(new Accuracy2D(10, 30, LengthUnit.CENTIMETER));
        const same = p.convertTo(LengthUnit.METER);
        expect(same).to.equal(p);
        expect([p.x, p.y, p.unit]).to.deep.equal([1.5, 0.2, LengthUnit.METER]);
        const a = p.accuracy as Accuracy2D;
        expect([a.x, a.y, a.unit]).to.deep.equal([0.1, 0.3, LengthUnit.METER]);
    });

    it('leaves a position already in the unit and an accuracy of another kind as they are', () => {
        const p = new Absolute3DPosition(1, 2, 3, LengthUnit.METER);
        p.convertTo(LengthUnit.METER);
        expect([p.x, p.y, p.z, p.hasAccuracy]).to.deep.equal([1, 2, 3, false]);
        const q = new Absolute3DPosition(1, 0, 0, LengthUnit.METER);
        q.accuracy = new Accuracy2D(1, 1, AngleUnit.DEGREE as any);
        q.convertTo(LengthUnit.MILLIMETER);
        expect([q.x, q.accuracy.unit]).to.deep.equal([1000, AngleUnit.DEGREE]);
    });

    it('hasAccuracy is false until an accuracy is set (convertTo does not set one)', () => {
        const p = new Absolute2DPosition(0, 0);
        expect(p.hasAccuracy).to.equal(false);
        p.convertTo(LengthUnit.CENTIMETER);
        expect(p.hasAccuracy).to.equal(false);
        p.setAccuracy(2);
        expect(p.hasAccuracy).to.equal(true);
        expect(p.accuracy.valueOf()).to.equal(2);
    });
});

describe('AbsolutePosition.extrapolate', () => {
    it('dead-reckons a copy by its velocity and grows its accuracy with the distance; the position is unchanged', () => {
        const p = new Absolute2DPosition(100, 0, LengthUnit.CENTIMETER).setAccuracy(10);
        p.velocity.linear = new LinearVelocity(0.5, 0, 0); // m/s
        const q = p.extrapolate(2, 0.1);
        expect(q).to.not.equal(p);
        expect([q.x, q.y, q.unit]).to.deep.equal([200, 0, LengthUnit.CENTIMETER]);
        expect(q.accuracy.valueOf()).to.be.closeTo(10 + 0.1 * 100, 1e-9); // 1 m travelled = 100 cm
        expect([p.x, p.accuracy.valueOf()]).to.deep.equal([100, 10]);
        expect(p.extrapolate(0).x).to.equal(100);
    });
});

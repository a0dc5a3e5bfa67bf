import { expect } from 'chai';
import { Absolute2DPosition, AngleUnit, DataObject, LengthUnit, mostAccurate, newest, Orientation, weightedAverage } from '../../src';

/** An object at (x, 0) with an accuracy, its position timestamped `t`. */
function at(uid: string, x: number, accuracy = 1, t = 0, unit = LengthUnit.METER): DataObject {
    const o = new DataObject(uid);
    const p = new Absolute2DPosition(x, 0, unit);
    p.accuracy = accuracy;
    p.timestamp = t;
    o.setPosition(p);
    return o;
}
const none = { slots: [], frames: [] };
const bare = (uid: string) => new DataObject(uid);

describe('merge strategies', () => {
    describe('newest', () => {
        it('the object with the newest position; of equally new ones the first, unless the last is as new', () => {
            expect(newest([at('a', 0, 1, 5), at('b', 0, 1, 3)], none).uid).to.equal('a');
            // the search starts from the last object and only a strictly newer one replaces it
            expect(newest([at('a', 0, 1, 5), at('b', 0, 1, 5), at('c', 0, 1, 3)], none).uid).to.equal('a');
            expect(newest([at('a', 0, 1, 5), at('b', 0, 1, 5)], none).uid).to.equal('b');
        });

        it('objects without a position count as oldest; of none positioned the last', () => {
            expect(newest([at('a', 0, 1, -100), bare('b')], none).uid).to.equal('a');
            expect(newest([bare('a'), at('b', 0, 1, -100), bare('c')], none).uid).to.equal('b');
            expect(newest([bare('a'), bare('b')], none).uid).to.equal('b');
        });
    });

    describe('mostAccurate', () => {
        it('the smallest accuracy, compared in one unit; the first of equals', () => {
            // 30 cm is better than 0.5 m
            expect(mostAccurate([at('m', 0, 0.5), at('cm', 0, 30, 0, LengthUnit.CENTIMETER)], none).uid).to.equal('cm');
            expect(mostAccurate([at('a', 0, 1), at('b', 0, 1)], none).uid).to.equal('a');
            expect(mostAccurate([at('a', 0, 2), bare('b'), at('c', 0, 1)], none).uid).to.equal('c');
        });

        it('without any position, the last object', () => {
            expect(mostAccurate([bare('a'), bare('b')], none).uid).to.equal('b');
        });
    });

    describe('weightedAverage', () => {
        it('skips objects without a position and merges onto the newest object', () => {
            // (0, 0) accuracy 1 and (4, 0) accuracy 3: weights 1 and 1/3, x = (4/3) / (4/3) = 1
            const objects = [at('a', 0, 1, 10), bare('n'), at('b', 4, 3, 20)];
            const merged = weightedAverage(objects, none);
            expect(merged).to.equal(objects[2]); // the newest, given the merged position
            const p = merged.position as Absolute2DPosition;
            expect(p.x).to.be.closeTo(1, 1e-12);
            expect(p.accuracy.valueOf()).to.be.closeTo(1.5, 1e-12); // (1 + 1) / (4/3)
            expect(p.timestamp).to.equal(20); // the newest position's time
        });

        it('the merged timestamp is the newest one even when it is not the first or last', () => {
            const merged = weightedAverage([at('a', 0, 1, 10), at('b', 2, 1, 30), at('c', 4, 1, 20)], none);
            expect(merged.position!.timestamp).to.equal(30);
            expect((merged.position as Absolute2DPosition).x).to.be.closeTo(2, 1e-12);
        });

        it('one positioned object is returned as it is; none positioned gives the newest object', () => {
            const one = at('a', 3, 1, 0);
            const before = one.position;
            expect(weightedAverage([bare('x'), one], none)).to.equal(one);
            expect(one.position).to.equal(before);
            const last = bare('z');
            expect(weightedAverage([bare('y'), last], none)).to.equal(last);
        });

        it('no orientations: the merged position has none; one orientation is kept', () => {
            const merged = weightedAverage([at('a', 0), at('b', 2)], none);
            expect(merged.position!.orientation).to.equal(undefined);
            const a = at('a', 0),
                b = at('b', 2);
            b.position!.orientation = Orientation.fromEuler({ yaw: 30, unit: AngleUnit.DEGREE });
            const one = weightedAverage([a, b], none).position!.orientation!;
            expect(Math.abs(one.dot(b.position!.orientation!))).to.be.closeTo(1, 1e-12);
        });
    });
});

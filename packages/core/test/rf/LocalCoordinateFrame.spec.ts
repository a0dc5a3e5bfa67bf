import { expect } from 'chai';
import { Absolute2DPosition, Absolute3DPosition, Fingerprint, GeographicalPosition, LengthUnit, LocalCoordinateFrame } from '../../src';

describe('LocalCoordinateFrame, exactly', () => {
    it('no positions: no frame', () => {
        expect(LocalCoordinateFrame.fromPositions([])).to.equal(undefined);
    });

    it('cartesian: has3D when any reference is 3D, the mean height, the unit of the first', () => {
        const frame = LocalCoordinateFrame.fromPositions([
            new Absolute2DPosition(100, 0, LengthUnit.CENTIMETER),
            new Absolute3DPosition(0, 0, 6, LengthUnit.METER),
        ])!;
        expect(frame.geographic).to.equal(false);
        expect(frame.has3D).to.equal(true);
        expect(frame.meanZ).to.equal(3);
        expect(frame.unit).to.equal(LengthUnit.CENTIMETER);
        expect(frame.lengthFromMeters(1.5)).to.equal(150);
        // a geographical position has no place in it
        expect(frame.toLocal(new GeographicalPosition(50, 4))).to.equal(undefined);
        const flat = LocalCoordinateFrame.fromPositions([new Absolute2DPosition(0, 0), new Absolute2DPosition(1, 0)])!;
        expect(flat.has3D).to.equal(false);
        expect(flat.fromLocal({ x: 1, y: 2, z: 0 }, 2)).to.be.instanceOf(Absolute2DPosition);
        const up = flat.fromLocal({ x: 1, y: 2, z: 3 }, 3) as Absolute3DPosition;
        expect(up).to.be.instanceOf(Absolute3DPosition);
        expect([up.x, up.y, up.z]).to.deep.equal([1, 2, 3]);
    });

    describe('geographical: ENU at the mean latitude, longitude and altitude', () => {
        const a = new GeographicalPosition(50.8, 4.3, 400);
        const b = new GeographicalPosition(50.9, 4.5, 600);
        // built in each test (code run while the specs load sees no mutant)
        let frame: LocalCoordinateFrame;
        beforeEach(() => {
            frame = LocalCoordinateFrame.fromPositions([a, b])!;
        });

        it('its origin, never 3D, no place for a cartesian position', () => {
            expect(frame.geographic).to.equal(true);
            expect(frame.has3D).to.equal(false);
            expect(frame.origin!.latitude).to.be.closeTo(50.85, 1e-12);
            expect(frame.origin!.longitude).to.be.closeTo(4.4, 1e-9);
            expect(frame.origin!.altitude).to.be.closeTo(500, 1e-9);
            expect(frame.toLocal(new Absolute2DPosition(1, 1))).to.equal(undefined);
        });

        it('the surface of 2D solutions is the ellipsoid at the origin altitude (to a micrometre 1 km out, east and north)', () => {
            for (const [x, y] of [
                [1000, 0],
                [0, 1000],
                [-700, 700],
            ]) {
                const s = frame.surface(x, y);
                const p = GeographicalPosition.fromENU(frame.origin!, { x, y, z: s.z });
                expect(p.altitude).to.be.closeTo(500, 1e-6);
            }
        });

        it('the gradient of the surface is the derivative of its height', () => {
            const s = frame.surface(800, -600);
            const h = 1e-3;
            expect(s.dzdx).to.be.closeTo((frame.surface(800 + h, -600).z - frame.surface(800 - h, -600).z) / (2 * h), 1e-9);
            expect(s.dzdy).to.be.closeTo((frame.surface(800, -600 + h).z - frame.surface(800, -600 - h).z) / (2 * h), 1e-9);
            expect(s.dzdx).to.be.below(0);
            expect(s.dzdy).to.be.above(0);
        });
    });
});

describe('Fingerprint', () => {
    it('addSample skips non-finite values; get reads one feature', () => {
        const fp = new Fingerprint(new Absolute2DPosition(0, 0), 'f').addSample({ a: NaN, b: -70 }).addSample({ a: -60 });
        expect(fp.get('a')).to.equal(-60);
        expect(fp.get('b')).to.equal(-70);
        expect(fp.get('c')).to.equal(undefined);
        expect(fp.sampleCounts.get('a')).to.equal(1);
        expect(fp.samples).to.equal(2);
    });
});

import { expect } from 'chai';
import { GCS, GeographicalPosition, Absolute2DPosition, Orientation, Accuracy2D, LengthUnit, Vector3, InvalidValueError } from '../../src';

describe('geographic coordinate systems (GCS)', () => {
    it('EPSG:3857 of the VUB campus is (488929, 6589612) m and converts back exactly', () => {
        const pos = new GeographicalPosition(50.820548, 4.392123, 1);
        const v = pos.toVector3(GCS.EPSG3857);
        expect(Math.round(v.x)).to.equal(488929);
        expect(Math.round(v.y)).to.equal(6589612);
        expect(v.z).to.equal(1);
        const back = new GeographicalPosition().fromVector(v, GCS.EPSG3857);
        expect(back.latitude).to.be.closeTo(50.820548, 1e-12);
        expect(back.longitude).to.be.closeTo(4.392123, 1e-12);
        expect(back.altitude).to.equal(1);
    });

    it('WGS84 to ECEF agrees with GeographicalPosition.toECEF, and ECEF back to WGS84 within a micrometre', () => {
        const pos = new GeographicalPosition(50.820548, 4.392123, 53);
        const ecef = GCS.WGS84.convert(new Vector3(4.392123, 50.820548, 53), GCS.ECEF);
        expect(ecef.distanceTo(pos.toECEF())).to.be.below(1e-6);
        const h1 = GCS.WGS84.convert(new Vector3(4.392123, 50.820548, 1), GCS.ECEF);
        expect([h1.x, h1.y, h1.z].map(Math.round)).to.eql([4025669, 309202, 4920958]);
        const wgs = GCS.ECEF.convert(ecef, GCS.WGS84);
        expect(wgs.x).to.be.closeTo(4.392123, 1e-10);
        expect(wgs.y).to.be.closeTo(50.820548, 1e-10);
        expect(wgs.z).to.be.closeTo(53, 1e-6);
        expect(GCS.EPSG4326).to.equal(GCS.WGS84);
    });

    it('bad input is a typed error', () => {
        expect(() => GCS.WGS84.convert({ x: 0, y: 89 }, GCS.EPSG3857)).to.throw(InvalidValueError, /85\.06/);
        expect(() => GCS.WGS84.convert({ x: NaN, y: 0 }, GCS.ECEF)).to.throw(InvalidValueError, /finite/);
        expect(() => GCS.WGS84.convert({ x: 0, y: 0 }, LengthUnit.METER as any)).to.throw(InvalidValueError, /target GCS/);
        expect(() => new GeographicalPosition(0, 0, 0, GCS.EPSG3857)).to.throw(InvalidValueError, /fromVector/);
    });

    it('GCS.WGS84 as the unit argument means metres', () => {
        const pos = new GeographicalPosition(5, 6, 1, GCS.WGS84);
        expect(pos.unit).to.equal(LengthUnit.METER);
        expect([pos.latitude, pos.longitude, pos.altitude]).to.eql([5, 6, 1]);
        expect(pos.toVector3(GCS.WGS84).toArray()).to.eql([6, 5, 1]);
    });

    it('setAccuracy and setOrientation chain; fromBearing(180) faces south', () => {
        const p = new GeographicalPosition(50.8, 4.39)
            .setOrientation(Orientation.fromBearing(180))
            .setAccuracy(new Accuracy2D(5, 5, LengthUnit.METER));
        expect(p.accuracy).to.be.instanceOf(Accuracy2D);
        const south = new Vector3(1, 0, 0).applyQuaternion(p.orientation!);
        expect(south.x).to.be.closeTo(0, 1e-12);
        expect(south.y).to.be.closeTo(-1, 1e-12);
        const east = new Vector3(1, 0, 0).applyQuaternion(Orientation.fromBearing(90));
        expect(east.x).to.be.closeTo(1, 1e-12);
        expect(new Absolute2DPosition(1, 1).setAccuracy(0.5).accuracy.valueOf()).to.equal(0.5);
        expect(() => Orientation.fromBearing(NaN)).to.throw(InvalidValueError);
    });

    it('a GCS prints as its EPSG code', () => {
        expect(String(GCS.WGS84)).to.equal('EPSG:4326');
        expect(`${GCS.ECEF}`).to.equal('EPSG:4978');
        expect(GCS.EPSG3857.toString()).to.equal('EPSG:3857');
    });
});

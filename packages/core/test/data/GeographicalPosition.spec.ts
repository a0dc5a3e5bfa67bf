import { expect } from 'chai';
import { GeographicalPosition, WGS84_A, WGS84_B, LengthUnit, DataObject, Absolute3DPosition, InvalidValueError } from '../../src';

describe('GeographicalPosition (WGS84)', () => {
    const vub = new GeographicalPosition(50.82075, 4.39234);
    const grandPlace = new GeographicalPosition(50.84673, 4.35247);

    it('two points in Brussels are 4.02 km apart (haversine and Vincenty agree)', () => {
        const d = vub.distanceTo(grandPlace);
        expect(d / 1000).to.be.closeTo(4.02, 0.005);
        const v = vub.vincentyDistanceTo(grandPlace);
        expect(Math.abs(v - d) / d).to.be.lessThan(0.003);
        expect(vub.vincentyDistanceTo(vub)).to.equal(0);
    });

    it('Vincenty gives the known geodesic of a long baseline (Flinders Peak - Buninyong)', () => {
        // the classic test case of Vincenty (1975): 54972.271 m
        const flinders = new GeographicalPosition(-(37 + 57 / 60 + 3.7203 / 3600), 144 + 25 / 60 + 29.5244 / 3600);
        const buninyong = new GeographicalPosition(-(37 + 39 / 60 + 10.1561 / 3600), 143 + 55 / 60 + 35.3839 / 3600);
        expect(flinders.vincentyDistanceTo(buninyong)).to.be.closeTo(54972.271, 0.001);
    });

    it('ECEF of known points to 1 mm, and back', () => {
        const e = new GeographicalPosition(0, 0, 0).toECEF();
        expect(e.x).to.be.closeTo(WGS84_A, 1e-3);
        expect(Math.abs(e.y) + Math.abs(e.z)).to.be.lessThan(1e-3);
        const pole = new GeographicalPosition(90, 0, 0).toECEF();
        expect(pole.z).to.be.closeTo(WGS84_B, 1e-3);
        const lon90 = new GeographicalPosition(0, 90, 100).toECEF();
        expect(lon90.y).to.be.closeTo(WGS84_A + 100, 1e-3);
        const back = new GeographicalPosition().fromECEF(vub.toECEF());
        expect(back.latitude).to.be.closeTo(vub.latitude, 1e-10);
        expect(back.longitude).to.be.closeTo(vub.longitude, 1e-10);
        expect(back.altitude).to.be.closeTo(0, 1e-4);
        const high = new GeographicalPosition(-33.9, 151.2, 1234.5);
        const h2 = new GeographicalPosition().fromECEF(high.toECEF());
        expect(h2.altitude).to.be.closeTo(1234.5, 1e-4);
    });

    it('bearing and destination are consistent', () => {
        const b = vub.bearing(grandPlace);
        expect(b).to.be.greaterThan(300).and.lessThan(330); // to the north-west
        const dest = vub.destination(b, vub.distanceTo(grandPlace));
        expect(dest.distanceTo(grandPlace)).to.be.lessThan(0.5);
        const north = vub.destination(0, 1000);
        expect(north.distanceTo(vub)).to.be.closeTo(1000, 1e-6);
        expect(north.longitude).to.be.closeTo(vub.longitude, 1e-12);
    });

    it('local east-north-up frame round trip', () => {
        const enu = grandPlace.toENU(vub);
        expect(enu.x).to.be.lessThan(0); // west
        expect(enu.y).to.be.greaterThan(0); // north
        // the ENU chord matches the ellipsoidal geodesic to a few centimetres at 4 km
        expect(Math.hypot(enu.x, enu.y, enu.z)).to.be.closeTo(vub.vincentyDistanceTo(grandPlace), 0.05);
        const back = GeographicalPosition.fromENU(vub, enu);
        expect(back.latitude).to.be.closeTo(grandPlace.latitude, 1e-10);
        expect(back.longitude).to.be.closeTo(grandPlace.longitude, 1e-10);
    });

    it('vector form is ECEF in the asked unit; invalid latitude is rejected', () => {
        const km = vub.toVector3(LengthUnit.KILOMETER);
        expect(km.length()).to.be.closeTo(vub.toECEF().length() / 1000, 1e-9);
        expect(() => new DataObject().setPosition(new GeographicalPosition(95, 0))).to.throw(/Latitude 95/);
    });
    it('Vincenty agrees with GeographicLib to 0.1 mm on long, equatorial and near-polar lines', () => {
        // references: Karney's geodesic (geographiclib-geodesic 2.x, Geodesic.WGS84.Inverse(...).s12)
        const lines: Array<[number, number, number, number, number]> = [
            [50.82075, 4.39234, -33.8688, 151.2093, 16739013.15682], // Brussels - Sydney
            [0, 0, 0.5, 179.5, 19936288.57897], // nearly antipodal
            [10, 20, -30, -150, 17563259.11837],
            [89, 0, -89, 1, 19780552.23637], // pole to pole
            [45, 0, 45, 90, 6690232.93254],
            [0, 0, 0, 120, 13358338.89519], // along the equator: cos²α = 0
        ];
        for (const [lat1, lng1, lat2, lng2, s12] of lines) {
            const d = new GeographicalPosition(lat1, lng1).vincentyDistanceTo(new GeographicalPosition(lat2, lng2));
            expect(d, `${lat1},${lng1} -> ${lat2},${lng2}`).to.be.closeTo(s12, 1e-4);
        }
    });

    it('Vincenty falls back to the haversine distance for antipodal points on the equator', () => {
        // the iteration does not converge there; half the mean great circle: π · 6371008.8 m
        const d = new GeographicalPosition(0, 0).vincentyDistanceTo(new GeographicalPosition(0, 180));
        expect(d).to.be.closeTo(Math.PI * 6371008.8, 1e-6);
    });

    it('ECEF at the pole: latitude 90° and the altitude above the semi-minor axis', () => {
        const p = new GeographicalPosition().fromECEF({ x: 0, y: 0, z: WGS84_B + 100 });
        expect(p.latitude).to.equal(90);
        expect(p.altitude).to.be.closeTo(100, 1e-9);
        const s = new GeographicalPosition().fromECEF({ x: 0, y: 0, z: -WGS84_B - 25 });
        expect(s.latitude).to.equal(-90);
        expect(s.altitude).to.be.closeTo(25, 1e-9);
    });

    it('fromVector reads ECEF in the given unit, and a 2D vector as z = 0', () => {
        const ecefKm = vub.toECEF().multiplyScalar(1 / 1000);
        const p = new GeographicalPosition().fromVector(ecefKm, LengthUnit.KILOMETER);
        expect(p.latitude).to.be.closeTo(vub.latitude, 1e-10);
        expect(p.longitude).to.be.closeTo(vub.longitude, 1e-10);
        expect(p.altitude).to.be.closeTo(0, 1e-6);
        // (A km, 0) on the equator at longitude 0, 0 m altitude
        const e = new GeographicalPosition().fromVector({ x: WGS84_A / 1000, y: 0 }, LengthUnit.KILOMETER);
        expect([e.latitude, e.longitude]).to.deep.equal([0, 0]);
        expect(e.altitude).to.be.closeTo(0, 1e-9);
    });

    it('the distance to a Cartesian ECEF position is the distance to its geographical form', () => {
        const ecef = grandPlace.toECEF();
        const cartesian = new Absolute3DPosition(ecef.x, ecef.y, ecef.z);
        expect(vub.distanceTo(cartesian)).to.be.closeTo(vub.distanceTo(grandPlace), 1e-6);
        expect(vub.dimensions).to.equal(3);
    });

    it('validate rejects non-finite coordinates with an InvalidValueError that names them, and accepts ±90°', () => {
        for (const [lat, lng, alt] of [
            [NaN, 0, 0],
            [0, Infinity, 0],
            [0, 0, -Infinity],
        ]) {
            expect(() => new GeographicalPosition(lat, lng, alt).validate())
                .to.throw(InvalidValueError)
                .with.property('message', `GeographicalPosition has a non-finite coordinate (${lat}, ${lng}, ${alt})`);
        }
        expect(new GeographicalPosition(90, 0).validate().latitude).to.equal(90);
        expect(new GeographicalPosition(-90, 0).validate().latitude).to.equal(-90);
        expect(() => new GeographicalPosition(-90.5, 0).validate()).to.throw(InvalidValueError, 'Latitude -90.5 is outside [-90, 90]');
    });
});

import { AngleUnit, LengthUnit } from '../../units';
import { Vector3 } from '../../math/Vector3';
import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { AbsolutePosition } from './AbsolutePosition';
import { InvalidValueError } from '../../utils/errors';

/** WGS84 semi-major axis in metres. */
export const WGS84_A = 6378137;
/** WGS84 flattening. */
export const WGS84_F = 1 / 298.257223563;
/** WGS84 semi-minor axis in metres. */
export const WGS84_B = WGS84_A * (1 - WGS84_F);
/** WGS84 first eccentricity squared. */
export const WGS84_E2 = WGS84_F * (2 - WGS84_F);
/** Mean Earth radius (IUGG) in metres, used by the haversine distance. */
export const EARTH_MEAN_RADIUS = 6371008.8;

/**
 * WGS84 geodetic coordinates (latitude and longitude in degrees, altitude in metres) to
 * Earth-centred, Earth-fixed metres.
 * @example geodeticToECEF(0, 0, 0) // Vector3(6378137, 0, 0)
 */
export function geodeticToECEF(latitude: number, longitude: number, altitude: number): Vector3 {
    const lat = (latitude * Math.PI) / 180;
    const lng = (longitude * Math.PI) / 180;
    const sinLat = Math.sin(lat);
    const n = WGS84_A / Math.sqrt(1 - WGS84_E2 * sinLat * sinLat);
    return new Vector3(
        (n + altitude) * Math.cos(lat) * Math.cos(lng),
        (n + altitude) * Math.cos(lat) * Math.sin(lng),
        (n * (1 - WGS84_E2) + altitude) * sinLat,
    );
}

/**
 * Earth-centred, Earth-fixed metres to WGS84 geodetic coordinates (degrees, altitude in metres),
 * iterating until the latitude changes by less than 1e-15 rad (below a micrometre).
 */
export function ecefToGeodetic(x: number, y: number, z: number): { latitude: number; longitude: number; altitude: number } {
    const p = Math.sqrt(x * x + y * y);
    const lng = Math.atan2(y, x);
    let lat = Math.atan2(z, p * (1 - WGS84_E2));
    let h = 0;
    for (let i = 0; i < 10; i++) {
        const sinLat = Math.sin(lat);
        const n = WGS84_A / Math.sqrt(1 - WGS84_E2 * sinLat * sinLat);
        h = Math.abs(Math.cos(lat)) > 1e-12 ? p / Math.cos(lat) - n : Math.abs(z) - WGS84_B;
        const next = Math.atan2(z, p * (1 - (WGS84_E2 * n) / (n + h)));
        const done = Math.abs(next - lat) < 1e-15;
        lat = next;
        if (done) break;
    }
    return { latitude: (lat * 180) / Math.PI, longitude: (lng * 180) / Math.PI, altitude: h };
}

const RAD = Math.PI / 180;

/**
 * A geographic coordinate system (see `GCS`): writes points as three numbers and converts them
 * to and from WGS84 (longitude°, latitude°, altitude m).
 */
export interface CoordinateSystem {
    /** The EPSG code, e.g. `'EPSG:3857'`. */
    readonly name: string;
    toWGS84(point: Vector3): Vector3;
    fromWGS84(point: Vector3): Vector3;
}

function isCoordinateSystem(u: unknown): u is CoordinateSystem {
    return typeof (u as any)?.toWGS84 === 'function' && typeof (u as any)?.fromWGS84 === 'function';
}

/**
 * A WGS84 geographical position: latitude and longitude in degrees, altitude above the
 * ellipsoid in the position's length unit (default metres). As a vector it is its ECEF
 * (Earth-centred, Earth-fixed) coordinate.
 *
 * @example
 * ```ts
 * const vub = new GeographicalPosition(50.82075, 4.39234);
 * const grandPlace = new GeographicalPosition(50.84673, 4.35247);
 * vub.distanceTo(grandPlace);       // metres (haversine)
 * vub.bearing(grandPlace);          // degrees clockwise from north
 * vub.destination(45, 100);         // 100 m to the north-east
 * ```
 */
@SerializableObject({ name: 'GeographicalPosition' })
export class GeographicalPosition extends AbsolutePosition {
    /** Latitude in degrees (-90..90). */
    @SerializableMember({ type: Number })
    public latitude: number;
    /** Longitude in degrees (-180..180). */
    @SerializableMember({ type: Number })
    public longitude: number;
    /** Altitude above the WGS84 ellipsoid, in {@link unit}. */
    @SerializableMember({ type: Number })
    public altitude: number;

    /**
     * @param unit The altitude's length unit; `GCS.WGS84` (upstream's form) means metres, as any
     *  geographical position is WGS84
     * @throws {InvalidValueError} For another coordinate system (convert with `fromVector(v, gcs)`)
     */
    constructor(latitude = 0, longitude = 0, altitude = 0, unit: LengthUnit | CoordinateSystem = LengthUnit.METER) {
        const gcs = isCoordinateSystem(unit);
        if (gcs && unit.name !== 'EPSG:4326') {
            throw new InvalidValueError(`A GeographicalPosition is WGS84; read ${unit.name} coordinates with fromVector(vector, GCS)`);
        }
        super(gcs ? LengthUnit.METER : (unit as LengthUnit));
        this.latitude = latitude;
        this.longitude = longitude;
        this.altitude = altitude;
    }

    public get dimensions(): number {
        return 3;
    }

    public validate(): this {
        if (!Number.isFinite(this.latitude) || !Number.isFinite(this.longitude) || !Number.isFinite(this.altitude)) {
            throw new InvalidValueError(
                `GeographicalPosition has a non-finite coordinate (${this.latitude}, ${this.longitude}, ${this.altitude})`,
            );
        }
        if (Math.abs(this.latitude) > 90) throw new InvalidValueError(`Latitude ${this.latitude} is outside [-90, 90]`);
        return this;
    }

    /**
     * ECEF coordinates in `unit` (default the position's unit), or the coordinates in a geographic
     * coordinate system (`GCS.EPSG3857`, `GCS.WGS84`, `GCS.ECEF`; altitudes in metres).
     */
    public toVector3(unit?: LengthUnit | CoordinateSystem): Vector3 {
        if (isCoordinateSystem(unit)) {
            return unit.fromWGS84(new Vector3(this.longitude, this.latitude, this.unit.convert(this.altitude, LengthUnit.METER)));
        }
        const target = unit ?? this.unit;
        const ecef = this.toECEF();
        return target === LengthUnit.METER ? ecef : ecef.multiplyScalar(LengthUnit.METER.convert(1, target));
    }

    /**
     * Set latitude, longitude and altitude from ECEF coordinates given in `unit` (default the
     * position's unit), or from coordinates in a geographic coordinate system.
     */
    public fromVector(v: { x: number; y: number; z?: number }, unit?: LengthUnit | CoordinateSystem): this {
        if (isCoordinateSystem(unit)) {
            const w = unit.toWGS84(new Vector3(v.x, v.y, v.z ?? 0));
            this.longitude = w.x;
            this.latitude = w.y;
            this.altitude = LengthUnit.METER.convert(w.z, this.unit);
            return this;
        }
        const f = (unit ?? this.unit).convert(1, LengthUnit.METER);
        return this.fromECEF(new Vector3(v.x * f, v.y * f, (v.z ?? 0) * f));
    }

    /** Earth-centred, Earth-fixed coordinates in metres. */
    public toECEF(): Vector3 {
        return geodeticToECEF(this.latitude, this.longitude, this.unit.convert(this.altitude, LengthUnit.METER));
    }

    /** Set this position from ECEF coordinates in metres (iterative, converges to below a micrometre). */
    public fromECEF(ecef: { x: number; y: number; z: number }): this {
        const g = ecefToGeodetic(ecef.x, ecef.y, ecef.z);
        this.latitude = g.latitude;
        this.longitude = g.longitude;
        this.altitude = LengthUnit.METER.convert(g.altitude, this.unit);
        return this;
    }

    /** Great-circle (haversine) distance in metres on the mean Earth sphere. */
    public distanceTo(other: AbsolutePosition): number {
        const o = toGeo(other);
        const dLat = (o.latitude - this.latitude) * RAD;
        const dLng = (o.longitude - this.longitude) * RAD;
        const a = Math.sin(dLat / 2) ** 2 + Math.cos(this.latitude * RAD) * Math.cos(o.latitude * RAD) * Math.sin(dLng / 2) ** 2;
        return 2 * EARTH_MEAN_RADIUS * Math.atan2(Math.sqrt(a), Math.sqrt(1 - a));
    }

    /**
     * Geodesic distance in metres on the WGS84 ellipsoid (Vincenty's inverse formula; accurate
     * to a millimetre). Falls back to haversine for nearly antipodal points where it does not converge.
     */
    public vincentyDistanceTo(other: GeographicalPosition): number {
        const L = (other.longitude - this.longitude) * RAD;
        const U1 = Math.atan((1 - WGS84_F) * Math.tan(this.latitude * RAD));
        const U2 = Math.atan((1 - WGS84_F) * Math.tan(other.latitude * RAD));
        const sinU1 = Math.sin(U1),
            cosU1 = Math.cos(U1),
            sinU2 = Math.sin(U2),
            cosU2 = Math.cos(U2);
        let lambda = L;
        for (let iter = 0; iter < 200; iter++) {
            const sinL = Math.sin(lambda),
                cosL = Math.cos(lambda);
            const sinSigma = Math.sqrt((cosU2 * sinL) ** 2 + (cosU1 * sinU2 - sinU1 * cosU2 * cosL) ** 2);
            if (sinSigma === 0) return 0;
            const cosSigma = sinU1 * sinU2 + cosU1 * cosU2 * cosL;
            const sigma = Math.atan2(sinSigma, cosSigma);
            const sinAlpha = (cosU1 * cosU2 * sinL) / sinSigma;
            const cos2Alpha = 1 - sinAlpha * sinAlpha;
            const cos2SigmaM = cos2Alpha !== 0 ? cosSigma - (2 * sinU1 * sinU2) / cos2Alpha : 0;
            const C = (WGS84_F / 16) * cos2Alpha * (4 + WGS84_F * (4 - 3 * cos2Alpha));
            const prev = lambda;
            lambda = L + (1 - C) * WGS84_F * sinAlpha * (sigma + C * sinSigma * (cos2SigmaM + C * cosSigma * (-1 + 2 * cos2SigmaM ** 2)));
            if (Math.abs(lambda - prev) < 1e-12) {
                const u2 = (cos2Alpha * (WGS84_A ** 2 - WGS84_B ** 2)) / WGS84_B ** 2;
                const A = 1 + (u2 / 16384) * (4096 + u2 * (-768 + u2 * (320 - 175 * u2)));
                const B = (u2 / 1024) * (256 + u2 * (-128 + u2 * (74 - 47 * u2)));
                const dSigma =
                    B *
                    sinSigma *
                    (cos2SigmaM +
                        (B / 4) *
                            (cosSigma * (-1 + 2 * cos2SigmaM ** 2) -
                                (B / 6) * cos2SigmaM * (-3 + 4 * sinSigma ** 2) * (-3 + 4 * cos2SigmaM ** 2)));
                return WGS84_B * A * (sigma - dSigma);
            }
        }
        return this.distanceTo(other);
    }

    /** Initial bearing to `other`, in `unit` (default degrees) clockwise from true north, in [0, 360). */
    public bearing(other: GeographicalPosition, unit: AngleUnit = AngleUnit.DEGREE): number {
        const lat1 = this.latitude * RAD,
            lat2 = other.latitude * RAD;
        const dLng = (other.longitude - this.longitude) * RAD;
        const y = Math.sin(dLng) * Math.cos(lat2);
        const x = Math.cos(lat1) * Math.sin(lat2) - Math.sin(lat1) * Math.cos(lat2) * Math.cos(dLng);
        const deg = (((Math.atan2(y, x) / RAD) % 360) + 360) % 360;
        return AngleUnit.DEGREE.convert(deg, unit);
    }

    /**
     * The position reached after travelling `distance` along a great circle with initial `bearing`.
     * @param bearing clockwise from north, in `angleUnit` (default degrees)
     * @param distance in `lengthUnit` (default metres)
     */
    public destination(
        bearing: number,
        distance: number,
        angleUnit: AngleUnit = AngleUnit.DEGREE,
        lengthUnit: LengthUnit = LengthUnit.METER,
    ): GeographicalPosition {
        const brng = angleUnit.convert(bearing, AngleUnit.RADIAN);
        const d = lengthUnit.convert(distance, LengthUnit.METER) / EARTH_MEAN_RADIUS;
        const lat1 = this.latitude * RAD,
            lng1 = this.longitude * RAD;
        const lat2 = Math.asin(Math.sin(lat1) * Math.cos(d) + Math.cos(lat1) * Math.sin(d) * Math.cos(brng));
        const lng2 = lng1 + Math.atan2(Math.sin(brng) * Math.sin(d) * Math.cos(lat1), Math.cos(d) - Math.sin(lat1) * Math.sin(lat2));
        const out = this.clone();
        out.latitude = lat2 / RAD;
        out.longitude = ((lng2 / RAD + 540) % 360) - 180;
        return out;
    }

    /** East-north-up coordinates (metres) of this position in the local tangent frame at `origin`. */
    public toENU(origin: GeographicalPosition): Vector3 {
        const d = this.toECEF().sub(origin.toECEF());
        const { sLat, cLat, sLng, cLng } = enuBasis(origin);
        return new Vector3(
            -sLng * d.x + cLng * d.y,
            -sLat * cLng * d.x - sLat * sLng * d.y + cLat * d.z,
            cLat * cLng * d.x + cLat * sLng * d.y + sLat * d.z,
        );
    }

    /** The geographical position of an east-north-up offset (metres) from `origin`. */
    public static fromENU(origin: GeographicalPosition, enu: { x: number; y: number; z: number }): GeographicalPosition {
        const { sLat, cLat, sLng, cLng } = enuBasis(origin);
        const o = origin.toECEF();
        const x = o.x - sLng * enu.x - sLat * cLng * enu.y + cLat * cLng * enu.z;
        const y = o.y + cLng * enu.x - sLat * sLng * enu.y + cLat * sLng * enu.z;
        const z = o.z + cLat * enu.y + sLat * enu.z;
        return new GeographicalPosition(0, 0, 0, origin.unit).fromECEF({ x, y, z });
    }

    public clone(): this {
        const copy = super.clone();
        copy.latitude = this.latitude;
        copy.longitude = this.longitude;
        copy.altitude = this.altitude;
        return copy;
    }
}

function toGeo(p: AbsolutePosition): GeographicalPosition {
    if (p instanceof GeographicalPosition) return p;
    return new GeographicalPosition().fromECEF(p.toVector3(LengthUnit.METER));
}

/** Sines and cosines of the origin's latitude and longitude: the axes of its east-north-up frame. */
function enuBasis(origin: GeographicalPosition): { sLat: number; cLat: number; sLng: number; cLng: number } {
    const lat = origin.latitude * RAD;
    const lng = origin.longitude * RAD;
    return { sLat: Math.sin(lat), cLat: Math.cos(lat), sLng: Math.sin(lng), cLng: Math.cos(lng) };
}

import { Vector3 } from '../../math/Vector3';
import { InvalidValueError } from '../../utils/errors';
import { ecefToGeodetic, geodeticToECEF, WGS84_A } from './GeographicalPosition';
import type { CoordinateSystem } from './GeographicalPosition';

/** WGS84 (longitude°, latitude°, altitude m) to ECEF metres. */
function wgs84ToEcef(v: Vector3): Vector3 {
    return geodeticToECEF(v.y, v.x, v.z);
}

/** ECEF metres to WGS84 (longitude°, latitude°, altitude m), iterating to below a micrometre. */
function ecefToWgs84(v: Vector3): Vector3 {
    const g = ecefToGeodetic(v.x, v.y, v.z);
    return new Vector3(g.longitude, g.latitude, g.altitude);
}

/** Spherical (web) Mercator, EPSG:3857: metres on the WGS84 semi-major axis sphere. */
function wgs84ToMercator(v: Vector3): Vector3 {
    if (Math.abs(v.y) > 85.06) throw new InvalidValueError(`EPSG:3857 covers latitudes within ±85.06°, got ${v.y}`);
    const lat = (v.y * Math.PI) / 180;
    return new Vector3((WGS84_A * v.x * Math.PI) / 180, WGS84_A * Math.log(Math.tan(Math.PI / 4 + lat / 2)), v.z);
}

function mercatorToWgs84(v: Vector3): Vector3 {
    const lat = 2 * Math.atan(Math.exp(v.y / WGS84_A)) - Math.PI / 2;
    return new Vector3(((v.x / WGS84_A) * 180) / Math.PI, (lat * 180) / Math.PI, v.z);
}

/**
 * A geographic coordinate system: how a point on the Earth is written as three numbers.
 * - `GCS.WGS84` (also `EPSG4326`): (longitude°, latitude°, altitude m), x east and y north as a
 *   GeographicalPosition's `x`/`y`/`z`;
 * - `GCS.ECEF`: Earth-centred, Earth-fixed metres (what `GeographicalPosition.toVector3()` gives);
 * - `GCS.EPSG3857`: spherical (web) Mercator metres, altitude kept as z.
 *
 * Conversions go through WGS84. In the browser, GCS is in the upstream add-on bundle
 * (`openhps-core-upstream.min.js`).
 *
 * @example
 * ```ts
 * GCS.WGS84.convert(new Vector3(4.392123, 50.820548, 0), GCS.EPSG3857); // (488929.., 6589612.., 0)
 * new GeographicalPosition(50.820548, 4.392123).toVector3(GCS.EPSG3857);  // the same
 * ```
 */
export class GCS implements CoordinateSystem {
    /** WGS84 longitude, latitude (degrees) and altitude (metres). */
    static readonly WGS84 = new GCS(
        'EPSG:4326',
        (v) => v.clone(),
        (v) => v.clone(),
    );
    /** The same as {@link GCS.WGS84}. */
    static readonly EPSG4326 = GCS.WGS84;
    /** Earth-centred, Earth-fixed metres (EPSG:4978). */
    static readonly ECEF = new GCS('EPSG:4978', ecefToWgs84, wgs84ToEcef);
    /** Spherical (web) Mercator metres. */
    static readonly EPSG3857 = new GCS('EPSG:3857', mercatorToWgs84, wgs84ToMercator);

    private constructor(
        /** The EPSG code, e.g. `'EPSG:3857'`. */
        public readonly name: string,
        /** A point in this system as WGS84 (longitude°, latitude°, altitude m). */
        public readonly toWGS84: (point: Vector3) => Vector3,
        /** A WGS84 point (longitude°, latitude°, altitude m) in this system. */
        public readonly fromWGS84: (point: Vector3) => Vector3,
    ) {}

    /** A point written in this system, written in `target`. */
    public convert(point: { x: number; y: number; z?: number }, target: GCS): Vector3 {
        if (!(target instanceof GCS)) throw new InvalidValueError(`GCS.convert needs a target GCS (GCS.WGS84, GCS.ECEF, GCS.EPSG3857)`);
        const v = new Vector3(point.x, point.y, point.z ?? 0);
        if (!v.isFinite()) throw new InvalidValueError(`GCS.convert needs finite coordinates, got (${point.x}, ${point.y}, ${point.z})`);
        if (target === this) return v;
        return target.fromWGS84(this.toWGS84(v));
    }

    /** The EPSG code. */
    public toString(): string {
        return this.name;
    }
}

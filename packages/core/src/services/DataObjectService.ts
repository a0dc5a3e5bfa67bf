import { DataService } from './DataService';
import { DataServiceDriver } from './DataServiceDriver';
import { MemoryDataService } from './MemoryDataService';
import { DataObject } from '../data/object/DataObject';
import { AbsolutePosition } from '../data/position/AbsolutePosition';
import { InvalidValueError } from '../utils/errors';

/**
 * Stores data objects and their last known position (and landmarks, beacons, reference spaces).
 * Every model has one for `DataObject` (in memory unless you add another); add more for
 * subclasses to keep them apart.
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .addService(new DataObjectService(new MemoryDataService(RFDataObject)))
 * ```
 */
export class DataObjectService<T extends DataObject = DataObject> extends DataService<string, T> {
    constructor(driver?: DataServiceDriver<string, T>) {
        super(driver ?? (new MemoryDataService<string, T>(DataObject as any) as DataServiceDriver<string, T>));
    }

    /** Store an object under its own uid. */
    public insertObject(object: T): Promise<T> {
        return this.insert(object.uid, object);
    }

    /** Objects whose position timestamp lies in [start, end]. */
    public findByPositionTimestamp(start: number, end: number): Promise<T[]> {
        return this.findAll({ 'position.timestamp': { $gte: start, $lte: end } });
    }

    /** Objects created before `timestamp` (their `createdTimestamp` is smaller), oldest first. */
    public findBefore(timestamp: number): Promise<T[]> {
        if (!Number.isFinite(timestamp)) throw new InvalidValueError(`findBefore needs a finite timestamp, got ${timestamp}`);
        return this.findAll({ createdTimestamp: { $lt: timestamp } }, { sort: [['createdTimestamp', 1]] });
    }

    /** Objects created after `timestamp` (their `createdTimestamp` is larger), oldest first. */
    public findAfter(timestamp: number): Promise<T[]> {
        if (!Number.isFinite(timestamp)) throw new InvalidValueError(`findAfter needs a finite timestamp, got ${timestamp}`);
        return this.findAll({ createdTimestamp: { $gt: timestamp } }, { sort: [['createdTimestamp', 1]] });
    }

    /**
     * Objects whose position is within `distance` of `position` (in `position`'s unit, default 0:
     * the same point up to 1e-9), nearest first. Positions are compared as 3D vectors in that unit,
     * so a 2D position is at z = 0 and positions stored in another unit are converted.
     *
     * @example
     * ```ts
     * await service.findByPosition(new Absolute2DPosition(5, 6), 0.5); // within 50 cm of (5, 6) m
     * ```
     * @throws {InvalidValueError} For a missing position or a negative or non-finite distance
     */
    public async findByPosition(position: AbsolutePosition, distance = 0): Promise<T[]> {
        if (!(position instanceof AbsolutePosition)) throw new InvalidValueError('findByPosition needs an AbsolutePosition');
        if (!(distance >= 0) || !Number.isFinite(distance)) {
            throw new InvalidValueError(`findByPosition needs a finite distance >= 0, got ${distance}`);
        }
        const unit = position.unit;
        const center = position.toVector3(unit);
        const limit = distance + 1e-9;
        const hits: Array<{ o: T; d: number }> = [];
        for (const o of await this.findAll({ position: { $exists: true } })) {
            const p = o.position;
            if (!p) continue;
            const d = p.toVector3(unit).distanceTo(center);
            if (d <= limit) hits.push({ o, d });
        }
        return hits.sort((a, b) => a.d - b.d).map((h) => h.o);
    }

    /** Objects whose parent is `parentUID`. */
    public findByParentUID(parentUID: string): Promise<T[]> {
        return this.findAll({ parentUID });
    }

    /** Objects by display name. */
    public findByDisplayName(displayName: string): Promise<T[]> {
        return this.findAll({ displayName });
    }
}

import { DataService } from './DataService';
import { DataServiceDriver } from './DataServiceDriver';
import { MemoryDataService } from './MemoryDataService';
import { SerializableMember, SerializableObject } from '../serialization/decorators';
import { AbsolutePosition } from '../data/position/AbsolutePosition';
import type { DataObject } from '../data/object/DataObject';
import type { Constructor } from '../serialization/metadata';

/** One stored position of an object's history. */
@SerializableObject({ name: 'TrajectoryEntry' })
export class TrajectoryEntry {
    /** `${objectUID}:${timestamp}` */
    @SerializableMember({ type: String })
    public uid: string;
    @SerializableMember({ type: String })
    public objectUID: string;
    @SerializableMember({ type: Number })
    public timestamp: number;
    @SerializableMember({ type: AbsolutePosition })
    public position: AbsolutePosition;

    constructor(objectUID = '', position?: AbsolutePosition) {
        this.objectUID = objectUID;
        this.position = position as AbsolutePosition;
        this.timestamp = position?.timestamp ?? 0;
        this.uid = `${objectUID}:${this.timestamp}`;
    }
}

/** Options of a {@link TrajectoryService}. */
export interface TrajectoryServiceOptions {
    /** Let the model's sinks append the position of every object they store. Default true. */
    autoBind?: boolean;
    /** With `autoBind`: append only the positions of objects of this class. Default: every object. */
    dataService?: Constructor<DataObject>;
}

/**
 * The position history of data objects, stored one entry per position. When a model has one,
 * its sinks append the position of every object they store (unless `autoBind` is false). Query
 * one object's trajectory by time range.
 *
 * `T` is the type of the stored values: {@link TrajectoryEntry}, or upstream's `Trajectory`
 * when the driver is made for it (`new TrajectoryService(new MemoryDataService(Trajectory))`, the
 * compat API: `appendPosition`, `findCurrentTrajectory`, `findTrajectoryByRange`).
 *
 * @example
 * ```ts
 * ModelBuilder.create().addService(new TrajectoryService())...
 * const track = await model.findService(TrajectoryService).findTrajectory('sphero', t0, t1);
 * ```
 */
export class TrajectoryService<T = TrajectoryEntry> extends DataService<string, T> {
    /** The options given to the constructor. */
    public options: TrajectoryServiceOptions;

    constructor(driver?: DataServiceDriver<string, T>, options: TrajectoryServiceOptions = {}) {
        super(driver ?? (new MemoryDataService<string, TrajectoryEntry>(TrajectoryEntry) as any));
        this.options = options;
    }

    /** Append a position to an object's trajectory. */
    public append(objectUID: string, position: AbsolutePosition): Promise<TrajectoryEntry> {
        const entry = new TrajectoryEntry(objectUID, position);
        return this.insert(entry.uid, entry as T) as Promise<any>;
    }

    /** The positions of an object, oldest first, optionally within [start, end]. */
    public async findTrajectory(objectUID: string, start?: number, end?: number): Promise<AbsolutePosition[]> {
        const ts: any = {};
        if (start !== undefined) ts.$gte = start;
        if (end !== undefined) ts.$lte = end;
        const query: any = { objectUID };
        if (start !== undefined || end !== undefined) query.timestamp = ts;
        const entries = (await this.driver.findAll(query, { sort: [['timestamp', 1]] })) as TrajectoryEntry[];
        return entries.map((e) => e.position);
    }
}

/**
 * Upstream 1.x's trajectory documents (`Trajectory`) and the TrajectoryService methods that use
 * them, built on this project's storage of one {@link TrajectoryEntry} per position: a
 * `Trajectory` is assembled from the stored entries when it is read, and appending a position
 * stores one entry (it never rewrites a growing document).
 *
 * A TrajectoryService is in "trajectory mode" when its driver is made for `Trajectory` (or a
 * subclass): `new TrajectoryService(new MemoryDataService(Trajectory))`, upstream's form. Its
 * `findAll`, `findOne`, `findByUID`, `count`, `insert(uid, trajectory)`, `delete(uid)` and
 * `deleteAll` then work on trajectories, while the driver keeps the entries.
 *
 * @module
 */
import { SerializableArrayMember, SerializableMember, SerializableObject } from '../serialization/decorators';
import { AbsolutePosition } from '../data/position/AbsolutePosition';
import { DataObject } from '../data/object/DataObject';
import { TrajectoryEntry, TrajectoryService } from '../services/TrajectoryService';
import { DataService } from '../services/DataService';
import { MemoryDataService } from '../services/MemoryDataService';
import type { FindOptions } from '../services/DataServiceDriver';
import type { FilterQuery } from '../services/Query';
import { InvalidValueError } from '../utils/errors';

/**
 * Upstream's trajectory: the positions of one object, oldest first, under a trajectory uid (by
 * default the object's uid). Here it is a value assembled from the stored entries, not a stored
 * document.
 *
 * @example
 * ```ts
 * const service = new TrajectoryService(new MemoryDataService(Trajectory));
 * await service.appendPosition(object);
 * const trajectory = await service.findCurrentTrajectory(object.uid);
 * trajectory.positions; // oldest first
 * ```
 */
@SerializableObject({ name: 'Trajectory' })
export class Trajectory {
    /** The trajectory's uid (the object's uid unless a uid was given to `appendPosition`). */
    @SerializableMember({ type: String })
    public uid: string;
    /** The uid of the object that moved. */
    @SerializableMember({ type: String })
    public objectUID: string;
    /** The positions, oldest first. */
    @SerializableArrayMember(AbsolutePosition)
    public positions: AbsolutePosition[] = [];
    /** The timestamp of the first position (upstream: when the trajectory was created). */
    @SerializableMember({ type: Number })
    public createdTimestamp: number;

    constructor(objectUID?: string, uid?: string) {
        this.objectUID = objectUID as string;
        this.uid = (uid ?? objectUID) as string;
        this.createdTimestamp = -1;
    }

    /** The timestamp of the first position, -1 without positions. */
    public get trajectoryStart(): number {
        return this.positions.length === 0 ? -1 : this.positions[0].timestamp;
    }

    /** The timestamp of the last position, -1 without positions. */
    public get trajectoryEnd(): number {
        return this.positions.length === 0 ? -1 : this.positions[this.positions.length - 1].timestamp;
    }

    /** The timestamps of the positions, oldest first. */
    public get timestamps(): number[] {
        return this.positions.map((p) => p.timestamp);
    }
}

// an entry of a trajectory whose uid is not its object's uid carries the trajectory's uid
SerializableMember({ type: String })(TrajectoryEntry.prototype, 'trajectoryUID');

declare module '../services/TrajectoryService' {
    interface TrajectoryEntry {
        /** The uid of the trajectory, when it is not the object's uid (`appendPosition(object, uid)`). */
        trajectoryUID?: string;
    }

    interface TrajectoryServiceOptions {
        /** The trajectory uid of an object's positions that `appendPosition(object)` stores. Default: its uid. */
        defaultUID?: (object: DataObject) => string;
    }

    // eslint-disable-next-line @typescript-eslint/no-unused-vars -- declaration merging needs the class's type parameter
    interface TrajectoryService<T> {
        /**
         * Append the object's current position (`object.position`) to its trajectory: the one with
         * the uid given, else `options.defaultUID(object)`, else the object's uid. Stores one entry.
         * @returns the stored entry
         * @throws {InvalidValueError} (rejects) when the object has no position
         */
        appendPosition(object: DataObject, uid?: string): Promise<TrajectoryEntry>;
        /**
         * The object's trajectory that has the latest position (of two that end at the same time,
         * the one that began first), or undefined when it has none.
         */
        findCurrentTrajectory(object: DataObject | string): Promise<Trajectory | undefined>;
        /**
         * The object's latest trajectory that has a position in [start, end] (each bound optional;
         * a Date is taken as milliseconds), whole, or undefined. For the positions within the
         * range alone use `findTrajectory(uid, start, end)`.
         */
        findTrajectoryByRange(object: DataObject | string, start?: Date | number, end?: Date | number): Promise<Trajectory | undefined>;
        /** The uids of the object's trajectories. */
        findTrajectories(object: DataObject | string): Promise<string[]>;
    }
}

type AnyTrajectoryService = TrajectoryService<any>;

/** Whether a service keeps upstream trajectories (its driver was made for Trajectory). */
function keepsTrajectories(service: AnyTrajectoryService): boolean {
    const type = service.dataType;
    return type === Trajectory || (typeof type === 'function' && type.prototype instanceof Trajectory);
}

/** The uid of the trajectory an entry belongs to. */
function trajectoryOf(entry: TrajectoryEntry): string {
    return entry.trajectoryUID ?? entry.objectUID;
}

/** Group entries into trajectories (instances of the service's type), positions oldest first. */
function assemble(service: AnyTrajectoryService, entries: TrajectoryEntry[]): Trajectory[] {
    const byUID = new Map<string, Trajectory>();
    const sorted = entries.slice().sort((a, b) => a.timestamp - b.timestamp);
    for (const entry of sorted) {
        const uid = trajectoryOf(entry);
        let trajectory = byUID.get(uid);
        if (!trajectory) {
            trajectory = new (service.dataType as typeof Trajectory)(entry.objectUID, uid);
            trajectory.uid = uid;
            trajectory.objectUID = entry.objectUID;
            trajectory.createdTimestamp = entry.timestamp;
            byUID.set(uid, trajectory);
        }
        trajectory.positions.push(entry.position);
    }
    return Array.from(byUID.values());
}

/** The entries of an object, or of every object. */
function entriesOf(service: AnyTrajectoryService, objectUID?: string): Promise<TrajectoryEntry[]> {
    return service.driver.findAll(objectUID === undefined ? undefined : { objectUID }) as Promise<TrajectoryEntry[]>;
}

/** The entry of one position of an object in a trajectory (marked with the trajectory's uid when it is not the object's). */
function entryOf(objectUID: string, position: AbsolutePosition, trajectoryUID: string): TrajectoryEntry {
    const entry = new TrajectoryEntry(objectUID, position);
    if (trajectoryUID !== objectUID) {
        entry.trajectoryUID = trajectoryUID;
        entry.uid = `${trajectoryUID}:${entry.timestamp}`;
    }
    return entry;
}

/** The trajectory with the latest position. */
function latest(trajectories: Trajectory[]): Trajectory | undefined {
    let best: Trajectory | undefined;
    for (const t of trajectories) if (!best || t.trajectoryEnd > best.trajectoryEnd) best = t;
    return best;
}

const uidOf = (object: DataObject | string): string => (object instanceof DataObject ? object.uid : object);
const timeOf = (t: Date | number | undefined): number | undefined => (t instanceof Date ? t.getTime() : t);

/** The trajectories matching a query (upstream's document query), sorted and limited as asked. */
async function queryTrajectories(service: AnyTrajectoryService, query?: FilterQuery<any>, options?: FindOptions): Promise<Trajectory[]> {
    const objectUID = query && typeof (query as any).objectUID === 'string' ? (query as any).objectUID : undefined;
    const trajectories = assemble(service, await entriesOf(service, objectUID));
    if (!query && !options) return trajectories;
    // the query, sort and limit mean what they mean for any data service: those of the memory driver
    const view = new MemoryDataService<string, Trajectory>(service.dataType as typeof Trajectory);
    for (const t of trajectories) await view.insert(t.uid, t);
    return view.findAll(query, options);
}

/** The entries of one trajectory. */
async function entriesOfTrajectory(service: AnyTrajectoryService, uid: string): Promise<TrajectoryEntry[]> {
    const candidates = (await service.driver.findAll({ $or: [{ trajectoryUID: uid }, { objectUID: uid }] } as any)) as TrajectoryEntry[];
    return candidates.filter((e) => trajectoryOf(e) === uid);
}

// the methods are set on the prototype (typed loosely: the DataService ones change their value type in trajectory mode)
const proto: any = TrajectoryService.prototype;
const base = DataService.prototype;

proto.appendPosition = function (this: AnyTrajectoryService, object: DataObject, uid?: string): Promise<TrajectoryEntry> {
    const position = object?.position;
    if (!position) return Promise.reject(new InvalidValueError(`appendPosition: object "${object?.uid}" has no position`));
    const entry = entryOf(object.uid, position, uid ?? (this.options as any).defaultUID?.(object) ?? object.uid);
    return this.insert(entry.uid, entry);
};

proto.findCurrentTrajectory = async function (this: AnyTrajectoryService, object: DataObject | string) {
    return latest(assemble(this, await entriesOf(this, uidOf(object))));
};

proto.findTrajectoryByRange = async function (
    this: AnyTrajectoryService,
    object: DataObject | string,
    start?: Date | number,
    end?: Date | number,
) {
    const from = timeOf(start) ?? -Infinity;
    const to = timeOf(end) ?? Infinity;
    const trajectories = assemble(this, await entriesOf(this, uidOf(object)));
    return latest(trajectories.filter((t) => t.positions.some((p) => p.timestamp >= from && p.timestamp <= to)));
};

proto.findTrajectories = async function (this: AnyTrajectoryService, object: DataObject | string) {
    return assemble(this, await entriesOf(this, uidOf(object))).map((t) => t.uid);
};

// in trajectory mode, the DataService methods work on trajectories

proto.findAll = function (this: AnyTrajectoryService, query?: FilterQuery<any>, options?: FindOptions) {
    if (!keepsTrajectories(this)) return base.findAll.call(this, query, options);
    return queryTrajectories(this, query, options);
};

proto.findOne = async function (this: AnyTrajectoryService, query?: FilterQuery<any>, options?: FindOptions) {
    if (!keepsTrajectories(this)) return base.findOne.call(this, query, options);
    return (await queryTrajectories(this, query, { ...options, limit: 1 }))[0];
};

proto.findByUID = async function (this: AnyTrajectoryService, uid: string) {
    if (!keepsTrajectories(this)) return base.findByUID.call(this, uid);
    return assemble(this, await entriesOfTrajectory(this, uid))[0];
};

proto.count = async function (this: AnyTrajectoryService, query?: FilterQuery<any>) {
    if (!keepsTrajectories(this)) return base.count.call(this, query);
    return (await queryTrajectories(this, query)).length;
};

proto.insert = async function (this: AnyTrajectoryService, uid: string, value: any) {
    if (!keepsTrajectories(this) || value instanceof TrajectoryEntry) return base.insert.call(this, uid, value);
    if (!(value instanceof Trajectory))
        throw new InvalidValueError(`TrajectoryService.insert("${uid}"): a Trajectory or a TrajectoryEntry, not ${String(value)}`);
    // a whole trajectory replaces the stored one: its entries are written again
    for (const e of await entriesOfTrajectory(this, uid)) await this.driver.delete(e.uid);
    for (const position of value.positions) {
        const entry = entryOf(value.objectUID, position, uid);
        await this.driver.insert(entry.uid, entry);
    }
    this.emit('insert', uid, value);
    return value;
};

proto.delete = async function (this: AnyTrajectoryService, uid: string) {
    if (!keepsTrajectories(this)) return base.delete.call(this, uid);
    for (const e of await entriesOfTrajectory(this, uid)) await this.driver.delete(e.uid);
    this.emit('delete', uid);
};

proto.deleteAll = async function (this: AnyTrajectoryService, query?: FilterQuery<any>) {
    if (!keepsTrajectories(this) || !query) return base.deleteAll.call(this, query);
    for (const t of await queryTrajectories(this, query)) {
        for (const e of await entriesOfTrajectory(this, t.uid)) await this.driver.delete(e.uid);
    }
    this.emit('deleteAll', query);
};

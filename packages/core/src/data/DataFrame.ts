import { SerializableMapMember, SerializableMember, SerializableObject } from '../serialization/decorators';
import { DataObject } from './object/DataObject';
import { TimeService } from '../services/TimeService';
import { generateUUID } from '../utils/uuid';
import { deepClone } from '../utils/deepClone';
import { InvalidValueError } from '../utils/errors';
import { SensorObject } from './object/SensorObject';

/**
 * The unit of data that travels through a positioning model: a uniquely identified,
 * timestamped envelope holding the source object that produced the data (a camera, a
 * receiver), any other objects relevant to it (detected objects, landmarks, reference
 * spaces) and, in subclasses, the raw sensor data itself (an image, an acceleration).
 *
 * @example
 * ```ts
 * const frame = new DataFrame(new DataObject('phone'));
 * frame.addObject(new DataObject('beacon-1'));
 * frame.getObjects();                 // [phone, beacon-1]
 * frame.getObjectByUID('beacon-1');
 * ```
 */
@SerializableObject({ name: 'DataFrame' })
export class DataFrame {
    /** Unique identifier, so frames processed in parallel can be merged later. */
    @SerializableMember({ type: String })
    public uid!: string;
    /** @internal the creation time, undefined until it is given, stamped or read */
    public _createdTimestamp?: number;
    /**
     * When the frame was created, in the TimeService unit of the model that handles it. Unless
     * set, it is stamped when the frame enters a node (with that node's model's time), or when
     * first read (with {@link TimeService.current}, else the real-time {@link TimeService.default}).
     */
    @SerializableMember({ type: Number })
    public get createdTimestamp(): number {
        return this._createdTimestamp ?? (this._createdTimestamp = TimeService.now());
    }

    public set createdTimestamp(timestamp: number) {
        this._createdTimestamp = timestamp;
    }

    @SerializableMember({ type: String, name: 'source' })
    protected _sourceUID?: string;
    @SerializableMapMember(String, DataObject, { name: 'objects' })
    protected _objects: Map<string, DataObject> = new Map();

    /**
     * @param source the object that obtained the data (held by reference, one of {@link getObjects});
     *  or a frame to copy: the new frame (of this class, e.g. a subclass frame made from a plain
     *  one) gets its uid, creation time, objects (the same instances, in a table of its own),
     *  source and any other data it has (by reference), as upstream's `new DataFrame(frame)`;
     *  use {@link clone} for a deep copy
     */
    constructor(source?: DataObject | DataFrame) {
        if (source instanceof DataFrame) {
            // its time is read (so stamped) once: both frames keep one time
            Object.assign(this, source, { _objects: new Map(source._objects), _createdTimestamp: source.createdTimestamp });
            return;
        }
        this.uid = generateUUID();
        this._createdTimestamp = TimeService.currentTime();
        if (source) this.source = source;
    }

    /**
     * Give the timestamps of this frame that are still unset (the frame's, its objects', their
     * positions') the current time of `time`. A node does this when a frame without a timestamp
     * is pushed into it, and a sink for every frame before it stores the objects, so what was
     * created outside any model (or after an `await` in a node) takes the time of the model that
     * handles it.
     */
    public stamp(time: TimeService): this {
        let now: number | undefined;
        if (this._createdTimestamp === undefined) this._createdTimestamp = now = time.now();
        for (const o of this._objects.values()) {
            if (!o._unstamped()) continue;
            if (now === undefined) now = time.now();
            o._stamp(now);
        }
        return this;
    }

    /**
     * The object that obtained the data (one of {@link getObjects}).
     *
     * Typed as always present, since a frame is almost always made from its source
     * (`new DataFrame(phone)`) and upstream OpenHPS 1.x types it the same way; it is `undefined`
     * for a frame made without one (`new DataFrame()`) or after `removeObject(source)`. Code that
     * handles such frames checks `hasSource()` (or `frame.source?.`).
     */
    public get source(): DataObject {
        return (this._sourceUID === undefined ? undefined : this._objects.get(this._sourceUID)) as DataObject;
    }

    /** Whether the frame has a source object (see {@link source}). */
    public hasSource(): boolean {
        return this._sourceUID !== undefined && this._objects.has(this._sourceUID);
    }

    public set source(object: DataObject | undefined) {
        if (object === undefined) {
            this._sourceUID = undefined;
            return;
        }
        this._sourceUID = object.uid;
        this._objects.set(object.uid, object);
    }

    /**
     * Add (or replace, by uid) an object.
     *
     * @throws {InvalidValueError} When `object` is not a DataObject (e.g. `undefined`)
     */
    public addObject(object: DataObject): this {
        if (!(object instanceof DataObject)) {
            throw new InvalidValueError(`DataFrame.addObject needs a DataObject, got ${object === null ? 'null' : typeof object}`);
        }
        this._objects.set(object.uid, object);
        return this;
    }

    /**
     * Add (or replace, by uid) a sensor: an object of the frame like any other, found again with
     * {@link getSensor}.
     *
     * @example
     * ```ts
     * frame.addSensor(new Gyroscope('imu-gyro', AngularVelocity.fromArray([0, 0, 0.1]), 100));
     * frame.getSensor(Gyroscope)!.value; // (0, 0, 0.1) rad/s
     * ```
     * @throws {InvalidValueError} When `sensor` is not a SensorObject
     */
    public addSensor(sensor: SensorObject): this {
        if (!(sensor instanceof SensorObject)) {
            throw new InvalidValueError(
                `DataFrame.addSensor needs a SensorObject, got ${(sensor as any)?.constructor?.name ?? String(sensor)}`,
            );
        }
        return this.addObject(sensor);
    }

    /** The first sensor of a class in the frame (in insertion order), or `undefined`. */
    public getSensor<T extends SensorObject>(type: new (...args: any[]) => T): T | undefined {
        for (const o of this._objects.values()) if (o instanceof type) return o as T;
        return undefined;
    }

    /** Remove an object (by instance or uid). Removing the source also clears the source. */
    public removeObject(object: DataObject | string): this {
        const uid = typeof object === 'string' ? object : object.uid;
        this._objects.delete(uid);
        if (uid === this._sourceUID) this._sourceUID = undefined;
        return this;
    }

    /** The objects of the frame, optionally only those of a class. */
    public getObjects<T extends DataObject = DataObject>(type?: new (...args: any[]) => T): T[] {
        const out: T[] = [];
        for (const o of this._objects.values()) if (type === undefined || o instanceof type) out.push(o as T);
        return out;
    }

    /** The object with a uid, if the frame has it. */
    public getObjectByUID<T extends DataObject = DataObject>(uid: string): T | undefined {
        return this._objects.get(uid) as T | undefined;
    }

    /** Whether the frame holds an object (by instance or uid). */
    public hasObject(object: DataObject | string): boolean {
        return this._objects.has(typeof object === 'string' ? object : object.uid);
    }

    /** Number of objects in the frame. */
    public get objectCount(): number {
        return this._objects.size;
    }

    /** A deep copy with the same uid and timestamp (use the `clone` shape with `repack` for a new frame). */
    public clone(): this {
        return deepClone(this);
    }
}

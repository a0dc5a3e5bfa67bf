import { SerializableArrayMember, SerializableMember, SerializableObject } from '../../serialization/decorators';
import { AbsolutePosition } from '../position/AbsolutePosition';
import { RelativePosition } from '../position/RelativePosition';
import { TimeService } from '../../services/TimeService';
import { generateUUID } from '../../utils/uuid';
import { InvalidValueError } from '../../utils/errors';
import { deepClone } from '../../utils/deepClone';
import type { ReferenceSpace } from '../space/ReferenceSpace';

/**
 * Anything relevant to positioning: a tracked person or asset, a sensor, a landmark, a
 * reference space. It keeps its last known absolute position (always stored in the global
 * reference space) and any number of positions relative to other objects.
 *
 * @example
 * ```ts
 * const object = new DataObject("mvdewync@vub.be");
 * object.displayName = "Maxim Van de Wynckel";
 * object.setPosition(new GeographicalPosition(50.82075, 4.39234));
 * ```
 */
@SerializableObject({ name: 'DataObject' })
export class DataObject {
    /** @internal the creation time, undefined until it is given, stamped or read */
    public _createdTimestamp?: number;

    /**
     * When the object was created, in the TimeService unit. Unless set, it is stamped when a frame
     * holding it enters a node, or when first read (see {@link TimeService.now}).
     */
    @SerializableMember({ type: Number })
    public get createdTimestamp(): number {
        return this._createdTimestamp ?? (this._createdTimestamp = TimeService.now());
    }

    public set createdTimestamp(timestamp: number) {
        this._createdTimestamp = timestamp;
    }

    /** Unique identifier: given, or a random UUID. */
    @SerializableMember({ type: String })
    public uid: string;
    /** A human-friendly name. */
    @SerializableMember({ type: String })
    public displayName?: string;
    /** The uid of the parent object (e.g. the tracked actor a sensor belongs to). */
    @SerializableMember({ type: String })
    public parentUID?: string;
    @SerializableMember({ type: AbsolutePosition, name: 'position' })
    protected _position?: AbsolutePosition;
    @SerializableArrayMember(RelativePosition, { name: 'relativePositions' })
    protected _relativePositions: RelativePosition[] = [];

    constructor(uid?: string, displayName?: string) {
        this.uid = uid ?? generateUUID();
        this.displayName = displayName;
        this._createdTimestamp = TimeService.currentTime();
    }

    /** @internal Whether this object or one of its positions has no timestamp yet. */
    public _unstamped(): boolean {
        if (this._createdTimestamp === undefined) return true;
        const p = this._position;
        if (p !== undefined && !p.hasTimestamp) return true;
        const relative = this._relativePositions;
        for (let i = 0; i < relative.length; i++) if (!relative[i].hasTimestamp) return true;
        return false;
    }

    /** @internal Give the unset timestamps of this object and its positions the time `now`. */
    public _stamp(now: number): void {
        if (this._createdTimestamp === undefined) this._createdTimestamp = now;
        if (this._position !== undefined && !this._position.hasTimestamp) this._position.timestamp = now;
        const relative = this._relativePositions;
        for (let i = 0; i < relative.length; i++) if (!relative[i].hasTimestamp) relative[i].timestamp = now;
    }

    /** The last known absolute position, in the global reference space. */
    public get position(): AbsolutePosition | undefined {
        return this._position;
    }

    public set position(position: AbsolutePosition | undefined) {
        if (position !== undefined) position.validate();
        this._position = position;
    }

    /**
     * Set the current position. With a reference space, `position` is expressed in that space and
     * stored transformed to the global space (the space's inverse transformation).
     * @throws InvalidValueError for NaN or infinite coordinates
     */
    public setPosition(position: AbsolutePosition, referenceSpace?: ReferenceSpace): this {
        if (position === undefined || position === null) throw new InvalidValueError('setPosition() needs a position');
        position.validate();
        this._position = referenceSpace ? referenceSpace.transform(position, { inverse: true }) : position;
        return this;
    }

    /** The current position, in the global space or transformed into `referenceSpace`. */
    public getPosition(referenceSpace?: ReferenceSpace): AbsolutePosition | undefined {
        if (!this._position || !referenceSpace) return this._position;
        return referenceSpace.transform(this._position);
    }

    /** Add a relative position, replacing an existing one of the same kind to the same object. */
    public addRelativePosition(relative: RelativePosition): this {
        const list = this._relativePositions;
        const i = list.findIndex((r) => r.referenceObjectUID === relative.referenceObjectUID && r.constructor === relative.constructor);
        if (i >= 0) list[i] = relative;
        else list.push(relative);
        return this;
    }

    /** The relative positions, all or those to one reference object. */
    public getRelativePositions<R extends RelativePosition = RelativePosition>(referenceObjectUID?: string): R[] {
        return (
            referenceObjectUID === undefined
                ? this._relativePositions.slice()
                : this._relativePositions.filter((r) => r.referenceObjectUID === referenceObjectUID)
        ) as R[];
    }

    /** The relative position of one kind to one object, if any. */
    public getRelativePosition<R extends RelativePosition>(referenceObjectUID: string, type?: new (...args: any[]) => R): R | undefined {
        return this._relativePositions.find(
            (r) => r.referenceObjectUID === referenceObjectUID && (type === undefined || r instanceof type),
        ) as R | undefined;
    }

    /** Remove relative positions to an object (of one kind, or all). */
    public removeRelativePositions(referenceObjectUID: string, type?: new (...args: any[]) => RelativePosition): this {
        this._relativePositions = this._relativePositions.filter(
            (r) => !(r.referenceObjectUID === referenceObjectUID && (type === undefined || r instanceof type)),
        );
        return this;
    }

    /** The uids of every object this object has a relative position to. */
    public get relativeObjectUIDs(): string[] {
        return Array.from(new Set(this._relativePositions.map((r) => r.referenceObjectUID)));
    }

    /** A deep copy with the same uid. */
    public clone(): this {
        return deepClone(this);
    }
}

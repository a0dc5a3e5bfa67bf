import { Unit } from '../../units';
import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { TimeService } from '../../services/TimeService';
import { Accuracy } from '../values/Accuracy';
import { Accuracy1D } from '../values/Accuracy1D';
import { InvalidValueError } from '../../utils/errors';

/** Anything with a uid that a relative position can refer to (a DataObject). */
export interface ReferenceObject {
    uid: string;
}

/**
 * A position relative to another object (the reference object): a distance, an angle, a
 * velocity, an offset or an orientation. A data object can hold several relative positions to
 * the same object, one of each kind.
 */
@SerializableObject({ name: 'RelativePosition' })
export abstract class RelativePosition<V = any, U extends Unit = Unit> {
    /** the timestamp, undefined until it is given, stamped or read */
    protected _timestamp?: number;

    /** Whether the position has a timestamp (given, stamped, or read: reading {@link timestamp} sets one). */
    public get hasTimestamp(): boolean {
        return this._timestamp !== undefined;
    }

    /**
     * When the relative position was measured, in the TimeService unit. Unless set, it is stamped
     * when a frame holding it enters a node, or when first read (see {@link TimeService.now}).
     */
    @SerializableMember({ type: Number })
    public get timestamp(): number {
        return this._timestamp ?? (this._timestamp = TimeService.now());
    }

    public set timestamp(timestamp: number) {
        this._timestamp = timestamp;
    }
    /** The uid of the object this position is relative to. */
    @SerializableMember({ type: String })
    public referenceObjectUID: string;
    /** The value: a distance, an angle, a vector ... */
    public abstract referenceValue: V;
    /** Unit of the reference value. */
    @SerializableMember({ type: Unit })
    public unit?: U;
    @SerializableMember({ type: Accuracy, name: 'accuracy' })
    protected _accuracy?: Accuracy;

    /**
     * @param referenceObject the uid of the reference object, or the object itself (its `uid` is taken)
     * @param unit unit of the reference value
     * @throws InvalidValueError for a reference that is neither a string nor an object with a string `uid`
     */
    constructor(referenceObject: string | ReferenceObject = '', unit?: U) {
        this.referenceObjectUID = RelativePosition.referenceUID(referenceObject);
        this.unit = unit;
        this._timestamp = TimeService.currentTime();
    }

    /** The uid of a reference given as a uid or as the object itself. */
    protected static referenceUID(reference: string | ReferenceObject): string {
        const uid = typeof reference === 'string' ? reference : reference?.uid;
        if (typeof uid !== 'string') throw new InvalidValueError(`Not a reference object or uid: ${String(reference)}`);
        return uid;
    }

    /** The accuracy of the value (default 1 in its unit); a number becomes a 1D accuracy in its unit. */
    public get accuracy(): Accuracy {
        if (!this._accuracy) this._accuracy = new Accuracy1D(1, this.unit as any);
        return this._accuracy;
    }

    public set accuracy(value: Accuracy | number) {
        this._accuracy = typeof value === 'number' ? new Accuracy1D(value, this.unit as any) : value;
    }
}

import { LengthUnit } from '../../units';
import { Vector3 } from '../../math/Vector3';
import { Quaternion } from '../../math/Quaternion';
import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { TimeService } from '../../services/TimeService';
import { Orientation } from '../values/Orientation';
import { Velocity } from '../values/Velocity';
import { LinearVelocity } from '../values/LinearVelocity';
import { AngularVelocity } from '../values/AngularVelocity';
import { Accuracy } from '../values/Accuracy';
import { Accuracy1D } from '../values/Accuracy1D';
import { InvalidValueError } from '../../utils/errors';

/**
 * A fixed position in a reference space, with its timestamp, accuracy, orientation, linear
 * velocity (body frame, m/s) and angular velocity (rad/s), and the length unit of its coordinates.
 * Every absolute position converts to a 3D vector ({@link toVector3}), so 2D positions can be
 * used in 3D spaces.
 *
 * @example
 * ```ts
 * const p = new Absolute2DPosition(3, 4, LengthUnit.CENTIMETER);
 * p.accuracy = 2;                      // 2 cm (a number takes the position's unit)
 * p.orientation = Orientation.fromEuler({ yaw: 90, unit: AngleUnit.DEGREE });
 * p.toVector3(LengthUnit.METER);       // (0.03, 0.04, 0)
 * ```
 */
@SerializableObject({ name: 'AbsolutePosition' })
export abstract class AbsolutePosition {
    /** the timestamp, undefined until it is given, stamped or read */
    protected _timestamp?: number;

    /** Whether the position has a timestamp (given, stamped, or read: reading {@link timestamp} sets one). */
    public get hasTimestamp(): boolean {
        return this._timestamp !== undefined;
    }

    /**
     * When the position was recorded or last modified, in the TimeService unit. Unless set, it is stamped
     * when a frame holding it enters a node, or when first read (see {@link TimeService.now}).
     */
    @SerializableMember({ type: Number })
    public get timestamp(): number {
        return this._timestamp ?? (this._timestamp = TimeService.now());
    }

    public set timestamp(timestamp: number) {
        this._timestamp = timestamp;
    }

    /** Linear and angular velocity at this position. */
    @SerializableMember({ type: Velocity })
    public velocity: Velocity = new Velocity();

    /**
     * The linear velocity (`velocity.linear`), as upstream OpenHPS 1.x spells it. Setting it
     * replaces `velocity.linear`, so it is serialised and transformed with the position.
     *
     * @example
     * ```ts
     * position.linearVelocity = new LinearVelocity(0.5, 0, 0); // same as position.velocity.linear = ...
     * ```
     * @throws InvalidValueError when set to anything but a LinearVelocity
     */
    public get linearVelocity(): LinearVelocity {
        return this.velocity.linear;
    }

    public set linearVelocity(value: LinearVelocity) {
        if (!(value instanceof LinearVelocity)) throw new InvalidValueError('Not a LinearVelocity');
        this.velocity.linear = value;
    }

    /** The angular velocity (`velocity.angular`), as upstream OpenHPS 1.x spells it. @throws InvalidValueError for anything but an AngularVelocity */
    public get angularVelocity(): AngularVelocity {
        return this.velocity.angular;
    }

    public set angularVelocity(value: AngularVelocity) {
        if (!(value instanceof AngularVelocity)) throw new InvalidValueError('Not an AngularVelocity');
        this.velocity.angular = value;
    }

    /** Orientation at this position, relative to the space's X axis. */
    @SerializableMember({ type: Orientation })
    public orientation?: Orientation;

    /** Length unit of the coordinates. */
    @SerializableMember({ type: LengthUnit })
    public unit: LengthUnit;

    /** The reference space the coordinates are expressed in (undefined: the global space). */
    @SerializableMember({ type: String })
    public referenceSpaceUID?: string;

    @SerializableMember({ type: Accuracy, name: 'accuracy' })
    protected _accuracy?: Accuracy;

    constructor(unit: LengthUnit = LengthUnit.METER) {
        this.unit = unit;
        this._timestamp = TimeService.currentTime();
    }

    /** The accuracy; by default 1 in the position's unit. Set a number for a 1D accuracy in the position's unit. */
    public get accuracy(): Accuracy {
        if (this._accuracy === undefined) this._accuracy = new Accuracy1D(1, this.unit);
        return this._accuracy;
    }

    public set accuracy(value: Accuracy | number) {
        if (typeof value === 'number') {
            if (!Number.isFinite(value) || value < 0) throw new InvalidValueError(`Invalid accuracy ${value}`);
            this._accuracy = new Accuracy1D(value, this.unit);
        } else {
            this._accuracy = value;
        }
    }

    /**
     * Set the accuracy (a number takes the position's unit); returns this for chaining.
     *
     * @example
     * ```ts
     * object.setPosition(new Absolute2DPosition(1, 1).setAccuracy(0.5));
     * ```
     */
    public setAccuracy(accuracy: Accuracy | number): this {
        this.accuracy = accuracy;
        return this;
    }

    /** Set the orientation; returns this for chaining. */
    public setOrientation(orientation: Orientation | undefined): this {
        this.orientation = orientation;
        return this;
    }

    /** The unit of the accuracy (serialised as `accuracyUnit`). */
    @SerializableMember({ type: LengthUnit })
    public get accuracyUnit(): LengthUnit {
        return (this._accuracy?.unit as LengthUnit) ?? this.unit;
    }

    public set accuracyUnit(unit: LengthUnit) {
        if (this._accuracy) this._accuracy.unit = unit;
        // without an accuracy, the position's own unit is the default accuracy's: nothing to set
        // (so a deserialised position without an accuracy has none, as the one serialised)
        else if (unit !== this.unit) this._accuracy = new Accuracy1D(1, unit);
    }

    /** Whether an accuracy was set (reading {@link accuracy} creates the default one). */
    public get hasAccuracy(): boolean {
        return this._accuracy !== undefined;
    }

    /**
     * Express this position in `unit`: its coordinates and a length accuracy are converted (an
     * accuracy in another kind of unit is kept as it is). Changes this position and returns it,
     * for chaining, as three.js's vector methods do.
     *
     * @example
     * ```ts
     * new Absolute2DPosition(150, 20, LengthUnit.CENTIMETER).convertTo(LengthUnit.METER); // (1.5, 0.2) m
     * ```
     */
    public convertTo(unit: LengthUnit): this {
        if (unit === this.unit) return this;
        const v = this.toVector3(unit);
        const accuracy = this._accuracy;
        this.unit = unit;
        this.fromVector(v);
        if (accuracy && accuracy.unit instanceof LengthUnit) this.accuracy = accuracy.to(unit);
        return this;
    }

    /**
     * Dead-reckon this position `dt` seconds ahead: move it by its linear velocity (body frame,
     * rotated by the midpoint orientation) and turn it by its angular velocity. The accuracy grows
     * by `accuracyGrowth` times the distance travelled. Returns a new position (the timestamp is
     * left to the caller); this one is not changed.
     *
     * @example
     * ```ts
     * const ahead = position.extrapolate(0.5); // where it is half a second later
     * ahead.timestamp = position.timestamp + 500;
     * ```
     */
    public extrapolate(dt: number, accuracyGrowth = 0.1): this {
        const p = this.clone();
        if (!(dt > 0)) return p;
        const linear = p.velocity.linear;
        const angular = p.velocity.angular;
        const q = p.orientation ? new Quaternion().copy(p.orientation) : new Quaternion();
        const w = angular.length();
        const half = w > 0 ? q.clone().multiply(new Quaternion().setFromAxisAngle(angular.clone().divideScalar(w), (w * dt) / 2)) : q;
        const displacement = new Vector3().copy(linear).applyQuaternion(half).multiplyScalar(dt); // metres
        const distance = displacement.length();
        if (distance > 0) p.fromVector(p.toVector3(LengthUnit.METER).add(displacement), LengthUnit.METER);
        if (w > 0) {
            const next = q.clone().multiply(new Quaternion().setFromAxisAngle(angular.clone().divideScalar(w), w * dt));
            p.orientation = Orientation.fromQuaternion(next.normalize());
        }
        if (accuracyGrowth > 0 && distance > 0) {
            const acc = p.accuracy;
            p.accuracy = new Accuracy1D(
                acc.valueOf() + accuracyGrowth * LengthUnit.METER.convert(distance, acc.unit as LengthUnit),
                acc.unit,
            );
        }
        return p;
    }

    /** The coordinates as a 3D vector in `unit` (default the position's unit). */
    public abstract toVector3(unit?: LengthUnit): Vector3;

    /** Set the coordinates from a vector given in `unit` (default the position's unit). */
    public abstract fromVector(vector: { x: number; y: number; z?: number }, unit?: LengthUnit): this;

    /** Number of spatial dimensions (2 or 3). */
    public abstract get dimensions(): number;

    /** Throw an InvalidValueError if a coordinate is NaN or infinite. */
    public validate(): this {
        const v = this.toVector3();
        if (!v.isFinite()) {
            throw new InvalidValueError(`${this.constructor.name} has a non-finite coordinate (${v.x}, ${v.y}, ${v.z})`);
        }
        return this;
    }

    /** Euclidean distance to another position, in this position's unit. */
    public distanceTo(other: AbsolutePosition): number {
        return this.toVector3().distanceTo(other.toVector3(this.unit));
    }

    /** Angle (radians, counter-clockwise from +X) of the direction from this position to `other` in the XY plane. */
    public angleTo(other: AbsolutePosition): number {
        const a = this.toVector3();
        const b = other.toVector3(this.unit);
        return Math.atan2(b.y - a.y, b.x - a.x);
    }

    /** Whether both positions have the same coordinates (after unit conversion) within `epsilon`. */
    public equals(other: AbsolutePosition, epsilon = 1e-9): boolean {
        return this.distanceTo(other) <= epsilon;
    }

    /** A deep copy. */
    public clone(): this {
        const copy: this = new (this.constructor as any)();
        copy.unit = this.unit;
        copy._timestamp = this._timestamp;
        copy.referenceSpaceUID = this.referenceSpaceUID;
        copy.velocity = this.velocity.clone();
        copy.orientation = this.orientation ? (this.orientation.clone() as Orientation) : undefined;
        copy._accuracy = this._accuracy ? this._accuracy.clone() : undefined;
        copy.fromVector(this.toVector3());
        return copy;
    }
}

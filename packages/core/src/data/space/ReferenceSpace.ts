import * as THREE from 'three';
import { AngleUnit, LengthUnit } from '../../units';
import { Vector3 } from '../../math/Vector3';
import { Quaternion } from '../../math/Quaternion';
import { Matrix4 } from '../../math/Matrix4';
import { Euler } from '../../math/Euler';
import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { DataObject } from '../object/DataObject';
import { AbsolutePosition } from '../position/AbsolutePosition';
import { GeographicalPosition } from '../position/GeographicalPosition';
import { Orientation, YawPitchRoll } from '../values/Orientation';
import { meanScale } from '../values/Accuracy1D';
import { InvalidValueError } from '../../utils/errors';

/** Options of {@link ReferenceSpace.transform}. */
export interface TransformOptions {
    /** Map from this space to the global space instead of from the global space to this one. */
    inverse?: boolean;
}

/**
 * A reference space: a coordinate system for absolute positions, given by its transformation
 * from its parent space (ultimately the model's global space). The transformation maps global
 * coordinates into the space as `space = P * (R * S * global + t)`: scale, then rotation, then
 * translation (in the space's coordinates), then an optional perspective (a 4x4 projective
 * matrix, applied with the homogeneous divide).
 *
 * - A scale of 0 on an axis (the paper's `scale(1, 1, 0)`) marks an axis the space does not
 *   have: values on it pass through unchanged in both directions.
 * - `unit(U)`: every length of the space (its translation, the perspective's offsets) is in U,
 *   and a position is converted into U before the space's transformation is applied, so one
 *   physical point maps to one point whatever unit it was given in. A space without a unit takes
 *   its parent's; a chain in which no space has one works in the unit of the position (what a
 *   pixel space such as the paper's video space wants). The result is expressed in the unit of
 *   the last space on the way that has one (into a space: that space's unit; back to the global
 *   space: the global space's unit, else the unit of the outermost space that has one), else in
 *   the position's own unit.
 * - Rotation turns orientation and angular velocity too; the body-frame linear velocity keeps
 *   its components but is scaled, as is the accuracy.
 * - Spaces nest: a room in a floor in a building composes the building's, the floor's and the
 *   room's transformations, in that order, from the global space.
 *
 * @example
 * ```ts
 * const refSpace = new ReferenceSpace(model.referenceSpace)
 *   .unit(LengthUnit.CENTIMETER)
 *   .translation(10, 10, 0)
 *   .scale(1, 1, 0)
 *   .rotation(0, 0, 0, AngleUnit.RADIANS);
 * // (5, 5, 5) cm in the space is stored as (-5, -5, 5) cm
 * myObject.setPosition(new Absolute3DPosition(5, 5, 5, LengthUnit.CENTIMETER), refSpace);
 * // (5, 5, 5) m is (500, 500, 500) cm in the space, stored as (490, 490, 500) cm
 * myObject.setPosition(new Absolute3DPosition(5, 5, 5), refSpace);
 * ```
 */
@SerializableObject({ name: 'ReferenceSpace' })
export class ReferenceSpace extends DataObject {
    @SerializableMember({ type: Vector3, name: 'translation' })
    protected _translation: Vector3 = new Vector3();
    @SerializableMember({ type: Quaternion, name: 'rotation' })
    protected _rotation: Quaternion = new Quaternion();
    @SerializableMember({ type: Vector3, name: 'scale' })
    protected _scale: Vector3 = new Vector3(1, 1, 1);
    @SerializableMember({ type: Matrix4, name: 'perspective' })
    protected _perspective?: Matrix4;
    @SerializableMember({ type: LengthUnit, name: 'unit' })
    protected _unit?: LengthUnit;

    private _parent?: ReferenceSpace;
    private _matrix?: Matrix4;
    private _inverse?: Matrix4;

    /**
     * @param parent the parent space (e.g. `model.referenceSpace`); none for a global space
     * @param uid optional uid
     */
    constructor(parent?: ReferenceSpace, uid?: string) {
        super(uid);
        if (parent) this.parent = parent;
    }

    /** The parent space, if it is known in this process. */
    public get parent(): ReferenceSpace | undefined {
        return this._parent;
    }

    public set parent(space: ReferenceSpace | undefined) {
        this._parent = space;
        this.parentUID = space?.uid;
    }

    /** Set the translation (in the space's coordinates and in the space's {@link unit}). */
    public translation(x: number, y: number, z = 0): this {
        this._translation.set(x, y, z);
        return this.changed();
    }

    /** Set the scale factors (0 marks an axis the space does not have). */
    public scale(x: number, y: number, z = 1): this {
        if (![x, y, z].every(Number.isFinite)) throw new InvalidValueError(`Invalid scale (${x}, ${y}, ${z})`);
        this._scale.set(x, y, z);
        return this.changed();
    }

    /**
     * Set the rotation: a quaternion, Euler angles, yaw/pitch/roll (as `Orientation.fromEuler`
     * takes them), or angles about x, y and z (order XYZ unless given) with a unit, as numbers or
     * as an object `{ x, y, z, order?, unit? }` (default radians).
     *
     * @example
     * ```ts
     * space.rotation({ yaw: 90, unit: AngleUnit.DEGREE }); // a quarter turn about +Z
     * space.rotation(0, 0, Math.PI / 2);                   // the same
     * space.rotation({ x: 0, y: 0, z: 90, unit: AngleUnit.DEGREE }); // the same, as upstream writes it
     * ```
     * @throws InvalidValueError for anything else, or angles that are not finite numbers
     */
    public rotation(rotation: THREE.Quaternion | THREE.Euler | YawPitchRoll | AxisRotation): this;
    public rotation(x: number, y: number, z: number, unit?: AngleUnit): this;
    public rotation(
        a: number | THREE.Quaternion | THREE.Euler | YawPitchRoll | AxisRotation,
        y = 0,
        z = 0,
        unit: AngleUnit = AngleUnit.RADIAN,
    ): this {
        const finite = (...v: number[]) => v.every(Number.isFinite);
        // a quaternion or an Euler with a value that is not finite falls through to the error
        if (a instanceof THREE.Quaternion && finite(a.x, a.y, a.z, a.w)) this._rotation.copy(a).normalize();
        else if (a instanceof THREE.Euler && finite(a.x, a.y, a.z)) this._rotation.setFromEuler(a);
        else if (typeof a === 'number' && finite(a, y, z)) this._rotation.setFromEuler(new Euler(a, y, z, 'XYZ', unit));
        // (yaw, pitch, roll and unit as own keys only: never a Quaternion or an Euler)
        else if (isYawPitchRoll(a)) this._rotation.copy(Orientation.fromEuler(a));
        else throw new InvalidValueError(`Invalid rotation ${typeof a === 'object' ? JSON.stringify(a) : [a, y, z]}`);
        return this.changed();
    }

    /**
     * Set a perspective (projective 4x4) transformation applied after the affine part: a matrix,
     * or a viewing frustum (its planes at `near` given by left, right, bottom and top, and the
     * near and far distances, as OpenGL's glFrustum and upstream OpenHPS take them).
     *
     * @example
     * ```ts
     * space.perspective(-0.5, 0.5, -0.5, 0.5, 2, 10);
     * ```
     * @throws InvalidValueError for a matrix that is not invertible, or a frustum with equal
     *  opposite planes, non-positive distances or far not beyond near (the frustum and the
     *  `{ x, y, z }` rotation are upstream 1.x forms: in the browser, load the upstream add-on)
     */
    public perspective(matrix: THREE.Matrix4 | undefined): this;
    public perspective(left: number, right: number, bottom: number, top: number, near: number, far: number): this;
    public perspective(m: THREE.Matrix4 | number | undefined): this {
        // (the frustum form is implemented by the compat module, the browser's upstream add-on)
        const matrix = m as THREE.Matrix4 | undefined;
        if (matrix) {
            if (Math.abs(matrix.determinant()) < 1e-15) throw new InvalidValueError('A perspective matrix must be invertible');
            this._perspective = new Matrix4().copy(matrix);
        } else {
            this._perspective = undefined;
        }
        return this.changed();
    }

    /**
     * Set the length unit of this space: its translation is in this unit, and positions are
     * converted into it before they are transformed (undefined: the parent's unit, or none).
     */
    public unit(unit: LengthUnit | undefined): this {
        if (unit !== undefined && !(unit instanceof LengthUnit)) {
            throw new InvalidValueError(`A reference space's unit must be a LengthUnit, not ${(unit as any)?.name ?? String(unit)}`);
        }
        this._unit = unit;
        return this;
    }

    /** The length unit of positions in this space, if set. */
    public get lengthUnit(): LengthUnit | undefined {
        return this._unit;
    }

    /** The rotation of this space (not including parents). */
    public get rotationQuaternion(): Quaternion {
        return this._rotation.clone();
    }

    /** The translation of this space. */
    public get translationVector(): Vector3 {
        return this._translation.clone();
    }

    /** The scale of this space. */
    public get scaleVector(): Vector3 {
        return this._scale.clone();
    }

    private changed(): this {
        this._matrix = undefined;
        this._inverse = undefined;
        return this;
    }

    /** This space's own matrix (parent to space). */
    public get localMatrix(): Matrix4 {
        return this.computeMatrices()._matrix!;
    }

    /** The inverse of {@link localMatrix} (space to parent). */
    private get localInverse(): Matrix4 {
        return this.computeMatrices()._inverse!;
    }

    /** Compute this space's own matrix and its inverse, once after every change. */
    private computeMatrices(): this {
        if (!this._matrix || !this._inverse) {
            const s = this._scale;
            const m = new Matrix4().compose(this._translation, this._rotation, new Vector3(s.x || 1, s.y || 1, s.z || 1));
            if (this._perspective) m.premultiply(this._perspective);
            this._matrix = m;
            this._inverse = new Matrix4().copy(m).invert();
        }
        return this;
    }

    /** The full matrix from the global space to this space (through the parent chain). */
    public get transformationMatrix(): Matrix4 {
        const chain = this.chain();
        const m = new Matrix4();
        for (const space of chain) m.premultiply(space.localMatrix);
        return m;
    }

    /** The spaces from the outermost parent down to this one. */
    private chain(): ReferenceSpace[] {
        const chain: ReferenceSpace[] = [];
        const seen = new Set<ReferenceSpace>();
        // eslint-disable-next-line @typescript-eslint/no-this-alias
        let s: ReferenceSpace | undefined = this;
        while (s) {
            if (seen.has(s)) throw new InvalidValueError(`Reference space ${this.uid} has a cyclic parent chain`);
            seen.add(s);
            chain.unshift(s);
            s = s._parent;
        }
        return chain;
    }

    /**
     * Transform a position (with its orientation, velocity and accuracy) from the global space into
     * this space, or back with `{ inverse: true }`. Returns a new position; the input is not changed.
     */
    public transform<P extends AbsolutePosition>(position: P, options: TransformOptions = {}): P {
        if (position instanceof GeographicalPosition) return position.clone(); // geographical positions are global
        const out = position.clone();
        const chain = this.chain();
        const n = chain.length;
        const v = out.toVector3();
        const rot = new Quaternion();
        const scale = { x: 1, y: 1, z: 1 };
        // the unit the coordinates are in while they pass through the chain: the position's own,
        // then the unit of each space that has one; a space without a unit works in its parent's
        let unit: LengthUnit = out.unit;
        let effective: (LengthUnit | undefined)[] | undefined;
        if (options.inverse) {
            effective = new Array(n);
            for (let i = 0; i < n; i++) effective[i] = chain[i]._unit ?? (i > 0 ? effective[i - 1] : undefined);
        }
        for (let k = 0; k < n; k++) {
            const i = options.inverse ? n - 1 - k : k;
            const space = chain[i];
            const q = space._rotation;
            const s = space._scale;
            const target = options.inverse ? effective![i] : space._unit;
            if (target !== undefined && target !== unit) {
                v.multiplyScalar(unit.convert(1, target));
                unit = target;
            }
            if (options.inverse) {
                v.applyMatrix4(space.localInverse);
                rot.premultiply(q.clone().invert());
                scale.x /= s.x || 1;
                scale.y /= s.y || 1;
                scale.z /= s.z || 1;
            } else {
                v.applyMatrix4(space.localMatrix);
                rot.premultiply(q);
                scale.x *= s.x || 1;
                scale.y *= s.y || 1;
                scale.z *= s.z || 1;
            }
        }
        out.convertTo(unit).fromVector(v); // v is in `unit` already
        if (out.orientation) out.orientation = Orientation.fromQuaternion(rot.clone().multiply(out.orientation));
        const m = meanScale(scale);
        out.velocity.linear.multiplyScalar(m);
        out.velocity.angular.applyQuaternion(rot);
        if (out.hasAccuracy) out.accuracy = out.accuracy.scale(scale);
        out.referenceSpaceUID = options.inverse ? (chain[0] === this ? undefined : chain[0].uid) : this.uid;
        return out;
    }

    /** This space's unit, or the nearest parent's; undefined when no space up the chain has one. */
    public get effectiveUnit(): LengthUnit | undefined {
        // eslint-disable-next-line @typescript-eslint/no-this-alias
        let s: ReferenceSpace | undefined = this;
        const seen = new Set<ReferenceSpace>();
        while (s && !seen.has(s)) {
            if (s._unit) return s._unit;
            seen.add(s);
            s = s._parent;
        }
        return undefined;
    }
}

/** Angles about x, y and z as an object (upstream's form of a rotation). */
export interface AxisRotation {
    x: number;
    y: number;
    z: number;
    /** Euler order, default 'XYZ'. */
    order?: THREE.EulerOrder;
    /** Angle unit, default radians. */
    unit?: AngleUnit;
}

/** Whether a value is a `{ yaw, pitch, roll, unit }` with finite angles, an AngleUnit and no other keys. */
function isYawPitchRoll(v: any): v is YawPitchRoll {
    if (v === null || typeof v !== 'object') return false;
    return Object.keys(v).every((k) =>
        k === 'unit'
            ? v.unit === undefined || v.unit instanceof AngleUnit
            : YPR.includes(k) && (v[k] === undefined || Number.isFinite(v[k])),
    );
}

const YPR = ['yaw', 'pitch', 'roll'];

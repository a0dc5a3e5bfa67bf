import * as THREE from 'three';
import { Vector3 } from '../../math/Vector3';
import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { InvalidValueError } from '../../utils/errors';
import { ReferenceSpace } from './ReferenceSpace';
import type { AngleUnit } from '../../units';
import type { YawPitchRoll } from '../values/Orientation';

/** Options of a {@link PerspectivePlaneSpace}. */
export interface PerspectivePlaneOptions {
    /**
     * The camera's centre of projection in the parent space's coordinates (the floor is the
     * parent's plane z = 0; z is the camera's height above it), in the space's unit. Required
     * (a space without a camera is the identity until {@link PerspectivePlaneSpace.calibrate}).
     */
    camera: { x: number; y: number; z: number };
    /** Height of the tracked point (e.g. a ball's centre) above the floor, in the space's unit. Default 0. */
    height?: number;
}

/**
 * The perspective of a calibrated camera onto the plane of the tracked object: a reference
 * space between the global (floor) space and a video space whose homography maps image pixels
 * onto the floor plane z = 0 (the paper's video space: four floor markers, an inverse
 * perspective warp, then `translation`/`rotation`/`scale` to floor units).
 *
 * Such a homography is exact only for points on the floor. A point at height `h` (the centre
 * of a ball, a marker on a robot) is seen along the ray from the camera centre `C` through it,
 * which meets the floor further from the camera: at the nadir `N = (C.x, C.y)` plus
 * `(p - N) * H / (H - h)` with `H = C.z`. This space undoes that: a floor-plane point `f` of the
 * video space is mapped to the ray's intersection with the plane z = h,
 * `p = N + (f - N) * (1 - h / H)` (x and y; z passes unchanged). With `h = 0` it is the identity,
 * so the floor mapping is reproduced exactly. The mapping is affine in the floor plane, so it is
 * a plain scale and translation of the {@link ReferenceSpace} model (global to space:
 * `f = s * p + (1 - s) * N`, `s = H / (H - h)`) and composes with nested spaces, units,
 * accuracies and serialisation as any space does; on the way back x, y and their accuracies are
 * scaled by `1 - h / H` (an Accuracy1D, like every space's, by the mean factor of x, y and the
 * unchanged z).
 *
 * Its translation, rotation, scale and perspective follow from the camera and the height; set
 * them with {@link calibrate}, not with the generic setters (those throw).
 *
 * @example
 * ```ts
 * // the camera hangs 2 m above the floor, 1.2 m in front of the area's near edge; the ball's
 * // centre is 2.1 cm above the floor
 * const plane = new PerspectivePlaneSpace(model.referenceSpace, { camera: { x: 130, y: -120, z: 200 }, height: 2.1 })
 *     .unit(LengthUnit.CENTIMETER);
 * // the paper's video space, now nested in the calibrated plane
 * const videoSpace = new ReferenceSpace(plane)
 *     .translation(1040, 800)
 *     .rotation(new Euler(180, 180, 0, 'ZXY', AngleUnit.DEGREE))
 *     .scale(4, 4);
 * GraphBuilder.create().from(camera).via(blobDetection).convertFromSpace(videoSpace).to();
 * ```
 */
@SerializableObject({ name: 'PerspectivePlaneSpace' })
export class PerspectivePlaneSpace extends ReferenceSpace {
    @SerializableMember({ type: Vector3, name: 'camera' })
    protected _camera?: Vector3;
    @SerializableMember({ type: Number, name: 'height' })
    protected _height = 0;

    /**
     * @param parent the floor space (e.g. `model.referenceSpace`)
     * @param options the camera centre and the object's height; none gives the identity (for deserialisation)
     * @param uid optional uid
     * @throws InvalidValueError for a camera or height that is not finite, a camera not above the
     *   floor, or a height not below the camera
     */
    constructor(parent?: ReferenceSpace, options?: PerspectivePlaneOptions, uid?: string) {
        super(parent, uid);
        if (options) this.calibrate(options);
    }

    /** The camera centre (parent coordinates, the space's unit), if calibrated. */
    public get camera(): Vector3 | undefined {
        return this._camera?.clone();
    }

    /** The tracked point's height above the floor (the space's unit). */
    public get objectHeight(): number {
        return this._height;
    }

    /**
     * Set the camera centre and the object's height, and with them the space's transformation.
     *
     * @throws InvalidValueError for values that are not finite numbers, `camera.z <= 0` (the
     *   camera not above the floor) or `height >= camera.z` (the camera not above the object's plane)
     */
    public calibrate(options: PerspectivePlaneOptions): this {
        const c = options?.camera;
        const h = options?.height ?? 0;
        if (!c || ![c.x, c.y, c.z].every((v) => typeof v === 'number' && Number.isFinite(v))) {
            throw new InvalidValueError(`Invalid camera centre ${JSON.stringify(c)}`);
        }
        if (typeof h !== 'number' || !Number.isFinite(h)) throw new InvalidValueError(`Invalid object height ${h}`);
        if (c.z <= 0 || h >= c.z)
            throw new InvalidValueError(`The camera (z = ${c.z}) must be above the floor and the object's plane (${h})`);
        this._camera = new Vector3(c.x, c.y, c.z);
        this._height = h;
        const s = c.z / (c.z - h);
        super.scale(s, s, 1);
        super.translation((1 - s) * c.x, (1 - s) * c.y, 0);
        return this;
    }

    /**
     * Map a floor-plane point (parent coordinates, the space's unit) onto the object's plane: the
     * ray from the camera centre through it, intersected with z = height. Identity if not calibrated.
     */
    public toObjectPlane(x: number, y: number): { x: number; y: number } {
        if (!this._camera) return { x, y };
        const f = 1 - this._height / this._camera.z;
        return { x: this._camera.x + (x - this._camera.x) * f, y: this._camera.y + (y - this._camera.y) * f };
    }

    /** Not settable: the translation follows from the camera and the height ({@link calibrate}). */
    public translation(x: number, y: number, z?: number): this {
        return this.fixed([x, y, z]);
    }

    /** Not settable: the scale follows from the camera and the height ({@link calibrate}). */
    public scale(x: number, y: number, z?: number): this {
        return this.fixed([x, y, z]);
    }

    /** Not settable: the space has no rotation (nest a {@link ReferenceSpace} for one). */
    public rotation(rotation: THREE.Quaternion | THREE.Euler | YawPitchRoll): this;
    public rotation(x: number, y: number, z: number, unit?: AngleUnit): this;
    public rotation(...args: unknown[]): this {
        return this.fixed(args);
    }

    /** Not settable: nest a {@link ReferenceSpace} for a projective transformation. */
    public perspective(matrix: THREE.Matrix4 | undefined): this;
    public perspective(left: number, right: number, bottom: number, top: number, near: number, far: number): this;
    public perspective(...args: unknown[]): this {
        return this.fixed(args);
    }

    private fixed(_args: unknown[]): never {
        throw new InvalidValueError(
            'A PerspectivePlaneSpace follows from its camera and height: use calibrate(), or nest a ReferenceSpace',
        );
    }
}

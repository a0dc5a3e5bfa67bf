import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { SensorObject } from './SensorObject';
import { Acceleration } from '../values/Acceleration';
import { AngularVelocity } from '../values/AngularVelocity';
import { LinearVelocity } from '../values/LinearVelocity';
import { Orientation } from '../values/Orientation';
import { Magnetism } from '../values/Magnetism';

/**
 * An accelerometer: its value is the latest linear acceleration (m/s^2, sensor frame).
 *
 * @example
 * ```ts
 * const imu = new Accelerometer('imu', Acceleration.fromArray([0.1, 0, 0]), 100);
 * imu.parentUID = 'robot'; // the object whose velocity it changes
 * ```
 */
@SerializableObject({ name: 'Accelerometer' })
export class Accelerometer extends SensorObject<Acceleration> {
    @SerializableMember({ type: Acceleration })
    public value?: Acceleration;

    constructor(uid?: string, value: Acceleration = new Acceleration(), frequency?: number, displayName?: string) {
        super(uid, value, frequency, displayName);
    }
}

/** A gyroscope: its value is the latest angular velocity (rad/s, sensor frame). */
@SerializableObject({ name: 'Gyroscope' })
export class Gyroscope extends SensorObject<AngularVelocity> {
    @SerializableMember({ type: AngularVelocity })
    public value?: AngularVelocity;

    constructor(uid?: string, value: AngularVelocity = new AngularVelocity(), frequency?: number, displayName?: string) {
        super(uid, value, frequency, displayName);
    }
}

/** A magnetometer: its value is the latest magnetic field vector (microtesla, sensor frame). */
@SerializableObject({ name: 'Magnetometer' })
export class Magnetometer extends SensorObject<Magnetism> {
    @SerializableMember({ type: Magnetism })
    public value?: Magnetism;

    constructor(uid?: string, value: Magnetism = new Magnetism(), frequency?: number, displayName?: string) {
        super(uid, value, frequency, displayName);
    }
}

/**
 * An orientation sensor: its value is an orientation (subclasses say whether it is absolute,
 * relative to north and gravity, or relative to where the sensor started).
 */
@SerializableObject({ name: 'OrientationSensor' })
export class OrientationSensor extends SensorObject<Orientation> {
    @SerializableMember({ type: Orientation })
    public value?: Orientation;

    constructor(uid?: string, value: Orientation = new Orientation(), frequency?: number, displayName?: string) {
        super(uid, value, frequency, displayName);
    }
}

/** A velocity sensor (wheel odometry, a toy's own estimate): its value is a body-frame linear velocity (m/s). */
@SerializableObject({ name: 'LinearVelocitySensor' })
export class LinearVelocitySensor extends SensorObject<LinearVelocity> {
    @SerializableMember({ type: LinearVelocity })
    public value?: LinearVelocity;

    constructor(uid?: string, value: LinearVelocity = new LinearVelocity(), frequency?: number, displayName?: string) {
        super(uid, value, frequency, displayName);
    }
}

/**
 * An absolute orientation sensor (accelerometer, gyroscope and magnetometer fused): its value is the
 * orientation relative to the earth (north and gravity).
 *
 * @example
 * ```ts
 * frame.addSensor(new AbsoluteOrientationSensor('phone-orientation', Orientation.fromEuler({ yaw: 90, unit: AngleUnit.DEGREE }), 50));
 * ```
 */
@SerializableObject({ name: 'AbsoluteOrientationSensor' })
export class AbsoluteOrientationSensor extends OrientationSensor {}

/** A relative orientation sensor (accelerometer and gyroscope, no magnetometer): orientation relative to where it started. */
@SerializableObject({ name: 'RelativeOrientationSensor' })
export class RelativeOrientationSensor extends OrientationSensor {}

/** A gravity sensor: its value is the gravity vector in the sensor's frame (m/s^2). */
@SerializableObject({ name: 'GravitySensor' })
export class GravitySensor extends SensorObject<Acceleration> {
    @SerializableMember({ type: Acceleration })
    public value?: Acceleration;

    constructor(uid?: string, value: Acceleration = new Acceleration(), frequency?: number, displayName?: string) {
        super(uid, value, frequency, displayName);
    }
}

/** A linear acceleration sensor: acceleration with gravity removed, in the sensor's frame (m/s^2). */
@SerializableObject({ name: 'LinearAccelerationSensor' })
export class LinearAccelerationSensor extends SensorObject<Acceleration> {
    @SerializableMember({ type: Acceleration })
    public value?: Acceleration;

    constructor(uid?: string, value: Acceleration = new Acceleration(), frequency?: number, displayName?: string) {
        super(uid, value, frequency, displayName);
    }
}

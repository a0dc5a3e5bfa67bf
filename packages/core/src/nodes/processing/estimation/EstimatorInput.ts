import { DataFrame } from '../../../data/DataFrame';
import { DataObject } from '../../../data/object/DataObject';
import { PushOptions } from '../../../graph/options';
import { StateVariable } from './StateVariable';

/**
 * The configuration of one input of a {@link StateEstimationNode} (one "sensor" in
 * robot_localization's terms).
 *
 * @example
 * ```ts
 * const video: EstimatorInput = { source: 'video', measure: ['x', 'y'], rejectionThreshold: 5 };
 * const odometry: EstimatorInput = { source: 'odometry', measure: ['x', 'y'], differential: true };
 * const gyro: EstimatorInput = { source: 'imu', measure: ['vyaw'], noise: { vyaw: 0.01 } };
 * ```
 */
export interface EstimatorInput {
    /**
     * Which frames this input is: the name or uid of the node that pushed the frame to the
     * estimator (`PushOptions.sourceNode`), or a predicate. Every input that matches is applied,
     * in the order of `inputs` (one source can be two inputs, e.g. a differential position and an
     * absolute yaw).
     */
    source: string | ((frame: DataFrame, object: DataObject, options: PushOptions) => boolean);
    /**
     * The state variables this input measures (robot_localization's `_config` vector, by name).
     * x, y, z are read from the object's position (global coordinates, converted to metres),
     * roll, pitch, yaw from its orientation (radians), vx, vy, vz from the body-frame linear
     * velocity (m/s) and vroll, vpitch, vyaw from the angular velocity (rad/s).
     */
    measure: StateVariable[];
    /**
     * Measurement standard deviation per variable, in the variable's SI unit (m, rad, m/s,
     * rad/s). For x, y, z it overrides the position's accuracy (Accuracy1D/2D/3D, converted to
     * metres); for every other measured variable it is required, because the data model has no
     * accuracy for it.
     */
    noise?: Partial<Record<StateVariable, number>>;
    /**
     * Mahalanobis distance (in standard deviations of the innovation, not squared) beyond which a
     * measurement is rejected and counted in `rejected`. Default Infinity (robot_localization's
     * default: accept everything).
     */
    rejectionThreshold?: number;
    /**
     * Differential mode: the change between consecutive measurements of this input is used as a
     * velocity (x, y[, z] become a world-frame velocity, observed as R(roll, pitch, yaw) (vx, vy,
     * vz) of the state; roll, pitch, yaw become their rates), with the variances of both
     * measurements, fused at the start of the interval it covers. For drifting absolute sources
     * (dead reckoning): a constant bias cancels. The first measurement only sets the reference.
     * Default false.
     */
    differential?: boolean;
    /**
     * Which timestamp is the measurement's time: `position` (default) the position's
     * `timestamp`, `frame` the frame's `createdTimestamp` (for sources that re-send a stored
     * position with fresh velocities, such as a commanded-velocity source).
     */
    time?: 'position' | 'frame';
    /**
     * Use this input as a control input of the prediction instead of a measurement
     * (robot_localization's `use_control`): the velocities it names in `measure` (vx, vy, vz,
     * vroll, vpitch, vyaw, read from the position's velocity) or angles (roll, pitch, yaw, read
     * from its orientation: set points) are the commanded ones, in force from the input's time
     * until this input's next command. See {@link EstimatorControl}.
     */
    control?: EstimatorControl;
}

/**
 * How a command drives the prediction of a {@link StateEstimationNode}. Over a prediction step of
 * dt seconds, each commanded body velocity v moves toward its command u by
 * `d = (u - v) (1 - exp(-dt / timeConstant))`, limited to `|d| <= accelerationLimit * dt` when a
 * limit is given: half of the step before the motion model's transition and half after it, so
 * that the position moves with the step's mean velocity (exact for a limited, constant
 * acceleration); its Jacobian entry is `exp(-dt / timeConstant)` (1 while the limit holds). A
 * commanded angle a (a set point) moves the same way, by `d = wrap(u - a) (1 - exp(-dt /
 * timeConstant))` the shortest way round, at most `accelerationLimit * dt` (the largest turn
 * rate, rad/s): its rate (vyaw for yaw, which the motion model must hold) is set to d / dt for
 * the step, so that the transition turns by d (on the arc of a midpoint step). `processNoise[v] *
 * dt` is added to the variance of the commanded variable on top of the motion model's. A command
 * is in force from its time until the same input's next one (several control inputs may be in
 * force at once); the commands are kept as long as the history, so that an interval re-predicted
 * for a late measurement uses the commands that were in force over it.
 *
 * @example
 * ```ts
 * const command: EstimatorInput = { source: 'input', measure: ['vx'], time: 'frame', control: { timeConstant: 0.3, processNoise: { vx: 0.01 } } };
 * // a commanded heading, turned to at most 360 deg/s
 * const heading: EstimatorInput = { source: 'input', measure: ['yaw'], time: 'frame', control: { timeConstant: 0.02, accelerationLimit: 2 * Math.PI } };
 * ```
 */
export interface EstimatorControl {
    /** Time constant of the first-order response to a command, seconds (> 0). */
    timeConstant: number;
    /** Largest change per second of a commanded velocity (m/s^2 or rad/s^2) or angle (rad/s), > 0. Default none. */
    accelerationLimit?: number;
    /** Extra process noise of the commanded variables, unit^2 per second (>= 0). Default 0. */
    processNoise?: Partial<Record<StateVariable, number>>;
}

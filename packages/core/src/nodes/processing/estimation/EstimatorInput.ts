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
     * vroll, vpitch, vyaw, read from the position's velocity) are the commanded ones, in force
     * from the input's time until the next command. See {@link EstimatorControl}.
     */
    control?: EstimatorControl;
}

/**
 * How a commanded velocity drives the prediction of a {@link StateEstimationNode}. Over a
 * prediction step of dt seconds, each commanded body velocity v (after the motion model's
 * transition) moves toward its command u by `d = (u - v) (1 - exp(-dt / timeConstant))`, limited
 * to `|d| <= accelerationLimit * dt` when a limit is given: `v' = v + d`. Its Jacobian entry is
 * `exp(-dt / timeConstant)` (1 while the limit holds), and `processNoise[v] * dt` is added to
 * the variance of v on top of the motion model's. A command applies from the state's time on;
 * intervals re-predicted for a late measurement use the newest command.
 *
 * @example
 * ```ts
 * const command: EstimatorInput = { source: 'input', measure: ['vx'], time: 'frame', control: { timeConstant: 0.3, processNoise: { vx: 0.01 } } };
 * ```
 */
export interface EstimatorControl {
    /** Time constant of the first-order response to a command, seconds (> 0). */
    timeConstant: number;
    /** Largest change of a commanded velocity per second (m/s^2 or rad/s^2, > 0). Default none. */
    accelerationLimit?: number;
    /** Extra process noise of the commanded variables, unit^2 per second (>= 0). Default 0. */
    processNoise?: Partial<Record<StateVariable, number>>;
}

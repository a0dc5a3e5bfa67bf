import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../../ObjectProcessingNode';
import { DataFrame } from '../../../data/DataFrame';
import { DataObject } from '../../../data/object/DataObject';
import { AbsolutePosition } from '../../../data/position/AbsolutePosition';
import { Absolute2DPosition } from '../../../data/position/Absolute2DPosition';
import { Absolute3DPosition } from '../../../data/position/Absolute3DPosition';
import { Accuracy1D } from '../../../data/values/Accuracy1D';
import { Accuracy2D } from '../../../data/values/Accuracy2D';
import { Accuracy3D } from '../../../data/values/Accuracy3D';
import { LinearVelocity } from '../../../data/values/LinearVelocity';
import { AngularVelocity } from '../../../data/values/AngularVelocity';
import { Orientation } from '../../../data/values/Orientation';
import { DenseMatrix } from '../../../math/linalg/DenseMatrix';
import { AngleUnit, LengthUnit, TimeUnit } from '../../../units';
import { NodeDataService } from '../../../services/NodeDataService';
import { NodeData } from '../../../services/NodeData';
import { InvalidValueError, ServiceNotFoundError, UnknownSourceError } from '../../../utils/errors';
import { PushOptions } from '../../../graph/options';
import { MotionModel } from './MotionModel';
import { MotionModel2D } from './MotionModel2D';
import { rotationZYX } from './MotionModel3D';
import { ExtendedKalmanFilter } from './ExtendedKalmanFilter';
import { UnscentedKalmanFilter, UnscentedOptions } from './UnscentedKalmanFilter';
import { FilterCommand, FilterOutcome, StateFilter, wrapState } from './StateFilter';
import { Measurement, decodeHistory, encodeEntry, entryLength } from './EstimatorHistory';
import { Command, ObjectState, Reference, stateProblem } from './storedState';
import { EstimatorInput } from './EstimatorInput';
import { STATE_VARIABLES, StateVariable, wrapAngle } from './StateVariable';

/** Options of a {@link StateEstimationNode}. */
export interface StateEstimationOptions extends ObjectProcessingNodeOptions {
    /** The motion model. Default `new MotionModel2D()` (constant velocity, robot_localization's process noise). */
    model?: MotionModel;
    /** The inputs, one per source. At least one. */
    inputs: EstimatorInput[];
    /**
     * How far back (in seconds, before the newest measurement of an object) a late measurement
     * is still inserted in time order, the later ones being re-applied. Older ones are dropped
     * with a `drop` event. Default 1. 0 drops every measurement older than the state.
     */
    historyLength?: number;
    /**
     * Initial variance of the state variables that the first measurement of an object does not
     * set, in the variable's unit squared. Default 1 for every variable. The variables that the
     * first measurement measures start at its value and variance.
     */
    initialCovariance?: Partial<Record<StateVariable, number>>;
    /**
     * Initial value of the state variables that the first measurement of an object does not set,
     * in the variable's SI unit (m, rad, m/s, rad/s; positions global). Default 0 for every
     * variable (robot_localization's `initial_state`). For example the known start of a robot
     * whose sources measure only velocities.
     */
    initialState?: Partial<Record<StateVariable, number>>;
    /**
     * What to do with a frame from a source that matches no input: `error` (default) rejects the
     * push with an {@link UnknownSourceError}; `drop` drops the measurement with a warning and a
     * `drop` event and leaves the object as it came.
     */
    unknownSource?: 'error' | 'drop';
    /**
     * Reset policy: when a variance exceeds this (unit squared) or the state stops being finite
     * or positive definite, the object's state is re-initialised from the measurement that
     * caused it, with a `reset` event and a warning. Default 1e9.
     */
    maxVariance?: number;
    /**
     * Output at a rate as well: every `predictionInterval` (in `predictionUnit`), each object
     * whose state had no update for that long is pushed again (a copy of its last frame) with the
     * state predicted to now. The prediction is not stored: the filter's state changes only with
     * measurements. Default off (robot_localization's `frequency`).
     */
    predictionInterval?: number;
    /** Unit of `predictionInterval`. Default milliseconds. */
    predictionUnit?: TimeUnit;
    /**
     * The filter: `ekf` (default), the extended Kalman filter (robot_localization's
     * `ekf_localization_node`: the motion model and the observations linearised by their
     * Jacobians), or `ukf`, the unscented Kalman filter (`ukf_localization_node`: 2n + 1 sigma
     * points through the motion model and the observations, right to second order where the
     * motion is strongly nonlinear, e.g. fast turns with an uncertain heading; about 2n + 1 model
     * evaluations per step instead of n).
     */
    filter?: 'ekf' | 'ukf';
    /** The sigma points' scaling of the `ukf` filter (alpha 0.001, beta 2, kappa 0 by default, as robot_localization). */
    unscented?: UnscentedOptions;
}

/** Why a measurement was dropped (the second argument of the `drop` event). */
export interface EstimatorDrop {
    /**
     * `rejected`: beyond the input's Mahalanobis threshold; `too-old`: older than the history;
     * `invalid-value`: NaN or infinite value or timestamp; `invalid-noise`: a variance that is not
     * positive and finite; `not-positive-definite`: the innovation covariance is not positive
     * definite; `unknown-source`: no input matches; `out-of-order`: a differential input's
     * measurement is not newer than its previous one.
     */
    reason: 'rejected' | 'too-old' | 'invalid-value' | 'invalid-noise' | 'not-positive-definite' | 'unknown-source' | 'out-of-order';
    /** The object the measurement was about. */
    objectUID: string;
    /** The measurement's timestamp (TimeService unit). */
    timestamp: number;
    /** A readable explanation. */
    message: string;
}

type Outcome = FilterOutcome;

const POSITION_VARS: StateVariable[] = ['x', 'y', 'z'];
const ANGLE_VARS: StateVariable[] = ['roll', 'pitch', 'yaw'];
const CONTROL_VARS: StateVariable[] = ['vx', 'vy', 'vz', 'vroll', 'vpitch', 'vyaw', 'roll', 'pitch', 'yaw'];
const RATE_OF: Partial<Record<StateVariable, StateVariable>> = {
    x: 'vx',
    y: 'vy',
    z: 'vz',
    roll: 'vroll',
    pitch: 'vpitch',
    yaw: 'vyaw',
};

/**
 * A state estimator: an extended Kalman filter per tracked object that fuses any number of
 * sources in time order, as robot_localization's `ekf_localization_node` does. Each input says
 * which state variables it measures, with what noise (by default the position's accuracy), how
 * far off a measurement may be (Mahalanobis threshold) and whether it is a drifting source to be
 * used differentially. The filter predicts with its {@link MotionModel} to each measurement's
 * timestamp (the position's `timestamp`, in the model's TimeService unit), inserts late
 * measurements within `historyLength` in time order and re-applies the later ones, and writes
 * the fused position, orientation, velocities and an accuracy from the covariance on the object.
 * State and covariance live in the model's NodeDataService.
 *
 * Events: `drop` (frame, {@link EstimatorDrop}) for every measurement that is not used, `reset`
 * (objectUID, reason) when the reset policy re-initialises an object (`diverged`) or a state read
 * back from the NodeDataService is not one of this estimator and is dropped (`invalid-state`).
 *
 * @example
 * ```ts
 * ModelBuilder.create()
 *   .from('video', 'odometry')
 *   .estimate({
 *     model: new MotionModel2D({ processNoise: { vx: 0.5, vy: 0.5 } }),
 *     inputs: [
 *       { source: 'video', measure: ['x', 'y'], rejectionThreshold: 5 },
 *       { source: 'odometry', measure: ['x', 'y'], differential: true },
 *     ],
 *   })
 *   .to();
 * ```
 */
export class StateEstimationNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    declare public options: StateEstimationOptions;
    /** The motion model. */
    public readonly motionModel: MotionModel;
    /** Measurements rejected by a Mahalanobis threshold (counted when they arrive). */
    public rejected = 0;
    /** Measurements dropped for any reason, rejections included. */
    public dropped = 0;
    /** Late measurements that were inserted into the history. */
    public reordered = 0;
    private readonly initialVariance: number[];
    private readonly initialState: number[];
    private readonly historyLength: number;
    private readonly maxVariance: number;
    /** The predict and correct steps (extended or unscented). */
    private readonly filter: StateFilter;
    /** The last frame per object, for the predictions at a rate. */
    private readonly lastFrames = new Map<string, { frame: In; options?: PushOptions }>();
    private stopPrediction?: () => void;
    /** The time of the reference a differential measurement was taken against (set by measure()). */
    private previousReference?: number;

    constructor(options: StateEstimationOptions) {
        super({
            concurrency: 1,
            overflow: 'queue',
            ...options,
            breaksCycles: options?.predictionInterval === undefined ? options?.breaksCycles : false,
        });
        const model = options?.model ?? new MotionModel2D();
        this.motionModel = model;
        if (!options || !Array.isArray(options.inputs) || options.inputs.length === 0)
            throw new InvalidValueError('StateEstimationNode needs at least one input in options.inputs');
        this.historyLength = options.historyLength ?? 1;
        if (!(this.historyLength >= 0) || !Number.isFinite(this.historyLength))
            throw new InvalidValueError(`historyLength must be a finite number of seconds >= 0, got ${options.historyLength}`);
        this.maxVariance = options.maxVariance ?? 1e9;
        if (!(this.maxVariance > 0)) throw new InvalidValueError(`maxVariance must be > 0, got ${options.maxVariance}`);
        this.initialVariance = model.variables.map((v) => {
            const c = options.initialCovariance?.[v] ?? 1;
            if (!(c > 0) || !Number.isFinite(c))
                throw new InvalidValueError(`initialCovariance.${v} must be a finite number > 0, got ${c}`);
            return c;
        });
        this.initialState = model.variables.map((v) => {
            const x = options.initialState?.[v] ?? 0;
            if (!Number.isFinite(x)) throw new InvalidValueError(`initialState.${v} must be a finite number, got ${x}`);
            return x;
        });
        for (const key of [...Object.keys(options.initialState ?? {}), ...Object.keys(options.initialCovariance ?? {})])
            if (!model.has(key as StateVariable))
                throw new InvalidValueError(`"${key}" in initialState/initialCovariance is not a variable of the motion model`);
        options.inputs.forEach((input, i) => this.validateInput(input, i));
        const kind = options.filter ?? 'ekf';
        if (kind !== 'ekf' && kind !== 'ukf')
            throw new InvalidValueError(`filter must be 'ekf' or 'ukf', got ${JSON.stringify(options.filter)}`);
        const u = options.unscented ?? {};
        if (u.alpha !== undefined && !(u.alpha > 0 && u.alpha <= 1))
            throw new InvalidValueError(`unscented.alpha must be in (0, 1], got ${u.alpha}`);
        if (u.beta !== undefined && !(u.beta >= 0 && Number.isFinite(u.beta)))
            throw new InvalidValueError(`unscented.beta must be a finite number >= 0, got ${u.beta}`);
        if (u.kappa !== undefined && !(Number.isFinite(u.kappa) && model.size + u.kappa > 0))
            throw new InvalidValueError(`unscented.kappa must be finite with n + kappa > 0 (n = ${model.size}), got ${u.kappa}`);
        this.filter = kind === 'ukf' ? new UnscentedKalmanFilter(model, u) : new ExtendedKalmanFilter(model);
        if (options.predictionInterval !== undefined && !(options.predictionInterval > 0))
            throw new InvalidValueError(`predictionInterval must be > 0, got ${options.predictionInterval}`);
        this.on('build', () => {
            if (!this.model!.findDataService(NodeData)) throw new ServiceNotFoundError('StateEstimationNode needs a NodeDataService');
        });
        this.on('ready', () => {
            if (this.options.predictionInterval === undefined) return;
            this.stopPrediction = this.model!.timeService.setInterval(
                () => void this.predictAll().catch((e) => this.emit('error', e)),
                this.options.predictionInterval,
                this.options.predictionUnit ?? TimeUnit.MILLISECOND,
            );
        });
        this.on('destroy', () => this.stopPrediction?.());
    }

    private validateInput(input: EstimatorInput, i: number): void {
        const name = `inputs[${i}]`;
        if (typeof input.source !== 'string' && typeof input.source !== 'function')
            throw new InvalidValueError(`${name}.source must be a node name or uid, or a predicate`);
        if (!Array.isArray(input.measure) || input.measure.length === 0)
            throw new InvalidValueError(`${name}.measure names no state variable`);
        const model = this.motionModel;
        for (const v of input.measure) {
            if (!STATE_VARIABLES.includes(v)) throw new InvalidValueError(`${name}.measure: "${v}" is not a state variable`);
            if (v === 'ax' || v === 'ay' || v === 'az')
                throw new InvalidValueError(`${name}.measure: "${v}" cannot be measured: positions carry no linear acceleration`);
            const target = input.differential ? (RATE_OF[v] ?? v) : v;
            if (!model.has(target))
                throw new InvalidValueError(
                    `${name}.measure: "${v}"${target !== v ? ` (differential: ${target})` : ''} is not held by the motion model`,
                );
            if (!input.control && !POSITION_VARS.includes(v) && input.noise?.[v] === undefined)
                throw new InvalidValueError(`${name}.noise.${v} is required: the data model has no accuracy for ${v}`);
        }
        for (const [v, sigma] of Object.entries(input.noise ?? {})) {
            if (!(sigma! > 0) || !Number.isFinite(sigma))
                throw new InvalidValueError(`${name}.noise.${v} must be a finite standard deviation > 0, got ${sigma}`);
        }
        if (input.rejectionThreshold !== undefined && !(input.rejectionThreshold > 0))
            throw new InvalidValueError(`${name}.rejectionThreshold must be > 0, got ${input.rejectionThreshold}`);
        if (input.control) {
            const c = input.control;
            if (input.differential) throw new InvalidValueError(`${name}: a control input cannot be differential`);
            if (!(c.timeConstant > 0) || !Number.isFinite(c.timeConstant))
                throw new InvalidValueError(`${name}.control.timeConstant must be a finite number of seconds > 0, got ${c.timeConstant}`);
            if (c.accelerationLimit !== undefined && !(c.accelerationLimit > 0))
                throw new InvalidValueError(`${name}.control.accelerationLimit must be > 0, got ${c.accelerationLimit}`);
            for (const v of input.measure) {
                if (!CONTROL_VARS.includes(v))
                    throw new InvalidValueError(`${name}.measure: "${v}" cannot be commanded (only velocities and angles)`);
                if (ANGLE_VARS.includes(v) && !model.has(RATE_OF[v]!))
                    throw new InvalidValueError(`${name}.measure: a commanded "${v}" needs its rate ${RATE_OF[v]} in the motion model`);
            }
            for (const [v, q] of Object.entries(c.processNoise ?? {}))
                if (!input.measure.includes(v as StateVariable) || !(q! >= 0) || !Number.isFinite(q))
                    throw new InvalidValueError(`${name}.control.processNoise.${v} must be a finite number >= 0 of a commanded variable`);
        }
        if (input.differential) {
            const pos = input.measure.filter((v) => POSITION_VARS.includes(v));
            const need = model.has('z') ? POSITION_VARS : ['x', 'y'];
            if (pos.length > 0 && !need.every((v) => pos.includes(v as StateVariable)))
                throw new InvalidValueError(`${name}: a differential position input must measure ${need.join(', ')} together`);
        }
    }

    private seconds(d: number): number {
        return this.model!.timeService.unit.convert(d, TimeUnit.SECOND);
    }

    private findInputs(frame: In, object: DataObject, options?: PushOptions): number[] {
        const uid = options?.sourceNode ?? options?.lastNode;
        const name = uid !== undefined ? this.model?.findNodeByUID(uid)?.name : undefined;
        const out: number[] = [];
        this.options.inputs.forEach((input, i) => {
            const match =
                typeof input.source === 'function'
                    ? input.source(frame, object, options ?? {})
                    : input.source === uid || input.source === name;
            if (match) out.push(i);
        });
        return out;
    }

    private drop(frame: In, objectUID: string, timestamp: number, reason: EstimatorDrop['reason'], message: string, warn: boolean): void {
        this.dropped++;
        if (reason === 'rejected') this.rejected++;
        if (warn) this.model?.logger('warn', `StateEstimationNode ${this.name}: ${message}`, { objectUID, timestamp, reason });
        const info: EstimatorDrop = { reason, objectUID, timestamp, message };
        this.emit('drop', frame, info);
    }

    public async processObject(object: DataObject, frame: In, options?: PushOptions): Promise<DataObject> {
        const position = object.position;
        if (!position) return this.predictWithout(object, frame);
        const matched = this.findInputs(frame, object, options);
        if (matched.length === 0) {
            const message = `a frame from source node ${options?.sourceNode ?? '(none)'} matches no input`;
            if ((this.options.unknownSource ?? 'error') === 'error')
                throw new UnknownSourceError(`StateEstimationNode ${this.name}: ${message}`);
            this.drop(frame, object.uid, position.timestamp, 'unknown-source', message, true);
            return object;
        }
        const service = this.model!.findDataService<NodeDataService>(NodeData)!;
        let state = await this.stored(object.uid);
        for (const i of matched) state = this.measure(state, i, position, frame, object.uid);
        if (state) await service.insertData(this.uid, object.uid, state);
        if (this.options.predictionInterval !== undefined) this.lastFrames.set(object.uid, { frame, options });
        return state ? this.write(object, state) : object;
    }

    /** Use one input's measurement of an object; returns the new state (or the old one when the measurement was dropped). */
    private measure(
        state: ObjectState | undefined,
        inputIndex: number,
        position: AbsolutePosition,
        frame: In,
        objectUID: string,
    ): ObjectState | undefined {
        const input = this.options.inputs[inputIndex];
        const t = input.time === 'frame' ? frame.createdTimestamp : position.timestamp;
        if (input.control) return this.command(state, inputIndex, position, t, frame, objectUID);
        const raw = this.read(position, input);
        if (typeof raw === 'string' || !Number.isFinite(t)) {
            const reason = raw === 'invalid-noise' ? 'invalid-noise' : 'invalid-value';
            this.drop(frame, objectUID, t, reason, `${reason} in a measurement of ${objectUID} from inputs[${inputIndex}]`, true);
            return state;
        }
        let m: Measurement | undefined;
        const references = state?.references ?? {};
        if (input.differential) {
            const key = `input:${inputIndex}`;
            const ref = references[key];
            if (ref && t <= ref.t) {
                this.drop(
                    frame,
                    objectUID,
                    t,
                    'out-of-order',
                    `differential inputs[${inputIndex}] measurement at ${t} is not newer than ${ref.t}`,
                    true,
                );
                return state;
            }
            if (ref) m = this.differentiate(ref, raw, t, input);
            this.previousReference = ref?.t;
            references[key] = { t, vars: raw.vars, z: raw.z, r: raw.r };
        } else {
            m = this.measurement(raw, t, input);
        }
        // a differential input's first measurement: only the reference is kept
        if (!m) return state ?? this.emptyState(t, references);
        if (!state || !state.initialised) {
            if (!input.differential || this.previousReference === undefined) return this.initialise(m, references, state?.commands);
            // a differential input's velocity holds from the start of its interval: initialise
            // there, then predict to now
            m.t = this.previousReference;
            const s = this.initialise(m, references, state?.commands);
            this.predictTo(s, t);
            return s;
        }
        if (input.differential) {
            // the displacement is the mean velocity over [previous, now]: fuse it at the start of
            // that interval (re-applying what came after), so that the prediction over the interval
            // uses it and the position does not lag by one interval; at `now` when the history does
            // not reach back that far
            const start = references[`input:${inputIndex}`] && this.previousReference;
            if (start !== undefined && this.reachable(state, start)) {
                m.t = start;
                const next = this.insert(state, m, frame, objectUID, false);
                // and on to now: the state is at the newest measurement's time
                this.predictTo(next, t);
                return next;
            }
        }
        return this.insert(state, m, frame, objectUID);
    }

    /**
     * A control input's command: predict the state to the command's time under the previous
     * commands (when it is newer than the state), then put the new one in force from its time.
     */
    private command(
        state: ObjectState | undefined,
        inputIndex: number,
        position: AbsolutePosition,
        t: number,
        frame: In,
        objectUID: string,
    ): ObjectState | undefined {
        const input = this.options.inputs[inputIndex];
        const u: number[] = [];
        let ypr: { yaw: number; pitch: number; roll: number } | undefined;
        for (const v of input.measure) {
            let value: number | undefined;
            if (ANGLE_VARS.includes(v)) {
                // a commanded angle: the position's orientation (radians)
                ypr ??= position.orientation?.toYawPitchRoll(AngleUnit.RADIAN);
                value = ypr?.[v as 'yaw' | 'pitch' | 'roll'];
            } else
                value =
                    v.startsWith('v') && v.length === 2
                        ? position.velocity.linear[v[1] as 'x' | 'y' | 'z']
                        : position.velocity.angular[v === 'vroll' ? 'x' : v === 'vpitch' ? 'y' : 'z'];
            if (typeof value !== 'number' || !Number.isFinite(value) || !Number.isFinite(t)) {
                this.drop(
                    frame,
                    objectUID,
                    t,
                    'invalid-value',
                    `invalid-value in a command for ${objectUID} from inputs[${inputIndex}]`,
                    true,
                );
                return state;
            }
            u.push(value);
        }
        const s = state ?? this.emptyState(t, {});
        if (s.initialised) this.predictTo(s, t);
        else if (t > s.t) s.t = t;
        const commands = (s.commands ??= []);
        let at = commands.length;
        while (at > 0 && commands[at - 1].t > t) at--;
        commands.splice(at, 0, { input: inputIndex, t, idx: input.measure.map((v) => this.motionModel.indexOf(v)), u });
        // keep the commands of the history: per input the newest at or before its start, and every later one
        const cutoff = s.t - this.model!.timeService.toUnit(this.historyLength, TimeUnit.SECOND);
        const seen = new Set<number>();
        for (let i = commands.length - 1; i >= 0; i--) {
            const c = commands[i];
            if (c.t > cutoff) continue;
            if (seen.has(c.input)) commands.splice(i, 1);
            else seen.add(c.input);
        }
        return s;
    }

    /** Read the measured variables from a position: values and variances, or why it cannot be used. */
    private read(
        p: AbsolutePosition,
        input: EstimatorInput,
    ): { vars: StateVariable[]; z: number[]; r: number[] } | 'invalid-value' | 'invalid-noise' {
        const vars: StateVariable[] = [];
        const z: number[] = [];
        const r: number[] = [];
        let pos: { x: number; y: number; z: number } | undefined;
        let acc: number[] | undefined;
        let ypr: { yaw: number; pitch: number; roll: number } | undefined;
        for (const v of input.measure) {
            let value: number;
            let sigma = input.noise?.[v];
            if (POSITION_VARS.includes(v)) {
                pos ??= p.toVector3(LengthUnit.METER);
                value = pos[v as 'x' | 'y' | 'z'];
                if (sigma === undefined) {
                    acc ??= accuracyInMetres(p);
                    sigma = acc[POSITION_VARS.indexOf(v)];
                }
            } else if (ANGLE_VARS.includes(v)) {
                if (!p.orientation) continue;
                ypr ??= p.orientation.toYawPitchRoll(AngleUnit.RADIAN);
                value = ypr[v as 'yaw' | 'pitch' | 'roll'];
            } else if (v === 'vx' || v === 'vy' || v === 'vz') {
                value = p.velocity.linear[v === 'vx' ? 'x' : v === 'vy' ? 'y' : 'z'];
            } else {
                value = p.velocity.angular[v === 'vroll' ? 'x' : v === 'vpitch' ? 'y' : 'z'];
            }
            if (typeof value !== 'number' || !Number.isFinite(value)) return 'invalid-value';
            if (!(sigma! > 0) || !Number.isFinite(sigma)) return 'invalid-noise';
            vars.push(v);
            z.push(value);
            r.push(sigma! * sigma!);
        }
        if (vars.length === 0) return 'invalid-value';
        return { vars, z, r };
    }

    private measurement(raw: { vars: StateVariable[]; z: number[]; r: number[] }, t: number, input: EstimatorInput): Measurement {
        const n = raw.vars.length;
        const R = new Array<number>(n * n).fill(0);
        for (let i = 0; i < n; i++) R[i * n + i] = raw.r[i];
        return {
            t,
            seq: 0,
            w: 0,
            idx: raw.vars.map((v) => this.motionModel.indexOf(v)),
            z: raw.z.slice(),
            R,
            threshold: input.rejectionThreshold ?? Infinity,
        };
    }

    /** Turn two consecutive measurements of a differential input into a velocity measurement. */
    private differentiate(
        ref: Reference,
        raw: { vars: StateVariable[]; z: number[]; r: number[] },
        t: number,
        input: EstimatorInput,
    ): Measurement | undefined {
        const dt = this.seconds(t - ref.t);
        const model = this.motionModel;
        const idx: number[] = [];
        const z: number[] = [];
        const blocks: number[][] = []; // covariance blocks (flattened, square)
        let w = 0;
        const value = (vars: StateVariable[], vals: number[], v: StateVariable) => {
            const i = vars.indexOf(v);
            return i < 0 ? undefined : vals[i];
        };
        // position: world displacement over dt, rotated into the body frame of the current estimate
        const posVars = raw.vars.filter((v) => POSITION_VARS.includes(v));
        if (posVars.length > 0) {
            const dims = posVars.length;
            const dw: number[] = [];
            const cw: number[] = [];
            for (const v of posVars) {
                const a = value(ref.vars, ref.z, v);
                const ra = value(ref.vars, ref.r, v);
                if (a === undefined || ra === undefined) return undefined;
                dw.push((value(raw.vars, raw.z, v)! - a) / dt);
                cw.push((value(raw.vars, raw.r, v)! + ra) / (dt * dt));
            }
            // world-frame velocity: observed as R(roll, pitch, yaw) (vx, vy[, vz]) of the state, so
            // that it stays right when the orientation estimate changes (also on re-application)
            const C: number[] = new Array(dims * dims).fill(0);
            for (let i = 0; i < dims; i++) {
                z.push(dw[i]);
                idx.push(model.indexOf(RATE_OF[posVars[i]]!));
                C[i * dims + i] = cw[i];
            }
            w = dims;
            blocks.push(C);
        }
        for (const v of raw.vars) {
            if (POSITION_VARS.includes(v)) continue;
            const i = raw.vars.indexOf(v);
            if (ANGLE_VARS.includes(v)) {
                const a = value(ref.vars, ref.z, v);
                const ra = value(ref.vars, ref.r, v);
                if (a === undefined || ra === undefined) continue;
                z.push(wrapAngle(raw.z[i] - a) / dt);
                idx.push(model.indexOf(RATE_OF[v]!));
                blocks.push([(raw.r[i] + ra) / (dt * dt)]);
            } else {
                z.push(raw.z[i]);
                idx.push(model.indexOf(v));
                blocks.push([raw.r[i]]);
            }
        }
        if (idx.length === 0) return undefined;
        const n = idx.length;
        const R = new Array<number>(n * n).fill(0);
        let off = 0;
        for (const b of blocks) {
            const d = Math.round(Math.sqrt(b.length));
            for (let i = 0; i < d; i++) for (let j = 0; j < d; j++) R[(off + i) * n + off + j] = b[i * d + j];
            off += d;
        }
        return { t, seq: 0, w, idx, z, R, threshold: input.rejectionThreshold ?? Infinity };
    }

    private emptyState(t: number, references: Record<string, Reference>): ObjectState {
        return {
            t,
            x: this.initialState.slice(),
            P: diagonal(this.initialVariance),
            seq: 0,
            initialised: false,
            history: [],
            references,
        };
    }

    /** A new state from a first measurement: measured variables take its values and covariance. */
    private initialise(m: Measurement, references: Record<string, Reference>, commands?: Command[]): ObjectState {
        const s = this.emptyState(m.t, references);
        s.initialised = true;
        if (commands) s.commands = commands;
        const n = this.motionModel.size;
        const k = m.idx.length;
        for (let i = 0; i < k; i++) {
            s.x[m.idx[i]] = m.z[i];
            for (let j = 0; j < k; j++) s.P[m.idx[i] * n + m.idx[j]] = m.R[i * k + j];
        }
        if (m.w > 0) {
            // world velocities into the body frame of the initial orientation: v = R' z
            const ang = (v: StateVariable) => (this.motionModel.has(v) ? s.x[this.motionModel.indexOf(v)] : 0);
            const R = rotationZYX(ang('roll'), ang('pitch'), ang('yaw'));
            for (let i = 0; i < m.w; i++) {
                let v = 0;
                for (let j = 0; j < m.w; j++) v += R[j][i] * m.z[j];
                s.x[m.idx[i]] = v;
            }
        }
        this.wrap(s.x);
        m.seq = s.seq++;
        encodeEntry(s.history, m, s, n);
        return s;
    }

    /** Insert a measurement in time order (re-applying later ones), or drop it when it is too old. */
    /** Whether a measurement at time t can be fused in time order (t within the history). */
    private reachable(s: ObjectState, t: number): boolean {
        if (t >= s.t) return true;
        const cutoff = s.t - this.model!.timeService.toUnit(this.historyLength, TimeUnit.SECOND);
        return t >= cutoff && s.history.length > 0 && s.history[0] <= t;
    }

    private insert(s: ObjectState, m: Measurement, frame: In, objectUID: string, countLate = true): ObjectState {
        m.seq = s.seq++;
        const n = this.motionModel.size;
        const unit = this.model!.timeService;
        const cutoff = s.t - unit.toUnit(this.historyLength, TimeUnit.SECOND);
        if (m.t >= s.t) {
            const outcome = this.apply(s, m);
            this.afterApply(s, m, outcome, frame, objectUID);
            encodeEntry(s.history, m, s, n);
        } else {
            const entries = decodeHistory(s.history, n);
            let k = -1;
            for (let i = entries.length - 1; i >= 0; i--)
                if (entries[i].t <= m.t) {
                    k = i;
                    break;
                }
            if (m.t < cutoff || k < 0) {
                this.drop(
                    frame,
                    objectUID,
                    m.t,
                    'too-old',
                    `measurement of ${objectUID} at ${m.t} is older than the history (state at ${s.t})`,
                    true,
                );
                return s;
            }
            if (countLate) this.reordered++;
            const anchor = entries[k];
            s.history = [];
            for (let i = 0; i <= k; i++) encodeEntry(s.history, entries[i].m, entries[i], n);
            s.x = anchor.x.slice();
            s.P = anchor.P.slice();
            s.t = anchor.t;
            const outcome = this.apply(s, m);
            this.afterApply(s, m, outcome, frame, objectUID);
            encodeEntry(s.history, m, s, n);
            for (let i = k + 1; i < entries.length; i++) {
                this.apply(s, entries[i].m);
                encodeEntry(s.history, entries[i].m, s, n);
            }
        }
        if (!this.healthy(s)) {
            this.model?.logger(
                'warn',
                `StateEstimationNode ${this.name}: state of ${objectUID} diverged; reset from the measurement at ${m.t}`,
            );
            this.emit('reset', objectUID, 'diverged');
            return this.initialise(m, s.references, s.commands);
        }
        // prune: keep the newest entry at or before the cutoff as the anchor for late measurements
        const newCutoff = s.t - unit.toUnit(this.historyLength, TimeUnit.SECOND);
        const h = s.history;
        let first = 0;
        for (;;) {
            const second = first + entryLength(h, first, n);
            if (second >= h.length || h[second] > newCutoff) break;
            first = second;
        }
        if (first > 0) s.history = h.slice(first);
        return s;
    }

    private afterApply(s: ObjectState, m: Measurement, outcome: Outcome, frame: In, objectUID: string): void {
        if (outcome === 'rejected')
            this.drop(
                frame,
                objectUID,
                m.t,
                'rejected',
                `measurement of ${objectUID} at ${m.t} beyond the Mahalanobis threshold ${m.threshold}`,
                false,
            );
        else if (outcome === 'not-positive-definite')
            this.drop(
                frame,
                objectUID,
                m.t,
                'not-positive-definite',
                `innovation covariance of ${objectUID} at ${m.t} is not positive definite`,
                true,
            );
        void s;
    }

    /** Predict to the measurement's time, then correct (unless rejected). */
    private apply(s: ObjectState, m: Measurement): Outcome {
        this.predictTo(s, m.t);
        return this.correct(s, m);
    }

    /**
     * Predict the state from its time to t (nothing when t is not later): in steps split at the
     * times of the commands, each step under the commands in force at its start.
     */
    private predictTo(s: ObjectState, t: number): void {
        if (!(t > s.t)) return;
        const commands = s.commands;
        if (!commands || commands.length === 0) {
            this.predict(s, this.seconds(t - s.t));
            s.t = t;
            return;
        }
        // the commands are in time order: those at or before the state's time are in force (the
        // newest per input); a newer one (known before its time came) starts a step of its own
        let next = 0;
        while (next < commands.length && commands[next].t <= s.t) next++;
        while (s.t < t) {
            const end = next < commands.length && commands[next].t < t ? commands[next].t : t;
            const active: Command[] = [];
            const seen = new Set<number>();
            for (let i = next - 1; i >= 0; i--)
                if (!seen.has(commands[i].input)) {
                    seen.add(commands[i].input);
                    active.push(commands[i]);
                }
            this.predict(s, this.seconds(end - s.t), active);
            s.t = end;
            while (next < commands.length && commands[next].t <= s.t) next++;
        }
    }

    /**
     * One prediction step of dt seconds under the given commands (EstimatorControl's law), by the
     * filter: a commanded angle sets its rate for the step, a commanded velocity takes half of its
     * step before the motion model's transition and half after it.
     */
    private predict(s: ObjectState, dt: number, commands: Command[] = []): void {
        const model = this.motionModel;
        const list: FilterCommand[] = [];
        for (const c of commands) {
            const opts = this.options.inputs[c.input].control!;
            c.idx.forEach((i, j) => {
                const v = model.variables[i];
                list.push({
                    i,
                    u: c.u[j],
                    timeConstant: opts.timeConstant,
                    accelerationLimit: opts.accelerationLimit,
                    processNoise: opts.processNoise?.[v] ?? 0,
                    rate: model.angular[i] ? model.indexOf(RATE_OF[v]!) : undefined,
                });
            });
        }
        this.filter.predict(s, dt, list);
    }

    private correct(s: ObjectState, m: Measurement): Outcome {
        return this.filter.correct(s, m);
    }

    private wrap(x: number[]): void {
        wrapState(this.motionModel, x);
    }

    /** Finite state, positive finite variances below maxVariance, and a Cholesky factor. */
    private healthy(s: ObjectState): boolean {
        const n = this.motionModel.size;
        for (let i = 0; i < n; i++) {
            if (!Number.isFinite(s.x[i])) return false;
            const v = s.P[i * n + i];
            if (!(v > 0) || !(v <= this.maxVariance)) return false;
        }
        return new DenseMatrix(n, n, s.P).cholesky() !== undefined;
    }

    /** Write the estimate on (a copy of) the object's position. */
    private write(object: DataObject, s: ObjectState): DataObject {
        if (!s.initialised) return object;
        const model = this.motionModel;
        const n = model.size;
        const get = (v: StateVariable) => (model.has(v) ? s.x[model.indexOf(v)] : undefined);
        const sd = (v: StateVariable) => (model.has(v) ? Math.sqrt(s.P[model.indexOf(v) * n + model.indexOf(v)]) : undefined);
        const p = object.position!.clone();
        const v3 = p.toVector3(LengthUnit.METER);
        p.fromVector({ x: get('x') ?? v3.x, y: get('y') ?? v3.y, z: get('z') ?? v3.z }, LengthUnit.METER);
        p.timestamp = s.t;
        const unit = p.unit;
        if (model.has('z') && p.dimensions === 3) p.accuracy = new Accuracy3D(sd('x')!, sd('y')!, sd('z')!, LengthUnit.METER).to(unit);
        else p.accuracy = new Accuracy2D(sd('x')!, sd('y')!, LengthUnit.METER).to(unit);
        if (model.has('yaw'))
            p.orientation = Orientation.fromEuler({
                yaw: get('yaw')!,
                pitch: get('pitch') ?? 0,
                roll: get('roll') ?? 0,
                unit: AngleUnit.RADIAN,
            });
        p.velocity.linear = new LinearVelocity(get('vx') ?? 0, get('vy') ?? 0, get('vz') ?? 0);
        p.velocity.angular = new AngularVelocity(get('vroll') ?? 0, get('vpitch') ?? 0, get('vyaw') ?? 0);
        object.position = p;
        return object;
    }

    /**
     * An object without a position that the filter tracks gets the state predicted to the frame's
     * time (not stored), with the accuracy of that prediction; an unknown one passes unchanged.
     */
    private async predictWithout(object: DataObject, frame: In): Promise<DataObject> {
        const s = await this.stored(object.uid);
        if (!s || !s.initialised) return object;
        this.predictTo(s, frame.createdTimestamp);
        object.position = this.motionModel.has('z') ? new Absolute3DPosition(0, 0, 0) : new Absolute2DPosition(0, 0);
        return this.write(object, s);
    }

    /** Push the prediction to now of every object without an update for one prediction interval. */
    protected async predictAll(): Promise<void> {
        const time = this.model!.timeService;
        const now = time.now();
        const interval = time.toUnit(this.options.predictionInterval!, this.options.predictionUnit ?? TimeUnit.MILLISECOND);
        for (const [uid, last] of this.lastFrames) {
            const s = await this.stored(uid);
            if (!s || !s.initialised || now - s.t < interval) continue;
            const frame = last.frame.clone();
            const object = frame.getObjectByUID(uid);
            if (!object?.position) continue;
            this.predictTo(s, now);
            s.t = now;
            this.write(object, s);
            frame.createdTimestamp = now;
            this.forward(frame, last.options);
        }
    }

    /**
     * The current state of an object: the variables by name, the covariance (row-major, in the
     * model's variable order) and the time of the state. `undefined` when the object is unknown.
     */
    public async getState(objectUID: string): Promise<{ t: number; state: Record<string, number>; covariance: number[][] } | undefined> {
        const s = await this.stored(objectUID);
        if (!s || !s.initialised) return undefined;
        const n = this.motionModel.size;
        const state: Record<string, number> = {};
        this.motionModel.variables.forEach((v, i) => (state[v] = s.x[i]));
        const covariance: number[][] = [];
        for (let i = 0; i < n; i++) covariance.push(s.P.slice(i * n, (i + 1) * n));
        return { t: s.t, state, covariance };
    }

    /**
     * An object's state from the NodeDataService, or undefined. A stored state is untrusted (a
     * database kept from a run with another motion model or inputs, another writer): one that is
     * not a state of this estimator is dropped with a warning and a `reset` event
     * (reason `invalid-state`), and the object starts again from its next measurement.
     */
    private async stored(objectUID: string): Promise<ObjectState | undefined> {
        const s = await this.model!.findDataService<NodeDataService>(NodeData)!.findData<ObjectState>(this.uid, objectUID);
        if (s === undefined || s === null) return undefined;
        const problem = stateProblem(s, this.motionModel.size, this.options.inputs);
        if (problem === undefined) return s;
        this.model?.logger(
            'warn',
            `StateEstimationNode ${this.name}: the stored state of ${objectUID} is not a state of this estimator (${problem}); starting again`,
        );
        this.emit('reset', objectUID, 'invalid-state');
        return undefined;
    }

    /** How many updates of an object the history holds (for late measurements), or undefined for an unknown object. */
    public async getHistoryDepth(objectUID: string): Promise<number | undefined> {
        const s = await this.stored(objectUID);
        return s ? decodeHistory(s.history, this.motionModel.size).length : undefined;
    }
}

function accuracyInMetres(p: AbsolutePosition): number[] {
    const a = p.accuracy;
    if (a instanceof Accuracy3D) {
        const m = a.to(LengthUnit.METER as any);
        return [m.x, m.y, m.z];
    }
    if (a instanceof Accuracy2D) {
        const m = a.to(LengthUnit.METER as any);
        return [m.x, m.y, (m.x + m.y) / 2];
    }
    if (a instanceof Accuracy1D) {
        const v = (a.unit as unknown as LengthUnit).convert(a.value, LengthUnit.METER);
        return [v, v, v];
    }
    const v = a.valueIn(LengthUnit.METER as any);
    return [v, v, v];
}

function diagonal(values: number[]): number[] {
    const n = values.length;
    const P = new Array<number>(n * n).fill(0);
    for (let i = 0; i < n; i++) P[i * n + i] = values[i];
    return P;
}

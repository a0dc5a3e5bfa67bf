import { ModelBuilder, GraphBuilder, Model, StateEstimationNode, MotionModel2D, EstimatorInput, LengthUnit, CallbackSinkNode, DataFrame } from '@openhps/core';
import { DemoModelParts, SourceName, ALL_SOURCES, SPHERO } from './model';
import type { Track } from './evaluation';
import { START } from './floor';

/**
 * The demonstrator's estimator configuration (noise as standard deviations in SI units: m, m/s,
 * rad, rad/s; `false` leaves a measurement out).
 */
export interface EstimatorConfig {
    /** Video detections (absolute x, y): noise override in m (undefined: the detection's accuracy) and a Mahalanobis threshold. */
    video: { noise?: number; rejectionThreshold: number };
    /** The Sphero's internal locator, used differentially: noise per sample, m. */
    internal: { noise: number } | false;
    /** The streamed body-frame forward speed (the Sphero's fused motor/IMU velocity), m/s. */
    velocity: { noise: number } | false;
    /** The streamed yaw (attitude), rad; differential: its changes only (a heading offset cancels). */
    yaw: { noise: number; differential?: boolean } | false;
    /** The gyroscope's yaw rate, rad/s. */
    yawRate: { noise: number } | false;
    /**
     * The input control's commanded speed as a measurement of the forward speed, m/s (at the
     * frame's time: the source re-sends the stored position with the command in force).
     */
    input: { noise: number; rejectionThreshold?: number } | false;
    /**
     * The rolling ball does not slide sideways: a body-frame lateral speed of 0 (the input
     * control's frames, whose velocity is (speed, 0, 0)), m/s.
     */
    lateral: { noise: number } | false;
    /**
     * The input control's commanded velocity (speed, 0) as a control input of the prediction
     * (EstimatorInput `control`): the body vx (and vy, with `lateral`) follow the command with a
     * time constant (s), an optional acceleration limit (m/s^2) and their own process noise ((m/s)^2/s).
     */
    control?: { timeConstant: number; accelerationLimit?: number; processNoise?: number; lateral?: boolean } | false;
    /**
     * The input control's commanded heading (the frame's yaw) as a control input of the
     * prediction: a set point that the yaw approaches with a time constant (s) at most at
     * `rateLimit` (rad/s: the toy turns at 360 deg/s), through the yaw rate; `processNoise` rad^2/s.
     */
    heading?: { timeConstant: number; rateLimit?: number; processNoise?: number } | false;
    /** Initial variances (m^2, rad^2, (m/s)^2, ...): the toy starts at START, aimed along +X, at rest. */
    initialCovariance: Partial<Record<'x' | 'y' | 'yaw' | 'vx' | 'vy' | 'vyaw', number>>;
    /** Rotate each prediction step by its midpoint yaw (MotionModel2D's `midpoint`). */
    midpoint?: boolean;
    /** The filter of the StateEstimationNode: 'ekf' (default) or 'ukf' (the unscented variant). */
    filter?: 'ekf' | 'ukf';
    /** Process noise of the 2D motion model (MotionModel2D's units: variance per second). */
    processNoise: Partial<Record<'x' | 'y' | 'yaw' | 'vx' | 'vy' | 'vyaw', number>>;
}

/**
 * The configuration before tuning (issue 18's first estimator): video with its accuracy, the
 * locator differentially, no dead reckoning or IMU inputs.
 */
export const UNTUNED_CONFIG: EstimatorConfig = {
    video: { rejectionThreshold: 5 },
    internal: { noise: 0.005 },
    velocity: false,
    yaw: false,
    yawRate: false,
    input: false,
    lateral: false,
    initialCovariance: { x: 1e-4, y: 1e-4, yaw: 1e-3 },
    processNoise: { x: 1e-5, y: 1e-5, yaw: 1e-3, vx: 0.05, vy: 0.05, vyaw: 1 },
};

/**
 * The demonstrator's configuration, chosen with `src/tune.ts eval` on the training seeds 100 to
 * 109 only (never on the reported seeds 1 to 5 and 42). What each step brought on training seeds
 * (the whole run, calibrated mapping; estimator mean / video mean, mean without video, max in
 * the left / right blind spot):
 * - untuned (the video's own 5 cm accuracy, the locator differentially): 0.77x, 5.8 cm, 6.1 / 7.1 cm;
 * - the video's noise set to its real 1 cm: 0.70x;
 * - the IMU's yaw (absolute, 0.003 rad: the attitude has no heading bias, the locator 1 degree)
 *   and the gyroscope's yaw rate (0.05 rad/s; its 2 pi rad/s samples are the toy's real
 *   360 deg/s turns, which the attitude confirms), a yaw rate process noise of 10: 0.52x;
 * - the commanded speed as a forward-speed measurement (5 mm/s) gated at 3 sigma (the 0.3 s in
 *   which the toy accelerates to the commanded speed are rejected), no lateral slip (a body vy
 *   of 0, 1 cm/s) and the toy known at rest at the start: 0.48x, 2.1 cm, 4.0 / 4.0 cm;
 * - each prediction step rotated by its midpoint yaw (MotionModel2D `midpoint`: the toy turns
 *   at 360 deg/s, 36 degrees between two IMU samples): 0.32x, blind spots 1.5 / 2.7 cm;
 * - without the streamed forward speed (2 % too fast, like the locator: with it the track drifts
 *   without video, 3.2 cm): 0.31x, 1.9 cm without video, 1.4 / 2.1 cm.
 * - the commanded speed also as a control input of the prediction (time constant 2.5 s, process
 *   noise 0.0005 m^2/s^3, beside the gated measurement; `tune.ts` candidate controlSlowest2, the
 *   best of the control candidates on the training seeds): 1.90 cm without video (worst seed 1.99
 *   instead of 2.23), the all-sources ratio and the blind spots unchanged.
 * - the commanded heading as a control input as well (a set point turned to at the toy's
 *   360 deg/s, time constant 5 ms; `tune.ts` candidate headingFast), with the input control's
 *   frames announced at each command's start: without video 0.36 cm (worst seed 0.43) instead
 *   of 1.87, all sources 0.25x, blind spots 1.49 / 1.63 cm. The 1.9 cm without video were the
 *   turns: the IMU samples come every 100 ms and the input's frames 50 ms after each command,
 *   so the estimator learnt of a turn 0 to 100 ms after it began and rolled straight meanwhile
 *   (0.1 to 0.9 cm per turn, depending on the turn's phase against the samples, 49 turns that
 *   add up without an absolute source); along the legs it drifted by 0.03 cm/s. Without the
 *   announced frames (each command known 50 ms late) the heading is worse than none: 1.92 cm
 *   without video, 0.69x with all sources. (The 1.87 cm of the step before: controlSlowest2
 *   with the announced frames and the estimator's commands kept in time order.)
 * Not better: the locator's noise at 1 or 2 cm instead of 5 mm (no change), no locator (17 cm
 * without video: it carries the turns), a tighter lateral constraint or yaw rate.
 */
export const DEFAULT_CONFIG: EstimatorConfig = {
    video: { noise: 0.01, rejectionThreshold: 5 },
    internal: { noise: 0.005 },
    velocity: false,
    yaw: { noise: 0.003 },
    yawRate: { noise: 0.05 },
    input: { noise: 0.005, rejectionThreshold: 3 },
    control: { timeConstant: 2.5, processNoise: 0.0005 },
    heading: { timeConstant: 0.005, rateLimit: 2 * Math.PI },
    lateral: { noise: 0.01 },
    initialCovariance: { x: 1e-4, y: 1e-4, yaw: 1e-3, vx: 1e-6, vy: 1e-6, vyaw: 1e-6 },
    midpoint: true,
    processNoise: { x: 1e-6, y: 1e-6, yaw: 1e-4, vx: 0.05, vy: 0.001, vyaw: 10 },
};

/** The inputs of the demonstrator's state estimator for the given sources and configuration. */
export function estimatorInputs(sources: SourceName[], config: EstimatorConfig = DEFAULT_CONFIG): EstimatorInput[] {
    const inputs: EstimatorInput[] = [];
    if (sources.includes('video')) {
        const v = config.video;
        inputs.push({ source: 'video', measure: ['x', 'y'], rejectionThreshold: v.rejectionThreshold, ...(v.noise !== undefined ? { noise: { x: v.noise, y: v.noise } } : {}) });
    }
    if (sources.includes('internal') && config.internal) {
        inputs.push({ source: 'sensor', measure: ['x', 'y'], differential: true, noise: { x: config.internal.noise, y: config.internal.noise } });
    }
    if (sources.includes('deadreckoning')) {
        if (config.velocity) inputs.push({ source: 'sensor', measure: ['vx'], noise: { vx: config.velocity.noise } });
        if (config.yaw) inputs.push({ source: 'sensor', measure: ['yaw'], differential: !!config.yaw.differential, noise: { yaw: config.yaw.noise } });
        if (config.yawRate) inputs.push({ source: 'sensor', measure: ['vyaw'], noise: { vyaw: config.yawRate.noise } });
    }
    if (sources.includes('input') && config.control) {
        const c = config.control;
        const measure: ('vx' | 'vy')[] = c.lateral ? ['vx', 'vy'] : ['vx'];
        const q = c.processNoise ?? 0;
        inputs.push({
            source: 'input',
            measure,
            time: 'frame',
            control: { timeConstant: c.timeConstant, accelerationLimit: c.accelerationLimit, processNoise: c.lateral ? { vx: q, vy: q } : { vx: q } },
        });
    }
    if (sources.includes('input') && config.heading) {
        const h = config.heading;
        inputs.push({
            source: 'input',
            measure: ['yaw'],
            time: 'frame',
            control: { timeConstant: h.timeConstant, accelerationLimit: h.rateLimit, processNoise: { yaw: h.processNoise ?? 0 } },
        });
    }
    if (sources.includes('input') && config.input) inputs.push({ source: 'input', measure: ['vx'], time: 'frame', noise: { vx: config.input.noise }, rejectionThreshold: config.input.rejectionThreshold });
    if (sources.includes('input') && config.lateral) inputs.push({ source: 'input', measure: ['vy'], time: 'frame', noise: { vy: config.lateral.noise } });
    return inputs;
}

/** The motion model of the ball: smooth position, velocities that change with the rolls. */
export function estimatorMotionModel(config: EstimatorConfig = DEFAULT_CONFIG): MotionModel2D {
    return new MotionModel2D({ processNoise: config.processNoise, midpoint: config.midpoint });
}

/** Build the demonstrator's model with the state estimator as its fusion. */
export async function buildEstimatorModel(parts: DemoModelParts, config: EstimatorConfig = DEFAULT_CONFIG): Promise<Model> {
    const sources = parts.sources ?? ALL_SOURCES;
    const builder = ModelBuilder.create().withName('sphero-demo-estimator').addService(parts.time, ...(parts.services ?? []));
    if (parts.referenceSpace) builder.withReferenceSpace(parts.referenceSpace);
    const inlets: string[] = [];
    if (sources.includes('video') && parts.video) {
        builder.addShape(parts.video);
        inlets.push('video');
    }
    if (parts.sensor && (sources.includes('internal') || sources.includes('deadreckoning'))) {
        builder.addShape(GraphBuilder.create().from(parts.sensor).to('sensor'));
        inlets.push('sensor');
    }
    if (parts.input && sources.includes('input') && (config.input || config.lateral || config.control || config.heading)) {
        builder.addShape(GraphBuilder.create().from(parts.input).to('input'));
        inlets.push('input');
    }
    builder.addShape(
        GraphBuilder.create()
            .from(...inlets)
            .via(
                new StateEstimationNode({
                    name: 'estimator',
                    model: estimatorMotionModel(config),
                    inputs: estimatorInputs(sources, config),
                    objectFilter: (o) => o.uid === SPHERO,
                    // the toy starts at START, aimed along +X, to within a centimetre
                    initialState: { x: LengthUnit.CENTIMETER.convert(START.x, LengthUnit.METER), y: LengthUnit.CENTIMETER.convert(START.y, LengthUnit.METER), yaw: 0 },
                    initialCovariance: config.initialCovariance,
                    filter: config.filter,
                }),
            )
            .to(parts.sink),
    );
    return builder.build();
}

/** A sink that records the estimator's track (cm, at the state's time; later times only). */
export function estimatorTrackSink(track: Track): CallbackSinkNode {
    return new CallbackSinkNode((frame) => {
        for (const f of (Array.isArray(frame) ? frame : [frame]) as DataFrame[]) {
            const p = f.getObjectByUID(SPHERO)?.getPosition();
            if (!p) continue;
            const v = p.toVector3(LengthUnit.CENTIMETER);
            const last = track[track.length - 1];
            if (last && p.timestamp < last.t) continue;
            if (last && p.timestamp === last.t) track.pop();
            track.push({ t: p.timestamp, x: v.x, y: v.y });
        }
    });
}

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
    processNoise: { x: 1e-5, y: 1e-5, yaw: 1e-3, vx: 0.05, vy: 0.05, vyaw: 1 },
};

/** The demonstrator's configuration (see DEFAULT_CONFIG's notes in docs/fusion.md: tuned on training seeds 100-109 only). */
export const DEFAULT_CONFIG: EstimatorConfig = UNTUNED_CONFIG;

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
    if (sources.includes('input') && config.input) inputs.push({ source: 'input', measure: ['vx'], time: 'frame', noise: { vx: config.input.noise }, rejectionThreshold: config.input.rejectionThreshold });
    return inputs;
}

/** The motion model of the ball: smooth position, velocities that change with the rolls. */
export function estimatorMotionModel(config: EstimatorConfig = DEFAULT_CONFIG): MotionModel2D {
    return new MotionModel2D({ processNoise: config.processNoise });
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
    if (parts.input && sources.includes('input') && config.input) {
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
                    initialCovariance: { x: 1e-4, y: 1e-4, yaw: 1e-3 },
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

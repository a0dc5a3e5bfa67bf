import { ModelBuilder, GraphBuilder, Model, StateEstimationNode, MotionModel2D, EstimatorInput, LengthUnit, CallbackSinkNode, DataFrame } from '@openhps/core';
import { DemoModelParts, SourceName, ALL_SOURCES, SPHERO } from './model';
import type { Track } from './evaluation';
import { START } from './floor';

/**
 * The inputs of the demonstrator's state estimator, per source:
 * - video: the detected position (absolute x, y; accuracy from the detection; 5 sigma rejection);
 * - internal position: the Sphero's locator used differentially (its drift cancels; 5 mm of
 *   short-term noise per sample, not the 5 cm absolute accuracy the sensor source reports).
 *
 * Not used, measured on seed 42 over 20 s: adding the IMU's yaw (0.02 rad) raised the mean
 * error without video from 3.6 to 4.6 cm (the locator's 1 degree heading bias and the IMU
 * disagree); the gyroscope's yaw rate has spikes of about 2 pi rad/s in the streamed samples
 * (129 of some 960 beyond 5 sigma over the full run); the input control as a loose velocity
 * and yaw measurement (0.05 m/s, 0.2 rad) doubled the error without video (the commanded heading
 * and speed lead the toy's motion), and a control input of the prediction (robot_localization's
 * `use_control`) is not implemented. So dead reckoning and the input control are not estimator
 * inputs here.
 */
export function estimatorInputs(sources: SourceName[]): EstimatorInput[] {
    const inputs: EstimatorInput[] = [];
    if (sources.includes('video')) inputs.push({ source: 'video', measure: ['x', 'y'], rejectionThreshold: 5 });
    if (sources.includes('internal')) inputs.push({ source: 'sensor', measure: ['x', 'y'], differential: true, noise: { x: 0.005, y: 0.005 } });
    return inputs;
}

/** The motion model of the ball: smooth position, velocities that change with the rolls. */
export function estimatorMotionModel(): MotionModel2D {
    return new MotionModel2D({ processNoise: { x: 1e-5, y: 1e-5, yaw: 1e-3, vx: 0.05, vy: 0.05, vyaw: 1 } });
}

/** Build the demonstrator's model with the state estimator as its fusion. */
export async function buildEstimatorModel(parts: DemoModelParts): Promise<Model> {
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
    builder.addShape(
        GraphBuilder.create()
            .from(...inlets)
            .via(
                new StateEstimationNode({
                    name: 'estimator',
                    model: estimatorMotionModel(),
                    inputs: estimatorInputs(sources),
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

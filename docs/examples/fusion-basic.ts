// Fusing a precise camera that has a blind spot with drifting odometry: the paper's merge
// against the state estimator, both against the ground truth of a robot driving a circle.
import {
    Absolute2DPosition,
    AngleUnit,
    Orientation,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    ModelBuilder,
    MotionModel2D,
    StateEstimationNode,
    VirtualTimeService,
} from '@openhps/core';

const radius = 1; // m
const omega = 0.5; // rad/s: 0.5 m/s along the circle
const truth = (t: number) => ({ x: radius * Math.cos(omega * t), y: radius * Math.sin(omega * t) });
const blind = (t: number) => t >= 4 && t < 5; // the camera does not see the robot for 1 s

// a seeded normal generator, so the run is the same everywhere
let seed = 42;
const uniform = () => ((seed = (seed * 16807) % 2147483647) - 1) / 2147483646;
const normal = () => Math.sqrt(-2 * Math.log(1 - uniform())) * Math.cos(2 * Math.PI * uniform());

function measurement(t: number, x: number, y: number, accuracy: number, yaw?: number): DataFrame {
    const position = new Absolute2DPosition(x, y);
    if (yaw !== undefined) position.orientation = Orientation.fromEuler({ yaw, unit: AngleUnit.RADIAN });
    position.timestamp = t * 1000; // the TimeService unit: milliseconds
    position.accuracy = accuracy;
    const frame = new DataFrame(new DataObject('robot').setPosition(position));
    frame.createdTimestamp = position.timestamp;
    return frame;
}

async function main(): Promise<void> {
    const time = new VirtualTimeService();
    const fused: Absolute2DPosition[] = [];
    const estimator = new StateEstimationNode({
        model: new MotionModel2D({ processNoise: { x: 1e-4, y: 1e-4, vx: 0.01, vy: 0.01, vyaw: 0.01 } }),
        inputs: [
            { source: 'camera', measure: ['x', 'y'], rejectionThreshold: 5 },
            // odometry drifts: its changes are used as body-frame velocity and yaw rate
            { source: 'odometry', measure: ['x', 'y', 'yaw'], noise: { yaw: 0.005 }, differential: true },
        ],
    });
    const model = await ModelBuilder.create()
        .addService(time)
        .from('camera', 'odometry')
        .via(estimator)
        .to(new CallbackSinkNode((frame) => void fused.push(frame.source!.position as Absolute2DPosition)))
        .build();

    const errors = { camera: [] as number[], odometry: [] as number[] };
    let odometry = { x: radius, y: 0 };
    for (let k = 0; k <= 200; k++) {
        const t = k * 0.05; // 20 Hz odometry, 10 Hz camera, 10 s
        time.setTime(t * 1000);
        const p = truth(t);
        if (k > 0) {
            // odometry integrates the true displacement with a 5 % scale error: it drifts
            const q = truth(t - 0.05);
            odometry = { x: odometry.x + 1.05 * (p.x - q.x), y: odometry.y + 1.05 * (p.y - q.y) };
        }
        errors.odometry.push(Math.hypot(odometry.x - p.x, odometry.y - p.y));
        const heading = omega * t + Math.PI / 2 + 0.02 * t; // the gyro drifts by 0.02 rad/s
        await model.findNodeByName('odometry')!.push(measurement(t, odometry.x, odometry.y, 0.002, heading));
        if (k % 2 === 0 && !blind(t)) {
            const c = { x: p.x + 0.03 * normal(), y: p.y + 0.03 * normal() };
            errors.camera.push(Math.hypot(c.x - p.x, c.y - p.y));
            await model.findNodeByName('camera')!.push(measurement(t, c.x, c.y, 0.03));
        }
    }
    await model.whenIdle();

    const err = (q: Absolute2DPosition) => Math.hypot(q.x - truth(q.timestamp / 1000).x, q.y - truth(q.timestamp / 1000).y);
    const mean = (v: number[]) => v.reduce((a, b) => a + b, 0) / v.length;
    const cm = (v: number) => `${(100 * v).toFixed(1)} cm`;
    console.log(`camera alone:    mean ${cm(mean(errors.camera))} (${errors.camera.length} fixes, none from 4 to 5 s)`);
    console.log(`odometry alone:  mean ${cm(mean(errors.odometry))}, ${cm(errors.odometry[errors.odometry.length - 1])} at the end`);
    console.log(`estimator:       mean ${cm(mean(fused.map(err)))} over ${fused.length} updates`);
    console.log(`  in the blind spot: max ${cm(Math.max(...fused.filter((q) => blind(q.timestamp / 1000)).map(err)))}`);
    const last = fused[fused.length - 1];
    console.log(
        `  last update: accuracy ${cm(last.accuracy.valueOf())}, speed ${Math.hypot(last.velocity.linear.x, last.velocity.linear.y).toFixed(3)} m/s`,
    );
    console.log(`  rejected: ${estimator.rejected}, dropped: ${estimator.dropped}`);
    await model.destroy();
}

main();

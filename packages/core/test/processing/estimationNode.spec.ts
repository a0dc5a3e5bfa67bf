import { expect } from 'chai';
import {
    DataFrame,
    DataObject,
    Absolute2DPosition,
    Absolute3DPosition,
    Accuracy,
    Accuracy1D,
    Accuracy2D,
    Accuracy3D,
    LinearVelocity,
    AngularVelocity,
    Orientation,
    AngleUnit,
    LengthUnit,
    VirtualTimeService,
    StateEstimationOptions,
    MotionModel2D,
    MotionModel3D,
    NodeData,
    NodeDataService,
    TimeUnit,
    MotionModel,
} from '../../src';
import { decodeHistory } from '../../src/nodes/processing/estimation/EstimatorHistory';
import { Estimator, estimator, frameAt } from './helpers';

/** No process noise at all: a prediction leaves velocities and their variances as they are. */
const still2D = () => new MotionModel2D({ processNoise: { x: 0, y: 0, yaw: 0, vx: 0, vy: 0, vyaw: 0 } });
const still3D = () =>
    new MotionModel3D({
        processNoise: { x: 0, y: 0, z: 0, roll: 0, pitch: 0, yaw: 0, vx: 0, vy: 0, vz: 0, vroll: 0, vpitch: 0, vyaw: 0 },
    });

interface Setup extends Omit<Estimator, 'push'> {
    push: (source: string, t: number, position?: Absolute2DPosition | Absolute3DPosition) => Promise<void>;
}

/** An estimator (see helpers' estimator) whose push makes the frame: at `t`, with `position` (stamped `t`) on the object obj. */
async function setup(options: StateEstimationOptions, sources = ['a'], time = new VirtualTimeService()): Promise<Setup> {
    const e = await estimator(options, sources, time);
    const push = (source: string, t: number, position?: Absolute2DPosition | Absolute3DPosition) => {
        if (position) position.timestamp = t;
        return e.push(source, frameAt(t, position));
    };
    return { ...e, push };
}

function p2(x: number, y: number, accuracy: number | Accuracy2D = 0.1): Absolute2DPosition {
    const p = new Absolute2DPosition(x, y);
    p.accuracy = typeof accuracy === 'number' ? new Accuracy1D(accuracy, LengthUnit.METER) : accuracy;
    return p;
}

const last = (s: Setup) => s.out[s.out.length - 1].source!.position!;

describe('StateEstimationNode (node internals)', () => {
    describe('reading a measurement and writing the estimate', () => {
        it("an accuracy of the user's own class is read by its valueIn: the same standard deviation on every axis", async () => {
            /** A circular error: one radius for every direction. */
            class CircularError extends Accuracy<LengthUnit> {
                constructor(
                    public radius: number,
                    unit: LengthUnit,
                ) {
                    super(unit);
                }
                public valueOf(): number {
                    return this.radius;
                }
                public scale(factor: number | { x: number }): CircularError {
                    return new CircularError(this.radius * (typeof factor === 'number' ? factor : factor.x), this.unit);
                }
                public to(unit: LengthUnit): CircularError {
                    return new CircularError(this.unit.convert(this.radius, unit), unit);
                }
                public clone(): CircularError {
                    return new CircularError(this.radius, this.unit);
                }
            }
            const s = await setup({ model: still2D(), inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            const p = new Absolute2DPosition(1, 2);
            p.accuracy = new CircularError(50, LengthUnit.CENTIMETER);
            await s.push('a', 0, p);
            expect(s.drops).to.deep.equal([]);
            const st = (await s.node.getState('obj'))!;
            expect(st.covariance[0][0]).to.be.closeTo(0.25, 1e-15);
            expect(st.covariance[1][1]).to.be.closeTo(0.25, 1e-15);
            await s.model.destroy();
        });

        it('a first 3D measurement of all twelve variables initialises the state with its values and variances, and is written back', async () => {
            const s = await setup({
                model: still3D(),
                inputs: [
                    {
                        source: 'a',
                        measure: ['x', 'y', 'z', 'roll', 'pitch', 'yaw', 'vx', 'vy', 'vz', 'vroll', 'vpitch', 'vyaw'],
                        noise: { roll: 0.01, pitch: 0.02, yaw: 0.03, vx: 0.04, vy: 0.05, vz: 0.06, vroll: 0.07, vpitch: 0.08, vyaw: 0.09 },
                    },
                ],
            });
            const p = new Absolute3DPosition(1, 2, 3);
            p.accuracy = new Accuracy3D(0.1, 0.2, 0.3, LengthUnit.METER);
            p.orientation = Orientation.fromEuler({ roll: 0.1, pitch: 0.2, yaw: 0.3, unit: AngleUnit.RADIAN });
            p.velocity.linear = new LinearVelocity(4, 5, 6);
            p.velocity.angular = new AngularVelocity(0.4, 0.5, 0.6);
            await s.push('a', 0, p);
            const st = (await s.node.getState('obj'))!;
            const expected: Record<string, number> = { x: 1, y: 2, z: 3, roll: 0.1, pitch: 0.2, yaw: 0.3, vx: 4, vy: 5, vz: 6 };
            Object.assign(expected, { vroll: 0.4, vpitch: 0.5, vyaw: 0.6 });
            for (const [v, value] of Object.entries(expected)) expect(st.state[v], v).to.be.closeTo(value, 1e-12);
            const sigma = [0.1, 0.2, 0.3, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09];
            sigma.forEach((sd, i) => expect(st.covariance[i][i], `P[${i}][${i}]`).to.be.closeTo(sd * sd, 1e-15));
            expect(st.covariance[0][1]).to.equal(0);
            // written back: position, Accuracy3D from the covariance, velocities and the orientation
            const out = last(s) as Absolute3DPosition;
            expect([out.x, out.y, out.z]).to.deep.equal([1, 2, 3]);
            expect(out.accuracy).to.be.instanceOf(Accuracy3D);
            const acc = out.accuracy as Accuracy3D;
            expect(acc.x).to.be.closeTo(0.1, 1e-15);
            expect(acc.y).to.be.closeTo(0.2, 1e-15);
            expect(acc.z).to.be.closeTo(0.3, 1e-15);
            expect([out.velocity.linear.x, out.velocity.linear.y, out.velocity.linear.z]).to.deep.equal([4, 5, 6]);
            const w = out.velocity.angular;
            expect(w.x).to.be.closeTo(0.4, 1e-12);
            expect(w.y).to.be.closeTo(0.5, 1e-12);
            expect(w.z).to.be.closeTo(0.6, 1e-12);
            const ypr = out.orientation!.toYawPitchRoll(AngleUnit.RADIAN);
            expect(ypr.yaw).to.be.closeTo(0.3, 1e-12);
            expect(ypr.pitch).to.be.closeTo(0.2, 1e-12);
            expect(ypr.roll).to.be.closeTo(0.1, 1e-12);
            await s.model.destroy();
        });

        it('a 2D model writes an Accuracy2D with the x and y standard deviations, the yaw, and the planar velocities', async () => {
            const s = await setup({
                model: still2D(),
                inputs: [{ source: 'a', measure: ['x', 'y', 'yaw', 'vx', 'vy', 'vyaw'], noise: { yaw: 0.1, vx: 0.1, vy: 0.1, vyaw: 0.1 } }],
            });
            const p = p2(1, 2, new Accuracy2D(0.1, 0.3, LengthUnit.METER));
            p.orientation = Orientation.fromEuler({ yaw: 0.7, unit: AngleUnit.RADIAN });
            p.velocity.linear = new LinearVelocity(0.5, -0.25, 0);
            p.velocity.angular = new AngularVelocity(0, 0, 0.125);
            await s.push('a', 0, p);
            const out = last(s) as Absolute2DPosition;
            expect(out.accuracy).to.be.instanceOf(Accuracy2D);
            expect((out.accuracy as Accuracy2D).x).to.be.closeTo(0.1, 1e-15);
            expect((out.accuracy as Accuracy2D).y).to.be.closeTo(0.3, 1e-15);
            expect(out.orientation!.toYawPitchRoll(AngleUnit.RADIAN).yaw).to.be.closeTo(0.7, 1e-12);
            expect([out.velocity.linear.x, out.velocity.linear.y, out.velocity.linear.z]).to.deep.equal([0.5, -0.25, 0]);
            expect([out.velocity.angular.x, out.velocity.angular.y, out.velocity.angular.z]).to.deep.equal([0, 0, 0.125]);
            await s.model.destroy();
        });

        it('a 3D model fed a 2D position writes an Accuracy2D; an unmeasured z is the state z, not the position z', async () => {
            const s = await setup({ model: still3D(), initialState: { z: 2 }, inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            await s.push('a', 0, p2(1, 2, 0.5));
            expect(last(s).accuracy).to.be.instanceOf(Accuracy2D);
            const q = new Absolute3DPosition(1, 2, 7);
            q.accuracy = new Accuracy1D(0.5, LengthUnit.METER);
            await s.push('a', 1000, q);
            const out = last(s) as Absolute3DPosition;
            expect(out.z).to.equal(2);
            expect(out.accuracy).to.be.instanceOf(Accuracy3D);
            // no process noise: var z = 1 + dt^2 var vz = 1 + 1 (the initial variances), dt = 1 s
            // (the 3D Jacobian is by central differences: to 1e-9)
            expect((out.accuracy as Accuracy3D).z).to.be.closeTo(Math.SQRT2, 1e-9);
            await s.model.destroy();
        });

        it('a measured z without its own accuracy takes the mean of an Accuracy2D, or the value of an Accuracy1D', async () => {
            for (const [accuracy, zz] of [
                [new Accuracy2D(0.1, 0.3, LengthUnit.METER), 0.04],
                [new Accuracy1D(0.5, LengthUnit.METER), 0.25],
            ] as const) {
                const s = await setup({ model: still3D(), inputs: [{ source: 'a', measure: ['x', 'y', 'z'] }] });
                const p = new Absolute3DPosition(1, 2, 3);
                p.accuracy = accuracy;
                await s.push('a', 0, p);
                const st = (await s.node.getState('obj'))!;
                expect(st.covariance[2][2]).to.be.closeTo(zz, 1e-15);
                await s.model.destroy();
            }
        });

        it('an object without a position gets the 3D prediction as an Absolute3DPosition', async () => {
            const s = await setup({ model: still3D(), inputs: [{ source: 'a', measure: ['x', 'y', 'z', 'vz'], noise: { vz: 0.1 } }] });
            const p = new Absolute3DPosition(1, 2, 3);
            p.accuracy = new Accuracy1D(0.1, LengthUnit.METER);
            p.velocity.linear = new LinearVelocity(0, 0, 2);
            await s.push('a', 0, p);
            await s.push('a', 1500);
            const out = last(s);
            expect(out).to.be.instanceOf(Absolute3DPosition);
            expect((out as Absolute3DPosition).z).to.be.closeTo(6, 1e-12); // 3 + 2 m/s * 1.5 s
            expect(out.timestamp).to.equal(1500);
            await s.model.destroy();
        });
        it('the orientation written is the estimated yaw, not the position orientation', async () => {
            const s = await setup({ model: still2D(), initialState: { yaw: 0.5 }, inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            const p = p2(1, 2);
            p.orientation = Orientation.fromEuler({ yaw: 0.1, unit: AngleUnit.RADIAN });
            await s.push('a', 0, p);
            expect(last(s).orientation!.toYawPitchRoll(AngleUnit.RADIAN).yaw).to.be.closeTo(0.5, 1e-12);
            await s.model.destroy();
        });

        it('a stored null is no state: the object starts from its next measurement', async () => {
            const s = await setup({ model: still2D(), inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            await s.model.findDataService<NodeDataService>(NodeData)!.insertData(s.node.uid, 'obj', null);
            expect(await s.node.getState('obj')).to.equal(undefined);
            await s.push('a', 0, p2(1, 2));
            expect((await s.node.getState('obj'))!.state.x).to.equal(1);
            await s.model.destroy();
        });
    });

    describe('a frame without a position older than the state', () => {
        it('is given the state as it is (never predicted backwards)', async () => {
            const s = await setup({ model: still2D(), inputs: [{ source: 'a', measure: ['x', 'y', 'vx'], noise: { vx: 0.1 } }] });
            const p = p2(1, 0);
            p.velocity.linear = new LinearVelocity(1, 0, 0);
            await s.push('a', 1000, p);
            const o = new DataObject('obj');
            const f = new DataFrame(o);
            f.createdTimestamp = 500;
            await s.model.findNodeByName('a')!.push(f);
            await s.model.whenIdle();
            const out = last(s) as Absolute2DPosition;
            expect(out.timestamp).to.equal(1000);
            expect(out.x).to.equal(1);
            await s.model.destroy();
        });
    });

    describe('differential inputs', () => {
        it('a differential position over 2 s is a velocity (z1 - z0) / dt with variance (r0 + r1) / dt^2; the state is predicted to now', async () => {
            const s = await setup({ model: still2D(), inputs: [{ source: 'a', measure: ['x', 'y'], differential: true }] });
            await s.push('a', 0, p2(10, 20, 0.1));
            // only a reference: nothing estimated yet, the position passes unchanged
            expect(await s.node.getState('obj')).to.equal(undefined);
            const first = last(s) as Absolute2DPosition;
            expect([first.x, first.y]).to.deep.equal([10, 20]);
            expect(first.accuracy.valueOf()).to.equal(0.1);
            await s.push('a', 2000, p2(12, 24, 0.1));
            const st = (await s.node.getState('obj'))!;
            expect(st.t).to.equal(2000);
            expect(st.state.vx).to.be.closeTo(1, 1e-12);
            expect(st.state.vy).to.be.closeTo(2, 1e-12);
            expect(st.covariance[3][3]).to.be.closeTo(0.02 / 4, 1e-15);
            expect(st.covariance[4][4]).to.be.closeTo(0.02 / 4, 1e-15);
            // initialised at t = 0 at the initial state (0, 0), then 2 s at (1, 2) m/s
            expect(st.state.x).to.be.closeTo(2, 1e-12);
            expect(st.state.y).to.be.closeTo(4, 1e-12);
            await s.model.destroy();
        });

        it('a differential yaw is a yaw rate wrap(z1 - z0) / dt with variance (r0 + r1) / dt^2, beside the position displacement', async () => {
            const s = await setup({
                model: still2D(),
                inputs: [{ source: 'a', measure: ['x', 'y', 'yaw'], differential: true, noise: { yaw: 0.1 } }],
            });
            const at = (yaw: number) => {
                const p = p2(3, 0, 0.1);
                p.orientation = Orientation.fromEuler({ yaw, unit: AngleUnit.RADIAN });
                return p;
            };
            await s.push('a', 0, at(0.1));
            await s.push('a', 2000, at(0.5));
            const st = (await s.node.getState('obj'))!;
            expect(st.state.vyaw).to.be.closeTo(0.2, 1e-12);
            expect(st.covariance[5][5]).to.be.closeTo(0.02 / 4, 1e-15);
            expect(st.state.yaw).to.be.closeTo(0.4, 1e-12);
            // yaw: var 1 + dt^2 * 0.005, cov(yaw, vyaw) = dt * 0.005
            expect(st.covariance[2][2]).to.be.closeTo(1 + 4 * 0.005, 1e-12);
            expect(st.covariance[2][5]).to.be.closeTo(2 * 0.005, 1e-12);
            // the position did not move: velocity 0 with variance 0.005, x stays at the initial 0
            expect(st.state.vx).to.be.closeTo(0, 1e-12);
            expect(st.state.vy).to.be.closeTo(0, 1e-12);
            expect(st.covariance[3][3]).to.be.closeTo(0.02 / 4, 1e-15);
            expect(st.state.x).to.be.closeTo(0, 1e-12);
            await s.model.destroy();
        });

        it('a differential input that measures a velocity uses it as it is, with its own variance', async () => {
            const s = await setup({
                model: still2D(),
                inputs: [{ source: 'a', measure: ['yaw', 'vx'], differential: true, noise: { yaw: 0.1, vx: 0.2 } }],
            });
            const at = (yaw: number) => {
                const p = p2(0, 0, 0.1);
                p.orientation = Orientation.fromEuler({ yaw, unit: AngleUnit.RADIAN });
                p.velocity.linear = new LinearVelocity(1.5, 0, 0);
                return p;
            };
            await s.push('a', 0, at(0));
            await s.push('a', 1000, at(0.3));
            const st = (await s.node.getState('obj'))!;
            expect(st.state.vx).to.be.closeTo(1.5, 1e-12);
            expect(st.covariance[3][3]).to.be.closeTo(0.04, 1e-15);
            expect(st.state.vyaw).to.be.closeTo(0.3, 1e-12);
            expect(st.covariance[5][5]).to.be.closeTo(0.02, 1e-15);
            await s.model.destroy();
        });
        it('a differential yaw whose previous position had no orientation is skipped; the displacement is still used', async () => {
            const s = await setup({
                model: still2D(),
                inputs: [{ source: 'a', measure: ['x', 'y', 'yaw'], differential: true, noise: { yaw: 0.1 } }],
            });
            await s.push('a', 0, p2(0, 0));
            const p = p2(1, 0);
            p.orientation = Orientation.fromEuler({ yaw: 0.5, unit: AngleUnit.RADIAN });
            await s.push('a', 1000, p);
            const st = (await s.node.getState('obj'))!;
            expect(st.state.vx).to.be.closeTo(1, 1e-12);
            expect(st.state.vyaw).to.equal(0);
            expect(st.covariance[5][5]).to.equal(1);
            await s.model.destroy();
        });
    });

    describe('differential 3D positions', () => {
        const p3 = (x: number, y: number, z: number) => {
            const p = new Absolute3DPosition(x, y, z);
            p.accuracy = new Accuracy1D(0.1, LengthUnit.METER);
            return p;
        };
        // a rotation by 90 degrees about one axis maps the world displacement on another axis
        // (whatever the sign convention): the body velocity is the world one turned into the body frame
        /** The body velocity (vx, vy, vz) after a first differential displacement of 1 m in 1 s from the given initial orientation. */
        const firstVelocity = async (initialState: { roll?: number; pitch?: number }, to: Absolute3DPosition): Promise<number[]> => {
            const s = await setup({
                model: still3D(),
                initialState,
                inputs: [{ source: 'a', measure: ['x', 'y', 'z'], differential: true }],
            });
            await s.push('a', 0, p3(0, 0, 0));
            await s.push('a', 1000, to);
            const st = (await s.node.getState('obj'))!;
            await s.model.destroy();
            return [st.state.vx, st.state.vy, st.state.vz];
        };

        it('the first velocity is turned into the body frame of the initial roll: a world z velocity is a body y one', async () => {
            const [vx, vy, vz] = await firstVelocity({ roll: Math.PI / 2 }, p3(0, 0, 1));
            expect(vx).to.be.closeTo(0, 1e-12);
            expect(Math.abs(vy)).to.be.closeTo(1, 1e-12);
            expect(vz).to.be.closeTo(0, 1e-12);
        });

        it('... and of the initial pitch: a world x velocity is a body z one', async () => {
            const [vx, vy, vz] = await firstVelocity({ pitch: Math.PI / 2 }, p3(1, 0, 0));
            expect(vx).to.be.closeTo(0, 1e-12);
            expect(vy).to.be.closeTo(0, 1e-12);
            expect(Math.abs(vz)).to.be.closeTo(1, 1e-12);
        });
    });

    describe('predictions at a rate', () => {
        it('the interval defaults to milliseconds; an object known only by a differential reference gets no prediction', async () => {
            const s = await setup(
                {
                    model: still2D(),
                    predictionInterval: 100,
                    inputs: [
                        { source: 'a', measure: ['x', 'y', 'vx'], noise: { vx: 0.1 } },
                        { source: 'b', measure: ['x', 'y'], differential: true },
                    ],
                },
                ['a', 'b'],
            );
            const p = p2(0, 0, 0.1);
            p.velocity.linear = new LinearVelocity(1, 0, 0);
            await s.push('a', 0, p);
            const measured = s.out.length;
            await s.time.advance(250);
            expect(s.out.length).to.equal(measured + 2);
            expect(s.out.map((f) => f.createdTimestamp).slice(measured)).to.deep.equal([100, 200]);
            expect((last(s) as Absolute2DPosition).x).to.be.closeTo(0.2, 1e-12);
            await s.model.destroy();

            const d = await setup(
                { model: still2D(), predictionInterval: 100, inputs: [{ source: 'b', measure: ['x', 'y'], differential: true }] },
                ['b'],
            );
            await d.push('b', 0, p2(1, 1));
            expect(d.out.length).to.equal(1);
            await d.time.advance(350);
            expect(d.out.length).to.equal(1);
            await d.model.destroy();
        });

        it('the last frame changed by a node after the estimator: an object it no longer holds, or holds without a position, gets no prediction', async () => {
            // the node predicts from the last frame it forwarded; here the sink's frame is that frame
            for (const change of [(f: DataFrame) => void (f.getObjectByUID('obj')!.position = undefined), (f: DataFrame) => void f.removeObject('obj')]) {
                const s = await setup({ model: still2D(), predictionInterval: 100, inputs: [{ source: 'a', measure: ['x', 'y', 'vx'], noise: { vx: 0.1 } }] });
                const errors: unknown[] = [];
                s.model.on('error', (e) => errors.push(e));
                s.node.on('error', (e: unknown) => errors.push(e));
                const p = p2(0, 0, 0.1);
                p.velocity.linear = new LinearVelocity(1, 0, 0);
                await s.push('a', 0, p);
                expect(s.out.length).to.equal(1);
                change(s.out[0]);
                await s.time.advance(250);
                expect(s.out.length).to.equal(1);
                expect(errors).to.deep.equal([]);
                expect(s.warnings).to.deep.equal([]);
                // the state is kept: the next measurement is fused with it
                expect((await s.node.getState('obj'))!.t).to.equal(0);
                await s.model.destroy();
            }
        });
    });

    describe('on a clock in seconds', () => {
        it('the prediction interval is still in milliseconds by default: 100 ms is 0.1 s', async () => {
            const s = await setup(
                { model: still2D(), predictionInterval: 100, inputs: [{ source: 'a', measure: ['x', 'y', 'vx'], noise: { vx: 0.1 } }] },
                ['a'],
                new VirtualTimeService({ unit: TimeUnit.SECOND }),
            );
            const p = p2(0, 0, 0.1);
            p.velocity.linear = new LinearVelocity(1, 0, 0);
            await s.push('a', 0, p);
            const measured = s.out.length;
            await s.time.advance(0.25);
            expect(s.out.length).to.equal(measured + 2);
            expect((last(s) as Absolute2DPosition).x).to.be.closeTo(0.2, 1e-12);
            await s.model.destroy();
        });
    });

    describe('health of the state', () => {
        it('a variance exactly at maxVariance is healthy (no reset); an initial yaw is wrapped to (-pi, pi]', async () => {
            const s = await setup({
                model: still2D(),
                maxVariance: 1,
                initialState: { yaw: 4 },
                inputs: [{ source: 'a', measure: ['x', 'y'] }],
            });
            await s.push('a', 0, p2(1, 2));
            // wrapped at the initialisation already (no update has run yet)
            expect((await s.node.getState('obj'))!.state.yaw).to.be.closeTo(4 - 2 * Math.PI, 1e-12);
            await s.push('a', 0, p2(1, 2));
            expect(s.resets).to.deep.equal([]);
            const st = (await s.node.getState('obj'))!;
            expect(st.covariance[2][2]).to.equal(1); // yaw unmeasured, no time passed
            expect(st.state.yaw).to.be.closeTo(4 - 2 * Math.PI, 1e-12);
            await s.model.destroy();
        });
    });

    describe('history and commands', () => {
        it('keeps the newest update at or before newest - historyLength and every later one', async () => {
            const s = await setup({ model: still2D(), historyLength: 1, inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            const depths: number[] = [];
            for (const t of [0, 500, 1000, 1500, 2000, 2500, 3000, 3700]) {
                await s.push('a', t, p2(t / 1000, 0));
                depths.push((await s.node.getHistoryDepth('obj'))!);
            }
            // at 1500 the cutoff is 500: keep 500, 1000, 1500; at 3700 (cutoff 2700): 2500, 3000, 3700
            expect(depths).to.deep.equal([1, 2, 3, 3, 3, 3, 3, 3]);
            expect(await s.node.getHistoryDepth('other')).to.equal(undefined);
            await s.model.destroy();
        });

        it('stores the commands in time order and keeps per input the newest at or before the cutoff and every later one', async () => {
            const s = await setup(
                {
                    model: still2D(),
                    historyLength: 1,
                    inputs: [
                        { source: 'c', measure: ['vx'], control: { timeConstant: 1 } },
                        { source: 'd', measure: ['vy'], control: { timeConstant: 1 } },
                    ],
                },
                ['c', 'd'],
            );
            const cmd = (v: number) => {
                const p = p2(0, 0);
                p.velocity.linear = new LinearVelocity(v, v, 0);
                return p;
            };
            await s.push('c', 500, cmd(1));
            await s.push('d', 600, cmd(2));
            await s.push('c', 1000, cmd(3));
            let st = await s.stored();
            expect(st.initialised).to.equal(false);
            expect(st.t).to.equal(1000);
            // a command older than the state does not move its time back; it is inserted in order
            await s.push('c', 700, cmd(4));
            st = await s.stored();
            expect(st.t).to.equal(1000);
            expect(st.commands.map((c: any) => [c.input, c.t, c.u[0]])).to.deep.equal([
                [0, 500, 1],
                [1, 600, 2],
                [0, 700, 4],
                [0, 1000, 3],
            ]);
            // nothing is predicted before the first measurement
            expect(st.x).to.deep.equal([0, 0, 0, 0, 0, 0]);
            expect(st.P).to.deep.equal([
                1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1,
            ]);
            await s.push('c', 3000, cmd(5));
            st = await s.stored();
            expect(st.t).to.equal(3000);
            // cutoff 2000: input 0 keeps 1000 (newest before) and 3000, input 1 keeps 600
            expect(st.commands.map((c: any) => [c.input, c.t])).to.deep.equal([
                [1, 600],
                [0, 1000],
                [0, 3000],
            ]);
            await s.model.destroy();
        });
    });

    describe('late measurements', () => {
        const opts = (historyLength: number): StateEstimationOptions => ({
            model: new MotionModel2D({ processNoise: { x: 0.1, y: 0.1, vx: 0.5, vy: 0.5 } }),
            historyLength,
            inputs: [{ source: 'a', measure: ['x', 'y'] }],
        });
        const xs = [0, 0.4, 1.1, 1.4, 2.2];

        it('a measurement at the state time is in order (not re-ordered); one older than every update is dropped as too old', async () => {
            const s = await setup(opts(1));
            await s.push('a', 1000, p2(1, 0));
            await s.push('a', 1000, p2(1.2, 0));
            expect(s.node.reordered).to.equal(0);
            expect((await s.stored()).seq).to.equal(2);
            const before = await s.node.getState('obj');
            await s.push('a', 500, p2(0.5, 0));
            expect(s.drops.map((d) => d.reason)).to.deep.equal(['too-old']);
            expect(s.drops[0].message).to.contain('older than the history');
            expect(await s.node.getState('obj')).to.deep.equal(before);
            expect(s.node.reordered).to.equal(0);
            await s.model.destroy();
        });

        it('a late measurement exactly at newest - historyLength is still inserted: the same state as in order (to 1e-12)', async () => {
            const inOrder = await setup(opts(1));
            for (const [i, t] of [0, 500, 500, 1000, 1500].entries()) await inOrder.push('a', t, p2(xs[i], 0));
            const late = await setup(opts(1));
            for (const [i, t] of [0, 500, 1000, 1500].entries()) await late.push('a', t, p2([0, 0.4, 1.4, 2.2][i], 0));
            await late.push('a', 500, p2(1.1, 0));
            expect(late.drops).to.deep.equal([]);
            expect(late.node.reordered).to.equal(1);
            const a = (await inOrder.node.getState('obj'))!;
            const b = (await late.node.getState('obj'))!;
            expect(b.t).to.equal(1500);
            for (const v of Object.keys(a.state)) expect(b.state[v], v).to.be.closeTo(a.state[v], 1e-12);
            a.covariance.forEach((row, i) => row.forEach((c, j) => expect(b.covariance[i][j]).to.be.closeTo(c, 1e-12)));
            await inOrder.model.destroy();
            await late.model.destroy();
        });

        it('the history keeps the updates before the late one, the late one and the re-applied ones', async () => {
            const s = await setup(opts(2));
            for (const t of [0, 500, 1000, 1500]) await s.push('a', t, p2(t / 1000, 0));
            expect(await s.node.getHistoryDepth('obj')).to.equal(4);
            await s.push('a', 700, p2(0.7, 0));
            expect(await s.node.getHistoryDepth('obj')).to.equal(5);
            expect((await s.stored()).seq).to.equal(5);
            await s.model.destroy();
        });
    });

    describe('commands (more)', () => {
        const cmdOpts = (): StateEstimationOptions => ({
            model: still2D(),
            historyLength: 1,
            inputs: [
                { source: 'a', measure: ['x', 'y'] },
                { source: 'c', measure: ['vx'], control: { timeConstant: 1 } },
            ],
        });
        const cmd = (v: number) => {
            const p = p2(0, 0);
            p.velocity.linear = new LinearVelocity(v, 0, 0);
            return p;
        };

        it('a second command at the same time goes after the first; one exactly at the cutoff is the one kept before it', async () => {
            const s = await setup(cmdOpts(), ['a', 'c']);
            await s.push('c', 1000, cmd(1));
            await s.push('c', 1000, cmd(2));
            expect((await s.stored()).commands.map((c: any) => c.u[0])).to.deep.equal([1, 2]);
            await s.push('c', 2000, cmd(3));
            await s.push('c', 3000, cmd(4));
            // cutoff 2000: the command at 2000 is the newest at or before it; the older ones go
            expect((await s.stored()).commands.map((c: any) => [c.t, c.u[0]])).to.deep.equal([
                [2000, 3],
                [3000, 4],
            ]);
            await s.model.destroy();
        });

        it('commands given before the first measurement are kept by it; a command older than the state does not predict backwards', async () => {
            const s = await setup(cmdOpts(), ['a', 'c']);
            await s.push('c', 0, cmd(1));
            await s.push('a', 1000, p2(1, 2));
            expect((await s.stored()).commands.map((c: any) => [c.t, c.u[0]])).to.deep.equal([[0, 1]]);
            const before = await s.node.getState('obj');
            await s.push('c', 700, cmd(2));
            expect(await s.node.getState('obj')).to.deep.equal(before);
            await s.model.destroy();
        });
    });

    describe('the command law from a state not at 0', () => {
        it('only the newest command of an input is in force: vx = u (1 - exp(-dt / tau)) from v0 = 0 over 1 s after t = 1000', async () => {
            const s = await setup(
                {
                    model: still2D(),
                    inputs: [
                        { source: 'a', measure: ['x', 'y', 'vx'], noise: { vx: 0.01 } },
                        { source: 'c', measure: ['vx'], control: { timeConstant: 0.5 } },
                    ],
                },
                ['a', 'c'],
            );
            const cmd = (v: number) => {
                const p = p2(0, 0);
                p.velocity.linear = new LinearVelocity(v, 0, 0);
                return p;
            };
            await s.push('c', 0, cmd(5));
            await s.push('a', 1000, p2(1, 2));
            await s.push('c', 1000, cmd(1));
            await s.push('a', 2000); // no position: the prediction to 2000, not stored
            const out = last(s);
            expect(out.timestamp).to.equal(2000);
            expect(out.velocity.linear.x).to.be.closeTo(1 - Math.exp(-1 / 0.5), 1e-12);
            expect((await s.node.getState('obj'))!.state.vx).to.equal(0);
            await s.model.destroy();
        });
    });

    describe('an invalid command', () => {
        it('a command with a non-finite velocity is dropped as invalid-value with a warning, and changes nothing', async () => {
            const s = await setup(
                {
                    model: still2D(),
                    inputs: [
                        { source: 'a', measure: ['x', 'y'] },
                        { source: 'c', measure: ['vx'], control: { timeConstant: 1 } },
                    ],
                },
                ['a', 'c'],
            );
            await s.push('a', 0, p2(1, 2));
            const before = await s.stored();
            const p = p2(0, 0);
            p.velocity.linear = new LinearVelocity(1, 0, 0);
            (p.velocity.linear as any).x = NaN;
            await s.push('c', 500, p);
            expect(s.drops.map((d) => [d.reason, d.timestamp])).to.deep.equal([['invalid-value', 500]]);
            expect(s.warnings.length).to.equal(1);
            expect(s.warnings[0]).to.contain('invalid-value in a command');
            expect(await s.stored()).to.deep.equal(before);
            await s.model.destroy();
        });
    });

    describe('commands over a re-predicted interval', () => {
        it('a late measurement re-predicts across a later command in two steps: the same state as in-order arrival (to 1e-12)', async () => {
            const opts = (): StateEstimationOptions => ({
                model: new MotionModel2D({ processNoise: { x: 0.01, y: 0.01, vx: 0.1, vy: 0.1 } }),
                historyLength: 2,
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'c', measure: ['vx'], control: { timeConstant: 0.5, processNoise: { vx: 0.2 } } },
                ],
            });
            const cmd = (v: number) => {
                const p = p2(0, 0);
                p.velocity.linear = new LinearVelocity(v, 0, 0);
                return p;
            };
            const inOrder = await setup(opts(), ['a', 'c']);
            await inOrder.push('a', 0, p2(0, 0));
            await inOrder.push('c', 0, cmd(1));
            await inOrder.push('a', 200, p2(0.15, 0.01));
            await inOrder.push('c', 1000, cmd(-2));
            await inOrder.push('a', 1500, p2(0.2, -0.02));
            const late = await setup(opts(), ['a', 'c']);
            await late.push('a', 0, p2(0, 0));
            await late.push('c', 0, cmd(1));
            await late.push('c', 1000, cmd(-2));
            await late.push('a', 1500, p2(0.2, -0.02));
            await late.push('a', 200, p2(0.15, 0.01));
            expect(late.node.reordered).to.equal(1);
            const a = (await inOrder.node.getState('obj'))!;
            const b = (await late.node.getState('obj'))!;
            expect(b.t).to.equal(1500);
            for (const v of Object.keys(a.state)) expect(b.state[v], v).to.be.closeTo(a.state[v], 1e-12);
            a.covariance.forEach((row, i) => row.forEach((c, j) => expect(b.covariance[i][j], `P${i}${j}`).to.be.closeTo(c, 1e-12)));
            // the command of -2 m/s was in force over the last 0.5 s: the velocity turned negative
            expect(a.state.vx).to.be.lessThan(0);
            await inOrder.model.destroy();
            await late.model.destroy();
        });

        it('a late measurement re-predicts across two later commands in three steps: the same state as in-order arrival (to 1e-12)', async () => {
            const opts = (): StateEstimationOptions => ({
                model: new MotionModel2D({ processNoise: { x: 0.01, y: 0.01, vx: 0.1, vy: 0.1 } }),
                historyLength: 5,
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'c', measure: ['vx'], control: { timeConstant: 0.5 } },
                ],
            });
            const cmd = (v: number) => {
                const p = p2(0, 0);
                p.velocity.linear = new LinearVelocity(v, 0, 0);
                return p;
            };
            const inOrder = await setup(opts(), ['a', 'c']);
            await inOrder.push('a', 0, p2(0, 0));
            await inOrder.push('c', 0, cmd(5));
            await inOrder.push('a', 500, p2(1.2, 0));
            await inOrder.push('c', 1000, cmd(1));
            await inOrder.push('c', 2000, cmd(-2));
            await inOrder.push('a', 3000, p2(4.1, 0.1));
            // the measurement at 500 arrives last: the one at 3000 is predicted again from 500,
            // across the commands of 1000 (1 m/s) and 2000 (-2 m/s), each in force for its second
            const late = await setup(opts(), ['a', 'c']);
            await late.push('a', 0, p2(0, 0));
            await late.push('c', 0, cmd(5));
            await late.push('c', 1000, cmd(1));
            await late.push('c', 2000, cmd(-2));
            await late.push('a', 3000, p2(4.1, 0.1));
            await late.push('a', 500, p2(1.2, 0));
            expect(late.node.reordered).to.equal(1);
            const a = (await inOrder.node.getState('obj'))!;
            const b = (await late.node.getState('obj'))!;
            expect(b.t).to.equal(3000);
            for (const v of Object.keys(a.state)) expect(b.state[v], v).to.be.closeTo(a.state[v], 1e-12);
            a.covariance.forEach((row, i) => row.forEach((c, j) => expect(b.covariance[i][j], `P${i}${j}`).to.be.closeTo(c, 1e-12)));
            await inOrder.model.destroy();
            await late.model.destroy();
        });
    });

    describe('a differential interval that starts before the state', () => {
        const opts = (historyLength: number): StateEstimationOptions => ({
            model: new MotionModel2D({ processNoise: { x: 0.1, y: 0.1, vx: 0.5, vy: 0.5 } }),
            historyLength,
            inputs: [
                { source: 'a', measure: ['x', 'y'] },
                { source: 'b', measure: ['x', 'y'], differential: true },
            ],
        });
        const entries = async (s: Setup) => decodeHistory((await s.stored()).history, 6);

        it('is fused at its start (here exactly at the cutoff and at the oldest update): the history of in-order arrival (to 1e-12)', async () => {
            // A: the displacement arrives after the absolute update at 500 and is fused at its start, 0
            const A = await setup(opts(0.5), ['a', 'b']);
            await A.push('b', 0, p2(5, 5));
            await A.push('a', 0, p2(0, 0));
            await A.push('a', 500, p2(0.6, 0.1));
            await A.push('b', 1000, p2(6, 5.2));
            // B: it arrives before the update at 500, when the state is still at 0
            const B = await setup(opts(0.5), ['a', 'b']);
            await B.push('b', 0, p2(5, 5));
            await B.push('a', 0, p2(0, 0));
            await B.push('b', 1000, p2(6, 5.2));
            await B.push('a', 500, p2(0.6, 0.1));
            expect(A.drops).to.deep.equal([]);
            expect(A.node.reordered).to.equal(0);
            expect(B.node.reordered).to.equal(1);
            const ea = await entries(A);
            const eb = await entries(B);
            expect(ea.map((e) => e.t)).to.deep.equal([0, 500]);
            expect(eb.map((e) => e.t)).to.deep.equal([0, 500]);
            ea.forEach((e, i) => {
                e.x.forEach((v, j) => expect(eb[i].x[j], `x${i}${j}`).to.be.closeTo(v, 1e-12));
                e.P.forEach((v, j) => expect(eb[i].P[j], `P${i}${j}`).to.be.closeTo(v, 1e-12));
            });
            expect((await A.stored()).t).to.equal(1000);
            await A.model.destroy();
            await B.model.destroy();
        });

        it('is fused now when its start is older than every update, without a drop', async () => {
            const s = await setup(opts(1), ['a', 'b']);
            await s.push('b', 0, p2(5, 5));
            await s.push('a', 500, p2(0, 0));
            await s.push('b', 1000, p2(6, 5));
            expect(s.drops).to.deep.equal([]);
            expect((await entries(s)).map((e) => e.t)).to.deep.equal([500, 1000]);
            await s.model.destroy();
        });
    });

    describe('drops', () => {
        it('a late measurement before the cutoff is too old even when an update at or before it is kept', async () => {
            const s = await setup({ model: still2D(), historyLength: 1, inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            for (const t of [0, 600, 1700]) await s.push('a', t, p2(t / 1000, 0));
            // cutoff 700: the update at 600 is the anchor kept, but 650 is before the cutoff
            await s.push('a', 650, p2(0.65, 0));
            expect(s.drops.map((d) => [d.reason, d.timestamp])).to.deep.equal([['too-old', 650]]);
            expect(s.node.reordered).to.equal(0);
            await s.model.destroy();
        });

        it('a rejected measurement names the threshold; a value that is not finite, or no value at all, is an invalid-value', async () => {
            const s = await setup(
                {
                    model: still2D(),
                    inputs: [
                        { source: 'a', measure: ['x', 'y'], rejectionThreshold: 3 },
                        { source: 'b', measure: ['x', 'y', 'vx'], noise: { vx: 0.1 } },
                        { source: 'c', measure: ['yaw'], noise: { yaw: 0.1 } },
                    ],
                },
                ['a', 'b', 'c'],
            );
            await s.push('a', 0, p2(0, 0));
            await s.push('a', 0, p2(100, 0));
            expect(s.drops.map((d) => d.reason)).to.deep.equal(['rejected']);
            expect(s.drops[0].message).to.contain('beyond the Mahalanobis threshold 3');
            const before = await s.stored();
            const p = p2(0, 0);
            p.velocity.linear = new LinearVelocity(1, 0, 0);
            (p.velocity.linear as any).x = Infinity;
            await s.push('b', 100, p);
            await s.push('c', 200, p2(0, 0)); // no orientation: nothing to measure
            expect(s.drops.map((d) => [d.reason, d.timestamp]).slice(1)).to.deep.equal([
                ['invalid-value', 100],
                ['invalid-value', 200],
            ]);
            expect(await s.stored()).to.deep.equal(before);
            await s.model.destroy();
        });
    });

    describe('stored states that pass the check but cannot be used', () => {
        it('a covariance that is not positive definite gives a not-positive-definite drop with a warning, then a reset', async () => {
            const s = await setup({ model: still2D(), inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            await s.push('a', 0, p2(0, 0));
            const st = await s.stored();
            st.P = st.P.map((v: number) => -v);
            await s.model.findDataService<NodeDataService>(NodeData)!.insertData(s.node.uid, 'obj', st);
            s.warnings.length = 0;
            await s.push('a', 0, p2(0, 0));
            expect(s.drops.map((d) => d.reason)).to.deep.equal(['not-positive-definite']);
            expect(s.drops[0].message).to.contain('is not positive definite');
            expect(s.warnings.some((w) => w.includes('is not positive definite'))).to.equal(true);
            expect(s.resets).to.deep.equal([['obj', 'diverged']]);
            await s.model.destroy();
        });

        it('a covariance with a positive diagonal that is not positive definite is reset after the update', async () => {
            const s = await setup({ model: still2D(), inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            await s.push('a', 0, p2(0, 0));
            const st = await s.stored();
            const model = still2D();
            const n = model.size;
            const [vx, vy] = [model.indexOf('vx'), model.indexOf('vy')];
            // the unmeasured velocities: variances 1 and 1, covariance 2 (determinant -3); the
            // measured x and y are uncorrelated with them, so the update itself succeeds
            expect([st.P[vx * n + vx], st.P[vy * n + vy], st.P[vx * n + vy]]).to.deep.equal([1, 1, 0]);
            st.P[vx * n + vy] = st.P[vy * n + vx] = 2;
            await s.model.findDataService<NodeDataService>(NodeData)!.insertData(s.node.uid, 'obj', st);
            await s.push('a', 0, p2(1, 2));
            expect(s.drops).to.deep.equal([]);
            expect(s.resets).to.deep.equal([['obj', 'diverged']]);
            expect(s.warnings).to.include(`StateEstimationNode ${s.node.name}: state of obj diverged; reset from the measurement at 0`);
            const now = (await s.node.getState('obj'))!;
            expect([now.state.x, now.state.y, now.covariance[vx][vy]]).to.deep.equal([1, 2, 0]);
            await s.model.destroy();
        });

        it('a state that is not finite is reset from the next measurement', async () => {
            const s = await setup({ model: still2D(), inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            await s.push('a', 0, p2(0, 0));
            const st = await s.stored();
            st.x[2] = NaN;
            await s.model.findDataService<NodeDataService>(NodeData)!.insertData(s.node.uid, 'obj', st);
            // at the same time: no prediction, so the covariance stays finite and only the state is not
            await s.push('a', 0, p2(1, 2));
            expect(s.resets).to.deep.equal([['obj', 'diverged']]);
            const now = (await s.node.getState('obj'))!;
            expect([now.state.x, now.state.y, now.state.yaw]).to.deep.equal([1, 2, 0]);
            await s.model.destroy();
        });

        /**
         * An estimator of one differential input measuring `measure`, whose stored reference is
         * spoiled between its first two frames (at 0 and at 1000).
         */
        const spoiledReference = async (
            measure: any[],
            first: Absolute2DPosition,
            spoil: (reference: any) => void,
            then: Absolute2DPosition,
        ): Promise<Setup> => {
            const s = await setup({ model: still2D(), inputs: [{ source: 'a', measure, differential: true, noise: { yaw: 0.1 } }] });
            await s.push('a', 0, first);
            const st = await s.stored();
            spoil(st.references['input:0']);
            await s.model.findDataService<NodeDataService>(NodeData)!.insertData(s.node.uid, 'obj', st);
            await s.push('a', 1000, then);
            return s;
        };
        const withYaw = (x: number, yaw: number) => {
            const p = p2(x, 0);
            p.orientation = Orientation.fromEuler({ yaw, unit: AngleUnit.RADIAN });
            return p;
        };
        /** Yaw is skipped and the displacement is used: vx 1, vyaw 0 with its variance unchanged. */
        const expectYawSkipped = async (b: Setup) => {
            const sb = (await b.node.getState('obj'))!;
            expect(sb.state.vx).to.be.closeTo(1, 1e-12);
            expect(sb.state.vyaw).to.equal(0);
            expect(sb.covariance[5][5]).to.equal(1);
        };

        it('a differential reference without a variance for a variable: that variable is not used', async () => {
            // position: a reference without the variance of y gives no measurement (a reference only)
            const a = await spoiledReference(['x', 'y'], p2(0, 0), (r) => (r.r = [0.01]), p2(1, 0));
            expect(await a.node.getState('obj')).to.equal(undefined);
            expect((await a.stored()).references['input:0'].t).to.equal(1000);
            await a.model.destroy();
            // yaw: skipped, the displacement is used
            const b = await spoiledReference(['x', 'y', 'yaw'], withYaw(0, 0.1), (r) => (r.r = [0.01, 0.01]), withYaw(1, 0.3));
            await expectYawSkipped(b);
            await b.model.destroy();
            // yaw only: nothing to measure, no state
            const c = await spoiledReference(['yaw'], withYaw(0, 0.1), (r) => (r.r = []), withYaw(0, 0.3));
            expect(await c.node.getState('obj')).to.equal(undefined);
            // the new reference is kept (the measurement was a reference only); the state stays
            // uninitialised, not one made from an empty measurement (which the check would reset)
            const kept = await c.stored();
            expect(kept.references['input:0'].t).to.equal(1000);
            expect(kept.initialised).to.equal(false);
            expect(c.resets).to.deep.equal([]);
            await c.model.destroy();
        });

        it('a differential reference with fewer values than variables: a variable without a reference value is not used', async () => {
            // position: a reference without the value of y gives no measurement (a reference only)
            const a = await spoiledReference(
                ['x', 'y'],
                p2(0, 0),
                (r) => {
                    expect(r.vars).to.deep.equal(['x', 'y']);
                    r.z = [0];
                },
                p2(1, 0),
            );
            expect(await a.node.getState('obj')).to.equal(undefined);
            expect((await a.stored()).references['input:0'].z).to.deep.equal([1, 0]);
            await a.model.destroy();
            // yaw without its reference value: skipped, the displacement is used
            const b = await spoiledReference(['x', 'y', 'yaw'], withYaw(0, 0.1), (r) => (r.z = r.z.slice(0, 2)), withYaw(1, 0.3));
            await expectYawSkipped(b);
            await b.model.destroy();
        });
    });

    describe('a motion model without a yaw', () => {
        class XY extends MotionModel {
            constructor() {
                super(['x', 'y']);
            }
            public transition(x: readonly number[]): number[] {
                return x.slice();
            }
        }
        it('leaves the orientation of the position as it is', async () => {
            const s = await setup({ model: new XY(), inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            const p = p2(1, 2);
            p.orientation = Orientation.fromEuler({ yaw: 0.3, unit: AngleUnit.RADIAN });
            await s.push('a', 0, p);
            const out = last(s) as Absolute2DPosition;
            expect([out.x, out.y]).to.deep.equal([1, 2]);
            expect(out.orientation!.toYawPitchRoll(AngleUnit.RADIAN).yaw).to.be.closeTo(0.3, 1e-12);
            await s.model.destroy();
        });
    });

    describe('the stored state', () => {
        const opts = (): StateEstimationOptions => ({ model: still2D(), inputs: [{ source: 'a', measure: ['x', 'y'] }] });

        it('an unknown object has no state, no history depth and no reset', async () => {
            const s = await setup(opts());
            expect(await s.node.getState('obj')).to.equal(undefined);
            expect(await s.node.getHistoryDepth('obj')).to.equal(undefined);
            expect(s.resets).to.deep.equal([]);
            await s.model.destroy();
        });

        it('accepts a well-formed state with commands, and drops each malformed one with a reset event', async () => {
            // input 0 absolute, input 1 differential: a reference is kept under input:1 only
            const s = await setup(
                { model: still2D(), inputs: [{ source: 'a', measure: ['x', 'y'] }, { source: 'b', measure: ['x', 'y'], differential: true }] },
                ['a', 'b'],
            );
            await s.push('a', 0, p2(1, 2));
            const good = JSON.parse(JSON.stringify(await s.stored()));
            const service = s.model.findDataService<NodeDataService>(NodeData)!;
            good.commands = [{ input: 0, t: 0, idx: [0, 5], u: [1, 2] }];
            good.references = { 'input:1': { t: 0, vars: ['x', 'y'], z: [1, 2], r: [0.01, 0.01] } };
            const check = async (state: any): Promise<unknown[][]> => {
                s.resets.length = 0;
                await service.insertData(s.node.uid, 'obj', JSON.parse(JSON.stringify(state)));
                const st = await s.node.getState('obj');
                if (s.resets.length === 0) expect(st!.state.x).to.equal(1);
                else expect(st).to.equal(undefined);
                return s.resets.slice();
            };
            expect(await check(good)).to.deep.equal([]);
            const cases: Record<string, (g: any) => void> = {
                'x not numbers': (g) => (g.x[1] = 'a'),
                'x too long': (g) => g.x.push(0),
                'P not numbers': (g) => (g.P[3] = null),
                't missing': (g) => delete g.t,
                'seq missing': (g) => delete g.seq,
                'initialised missing': (g) => delete g.initialised,
                'references null': (g) => (g.references = null),
                'references a number': (g) => (g.references = 5),
                'reference null': (g) => (g.references['input:1'] = null),
                'reference t a string': (g) => (g.references['input:1'].t = '0'),
                'reference vars missing': (g) => delete g.references['input:1'].vars,
                'reference z not numbers': (g) => (g.references['input:1'].z = ['a']),
                'reference r not numbers': (g) => (g.references['input:1'].r = ['a']),
                'reference of the absolute input': (g) => (g.references = { 'input:0': g.references['input:1'] }),
                'reference of no input': (g) => (g.references = { 'input:2': g.references['input:1'] }),
                'reference under input:01': (g) => (g.references = { 'input:01': g.references['input:1'] }),
                'reference under xinput:1': (g) => (g.references = { 'xinput:1': g.references['input:1'] }),
                'reference under input:1x': (g) => (g.references = { 'input:1x': g.references['input:1'] }),
                'commands an object': (g) => (g.commands = {}),
                'command null': (g) => (g.commands = [null]),
                'command input 0.5': (g) => (g.commands[0].input = 0.5),
                'command input -1': (g) => (g.commands[0].input = -1),
                'command input = inputs': (g) => (g.commands[0].input = 2),
                'command t a string': (g) => (g.commands[0].t = '0'),
                'command idx not numbers': (g) => (g.commands[0].idx = ['a', 5]),
                'command idx 0.5': (g) => (g.commands[0].idx = [0.5, 5]),
                'command idx -1': (g) => (g.commands[0].idx = [0, -1]),
                'command idx n': (g) => (g.commands[0].idx = [0, 6]),
                'command u too short': (g) => (g.commands[0].u = [1]),
            };
            for (const [name, spoil] of Object.entries(cases)) {
                const bad = JSON.parse(JSON.stringify(good));
                spoil(bad);
                expect(await check(bad), name).to.deep.equal([['obj', 'invalid-state']]);
                if (name === 'references null') expect(s.warnings[s.warnings.length - 1]).to.contain('(its references are missing)');
                if (name === 'commands an object') expect(s.warnings[s.warnings.length - 1]).to.contain('(its commands are not an array)');
            }
            await s.model.destroy();
        });
    });
});

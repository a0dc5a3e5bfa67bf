import { expect } from 'chai';
import {
    Absolute2DPosition,
    Absolute3DPosition,
    AngularVelocity,
    DataFrame,
    DataObject,
    EstimatorDrop,
    EstimatorInput,
    InvalidValueError,
    LinearVelocity,
    Model,
    MotionModel,
    MotionModel3D,
    NodeData,
    NodeDataService,
    ServiceNotFoundError,
    StateEstimationNode,
    StateEstimationOptions,
    TimeUnit,
    UnknownSourceError,
} from '../../src';
import { Estimator, estimator } from './helpers';

/** A model with a heading but no heading rate (so a differential heading has nothing to go to). */
class XYYaw extends MotionModel {
    constructor() {
        super(['x', 'y', 'yaw']);
    }
    public transition(x: readonly number[]): number[] {
        return x.slice();
    }
}

const XY: EstimatorInput = { source: 'a', measure: ['x', 'y'] };

function make(options: Partial<StateEstimationOptions>): StateEstimationNode {
    return new StateEstimationNode({ inputs: [XY], ...options } as StateEstimationOptions);
}

function refused(options: Partial<StateEstimationOptions>, message: string): void {
    expect(() => make(options)).to.throw(InvalidValueError, message);
    // the message is the whole message
    try {
        make(options);
    } catch (e) {
        expect((e as Error).message).to.equal(message);
    }
}

function input(i: Partial<EstimatorInput>): Partial<StateEstimationOptions> {
    return { inputs: [{ ...XY, ...i } as EstimatorInput] };
}

function frame(t: number, x: number, y: number, uid = 'obj', accuracy = 0.1): DataFrame {
    const o = new DataObject(uid);
    const p = new Absolute2DPosition(x, y);
    p.timestamp = t;
    p.accuracy = accuracy;
    o.setPosition(p);
    const f = new DataFrame(o);
    f.createdTimestamp = t;
    return f;
}

/** An estimator with the inlets a and b (see helpers' estimator). */
const build = (options: StateEstimationOptions): Promise<Estimator> => estimator(options, ['a', 'b']);

describe('StateEstimationNode options', () => {
    describe('are checked when the node is made', () => {
        it('needs options with at least one input', () => {
            const message = 'StateEstimationNode needs at least one input in options.inputs';
            expect(() => new StateEstimationNode(undefined as unknown as StateEstimationOptions)).to.throw(InvalidValueError, message);
            refused({ inputs: [] }, message);
            refused({ inputs: {} as unknown as EstimatorInput[] }, message);
            refused({ inputs: 'a' as unknown as EstimatorInput[] }, message);
        });

        it('historyLength: 0 and more seconds, finite', () => {
            expect(() => make({ historyLength: 0 })).not.to.throw();
            refused({ historyLength: -1 }, 'historyLength must be a finite number of seconds >= 0, got -1');
            refused({ historyLength: Infinity }, 'historyLength must be a finite number of seconds >= 0, got Infinity');
            refused({ historyLength: NaN }, 'historyLength must be a finite number of seconds >= 0, got NaN');
        });

        it('maxVariance: above 0', () => {
            expect(() => make({ maxVariance: 1e-12 })).not.to.throw();
            refused({ maxVariance: 0 }, 'maxVariance must be > 0, got 0');
            refused({ maxVariance: -1 }, 'maxVariance must be > 0, got -1');
        });

        it('unscented: alpha in (0, 1], beta finite >= 0, n + kappa > 0', () => {
            expect(() => make({ filter: 'ukf', unscented: { alpha: 1 } })).not.to.throw();
            refused({ filter: 'ukf', unscented: { alpha: 0 } }, 'unscented.alpha must be in (0, 1], got 0');
            refused({ filter: 'ukf', unscented: { alpha: 1.0001 } }, 'unscented.alpha must be in (0, 1], got 1.0001');
            expect(() => make({ filter: 'ukf', unscented: { beta: 0 } })).not.to.throw();
            refused({ filter: 'ukf', unscented: { beta: -1 } }, 'unscented.beta must be a finite number >= 0, got -1');
            refused({ filter: 'ukf', unscented: { beta: Infinity } }, 'unscented.beta must be a finite number >= 0, got Infinity');
            // MotionModel2D holds 6 variables
            expect(() => make({ filter: 'ukf', unscented: { kappa: -5.5 } })).not.to.throw();
            refused({ filter: 'ukf', unscented: { kappa: -6 } }, 'unscented.kappa must be finite with n + kappa > 0 (n = 6), got -6');
            refused({ filter: 'ukf', unscented: { kappa: NaN } }, 'unscented.kappa must be finite with n + kappa > 0 (n = 6), got NaN');
        });

        it('predictionInterval: above 0', () => {
            refused({ predictionInterval: 0 }, 'predictionInterval must be > 0, got 0');
        });

        it('breaksCycles: as given without predictions, false with them', () => {
            expect(make({ breaksCycles: true }).options.breaksCycles).to.equal(true);
            expect(make({ breaksCycles: false }).options.breaksCycles).to.equal(false);
            expect(make({ breaksCycles: true, predictionInterval: 100 }).options.breaksCycles).to.equal(false);
            expect(make({ predictionInterval: 100 }).options.breaksCycles).to.equal(false);
        });
    });

    describe('each input is checked', () => {
        it('source: a name, uid or predicate', () => {
            refused(input({ source: 3 as unknown as string }), 'inputs[0].source must be a node name or uid, or a predicate');
            expect(() => make(input({ source: () => true }))).not.to.throw();
            // the index is the input's
            expect(() => make({ inputs: [XY, { ...XY, source: undefined as unknown as string }] })).to.throw(
                InvalidValueError,
                'inputs[1].source must be a node name or uid, or a predicate',
            );
        });

        it('measure: at least one state variable, measurable and held by the model', () => {
            refused(input({ measure: [] }), 'inputs[0].measure names no state variable');
            refused(input({ measure: 'x' as unknown as ['x'] }), 'inputs[0].measure names no state variable');
            refused(input({ measure: ['w' as 'x'] }), 'inputs[0].measure: "w" is not a state variable');
            for (const v of ['ax', 'ay', 'az'] as const)
                refused(
                    { model: new MotionModel3D({ acceleration: true }), ...input({ measure: [v] }) },
                    `inputs[0].measure: "${v}" cannot be measured: positions carry no linear acceleration`,
                );
            refused(input({ measure: ['z'] }), 'inputs[0].measure: "z" is not held by the motion model');
            refused(
                { model: new XYYaw(), ...input({ measure: ['yaw'], differential: true, noise: { yaw: 0.1 } }) },
                'inputs[0].measure: "yaw" (differential: vyaw) is not held by the motion model',
            );
            // a differential velocity stays a velocity
            expect(() => make(input({ measure: ['vx'], differential: true, noise: { vx: 0.1 } }))).not.to.throw();
            refused(input({ measure: ['yaw'] }), 'inputs[0].noise.yaw is required: the data model has no accuracy for yaw');
        });

        it('noise: finite standard deviations above 0; rejectionThreshold above 0', () => {
            refused(input({ noise: { x: 0 } }), 'inputs[0].noise.x must be a finite standard deviation > 0, got 0');
            refused(input({ noise: { y: Infinity } }), 'inputs[0].noise.y must be a finite standard deviation > 0, got Infinity');
            expect(() => make(input({ noise: { x: 1e-9 }, rejectionThreshold: 1e-9 }))).not.to.throw();
            refused(input({ rejectionThreshold: 0 }), 'inputs[0].rejectionThreshold must be > 0, got 0');
        });

        it('control: not differential, a time constant, an acceleration limit above 0, commanded velocities and angles', () => {
            const c = (control: object, measure: EstimatorInput['measure'] = ['vx'], extra: Partial<EstimatorInput> = {}) =>
                input({ measure, noise: {}, control: { timeConstant: 0.5, ...control }, ...extra } as Partial<EstimatorInput>);
            expect(() => make(c({}))).not.to.throw();
            refused(c({}, ['vx'], { differential: true }), 'inputs[0]: a control input cannot be differential');
            refused(c({ timeConstant: 0 }), 'inputs[0].control.timeConstant must be a finite number of seconds > 0, got 0');
            refused(c({ timeConstant: Infinity }), 'inputs[0].control.timeConstant must be a finite number of seconds > 0, got Infinity');
            expect(() => make(c({ accelerationLimit: 0.001 }))).not.to.throw();
            refused(c({ accelerationLimit: 0 }), 'inputs[0].control.accelerationLimit must be > 0, got 0');
            refused(c({}, ['x']), 'inputs[0].measure: "x" cannot be commanded (only velocities and angles)');
            refused(
                { model: new XYYaw(), ...c({}, ['yaw']) },
                'inputs[0].measure: a commanded "yaw" needs its rate vyaw in the motion model',
            );
            const noise = 'inputs[0].control.processNoise.vx must be a finite number >= 0 of a commanded variable';
            expect(() => make(c({ processNoise: { vx: 0 } }))).not.to.throw();
            refused(c({ processNoise: { vx: -1 } }), noise);
            refused(c({ processNoise: { vx: Infinity } }), noise);
            refused(c({ processNoise: { vx: 0 } }, ['vy']), noise);
        });

        it("differential positions: all of the model's position variables together", () => {
            expect(() => make(input({ differential: true }))).not.to.throw();
            // no position at all is fine
            expect(() => make(input({ measure: ['yaw'], noise: { yaw: 0.1 }, differential: true }))).not.to.throw();
            refused(input({ measure: ['x'], differential: true }), 'inputs[0]: a differential position input must measure x, y together');
            refused(
                { model: new MotionModel3D(), ...input({ differential: true }) },
                'inputs[0]: a differential position input must measure x, y, z together',
            );
        });
    });

    describe('in a model', () => {
        it('needs a NodeDataService when it is built', async () => {
            const node = make({});
            node.model = new Model(); // ModelBuilder always adds one
            const message = 'StateEstimationNode needs a NodeDataService';
            await expect(node.emitAsync('build')).to.be.rejectedWith(ServiceNotFoundError, message);
        });

        it('predicts at the rate in predictionUnit, and stops when the model is destroyed', async () => {
            const b = await build({
                predictionInterval: 1,
                predictionUnit: TimeUnit.SECOND,
                inputs: [{ source: 'a', measure: ['x', 'y'] }],
            });
            expect(b.time.pendingTimers).to.equal(1);
            await b.push('a', frame(0, 2, 3));
            expect(b.out.length).to.equal(1);
            await b.time.advance(999);
            expect(b.out.length).to.equal(1); // seconds, not milliseconds
            await b.time.advance(1);
            expect(b.out.length).to.equal(2);
            expect(b.out[1].source!.position!.timestamp).to.equal(1000);
            await b.time.advance(1);
            expect(b.out.length).to.equal(2); // the next one at 2 s
            await b.model.destroy();
            expect(b.time.pendingTimers).to.equal(0);
        });

        it('emits an error when a prediction fails', async () => {
            const b = await build({ predictionInterval: 100, inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            const errors: unknown[] = [];
            b.node.on('error', (e: unknown) => void errors.push(e));
            await b.push('a', frame(0, 2, 3));
            const down = new Error('the data service is down');
            b.model.findDataService<NodeDataService>(NodeData)!.findData = () => Promise.reject(down);
            await b.time.advance(100);
            await b.model.whenIdle();
            expect(errors).to.deep.equal([down]);
            await b.model.destroy();
        });

        it("takes a frame's creation time with time: frame", async () => {
            const b = await build({ inputs: [{ source: 'a', measure: ['x', 'y'], time: 'frame' }] });
            const f = frame(1000, 2, 3);
            f.createdTimestamp = 4000;
            await b.push('a', f);
            expect((await b.node.getState('obj'))!.t).to.equal(4000);
            await b.model.destroy();
        });
    });

    describe('matches a frame to inputs', () => {
        it("by the source node's name or uid; a predicate gets the frame, the object and the push options", async () => {
            const seen: [DataFrame, DataObject, object][] = [];
            const b = await build({
                unknownSource: 'drop',
                inputs: [
                    { source: 'a', measure: ['x'] },
                    { source: 'uid-of-b', measure: ['y'] },
                    {
                        source: (f, o, opts) => {
                            seen.push([f, o, opts]);
                            return false;
                        },
                        measure: ['x'],
                    },
                ],
            });
            const bNode = b.model.findNodeByName('b')!;
            // by uid: b's uid
            (b.node.options.inputs[1] as { source: string }).source = bNode.uid;
            const fa = frame(1000, 2, 3);
            await b.push('a', fa);
            let s = await b.node.getState('obj');
            expect(s!.state.x).to.equal(2); // input 0 only: x measured, y at its initial 0
            expect(s!.state.y).to.equal(0);
            expect(seen.length).to.equal(1);
            expect(seen[0][0]).to.equal(fa);
            expect(seen[0][1].uid).to.equal('obj');
            expect((seen[0][2] as { sourceNode?: string }).sourceNode).to.equal(b.model.findNodeByName('a')!.uid);
            await b.push('b', frame(2000, 5, 7, 'other'));
            s = await b.node.getState('other');
            expect(s!.state.x).to.equal(0);
            expect(s!.state.y).to.equal(7);
            await b.model.destroy();
        });

        it('a predicate gets {} without push options', async () => {
            const seen: object[] = [];
            const b = await build({
                inputs: [{ source: (_f, _o, opts) => (seen.push(opts), true), measure: ['x', 'y'] }],
            });
            const f = frame(1000, 2, 3);
            const out = await b.node.processObject(f.source!, f);
            expect(seen).to.deep.equal([{}]);
            expect(out.position!.toVector3().x).to.equal(2);
            await b.model.destroy();
        });

        it("by the push options' sourceNode, else their lastNode", async () => {
            const b = await build({ inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            const aUID = b.model.findNodeByName('a')!.uid;
            const f = frame(1000, 2, 3);
            await b.node.processObject(f.source!, f, { sourceNode: aUID, lastNode: 'elsewhere' });
            const g = frame(2000, 4, 5, 'other');
            await b.node.processObject(g.source!, g, { lastNode: aUID });
            expect((await b.node.getState('obj'))!.state.x).to.equal(2);
            expect((await b.node.getState('other'))!.state.x).to.equal(4);
            await expect(b.node.processObject(f.source!, f, { sourceNode: 'elsewhere', lastNode: aUID })).to.be.rejectedWith(
                UnknownSourceError,
                'a frame from source node elsewhere matches no input',
            );
            await b.model.destroy();
        });

        it('an unmatched frame: an UnknownSourceError naming the source, or a drop with a warning', async () => {
            const lone = make({});
            const f = frame(1000, 2, 3);
            // not in a model, no source
            await expect(lone.processObject(f.source!, f)).to.be.rejectedWith(
                UnknownSourceError,
                `StateEstimationNode ${lone.name}: a frame from source node (none) matches no input`,
            );
            await expect(lone.processObject(f.source!, f, { sourceNode: 'nowhere' })).to.be.rejectedWith(
                UnknownSourceError,
                'a frame from source node nowhere matches no input',
            );
            const dropping = make({ unknownSource: 'drop' });
            const drops: EstimatorDrop[] = [];
            dropping.on('drop', (_f: DataFrame, d: EstimatorDrop) => drops.push(d));
            expect(await dropping.processObject(f.source!, f)).to.equal(f.source);
            expect(drops).to.deep.equal([
                {
                    reason: 'unknown-source',
                    objectUID: 'obj',
                    timestamp: 1000,
                    message: 'a frame from source node (none) matches no input',
                },
            ]);

            const b = await build({ unknownSource: 'drop', inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            await expect(b.node.processObject(f.source!, f, { sourceNode: 'no-such-uid' })).to.eventually.equal(f.source);
            await b.push('b', frame(2000, 1, 1));
            expect(b.node.dropped).to.equal(2);
            expect(b.node.rejected).to.equal(0);
            const bUID = b.model.findNodeByName('b')!.uid;
            expect(b.warnings).to.deep.equal([
                `StateEstimationNode ${b.node.name}: a frame from source node no-such-uid matches no input`,
                `StateEstimationNode ${b.node.name}: a frame from source node ${bUID} matches no input`,
            ]);
            expect(b.warningData).to.deep.equal([
                { objectUID: 'obj', timestamp: 1000, reason: 'unknown-source' },
                { objectUID: 'obj', timestamp: 2000, reason: 'unknown-source' },
            ]);
            await b.model.destroy();
        });
    });

    describe('drops', () => {
        it('counts rejections apart from other drops', async () => {
            const b = await build({ historyLength: 0, inputs: [{ source: 'a', measure: ['x', 'y'], rejectionThreshold: 3 }] });
            await b.push('a', frame(1000, 0, 0));
            await b.push('a', frame(500, 0, 0)); // too old
            expect([b.node.dropped, b.node.rejected]).to.deep.equal([1, 0]);
            await b.push('a', frame(1000, 100, 0)); // far beyond 3 sigma
            expect([b.node.dropped, b.node.rejected]).to.deep.equal([2, 1]);
            expect(b.drops.map((d) => d.reason)).to.deep.equal(['too-old', 'rejected']);
            // a rejection is counted, not warned about
            expect(b.warningData.map((d) => (d as EstimatorDrop).reason)).to.deep.equal(['too-old']);
            await b.model.destroy();
        });

        it('an invalid value: a drop naming the input, with a warning', async () => {
            const b = await build({ inputs: [{ source: 'a', measure: ['x', 'y'] }] });
            const f = frame(1000, 0, 0);
            (f.source!.position as Absolute2DPosition).x = NaN;
            await b.push('a', f);
            const message = 'invalid-value in a measurement of obj from inputs[0]';
            expect(b.drops).to.deep.equal([{ reason: 'invalid-value', objectUID: 'obj', timestamp: 1000, message }]);
            expect(b.warnings).to.deep.equal([`StateEstimationNode ${b.node.name}: ${message}`]);
            expect(await b.node.getState('obj')).to.equal(undefined);
            // nothing stored either
            const service = b.model.findDataService<NodeDataService>(NodeData)!;
            expect(await service.findByUID(`${b.node.uid}:obj`)).to.equal(undefined);
            await b.model.destroy();
        });

        it('a differential measurement not newer than the previous one: out-of-order, with a warning', async () => {
            const b = await build({ inputs: [{ source: 'a', measure: ['x', 'y'], differential: true }] });
            await b.push('a', frame(1000, 0, 0));
            await b.push('a', frame(1000, 1, 0));
            const message = 'differential inputs[0] measurement at 1000 is not newer than 1000';
            expect(b.drops).to.deep.equal([{ reason: 'out-of-order', objectUID: 'obj', timestamp: 1000, message }]);
            expect(b.warnings).to.deep.equal([`StateEstimationNode ${b.node.name}: ${message}`]);
            // the reference is kept per input
            const stored = (await b.model.findDataService<NodeDataService>(NodeData)!.findData(b.node.uid, 'obj')) as {
                references: Record<string, { t: number }>;
            };
            expect(Object.keys(stored.references)).to.deep.equal(['input:0']);
            expect(stored.references['input:0'].t).to.equal(1000);
            await b.model.destroy();
        });
    });

    it('an absolute first measurement starts from itself, whatever a differential input of another object did before', async () => {
        const b = await build({
            inputs: [
                { source: 'a', measure: ['x', 'y'] },
                { source: 'b', measure: ['x', 'y'], differential: true },
            ],
        });
        await b.push('b', frame(1000, 0, 0, 'other'));
        await b.push('b', frame(2000, 1, 0, 'other'));
        await b.push('a', frame(3000, 2, 3));
        const s = (await b.node.getState('obj'))!;
        expect(s.t).to.equal(3000);
        expect([s.state.x, s.state.y]).to.deep.equal([2, 3]);
        // the measurement's variance (0.1 m)^2, not a prediction from an older time
        expect(s.covariance[0][0]).to.be.closeTo(0.01, 1e-15);
        expect(s.covariance[1][1]).to.be.closeTo(0.01, 1e-15);
        await b.model.destroy();
    });

    describe('a differential input in a running state', () => {
        it('is fused at the start of its interval: over it the state moves at the fused velocity', async () => {
            const b = await build({
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['x', 'y'], differential: true },
                ],
            });
            await b.push('a', frame(1000, 0, 0));
            await b.push('b', frame(1000, 5, 5)); // the reference
            await b.push('b', frame(2000, 6, 5)); // 1 m in x over 1 s
            const s = (await b.node.getState('obj'))!;
            expect(s.t).to.equal(2000);
            // the velocity holds from 1 s (where x = 0 and x, vx are uncorrelated): x(2 s) = vx * 1 s
            // exactly; fused at 2 s instead, x and vx would differ by the process noise over the interval
            expect(s.state.vx).to.be.within(0.9, 1);
            expect(s.state.x).to.be.closeTo(s.state.vx, 1e-12);
            expect(s.state.y).to.equal(0);
            // fusing at the interval's start is not a late measurement
            expect(b.node.reordered).to.equal(0);
            expect(b.node.dropped).to.equal(0);
            await b.model.destroy();
        });

        it('fused before the newest update, it re-applies that one without counting itself as late', async () => {
            const b = await build({
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['x', 'y'], differential: true },
                ],
            });
            await b.push('a', frame(1000, 0, 0));
            await b.push('b', frame(1000, 5, 5));
            await b.push('a', frame(1500, 0.5, 0));
            await b.push('b', frame(2000, 6, 5)); // fused at 1 s, before the update at 1.5 s
            expect((await b.node.getState('obj'))!.t).to.equal(2000);
            expect(b.node.reordered).to.equal(0);
            await b.push('a', frame(1800, 0.8, 0)); // a late measurement is counted
            expect(b.node.reordered).to.equal(1);
            expect(b.node.dropped).to.equal(0);
            await b.model.destroy();
        });

        it('is fused at now when its interval starts before the history', async () => {
            const b = await build({
                historyLength: 0.5,
                inputs: [
                    { source: 'a', measure: ['x', 'y'] },
                    { source: 'b', measure: ['x', 'y'], differential: true },
                ],
            });
            await b.push('a', frame(0, 0, 0));
            await b.push('b', frame(0, 5, 5));
            await b.push('a', frame(900, 0, 0));
            await b.push('b', frame(1000, 6, 5));
            const s = (await b.node.getState('obj'))!;
            expect(s.t).to.equal(1000);
            expect(b.node.dropped).to.equal(0);
            expect(b.node.reordered).to.equal(0);
            expect(s.state.vx).to.be.greaterThan(0.5);
            await b.model.destroy();
        });
    });

    it('keeps no frames for predictions when it makes none', async () => {
        class Exposed extends StateEstimationNode {
            public predictNow(): Promise<void> {
                return this.predictAll();
            }
        }
        const node = new Exposed({ inputs: [{ source: 'a', measure: ['x', 'y'] }] });
        const { model, time, out, push } = await estimator(node);
        await push('a', frame(0, 1, 1));
        await time.setTime(5000);
        await node.predictNow();
        await model.whenIdle();
        expect(out.length).to.equal(1);
        await model.destroy();
    });

    describe('a control input', () => {
        function frame3(t: number, linear: number[], angular: number[]): DataFrame {
            const o = new DataObject('obj');
            const p = new Absolute3DPosition(0, 0, 0);
            p.timestamp = t;
            p.accuracy = 0.1;
            o.setPosition(p);
            o.position!.velocity.linear = new LinearVelocity(linear[0], linear[1], linear[2]);
            o.position!.velocity.angular = new AngularVelocity(angular[0], angular[1], angular[2]);
            const f = new DataFrame(o);
            f.createdTimestamp = t;
            return f;
        }

        it('commands each velocity from its own component', async () => {
            const b = await build({
                model: new MotionModel3D(),
                inputs: [
                    { source: 'a', measure: ['x', 'y', 'z'] },
                    { source: 'b', measure: ['vx', 'vy', 'vz', 'vroll', 'vpitch', 'vyaw'], control: { timeConstant: 0.001 } },
                ],
            });
            await b.push('a', frame3(0, [0, 0, 0], [0, 0, 0]));
            await b.push('b', frame3(0, [1, 2, 3], [0.1, 0.2, 0.3]));
            await b.push('b', frame3(1000, [1, 2, 3], [0.1, 0.2, 0.3]));
            const s = (await b.node.getState('obj'))!;
            expect(s.t).to.equal(1000);
            // over 1 s = 1000 time constants each velocity reaches its command: (u - v) (1 - e^-1000) = u - v
            const v = ['vx', 'vy', 'vz', 'vroll', 'vpitch', 'vyaw'].map((k) => s.state[k]);
            [1, 2, 3, 0.1, 0.2, 0.3].forEach((u, i) => expect(v[i]).to.be.closeTo(u, 1e-12));
            expect(b.drops).to.deep.equal([]);
            await b.model.destroy();
        });

        it('drops a command without a value or a time: invalid-value, with a warning', async () => {
            const b = await build({
                inputs: [
                    { source: 'a', measure: ['yaw'], control: { timeConstant: 0.5 } },
                    { source: 'b', measure: ['vx'], control: { timeConstant: 0.5 }, time: 'frame' },
                ],
            });
            // a commanded heading without an orientation
            await b.push('a', frame(1000, 0, 0));
            const nan = frame(2000, 0, 0);
            nan.source!.position!.velocity.linear.x = NaN;
            await b.push('b', nan);
            const late = frame(3000, 0, 0);
            late.createdTimestamp = NaN;
            await b.node.processObject(late.source!, late, { sourceNode: b.model.findNodeByName('b')!.uid });
            const message = (i: number) => `invalid-value in a command for obj from inputs[${i}]`;
            expect(b.drops).to.deep.equal([
                { reason: 'invalid-value', objectUID: 'obj', timestamp: 1000, message: message(0) },
                { reason: 'invalid-value', objectUID: 'obj', timestamp: 2000, message: message(1) },
                { reason: 'invalid-value', objectUID: 'obj', timestamp: NaN, message: message(1) },
            ]);
            expect(b.warnings).to.deep.equal([0, 1, 1].map((i) => `StateEstimationNode ${b.node.name}: ${message(i)}`));
            expect(await b.node.getState('obj')).to.equal(undefined);
            await b.model.destroy();
        });
    });
});

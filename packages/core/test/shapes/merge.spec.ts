import { expect } from 'chai';
import {
    DataFrame,
    DataObject,
    ModelBuilder,
    GraphBuilder,
    CallbackSinkNode,
    VirtualTimeService,
    Absolute2DPosition,
    LengthUnit,
    Orientation,
    AngleUnit,
    NodeError,
    Model,
    LinearVelocity,
    averageQuaternions,
    Quaternion,
    TimeUnit,
    VelocityProcessingNode,
    weightedAverage,
    MergeNode,
    InvalidValueError,
    RelativeDistance,
} from '../../src';
import { positioned } from './helpers';

async function mergeModel(options: any = {}, key?: any): Promise<{ model: Model; time: VirtualTimeService; out: DataFrame[] }> {
    const time = new VirtualTimeService();
    const out: DataFrame[] = [];
    const model = await ModelBuilder.create()
        .addService(time)
        .addShape(
            GraphBuilder.create()
                .from('a', 'b', 'c')
                .merge(key ?? ((_f: DataFrame, o: any) => o.sourceNode), {
                    objectFilter: (o: DataObject) => o.uid === 'obj',
                    timeout: 20,
                    ...options,
                })
                .to(
                    new CallbackSinkNode((f) => {
                        out.push(f as DataFrame);
                    }),
                ),
        )
        .build();
    return { model, time, out };
}

const push = (model: Model, name: string, frame: DataFrame) => model.findNodeByName(name)!.push(frame);

describe('merge', () => {
    it("the merged object keeps every contributor's relative positions, in slot order; its own wins for one reference", async () => {
        const { model, out } = await mergeModel({ expected: 3 });
        const ranged = (time: number, ...ranges: [string, number][]) => {
            const frame = positioned('obj', 1, 1, 1, time);
            for (const [beacon, d] of ranges) frame.source!.addRelativePosition(new RelativeDistance(beacon, d));
            return frame;
        };
        await push(model, 'a', ranged(0, ['a', 1], ['c', 9]));
        await push(model, 'b', ranged(1, ['b', 2]));
        await push(model, 'c', ranged(2, ['c', 3])); // the newest contributor: the merged object is its copy
        await model.whenIdle();
        expect(out).to.have.length(1);
        const rel = out[0].source!.getRelativePositions() as RelativeDistance[];
        expect(rel.map((r) => [r.referenceObjectUID, r.referenceValue])).to.deep.equal([
            ['a', 1],
            ['c', 3],
            ['b', 2],
        ]);
        await model.destroy();
    });

    it('weighted average: (0,0) accuracy 1 and (4,0) accuracy 3 gives x = 1', async () => {
        const { model, time, out } = await mergeModel({ expected: 2 });
        await push(model, 'a', positioned('obj', 0, 0, 1, 0));
        await push(model, 'b', positioned('obj', 4, 0, 3, 0));
        await model.whenIdle();
        expect(out).to.have.length(1);
        const p = out[0].source!.position as Absolute2DPosition;
        expect(p.x).to.be.closeTo(1, 1e-12);
        expect(p.y).to.equal(0);
        // the merged accuracy is the weighted mean of the accuracies: (1*1 + 3/3) / (1 + 1/3) = 1.5
        expect(p.accuracy.valueOf()).to.be.closeTo(1.5, 1e-12);
        await time.advance(100);
        expect(out).to.have.length(1);
        await model.destroy();
    });

    it('waits for every inlet; at the timeout pushes with at least minCount, else drops', async () => {
        const { model, time, out } = await mergeModel({ minCount: 2 });
        await push(model, 'a', positioned('obj', 1, 0, 1, 0));
        await push(model, 'b', positioned('obj', 3, 0, 1, 5));
        await time.advance(19);
        expect(out).to.have.length(0);
        await time.advance(1);
        expect(out).to.have.length(1);
        expect((out[0].source!.position as Absolute2DPosition).x).to.be.closeTo(2, 1e-12);
        expect(out[0].createdTimestamp).to.equal(5); // the newest contributor's timestamp
        // a lone contributor is dropped at the timeout
        const dropped: unknown[] = [];
        model.findAllNodes(require('../../src').MergeNode)[0].on('drop', (f: unknown) => dropped.push(f));
        await push(model, 'c', positioned('obj', 9, 9, 1, 30));
        await time.advance(50);
        expect(out).to.have.length(1);
        expect(dropped).to.have.length(1);
        // all three inlets: pushed at once
        await push(model, 'a', positioned('obj', 0, 0, 1, 100));
        await push(model, 'b', positioned('obj', 3, 0, 1, 100));
        await push(model, 'c', positioned('obj', 6, 0, 1, 100));
        await model.whenIdle();
        expect(out).to.have.length(2);
        expect((out[1].source!.position as Absolute2DPosition).x).to.be.closeTo(3, 1e-12);
        await model.destroy();
    });

    it('with sameSlot: replace, a second frame from the same slot replaces the first; units are converted first', async () => {
        const { model, out } = await mergeModel({ expected: 2, sameSlot: 'replace' });
        await push(model, 'a', positioned('obj', 100, 0, 1, 0));
        const cm = positioned('obj', 0, 0, 1, 1);
        const p = cm.source!.position as Absolute2DPosition;
        p.unit = LengthUnit.CENTIMETER;
        p.x = 200; // 2 m
        p.accuracy = 100; // 1 m
        await push(model, 'a', positioned('obj', 0, 0, 1, 1)); // replaces (100, 0)
        await push(model, 'b', cm);
        await model.whenIdle();
        expect(out).to.have.length(1);
        const merged = out[0].source!.position!;
        expect(merged.unit).to.equal(LengthUnit.METER);
        expect(merged.toVector3().x).to.be.closeTo(1, 1e-12);
        await model.destroy();
    });

    it('a second frame from a slot flushes an open group that has minCount contributors, else replaces', async () => {
        const { model, time, out } = await mergeModel({ minCount: 2 });
        await push(model, 'a', positioned('obj', 0, 0, 1, 0));
        await push(model, 'a', positioned('obj', 2, 0, 1, 1)); // one contributor: replaces (0, 0)
        await push(model, 'b', positioned('obj', 4, 0, 1, 2));
        expect(out).to.have.length(0);
        await push(model, 'a', positioned('obj', 10, 0, 1, 3)); // {a, b} is complete enough: pushed first
        await model.whenIdle();
        expect(out).to.have.length(1);
        expect((out[0].source!.position as Absolute2DPosition).x).to.be.closeTo(3, 1e-12);
        await push(model, 'b', positioned('obj', 20, 0, 1, 4));
        await time.advance(20);
        expect(out).to.have.length(2);
        expect((out[1].source!.position as Absolute2DPosition).x).to.be.closeTo(15, 1e-12);
        await model.destroy();
        expect(() => new MergeNode(undefined, { sameSlot: 'keep' as any })).to.throw(
            InvalidValueError,
            /sameSlot must be 'flush' or 'replace', not "keep"/,
        );
    });

    for (const stagger of [0, 5]) {
        it(`the demonstrator's shape (pairs every 15 ms, ${stagger} ms apart, timeout 20 ms, minCount 2, a feedback loop): 20 pairs in, 20 fused out`, async () => {
            const time = new VirtualTimeService();
            const out: DataFrame[] = [];
            const merges: string[][] = [];
            const model = await ModelBuilder.create()
                .addService(time)
                .addShape(
                    GraphBuilder.create()
                        .from('merged')
                        .debounce(10)
                        .clone({ repack: true })
                        .via(new VelocityProcessingNode())
                        .to('feedback'),
                )
                .addShape(
                    GraphBuilder.create()
                        .from('video', 'input', 'feedback')
                        .merge((_f: DataFrame, o: any) => o.sourceNode, {
                            timeout: 20,
                            timeoutUnit: TimeUnit.MILLISECOND,
                            minCount: 2,
                            objectFilter: (o: DataObject) => o.uid === 'sphero',
                            strategy: (objects, context) => {
                                merges.push(context.frames.map((f) => f.uid));
                                return weightedAverage(objects, context);
                            },
                        })
                        .via('merged')
                        .to(
                            new CallbackSinkNode((f) => {
                                out.push(f as DataFrame);
                            }),
                        ),
                )
                .build();
            const pairs: [string, string][] = [];
            for (let k = 0; k < 20; k++) {
                if (k > 0) await time.advance(15 - stagger);
                const v = positioned('sphero', k, 0, 1, time.now());
                await push(model, 'video', v);
                if (stagger > 0) await time.advance(stagger);
                const i = positioned('sphero', k, 1, 1, time.now());
                await push(model, 'input', i);
                pairs.push([v.uid, i.uid]);
            }
            await time.advance(100);
            await model.whenIdle();
            // every pair was fused, each exactly once, each in a frame of its own (the old
            // replacement fused 19 of 20 pairs at 0 ms apart and none at 5 ms apart)
            for (const [v, i] of pairs)
                expect(
                    merges.filter((m) => m.includes(v) && m.includes(i)),
                    `pair ${v}`,
                ).to.have.length(1);
            expect(out).to.have.length(20);
            await model.destroy();
        });
    }

    it('averages orientations as quaternions and velocities with the same weights', async () => {
        const { model, out } = await mergeModel({ expected: 2 });
        const f1 = positioned('obj', 0, 0, 1);
        f1.source!.position!.orientation = Orientation.fromEuler({ yaw: 0, unit: AngleUnit.DEGREE });
        f1.source!.position!.velocity.linear = new LinearVelocity(1, 0, 0);
        const f2 = positioned('obj', 0, 0, 1);
        f2.source!.position!.orientation = Orientation.fromEuler({ yaw: 90, unit: AngleUnit.DEGREE });
        f2.source!.position!.velocity.linear = new LinearVelocity(0, 1, 0);
        await push(model, 'a', f1);
        await push(model, 'b', f2);
        await model.whenIdle();
        const p = out[0].source!.position!;
        expect(p.orientation!.toYawPitchRoll(AngleUnit.DEGREE).yaw).to.be.closeTo(45, 1e-9);
        expect(p.velocity.linear.x).to.be.closeTo(0.5, 1e-12);
        expect(p.velocity.linear.y).to.be.closeTo(0.5, 1e-12);
        await model.destroy();
        // q and -q are the same rotation
        const q = Orientation.fromEuler({ yaw: 30, unit: AngleUnit.DEGREE });
        const neg = new Quaternion(-q.x, -q.y, -q.z, -q.w);
        const avg = averageQuaternions([q, neg, q], [1, 1, 1]);
        expect(Math.abs(avg.dot(q))).to.be.closeTo(1, 1e-12);
    });

    it('most-accurate strategy picks the most accurate contributor', async () => {
        const { model, out } = await mergeModel({ expected: 2, strategy: 'most-accurate' });
        await push(model, 'a', positioned('obj', 5, 5, 0.1));
        await push(model, 'b', positioned('obj', 0, 0, 2));
        await model.whenIdle();
        expect((out[0].source!.position as Absolute2DPosition).x).to.equal(5);
        await model.destroy();
    });

    it('frames without a matching object pass unchanged; a throwing key function rejects with a NodeError', async () => {
        const { model, out } = await mergeModel({}, () => {
            throw new Error('no key');
        });
        // the inlet placeholder is transparent: the push into it rejects with the merge's error
        await expect(push(model, 'a', new DataFrame(new DataObject('other')))).to.be.rejectedWith(
            NodeError,
            /merge key function threw: no key/,
        );
        await model.whenIdle();
        expect(out).to.have.length(0);
        await model.destroy();
        const m2 = await mergeModel();
        await push(m2.model, 'a', new DataFrame(new DataObject('other')));
        await m2.model.whenIdle();
        expect(m2.out.map((f) => f.source!.uid)).to.deep.equal(['other']);
        await m2.model.destroy();
    });
});

import { expect } from 'chai';
import {
    Absolute2DPosition,
    Absolute3DPosition,
    AbsolutePosition,
    DataFrame,
    DataObject,
    GeographicalPosition,
    LengthUnit,
    MultilaterationNode,
    MultilaterationOptions,
    Multilateration,
    RelativeDistance,
    ModelBuilder,
    CallbackSinkNode,
} from '../../src';

function beacon(uid: string, position: AbsolutePosition): DataObject {
    return new DataObject(uid).setPosition(position);
}

/** A frame with the phone as source and the given ranges (metres) and range accuracies (metres) to beacons in the frame. */
function frameOf(beacons: DataObject[], ranges: number[], accuracies?: number[]): DataFrame {
    const phone = new DataObject('phone');
    beacons.forEach((b, i) => {
        const rel = new RelativeDistance(b.uid, ranges[i], LengthUnit.METER);
        if (accuracies) rel.accuracy = accuracies[i];
        phone.addRelativePosition(rel);
    });
    const frame = new DataFrame(phone);
    beacons.forEach((b) => frame.addObject(b));
    return frame;
}

/** Exact ranges from a point to the beacons. */
function rangesFrom(truth: AbsolutePosition, beacons: DataObject[]): number[] {
    return beacons.map((b) => truth.toVector3(LengthUnit.METER).distanceTo(b.getPosition()!.toVector3(LengthUnit.METER)));
}

/** A node that lists the causes it warned about. */
class ProbeNode extends MultilaterationNode {
    public causes(): string[] {
        return Array.from(this.warned).sort();
    }
}

/** Model inlet -> node -> sink, recording every log line (warn and debug) with its level. */
async function run(node: MultilaterationNode) {
    const logged: { level: string; message: string }[] = [];
    const frames: DataFrame[] = [];
    const model = await ModelBuilder.create()
        .withLogger((level, message) => void logged.push({ level, message }))
        .from()
        .via(node)
        .to(new CallbackSinkNode((f) => void frames.push(f as DataFrame)))
        .build();
    logged.length = 0;
    const push = async (frame: DataFrame) => {
        await model.push(frame);
        await model.whenIdle();
        return frames[frames.length - 1].source!.getPosition();
    };
    const warnings = () => logged.filter((l) => l.level === 'warn').map((l) => l.message);
    return { push, warnings, logged };
}

const square = () => [
    beacon('a', new Absolute2DPosition(0, 0)),
    beacon('b', new Absolute2DPosition(10, 0)),
    beacon('c', new Absolute2DPosition(0, 10)),
];

describe('MultilaterationNode options and edge cases, exactly', () => {
    it('a range of 0 is valid: the object is at that reference', async () => {
        // (0, 0) is 0 from a and 10 from b and c; without the 0 the two circles would leave (0, 0) and (10, 10)
        const { push, warnings } = await run(new MultilaterationNode({ method: 'linear' }));
        const p = (await push(frameOf(square(), [0, 10, 10]))) as Absolute2DPosition;
        expect(p.x).to.be.closeTo(0, 1e-9);
        expect(p.y).to.be.closeTo(0, 1e-9);
        expect(warnings()).to.deep.equal([]);
    });

    it('maxRange keeps a range of exactly maxRange', async () => {
        // the largest range, to c (0, 10), is sqrt(16 + 49): without it two circles would leave two crossings
        const truth = new Absolute2DPosition(4, 3);
        const ranges = rangesFrom(truth, square());
        expect(Math.max(...ranges)).to.equal(ranges[2]);
        const { push, warnings } = await run(new MultilaterationNode({ maxRange: ranges[2], method: 'linear' }));
        const p = (await push(frameOf(square(), ranges)))!;
        expect(p.distanceTo(truth)).to.be.below(1e-9);
        expect(warnings()).to.deep.equal([]);
    });

    it('maxReferences keeps the nearest ranges, wherever they are in the frame; a maximum above the count keeps all', async () => {
        const beacons = [beacon('far', new Absolute2DPosition(100, 100)), ...square()];
        const truth = new Absolute2DPosition(4, 3);
        const ranges = rangesFrom(truth, beacons);
        ranges[0] += 40; // far and wrong: the farthest range
        const three = await run(new MultilaterationNode({ maxReferences: 3 }));
        const p = (await three.push(frameOf(beacons, ranges)))!;
        expect(p.distanceTo(truth)).to.be.below(1e-6);
        // exact ranges, a maximum of 10 with four references: all four are used (exact solution)
        const ten = await run(new MultilaterationNode({ maxReferences: 10 }));
        const q = (await ten.push(frameOf(beacons, rangesFrom(truth, beacons))))!;
        expect(q.distanceTo(truth)).to.be.below(1e-6);
    });

    it('range accuracies of 0 are taken as 1e-9 m: the exact solution with that accuracy floor', async () => {
        const truth = new Absolute2DPosition(4, 3);
        const { push } = await run(new MultilaterationNode());
        const p = (await push(frameOf(square(), rangesFrom(truth, square()), [0, 0, 0])))!;
        expect(p.distanceTo(truth)).to.be.below(1e-6);
        // sqrt(n / sum(1 / sigma^2)) with sigma = 1e-9
        expect(p.accuracy.valueOf()).to.be.closeTo(1e-9, 1e-15);
    });

    describe('outlier rejection', () => {
        // a (0, 0), b (10, 0), c (3, 8), d (8, 9), e (-3, 4); the phone at (4, 3)
        const five = () => [
            ...[
                [0, 0],
                [10, 0],
                [3, 8],
                [8, 9],
                [-3, 4],
            ].map(([x, y], i) => beacon('abcde'[i], new Absolute2DPosition(x, y))),
        ];
        const truth = new Absolute2DPosition(4, 3);
        const sigmas = [0.1, 0.2, 0.1, 0.1, 0.2];

        it('drops the worst range (here the shortest, d 3 m short) and stops when the rest fit', async () => {
            const ranges = rangesFrom(truth, five());
            ranges[3] -= 3; // d: 7.21 m measured as 4.21 m, the shortest
            const { push } = await run(new MultilaterationNode({ outlierThreshold: 3 }));
            const p = (await push(frameOf(five(), ranges, sigmas)))!;
            expect(p.distanceTo(truth)).to.be.below(1e-6);
            // the four kept: the accuracy floor sqrt(4 / (1/0.1² + 1/0.2² + 1/0.1² + 1/0.2²)) = sqrt(4 / 250)
            expect(p.accuracy.valueOf()).to.be.closeTo(Math.sqrt(4 / 250), 1e-9);
        });

        it('never drops below dimensions + 1 references (nor below minReferences)', async () => {
            const beacons = five().slice(0, 4); // a, b, c, d
            const ranges = rangesFrom(truth, beacons);
            ranges[1] += 2; // b and d both 2 m too long
            ranges[3] += 2;
            const { push, warnings } = await run(new ProbeNode({ outlierThreshold: 0.5 }));
            const p = (await push(frameOf(beacons, ranges, [0.1, 0.1, 0.1, 0.1])))!;
            // three references remain (two would be colinear and give the centroid with a warning)
            expect(warnings()).to.deep.equal([]);
            const local = beacons.map((b, i) => ({ ...b.getPosition()!.toVector3(), range: ranges[i], sigma: 0.1 }));
            // the accuracy is the RMS residual over exactly three of them (least squares spreads the two
            // errors, so the reference it drops need not be b or d)
            const rmsWithout = [0, 1, 2, 3].map((drop) =>
                Multilateration.rms(
                    local.filter((_, i) => i !== drop),
                    p.toVector3(),
                ),
            );
            expect(rmsWithout.filter((r) => Math.abs(r - p.accuracy.valueOf()) < 1e-9)).to.have.length(1);
            expect(p.accuracy.valueOf()).to.be.above(0.1);
            // with minReferences 4, nothing is dropped: the RMS over all four
            const strict = await run(new MultilaterationNode({ outlierThreshold: 0.5, minReferences: 4 }));
            const q = (await strict.push(frameOf(beacons, ranges, [0.1, 0.1, 0.1, 0.1])))!;
            expect(q.accuracy.valueOf()).to.be.closeTo(Multilateration.rms(local, q.toVector3()), 1e-9);
        });
    });

    describe('the weighted centroid of references that do not fix a position', () => {
        // ranges 1, 1, 2 m: weights 1/d² = 1, 1, 1/4 (sum 9/4); the references at 0, 2 and 6 along a
        // line give the centroid at (0 + 2 + 6/4) / (9/4) = 14/9 along it
        it('2D, references on the diagonal: the centroid (14/9, 14/9), spread² Σw(2(t - 14/9)² + d²)/Σw = 652/81', async () => {
            const line = [0, 2, 6].map((t, i) => beacon(`l${i}`, new Absolute2DPosition(t, t)));
            const { push, warnings } = await run(new MultilaterationNode());
            const p = (await push(frameOf(line, [1, 1, 2], [0.5, 0.5, 0.5]))) as Absolute2DPosition;
            expect(p.x).to.be.closeTo(14 / 9, 1e-12);
            expect(p.y).to.be.closeTo(14 / 9, 1e-12);
            // combined with the weighted mean range accuracy 0.5
            expect(p.accuracy.valueOf()).to.be.closeTo(Math.sqrt(652 / 81 + 0.25), 1e-12);
            expect(warnings()[0]).to.contain('the references are colinear');
            expect(warnings()[0]).to.match(/the references are colinear \(conditioning [^)]*\): their weighted centroid$/);
        });

        it('3D, four references on a vertical line: the centroid at z = 13/5, spread² 361/25 from the heights', async () => {
            // heights 0, 2, 6, 12 with ranges 1, 1, 2, 2: weights 1, 1, 1/4, 1/4 (sum 5/2), z = (2 + 6/4 + 12/4) / (5/2) = 13/5
            const line = [0, 2, 6, 12].map((z, i) => beacon(`l${i}`, new Absolute3DPosition(1, 2, z)));
            const { push, warnings } = await run(new MultilaterationNode());
            const p = (await push(frameOf(line, [1, 1, 2, 2], [0.5, 0.5, 0.5, 0.5]))) as Absolute3DPosition;
            expect(p.x).to.be.closeTo(1, 1e-12);
            expect(p.y).to.be.closeTo(2, 1e-12);
            expect(p.z).to.be.closeTo(13 / 5, 1e-12);
            // Σw((z - 13/5)² + d²)/Σw = 361/25
            expect(p.accuracy.valueOf()).to.be.closeTo(Math.sqrt(361 / 25 + 0.25), 1e-12);
            expect(warnings()[0]).to.contain('coplanar');
            expect(warnings()[0]).to.contain('(references at one height need dimensions: 2)');
        });

        it('solved in 2D, the same references: the centroid on the plane at their mean height 8/3, spread² Σw d²/Σw = 4/3', async () => {
            const line = [0, 2, 6].map((z, i) => beacon(`l${i}`, new Absolute3DPosition(1, 2, z)));
            const { push } = await run(new MultilaterationNode({ dimensions: 2 }));
            const p = (await push(frameOf(line, [1, 1, 2], [0.5, 0.5, 0.5]))) as Absolute3DPosition;
            expect([p.x, p.y]).to.deep.equal([1, 2]);
            expect(p.z).to.be.closeTo(8 / 3, 1e-12);
            expect(p.accuracy.valueOf()).to.be.closeTo(Math.sqrt(4 / 3 + 0.25), 1e-12);
        });

        it('degeneracyThreshold: a conditioning equal to it is solved, one below it gives the centroid', async () => {
            // a flat triangle: conditioning well below the default 0.01
            const flat = [
                beacon('a', new Absolute2DPosition(0, 0)),
                beacon('b', new Absolute2DPosition(10, 0)),
                beacon('c', new Absolute2DPosition(5, 0.05)),
            ];
            // in the node's order of the references: nearest first (c, then a and b at equal ranges)
            const conditioning = Multilateration.geometryConditioning(
                [flat[2], flat[0], flat[1]].map((b) => b.getPosition()!.toVector3()),
                2,
            );
            expect(conditioning).to.be.within(1e-4, 0.01);
            const truth = new Absolute2DPosition(5, 3);
            const ranges = rangesFrom(truth, flat);
            const defaults = await run(new MultilaterationNode({ method: 'linear' }));
            const c = (await defaults.push(frameOf(flat, ranges)))!;
            expect(defaults.warnings()[0]).to.contain('colinear');
            expect(c.distanceTo(truth)).to.be.above(1);
            const at = await run(new MultilaterationNode({ method: 'linear', degeneracyThreshold: conditioning }));
            const p = (await at.push(frameOf(flat, ranges)))!;
            expect(p.distanceTo(truth)).to.be.below(1e-6);
            expect(at.warnings()).to.deep.equal([]);
        });

        it('absurd ranges (1e200 m) give no position: the frame passes on unchanged with one warning that says the solve is not finite', async () => {
            // the references are well spread (a 10 m right angle); it is r² = 1e400 that overflows the linear solve
            const node = new ProbeNode();
            const { push, warnings } = await run(node);
            expect(await push(frameOf(square(), [1e200, 1e200, 1e200]))).to.equal(undefined);
            expect(node.causes()).to.deep.equal(['non-finite-solve']);
            expect(warnings()).to.have.length(1);
            expect(warnings()[0]).to.match(
                /: the linear solve of the ranges is not finite \(largest range 1\.00e\+200 m\): frame passed on unchanged$/,
            );
        });

        it('colinear references with absurd ranges: the centroid would have no finite accuracy, so the frame passes on unchanged', async () => {
            // weights 1/d² = 1e-400 underflow to 0 (and d² overflows): no NaN or infinite accuracy is stated
            const line = [0, 2, 6].map((t, i) => beacon(`l${i}`, new Absolute2DPosition(t, t)));
            const node = new ProbeNode();
            const { push, warnings } = await run(node);
            expect(await push(frameOf(line, [1e200, 1e200, 1e200]))).to.equal(undefined);
            expect(node.causes()).to.deep.equal(['degenerate-geometry', 'non-finite-solve']);
            expect(warnings()[0]).to.match(/the references are colinear \(conditioning [^)]*\): their weighted centroid$/);
            expect(warnings()).to.have.length(2);
            expect(warnings()[1]).to.contain(
                ': object "phone": the weighted centroid of its references has no finite accuracy (largest range 1.00e+200 m): frame passed on unchanged',
            );
        });
    });

    describe('the search box', () => {
        it("method 'linear' clamps the closed form to the bounds, given in either corner order", async () => {
            const truth = new Absolute2DPosition(4, 3);
            for (const bounds of [
                [new Absolute2DPosition(0, 0), new Absolute2DPosition(3, 5)],
                [new Absolute2DPosition(3, 5), new Absolute2DPosition(0, 0)],
            ] as [AbsolutePosition, AbsolutePosition][]) {
                const { push } = await run(new MultilaterationNode({ method: 'linear', bounds }));
                const p = (await push(frameOf(square(), rangesFrom(truth, square())))) as Absolute2DPosition;
                expect(p.x).to.be.closeTo(3, 1e-12);
                expect(p.y).to.be.closeTo(3, 1e-9);
            }
        });

        it('3D bounds clamp z', async () => {
            const four = [
                beacon('a', new Absolute3DPosition(0, 0, 0)),
                beacon('b', new Absolute3DPosition(10, 0, 0)),
                beacon('c', new Absolute3DPosition(0, 10, 0)),
                beacon('d', new Absolute3DPosition(0, 0, 10)),
            ];
            const truth = new Absolute3DPosition(2, 3, 4);
            // x and y held at 1.5, z free within [1, 5]
            const bounds: [AbsolutePosition, AbsolutePosition] = [new Absolute3DPosition(1.5, 1.5, 5), new Absolute3DPosition(0, 0, 1)];
            const { push } = await run(new MultilaterationNode({ method: 'linear', bounds }));
            const p = (await push(frameOf(four, rangesFrom(truth, four)))) as Absolute3DPosition;
            expect(p.x).to.be.closeTo(1.5, 1e-12);
            expect(p.y).to.be.closeTo(1.5, 1e-12);
            expect(p.z).to.be.closeTo(4, 1e-9);
        });

        it('the default box: the references grown by the largest range on every side', async () => {
            // circles of radius 3, 0, 0 around (0, 0), (1, 0), (0, 1) meet in the radical centre (5, 5)
            // ((1 + 3² - 0²) / 2 on each axis), outside the box [-3, 4]²: clamped to (4, 4)
            const refs = [
                beacon('a', new Absolute2DPosition(0, 0)),
                beacon('b', new Absolute2DPosition(1, 0)),
                beacon('c', new Absolute2DPosition(0, 1)),
            ];
            const { push } = await run(new MultilaterationNode({ method: 'linear' }));
            const p = (await push(frameOf(refs, [3, 0, 0]))) as Absolute2DPosition;
            expect(p.x).to.be.closeTo(4, 1e-12);
            expect(p.y).to.be.closeTo(4, 1e-12);
        });

        it('the default box in 3D: spheres of radius 3, 0, 0, 0 meet in (5, 5, 5), clamped to the box [-3, 4]³', async () => {
            const refs = [
                beacon('a', new Absolute3DPosition(0, 0, 0)),
                beacon('b', new Absolute3DPosition(1, 0, 0)),
                beacon('c', new Absolute3DPosition(0, 1, 0)),
                beacon('d', new Absolute3DPosition(0, 0, 1)),
            ];
            const { push } = await run(new MultilaterationNode({ method: 'linear' }));
            const p = (await push(frameOf(refs, [3, 0, 0, 0]))) as Absolute3DPosition;
            expect([p.x, p.y, p.z].map((v) => +v.toFixed(12))).to.deep.equal([4, 4, 4]);
        });

        it('bounds of the other kind (geographical for cartesian references) are ignored with a warning', async () => {
            const truth = new Absolute2DPosition(4, 3);
            for (const bounds of [
                [new GeographicalPosition(50, 4), new GeographicalPosition(51, 5)],
                [new Absolute2DPosition(0, 0), new GeographicalPosition(51, 5)],
            ] as [AbsolutePosition, AbsolutePosition][]) {
                const node = new ProbeNode({ bounds });
                const { push, warnings } = await run(node);
                const p = (await push(frameOf(square(), rangesFrom(truth, square()))))!;
                expect(p.distanceTo(truth)).to.be.below(1e-6);
                expect(warnings()).to.have.length(1);
                expect(warnings()[0]).to.contain('the bounds are of another kind than the references (geographical vs cartesian)');
                expect(node.causes()).to.deep.equal(['bounds']);
            }
        });

        it('the fallback is clamped to the bounds as well', async () => {
            // two circles of radius 5 around (0, 0) and (8, 0) cross at (4, 3); the box ends at y = 2
            const pair = [beacon('a', new Absolute2DPosition(0, 0)), beacon('b', new Absolute2DPosition(8, 0))];
            const bounds: [AbsolutePosition, AbsolutePosition] = [new Absolute2DPosition(0, 0), new Absolute2DPosition(8, 2)];
            const { push } = await run(new MultilaterationNode({ bounds }));
            const frame = frameOf(pair, [5, 5]);
            frame.source!.setPosition(new Absolute2DPosition(4, 2.5));
            const p = (await push(frame)) as Absolute2DPosition;
            expect(p.x).to.be.closeTo(4, 1e-9);
            expect(p.y).to.be.closeTo(2, 1e-12);
        });
    });

    describe('solver options', () => {
        // inconsistent ranges: the linearised solution and the least-squares one differ
        const four = () => [...square(), beacon('d', new Absolute2DPosition(10, 10))];
        const ranges = [5.5, 6.5, 8.5, 7.5];

        it('maxIterations 0 and a huge tolerance stop Levenberg-Marquardt at its start, the linear solution', async () => {
            const linear = (await (await run(new MultilaterationNode({ method: 'linear' }))).push(frameOf(four(), ranges)))!;
            const full = (await (await run(new MultilaterationNode())).push(frameOf(four(), ranges)))!;
            expect(full.distanceTo(linear)).to.be.above(0.01);
            for (const options of [{ maxIterations: 0 }, { tolerance: 1e6 }] as MultilaterationOptions[]) {
                const p = (await (await run(new MultilaterationNode(options))).push(frameOf(four(), ranges)))!;
                expect(p.distanceTo(linear)).to.be.below(1e-12);
            }
            // one iteration moves off the linear solution but does not reach the optimum
            const one = (await (await run(new MultilaterationNode({ maxIterations: 1 }))).push(frameOf(four(), ranges)))!;
            expect(one.distanceTo(linear)).to.be.above(1e-6);
            expect(one.distanceTo(full)).to.be.above(1e-6);
        });

        it('incrementStep only applies to three references in 2D: four use the nonlinear solver, 3D too', async () => {
            const full = (await (await run(new MultilaterationNode())).push(frameOf(four(), ranges)))!;
            const stepped = (await (await run(new MultilaterationNode({ incrementStep: 0.1 }))).push(frameOf(four(), ranges)))!;
            expect(stepped.distanceTo(full)).to.be.below(1e-9);
            const tetra = [
                beacon('a', new Absolute3DPosition(0, 0, 0)),
                beacon('b', new Absolute3DPosition(10, 0, 0)),
                beacon('c', new Absolute3DPosition(0, 10, 0)),
                beacon('d', new Absolute3DPosition(0, 0, 10)),
            ];
            const truth = new Absolute3DPosition(2, 3, 4);
            const p = (await (
                await run(new MultilaterationNode({ incrementStep: 0.1 }))
            ).push(frameOf(tetra, rangesFrom(truth, tetra)))) as Absolute3DPosition;
            expect(p.distanceTo(truth)).to.be.below(1e-6);
        });
    });

    describe('geographical solutions lie on the ellipsoid', () => {
        // 1 km from the origin the ellipsoid is d² / 2R = 8 cm below the tangent plane
        const vub = new GeographicalPosition(50.82075, 4.39234);

        it("method 'linear': the closed form is put on the ellipsoid at the references' altitude", async () => {
            const refs = [
                beacon('a', vub.destination(0, 1000)),
                beacon('b', vub.destination(120, 1000)),
                beacon('c', vub.destination(240, 1000)),
            ];
            const truth = vub.destination(30, 900);
            const { push } = await run(new MultilaterationNode({ method: 'linear' }));
            const p = (await push(frameOf(refs, rangesFrom(truth, refs)))) as GeographicalPosition;
            expect(p.altitude).to.be.closeTo(0, 1e-3);
        });

        it('the fallback of two references as well', async () => {
            const refs = [beacon('a', vub.destination(0, 1000)), beacon('b', vub.destination(90, 1000))];
            const truth = vub.destination(45, 900);
            const frame = frameOf(refs, rangesFrom(truth, refs));
            frame.source!.setPosition(truth.destination(45, 50));
            const { push } = await run(new MultilaterationNode());
            const p = (await push(frame)) as GeographicalPosition;
            expect(p.distanceTo(truth)).to.be.below(1e-2);
            expect(p.altitude).to.be.closeTo(0, 1e-3);
        });
    });

    describe('warnings: each cause once, with its own text', () => {
        it('no ranges, invalid ranges, unknown references, no usable reference, mixed kinds', async () => {
            const node = new ProbeNode();
            const { push, warnings } = await run(node);
            await push(new DataFrame(new DataObject('lonely')));
            const invalid = frameOf(square(), [-1, 10, 10]);
            await push(invalid);
            const ghosts = new DataObject('phone');
            ghosts.addRelativePosition(new RelativeDistance('ghost', 3));
            expect(await push(new DataFrame(ghosts))).to.equal(undefined);
            await push(frameOf([...square(), beacon('g', new GeographicalPosition(50, 4))], [1, 2, 3, 4]));
            const w = warnings();
            expect(w[0]).to.contain('object "lonely" has no relative distances: frame passed on unchanged');
            expect(w[1]).to.contain('ignoring an invalid range -1 to "a"');
            expect(w.filter((m) => m.includes('ignoring a range to "ghost"'))).to.have.length(1);
            expect(w.filter((m) => m.includes('object "phone" has 0 usable references, 1 are needed'))).to.have.length(1);
            expect(w[w.length - 1]).to.contain('geographical and cartesian reference positions cannot be combined');
            expect(node.causes()).to.deep.equal([
                'few-references',
                'invalid-range',
                'mixed-references',
                'no-ranges',
                'too-few-references',
                'unknown-reference',
            ]);
        });

        it('the fallback says which case it took', async () => {
            const pair = () => [beacon('a', new Absolute2DPosition(0, 0)), beacon('b', new Absolute2DPosition(8, 0))];
            const texts: string[] = [];
            for (const [refs, ranges] of [
                [pair().slice(0, 1), [3]],
                [pair(), [5, 5]],
                [pair(), [3, 3]],
            ] as [DataObject[], number[]][]) {
                const node = new ProbeNode();
                const { push, warnings } = await run(node);
                await push(frameOf(refs, ranges));
                texts.push(warnings()[0]);
                expect(node.causes()).to.deep.equal(['few-references']);
            }
            expect(texts[0]).to.contain("1 usable references, fewer than the 3 that fix a 2D position: the reference's position");
            expect(texts[1]).to.contain('the midpoint of the crossings (no previous position to choose one)');
            expect(texts[2]).to.contain('the point between ranges that do not meet');
        });

        it('colinear references: the degenerate-geometry and centroid causes', async () => {
            const node = new ProbeNode();
            const { push } = await run(node);
            await push(
                frameOf(
                    [0, 2, 6].map((t, i) => beacon(`l${i}`, new Absolute2DPosition(t, t))),
                    [1, 1, 2],
                ),
            );
            expect(node.causes()).to.deep.equal(['centroid', 'degenerate-geometry']);
        });
    });
});

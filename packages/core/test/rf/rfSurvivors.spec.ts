import { expect } from 'chai';
import {
    Absolute2DPosition,
    AngleUnit,
    BearingMeasurement,
    DataFrame,
    DataObject,
    Fingerprint,
    FingerprintingNode,
    FingerprintService,
    LengthUnit,
    Multilateration,
    MultilaterationFallback,
    MultilaterationNode,
    Orientation,
    RelativeAngle,
    RelativeDistance,
    RelativeRSSI,
    Triangulation,
    TriangulationNode,
    TriangulationOptions,
} from '../../src';
import { harness } from './helpers';

// Exact cases for mutants of src/nodes/processing/rf that the other specs let survive
// (docs/mutation-testing.md, the rf section): Jacobians checked through one
// Levenberg-Marquardt step, tolerances at their thresholds, the choices between solutions.

/** A frame with the phone as source and ranges (metres, accuracy 1 m) to beacons in the frame. */
function rangeFrame(beacons: DataObject[], ranges: number[]): DataFrame {
    const phone = new DataObject('phone');
    beacons.forEach((b, i) => phone.addRelativePosition(new RelativeDistance(b.uid, ranges[i], LengthUnit.METER)));
    const frame = new DataFrame(phone);
    beacons.forEach((b) => frame.addObject(b));
    return frame;
}

/** The bearings an object at (x, y) with heading h sees from references at `points` (angle accuracies `sigmas`). */
function seen(x: number, y: number, h: number, points: number[][], sigmas: number[]): BearingMeasurement[] {
    return points.map(([px, py], i) => ({ x: px, y: py, angle: Triangulation.wrap(Math.atan2(py - y, px - x) - h), sigma: sigmas[i] }));
}

/**
 * A frame with the robot as source and its angles of arrival (radians, accuracies `sigmas`) to beacons at
 * `points`; with `known` the robot's previous position (0, 0) carries that yaw.
 */
function angleFrame(measurements: BearingMeasurement[], known?: number): DataFrame {
    const robot = new DataObject('robot');
    if (known !== undefined) {
        const p = new Absolute2DPosition(0, 0);
        p.orientation = Orientation.fromEuler({ yaw: known, pitch: 0, roll: 0, unit: AngleUnit.RADIAN });
        robot.setPosition(p);
    }
    const frame = new DataFrame(robot);
    measurements.forEach((m, i) => {
        const rel = new RelativeAngle(`b${i}`, m.angle, AngleUnit.RADIAN);
        rel.accuracy = m.sigma;
        robot.addRelativePosition(rel);
        frame.addObject(new DataObject(`b${i}`).setPosition(new Absolute2DPosition(m.x, m.y)));
    });
    return frame;
}

/** A node that lists the causes it warned about. */
class ProbeNode extends TriangulationNode {
    public causes(): string[] {
        return Array.from(this.warned).sort();
    }
}

async function triangulate(measurements: BearingMeasurement[], options: TriangulationOptions = {}, known?: number) {
    const node = new ProbeNode(options);
    const { push, warnings } = await harness(node);
    const out = (await push(angleFrame(measurements, known)))!;
    const p = out.source!.getPosition() as Absolute2DPosition | undefined;
    return { p, warnings, yaw: p?.orientation?.toYawPitchRoll(AngleUnit.RADIAN).yaw, causes: node.causes() };
}

describe('rf: exact cases for the surviving mutants', () => {
    describe('Multilateration.nonlinear on a surface: the Jacobian is the derivative along it', () => {
        // on the plane z = x (or z = y) the height moves with x (y): d|q - pᵢ|/dx = (dx + dz dz/dx) / d,
        // twice dx / d for a reference on the plane (dz = dx). One damped Gauss-Newton step from 1.4 mm
        // off lands within about 1e-3 of that error (the damping 1e-3) plus its square: within 10 µm.
        // A Jacobian without the surface term (dx / d) doubles the x step; one that subtracts it
        // (dx - dz) is 0 and leaves x where it was.
        const truth = { x: 1, y: 2 };
        const corners = [
            [0, 0],
            [6, 0],
            [0, 6],
            [5, 5],
        ];
        for (const axis of ['x', 'y'] as const) {
            it(`surface z = ${axis}: one step from (1.001, 2.001) lands within 1e-5 of (1, 2); converged in a few`, () => {
                const height = (x: number, y: number) => (axis === 'x' ? x : y);
                const surface = (x: number, y: number) => ({ z: height(x, y), dzdx: axis === 'x' ? 1 : 0, dzdy: axis === 'y' ? 1 : 0 });
                const refs = corners.map(([x, y]) => ({
                    x,
                    y,
                    z: height(x, y),
                    range: Math.hypot(truth.x - x, truth.y - y, height(truth.x, truth.y) - height(x, y)),
                    sigma: 1,
                }));
                const start = { x: 1.001, y: 2.001, z: height(1.001, 2.001) };
                const one = Multilateration.nonlinear(refs, 2, start, { surface, maxIterations: 1 });
                expect(one.iterations).to.equal(1);
                expect(Math.abs(one.point.x - 1)).to.be.below(1e-5);
                expect(Math.abs(one.point.y - 2)).to.be.below(1e-5);
                expect(one.point.z).to.equal(height(one.point.x, one.point.y));
                const all = Multilateration.nonlinear(refs, 2, start, { surface });
                expect(all.converged).to.equal(true);
                expect(all.iterations).to.be.at.most(6);
                expect(all.point.x).to.be.closeTo(1, 1e-9);
                expect(all.point.y).to.be.closeTo(2, 1e-9);
            });
        }

        it("in 2D the start's z is not a variable: a start at z = 1e6 takes the same steps as one at z = 0", () => {
            // ranges 0.1 m too long to four corners: no exact point. With tolerance 1e-3 the step test is
            // step <= 1e-3 (|x| + 1e-3) over (x, y) only; counting z = 1e6 in |x| would stop after one step
            const refs = [
                [0, 0],
                [6, 0],
                [0, 6],
                [5, 5],
            ].map(([x, y]) => ({ x, y, z: 0, range: Math.hypot(1 - x, 2 - y) + 0.1, sigma: 1 }));
            const low = Multilateration.nonlinear(refs, 2, { x: 1.3, y: 2.4, z: 0 }, { tolerance: 1e-3 });
            const high = Multilateration.nonlinear(refs, 2, { x: 1.3, y: 2.4, z: 1e6 }, { tolerance: 1e-3 });
            expect(low.iterations).to.be.above(1);
            expect(high.iterations).to.equal(low.iterations);
            expect(high.point).to.deep.equal(low.point);
            expect(high.point.z).to.equal(0);
        });
    });

    it('Multilateration.linear: a range of 1 m with σ 5e-13 m has the weight 1 / (2·1·5e-13 + 1e-12) = 5e11', () => {
        // 2 max(r, σ) σ = 1e-12 exactly: without the + 1e-12 (or with - 1e-12) the weight is 1/0 and the
        // weighted mean NaN. The phone is at (0.6, 0.8), 1 m from the first reference; exact ranges (the
        // other weights, 1 / (2 rᵢ 5e-13 + 1e-12), are of the same order).
        const p = Multilateration.linear(
            [
                { x: 0, y: 0, z: 0, range: 1, sigma: 5e-13 },
                { x: 10, y: 0, z: 0, range: Math.hypot(9.4, 0.8), sigma: 5e-13 },
                { x: 0, y: 10, z: 0, range: Math.hypot(0.6, 9.2), sigma: 5e-13 },
            ],
            2,
        )!;
        expect(p.x).to.be.closeTo(0.6, 1e-9);
        expect(p.y).to.be.closeTo(0.8, 1e-9);
        expect(p.z).to.equal(0);
    });

    describe('MultilaterationFallback: nearly coincident references (the Gram-Schmidt tolerance 1e-9 times the spread)', () => {
        it('3D: a third reference 1e-7 m beside the first, 1000 m from the second, adds no direction', () => {
            // the tolerance is 1e-9 · 1000 = 1e-6 m > 1e-7 m: the hull is the x axis. The centre: 2·1000 α =
            // 600² - 600² + 1000² gives α = 500, c = (500, 0, 0); h² = mean of rᵢ² - |c - pᵢ|² =
            // (110000 + 110000 + 361201 - 250000 - 1e-14) / 3 = 331201 / 3. Taken as a direction, the
            // 1e-7 m would put the centre 6e9 m away (2·1e-7 β = 600² - 601²) and the spheres apart.
            const s = MultilaterationFallback.solve(
                [
                    { x: 0, y: 0, z: 0, range: 600, sigma: 1 },
                    { x: 1000, y: 0, z: 0, range: 600, sigma: 1 },
                    { x: 0, y: 1e-7, z: 0, range: 601, sigma: 1 },
                ],
                3,
            )!;
            expect(s.kind).to.equal('ambiguous');
            expect(s.point.x).to.be.closeTo(500, 1e-9);
            expect(s.point.y).to.equal(0);
            expect(s.point.z).to.equal(0);
            expect(s.spread).to.be.closeTo(Math.sqrt(331201 / 3), 1e-9);
        });

        it('2D: two references 1e-10 m apart are one point (the scale is at least 1 m)', () => {
            // no direction: c is the first reference and h² the mean of the squared ranges (25 + 26.01) / 2
            const s = MultilaterationFallback.solve(
                [
                    { x: 0, y: 0, z: 0, range: 5, sigma: 1 },
                    { x: 1e-10, y: 0, z: 0, range: 5.1, sigma: 1 },
                ],
                2,
            )!;
            expect(s.kind).to.equal('ambiguous');
            expect(s.point).to.deep.equal({ x: 0, y: 0, z: 0 });
            expect(s.spread).to.be.closeTo(Math.sqrt(25.505), 1e-12);
        });
    });

    describe('MultilaterationNode: a linear solve without a finite point', () => {
        it('ranges 5, 5 and 1e100 m: the third weighs nothing, the other two are colinear with the centre: not finite, unchanged', async () => {
            // a 10 m right angle (conditioning 1/2 is fine); the equation of the 1e100 m range has the weight
            // 1 / (2·1e100) and the two others leave a rank-1 system. The warning names the largest range;
            // the weighted centroid (weights 1/d²) would have a finite accuracy here, and is not used.
            const beacons = [new Absolute2DPosition(0, 0), new Absolute2DPosition(10, 0), new Absolute2DPosition(0, 10)].map((p, i) =>
                new DataObject(`b${i}`).setPosition(p),
            );
            const { push, warnings } = await harness(new MultilaterationNode());
            const out = (await push(rangeFrame(beacons, [5, 5, 1e100])))!;
            expect(out.source!.getPosition()).to.equal(undefined);
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.match(
                /: the linear solve of the ranges is not finite \(largest range 1\.00e\+100 m\): frame passed on unchanged$/,
            );
        });
    });

    it('Triangulation.total: the robot on the line through the three references is undetermined', () => {
        // beacons at (1, 0), (2, 0), (-1, 0), seen at -0.3, -0.3 and π - 0.3 (heading 0.3): every point of
        // the segment from (-1, 0) to (1, 0) explains them ((0, 0) and (0.5, 0) alike): there is no position.
        // (The angle differences 0, π, -π are what tells it; their sums would not.)
        const m = seen(
            0,
            0,
            0.3,
            [
                [1, 0],
                [2, 0],
                [-1, 0],
            ],
            [0.01, 0.01, 0.01],
        );
        expect(Triangulation.rms(m, { x: 0.5, y: 0, heading: 0.3 })).to.be.below(1e-15);
        expect(Triangulation.total(m)).to.equal(undefined);
        expect(Triangulation.total([m[2], m[0], m[1]])).to.equal(undefined);
    });

    describe('positions without a finite accuracy are not set', () => {
        class ProbeMultilateration extends MultilaterationNode {
            public causes(): string[] {
                return Array.from(this.warned).sort();
            }
        }
        const beaconsAt = (points: number[][]) =>
            points.map(([x, y], i) => new DataObject(`b${i}`).setPosition(new Absolute2DPosition(x, y)));

        it('MultilaterationNode, one reference 1e200 m away: the fallback has no finite accuracy (r² overflows): unchanged, one warning', async () => {
            // (it warned that the reference's position was set "with an accuracy of Infinity m", then did not set it)
            const node = new ProbeMultilateration();
            const { push, warnings } = await harness(node);
            const out = (await push(rangeFrame(beaconsAt([[0, 0]]), [1e200])))!;
            expect(out.source!.getPosition()).to.equal(undefined);
            expect(node.causes()).to.deep.equal(['non-finite-solve']);
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.match(
                /: object "phone" has 1 usable references: their fallback has no finite accuracy \(largest range 1\.00e\+200 m\): frame passed on unchanged$/,
            );
        });

        it('MultilaterationNode, two of five ranges 1.3e154 m: the RMS residual overflows: unchanged, no-solution', async () => {
            // the two absurd ranges pull the solution about 1e153 m away (the warning names it), and the
            // squared residuals (1.69e308 each) sum to Infinity: no accuracy, so no position
            const node = new ProbeMultilateration();
            const { push, warnings } = await harness(node);
            const ranges = [5, Math.hypot(7, 4), Math.hypot(3, 6), 1.3e154, 1.3e154];
            const out = (await push(
                rangeFrame(
                    beaconsAt([
                        [0, 0],
                        [10, 0],
                        [0, 10],
                        [10, 10],
                        [5, 5],
                    ]),
                    ranges,
                ),
            ))!;
            expect(out.source!.getPosition()).to.equal(undefined);
            expect(node.causes()).to.deep.equal(['no-solution']);
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.match(/: the solution \(\S+, \S+\) with an accuracy of Infinity m is not finite: frame passed on unchanged$/);
        });

        it('FingerprintingNode, neighbours at x = 1e308 and 1.5e308: their weighted mean overflows: unchanged, no-solution', async () => {
            // feature distances 0.5 to both: weights 2 and 2, and 2 · 1e308 is already Infinity
            class ProbeFingerprinting extends FingerprintingNode {
                public causes(): string[] {
                    return Array.from(this.warned).sort();
                }
            }
            const service = new FingerprintService();
            await service.insert('f1', new Fingerprint(new Absolute2DPosition(1e308, 0), 'f1').addSample(new Map([['a', -60.5]])));
            await service.insert('f2', new Fingerprint(new Absolute2DPosition(1.5e308, 1), 'f2').addSample(new Map([['a', -59.5]])));
            const node = new ProbeFingerprinting({ k: 2 });
            const { push, warnings } = await harness(node, [service]);
            const phone = new DataObject('phone');
            phone.addRelativePosition(new RelativeRSSI('a', -60));
            const out = (await push(new DataFrame(phone)))!;
            expect(out.source!.getPosition()).to.equal(undefined);
            expect(node.causes()).to.deep.equal(['no-solution']);
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.match(/: the estimate is not a finite position: frame passed on unchanged$/);
        });
    });

    describe('Triangulation.total: the polish of a stand-in cotangent', () => {
        // two beacons in one direction from the robot (an angle difference of 0) make a cotangent infinite:
        // each cyclic order of ToTal uses the stand-in 1e8 for it (or for T31) and is off by 1e-8 to 1e-7 of
        // the distances. The polish, Levenberg-Marquardt on the bearing lines within 1e-6 of the mean
        // distance, solves the three equations exactly.
        it('the third bearing reversed: the polish on bearing lines (where the reversed one fits) finds the pose to 1e-12', () => {
            // the robot at (1, 2), heading 0.1; beacons (4, 6) and (7, 10) on one ray from it, (-3, 2) seen
            // reversed. Rays cannot all be fitted: a polish on them, or a choice by the RMS of rays, keeps 1e-7.
            const m = seen(
                1,
                2,
                0.1,
                [
                    [4, 6],
                    [7, 10],
                    [-3, 2],
                ],
                [0.01, 0.01, 0.01],
            );
            m[2].angle = Triangulation.wrap(m[2].angle + Math.PI);
            const p = Triangulation.total(m)!;
            expect(Math.hypot(p.x - 1, p.y - 2)).to.be.below(1e-12);
            expect(Math.abs(Triangulation.wrap(p.heading - 0.1))).to.be.below(1e-12);
        });

        it('a hundred times larger: the box of the polish, 1e-6 times the mean distance (6.3e-4 m here), reaches the pose', () => {
            // the errors before the polish grow with the geometry (about 1e-5 m here): a box of 1e-6 / scale
            // would hold it there. Within 1e-11 m (the rounding of 1e2-metre coordinates is about 1e-14 m).
            const m = seen(
                100,
                200,
                0.1,
                [
                    [400, 600],
                    [700, 1000],
                    [-300, 200],
                ],
                [0.01, 0.01, 0.01],
            );
            const p = Triangulation.total(m)!;
            expect(Math.hypot(p.x - 100, p.y - 200)).to.be.below(1e-11);
        });
    });

    it('Triangulation.total at 1e103 m: a solve whose products overflow gives no pose, never an infinite coordinate', () => {
        // the robot at (1e103, 2e103); k31 (a squared length, about 1e206) times a length (1e103) overflows
        // while the determinant D (about 1e206) does not: x or y is infinite, so that order has no pose
        const m = seen(
            1e103,
            2e103,
            0.2,
            [
                [4e103, 6e103],
                [1e103, 7e103],
                [-3e103, 2e103],
            ],
            [0.01, 0.01, 0.01],
        );
        const p = Triangulation.total(m);
        if (p) for (const v of [p.x, p.y, p.heading]) expect(Number.isFinite(v)).to.equal(true);
        expect(p).to.equal(undefined);
    });

    it('Triangulation.total: the box of the polish is 1e-6 of the mean distance from the pose, wherever the origin is', () => {
        // the robot at (10, 0) (then at (0, 10)), beacons in one direction at (-10, 0) and (-12, 0) and one at
        // (-10, 2): mean distance 20.7 m, a box of 2.1e-5 m around ToTal's point (1e-6 m off). Distances
        // taken to the mirror image (-10, 0) of the pose would be 0, 2 and 2 m: a box of 1.3e-6 m that
        // holds the polish short of the pose.
        const a = Triangulation.total(
            seen(
                10,
                0,
                0.2,
                [
                    [-10, 0],
                    [-12, 0],
                    [-10, 2],
                ],
                [0.01, 0.01, 0.01],
            ),
        )!;
        expect(Math.hypot(a.x - 10, a.y)).to.be.below(1e-11);
        const b = Triangulation.total(
            seen(
                0,
                10,
                0.2,
                [
                    [0, -10],
                    [0, -12],
                    [2, -10],
                ],
                [0.01, 0.01, 0.01],
            ),
        )!;
        expect(Math.hypot(b.x, b.y - 10)).to.be.below(1e-11);
    });

    it('Triangulation.total near the circle through the references: the same answer at 1 m and at 1 km', () => {
        // beacons at (R, 0), (0, -R), (-R, 0) on the circle of radius R around (0, 0); the robot ε R outside it
        // above (0.6 R, 0.8 R). ToTal's determinant D is a squared length: compared with 1e-10 of the squared
        // size of the circle centres it decides the same for every R. 1e-3 R off is solved (to 1e-9 R),
        // 1e-5 R and 1e-7 R off are refused (an absolute threshold of 1e-10 solves them at R = 1000 only).
        for (const R of [1, 1000]) {
            const at = (eps: number) =>
                Triangulation.total(
                    seen(
                        0.6 * R,
                        0.8 * R + eps * R,
                        0.3,
                        [
                            [R, 0],
                            [0, -R],
                            [-R, 0],
                        ],
                        [0.01, 0.01, 0.01],
                    ),
                );
            const solved = at(1e-3)!;
            expect(Math.hypot(solved.x - 0.6 * R, solved.y - (0.8 + 1e-3) * R)).to.be.below(1e-9 * R);
            expect(at(1e-5)).to.equal(undefined);
            expect(at(1e-7)).to.equal(undefined);
        }
    });

    describe('Triangulation.refine: the Jacobian is the derivative of the weighted angle residuals', () => {
        // exact bearings with accuracies 0.05 to 0.2 rad: from 1.4 mm and 1 mrad off, Gauss-Newton
        // converges quadratically (errors about 1.7e-4, 1e-5, 2e-7, 1.4e-9 after one to four steps).
        // Row i of J is (dy/d², -dx/d², -1) / σᵢ; a column multiplied by σᵢ instead scales it by σᵢ²
        // (1/400 to 1/25) per reference, a direction that no longer lands near the pose.
        const refs = seen(
            1,
            1,
            0.3,
            [
                [3, 1],
                [1, 4],
                [-2, 1],
                [5, 5],
            ],
            [0.1, 0.2, 0.05, 0.1],
        );

        it('with the heading: four steps from (1.001, 1.001, 0.301) reach (1, 1, 0.3) within 1e-8', () => {
            const p = Triangulation.refine(refs, { x: 1.001, y: 1.001, heading: 0.301 }, true, { maxIterations: 4 });
            expect(Math.hypot(p.x - 1, p.y - 1)).to.be.below(1e-8);
            expect(Math.abs(p.heading - 0.3)).to.be.below(1e-8);
        });

        it('heading fixed at 0.3: one step from (1.001, 1.001) lands within 1e-4, three within 1e-9', () => {
            const one = Triangulation.refine(refs, { x: 1.001, y: 1.001, heading: 0.3 }, false, { maxIterations: 1 });
            expect(Math.hypot(one.x - 1, one.y - 1)).to.be.below(1e-4);
            expect(one.heading).to.equal(0.3);
            const three = Triangulation.refine(refs, { x: 1.001, y: 1.001, heading: 0.3 }, false, { maxIterations: 3 });
            expect(Math.hypot(three.x - 1, three.y - 1)).to.be.below(1e-9);
        });
    });

    describe('TriangulationNode', () => {
        it('the default trust radius, half the distance from the direct solution to the nearest reference, holds the refinement', async () => {
            // the robot at (4, 2), heading 0; beacons at (10, 2), (4, 10), (2, 2), (4, -6) with σ 0.1, 0.1, 0.1,
            // 0.001 rad, the last one 0.3 rad off. ToTal on the first three is exact: (4, 2). The nearest
            // beacon, (2, 2), is 2 m away: the box is 4 ± 1 by 2 ± 1. The heavy fourth bearing pulls the
            // refinement to x ≈ 2.5 (trustRadius 10): with the default it stops at the bound x = 3.
            const m = seen(
                4,
                2,
                0,
                [
                    [10, 2],
                    [4, 10],
                    [2, 2],
                    [4, -6],
                ],
                [0.1, 0.1, 0.1, 0.001],
            );
            m[3].angle += 0.3;
            const held = await triangulate(m);
            expect(held.p!.x).to.be.closeTo(3, 1e-9);
            expect(held.p!.y).to.be.within(1, 3);
            expect(held.warnings).to.deep.equal([]);
            const free = await triangulate(m, { trustRadius: 10 });
            expect(free.p!.x).to.be.below(2.6);
        });

        it('contradicting bearings at the minimum: the accuracy is max(rms, 1) times the mean distance, 1 m', async () => {
            // the robot at (0, 0), heading 0, beacons 1 m away on the axes, σ 0.01 rad; the fourth bearing
            // 1 rad off. minReferences 4 and inconsistencyThreshold 0.3: the refinement cannot explain it and
            // nothing may be dropped, so the direct solution (ToTal on the first three, exact) is reported.
            // There the residuals are 0, 0, 0, 1: rms 1/2; the geometry's bound sqrt(Cxx + Cyy) = 0.01 m (four
            // unit rows dy/d², -dx/d² of weight 1e4) times rms/angle scale = 50 is 0.5 m; max(1/2, 1) · 1 m = 1 m.
            const m = seen(
                0,
                0,
                0,
                [
                    [1, 0],
                    [0, 1],
                    [-1, 0],
                    [0, -1],
                ],
                [0.01, 0.01, 0.01, 0.01],
            );
            m[3].angle += 1;
            const { p, warnings } = await triangulate(m, { minReferences: 4, inconsistencyThreshold: 0.3 });
            expect(p!.x).to.be.closeTo(0, 1e-12);
            expect(p!.y).to.be.closeTo(0, 1e-12);
            expect(p!.accuracy.valueOf()).to.be.closeTo(1, 1e-12);
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.contain('the angles of arrival contradict each other');
        });

        it('the first triple on the circle through the robot: ToTal on the next one in order, (0, 1, 3)', async () => {
            // the robot at (0, 0), heading 0; beacons 0, 1, 2 at (2, 0), (1, 1), (1, -1), on the circle of
            // radius 1 around (1, 0) through the robot (ToTal is undefined there); beacon 3 at (-1, 0.5). The
            // bearing of beacon 2 is reversed (π off) with σ 0.001 rad against 0.01 for the others: on bearing
            // lines every triple finds (0, 0), but a triple with beacon 2 takes the heading from weights
            // 1e4 + 1e4 - 1e6 < 0: π. 'linear' reports the direct solution, that of (0, 1, 3): heading 0.
            const m = seen(
                0,
                0,
                0,
                [
                    [2, 0],
                    [1, 1],
                    [1, -1],
                    [-1, 0.5],
                ],
                [0.01, 0.01, 0.001, 0.01],
            );
            m[2].angle = Triangulation.wrap(m[2].angle + Math.PI);
            expect(Triangulation.total([m[0], m[1], m[2]])).to.equal(undefined);
            expect(Triangulation.total([m[0], m[2], m[3]])!.heading).to.be.closeTo(Math.PI, 1e-12);
            // inconsistencyThreshold π: the reversed bearing (residual π) is kept, so the triple decides
            const { p, yaw } = await triangulate(m, { method: 'linear', inconsistencyThreshold: Math.PI });
            expect(p!.x).to.be.closeTo(0, 1e-12);
            expect(p!.y).to.be.closeTo(0, 1e-12);
            expect(yaw).to.be.closeTo(0, 1e-12);
        });

        it('three beacons on a line through the robot: a degenerate geometry, unchanged', async () => {
            // (the direct solution was a point of the line with an infinite accuracy bound: 'no-solution')
            const m = seen(
                0,
                0,
                0,
                [
                    [1, 0],
                    [2, 0],
                    [-1, 0],
                ],
                [0.01, 0.01, 0.01],
            );
            const { p, causes } = await triangulate(m);
            expect(p).to.equal(undefined);
            expect(causes).to.deep.equal(['degenerate-geometry']);
        });

        it('two bearings that cross at a reference: no finite accuracy (the bearing from a reference is undefined): unchanged', async () => {
            // heading 0 known; the line through (0, 0) at 90 degrees and the one through (1, 0) at 180 degrees
            // meet at (0, 0), the first beacon itself: its distance 0 leaves the accuracy's bound infinite
            const m = [
                { x: 0, y: 0, angle: Math.PI / 2, sigma: 0.01 },
                { x: 1, y: 0, angle: Math.PI, sigma: 0.01 },
            ];
            const crossing = Triangulation.bearingIntersection(m, 0)!;
            expect(Math.hypot(crossing.x, crossing.y)).to.be.below(1e-15);
            const { p, warnings, causes } = await triangulate(m, {}, 0);
            expect(causes).to.deep.equal(['contradiction', 'no-solution']);
            // the previous position (0, 0) without an accuracy, not a solution (which has one)
            expect(p!.hasAccuracy).to.equal(false);
            // (the crossing lies 1e-33 m from the first beacon, in a direction of rounding: its bearing is
            // taken for a contradiction first, and the direct solution is the one reported)
            expect(warnings).to.have.length(2);
            expect(warnings[0]).to.contain('the angles of arrival contradict each other');
            expect(warnings[1]).to.match(/: the solution \(\S+, \S+\) with an accuracy of (Infinity|NaN) m is not finite: frame passed on unchanged$/);
        });
    });
});

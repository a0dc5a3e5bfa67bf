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
    TrilaterationNode,
    RelativeDistance,
    Orientation,
    AngleUnit,
    Multilateration,
    MultilaterationFallback,
    DataSerializer,
    InvalidValueError,
} from '../../src';
import { harness, Random } from './helpers';

function beacon(uid: string, position: AbsolutePosition): DataObject {
    return new DataObject(uid).setPosition(position);
}

/** A frame with the phone as source, exact (or perturbed) ranges to each beacon, beacons in the frame. */
function rangedFrame(
    truth: AbsolutePosition,
    beacons: DataObject[],
    noise: (i: number) => number = () => 0,
    accuracy?: (i: number) => number,
): DataFrame {
    const phone = new DataObject('phone');
    beacons.forEach((b, i) => {
        const d =
            truth instanceof GeographicalPosition
                ? truth.toVector3(LengthUnit.METER).distanceTo(b.getPosition()!.toVector3(LengthUnit.METER))
                : truth.toVector3(LengthUnit.METER).distanceTo(b.getPosition()!.toVector3(LengthUnit.METER));
        const rel = new RelativeDistance(b.uid, d + noise(i), LengthUnit.METER);
        if (accuracy) rel.accuracy = accuracy(i);
        phone.addRelativePosition(rel);
    });
    const frame = new DataFrame(phone);
    beacons.forEach((b) => frame.addObject(b));
    return frame;
}

describe('MultilaterationNode', () => {
    const b2 = () => [
        beacon('a', new Absolute2DPosition(0, 0)),
        beacon('b', new Absolute2DPosition(10, 0)),
        beacon('c', new Absolute2DPosition(3, 8)),
    ];

    it('trilateration of three 2D references with exact ranges recovers (x, y) to 1e-6 (closed form and LM)', async () => {
        for (const method of ['linear', 'nonlinear'] as const) {
            const { push, warnings } = await harness(new MultilaterationNode({ method }));
            for (const [x, y] of [
                [4.2, 3.1],
                [-2, 7.5],
                [12, -3],
                [0.001, 0.002],
            ]) {
                const out = await push(rangedFrame(new Absolute2DPosition(x, y), b2()));
                const p = out!.source!.getPosition() as Absolute2DPosition;
                expect(p).to.be.instanceOf(Absolute2DPosition);
                expect(p.x).to.be.closeTo(x, 1e-6);
                expect(p.y).to.be.closeTo(y, 1e-6);
            }
            expect(warnings).to.deep.equal([]);
        }
    });

    it('geometryConditioning: the singular value ratio of the centred references, the same wherever they are', () => {
        const at = (pts: number[][], dx = 0, dy = 0, dz = 0) => pts.map(([x, y, z = 0]) => ({ x: x + dx, y: y + dy, z: z + dz }));
        const triangle = [
            [0, 0],
            [4, 0],
            [0, 2],
        ];
        // numpy: svd of the centred (x, y) coordinates, s[-1] / s[0]
        expect(Multilateration.geometryConditioning(at(triangle), 2)).to.be.closeTo(0.402542673240998, 1e-12);
        expect(Multilateration.geometryConditioning(at(triangle, 100, -50, 7), 2)).to.be.closeTo(0.402542673240998, 1e-9);
        const tetra = [
            [0, 0, 0],
            [4, 0, 0],
            [0, 2, 0],
            [0, 0, 1],
        ];
        expect(Multilateration.geometryConditioning(at(tetra), 3)).to.be.closeTo(0.19128397997460425, 1e-12);
        expect(Multilateration.geometryConditioning(at(tetra, -3, 9, 20), 3)).to.be.closeTo(0.19128397997460425, 1e-9);
        // in 2D the heights do not count
        expect(Multilateration.geometryConditioning(at(tetra).slice(0, 3), 2)).to.be.closeTo(0.402542673240998, 1e-12);
        // colinear, one point four times, too few references
        expect(
            Multilateration.geometryConditioning(
                at(
                    [
                        [0, 0],
                        [1, 1],
                        [3, 3],
                    ],
                    5,
                    5,
                ),
                2,
            ),
        ).to.be.below(1e-12);
        expect(
            Multilateration.geometryConditioning(
                at([
                    [2, 3],
                    [2, 3],
                    [2, 3],
                    [2, 3],
                ]),
                2,
            ),
        ).to.equal(0);
        expect(Multilateration.geometryConditioning(at([[2, 3]]), 2)).to.equal(0);
        expect(Multilateration.geometryConditioning(at(triangle), 3)).to.equal(0);
    });

    it("incrementStep (upstream's trilateration): three ranges too short to meet are grown until the closed form lies within the nearest circle", async () => {
        // a (0,0) range 1, b (4,0) range 2, c (0,4) range 1.5, all grown by t: the radical lines
        // give x = (13 - 2t) / 8, y = (14.75 - t) / 8, inside the circle of a from t = 1.2 (12 steps)
        const refs = [
            beacon('a', new Absolute2DPosition(0, 0)),
            beacon('b', new Absolute2DPosition(4, 0)),
            beacon('c', new Absolute2DPosition(0, 4)),
        ];
        const frame = () => {
            const phone = new DataObject('phone');
            [1, 2, 1.5].forEach((d, i) => phone.addRelativePosition(new RelativeDistance(refs[i].uid, d, LengthUnit.METER)));
            const f = new DataFrame(phone);
            refs.forEach((r) => f.addObject(r.clone()));
            return f;
        };
        const { push } = await harness(new MultilaterationNode({ incrementStep: 0.1 }));
        const p = (await push(frame()))!.source!.getPosition() as Absolute2DPosition;
        expect(p.x).to.be.closeTo(1.325, 1e-9);
        expect(p.y).to.be.closeTo(1.69375, 1e-9);
        // the accuracy is the RMS of the original (not grown) range residuals there
        const residuals = [Math.hypot(1.325, 1.69375) - 1, Math.hypot(1.325 - 4, 1.69375) - 2, Math.hypot(1.325, 1.69375 - 4) - 1.5];
        expect(p.accuracy.valueOf()).to.be.closeTo(Math.sqrt(residuals.reduce((s, r) => s + r * r, 0) / 3), 1e-9);
        // a step of 1 m stops at the first grown closed form inside: t = 2
        const coarse = (await (
            await harness(new MultilaterationNode({ incrementStep: 1 }))
        ).push(frame()))!.source!.getPosition() as Absolute2DPosition;
        expect(coarse.x).to.be.closeTo((13 - 4) / 8, 1e-9);
        expect(coarse.y).to.be.closeTo((14.75 - 2) / 8, 1e-9);
        // the same references 10 m east and north: the same point, shifted
        const shifted = [
            { x: 10, y: 10, z: 0, range: 1, sigma: 1 },
            { x: 14, y: 10, z: 0, range: 2, sigma: 1 },
            { x: 10, y: 14, z: 0, range: 1.5, sigma: 1 },
        ];
        const q = Multilateration.grownClosedForm(shifted, 0.1)!;
        expect(q.x).to.be.closeTo(11.325, 1e-9);
        expect(q.y).to.be.closeTo(11.69375, 1e-9);
        // colinear references have no closed form
        expect(
            Multilateration.grownClosedForm(
                shifted.map((r, i) => ({ ...r, y: 10, x: 10 + 2 * i })),
                0.1,
            ),
        ).to.equal(undefined);
        // without the option the nonlinear solver gives another point
        const nls = (await (await harness(new MultilaterationNode())).push(frame()))!.source!.getPosition() as Absolute2DPosition;
        expect(Math.hypot(nls.x - 1.325, nls.y - 1.69375)).to.be.greaterThan(0.05);
        for (const bad of [0, -0.1, NaN, Infinity, '0.1']) {
            expect(() => new MultilaterationNode({ incrementStep: bad as number })).to.throw(InvalidValueError, /incrementStep/);
        }
    });

    it("the paper's TrilaterationNode is a MultilaterationNode", async () => {
        const node = new TrilaterationNode();
        expect(node).to.be.instanceOf(MultilaterationNode);
        const { push } = await harness(node);
        const p = (await push(rangedFrame(new Absolute2DPosition(1, 2), b2())))!.source!.getPosition() as Absolute2DPosition;
        expect(p.x).to.be.closeTo(1, 1e-6);
        expect(p.y).to.be.closeTo(2, 1e-6);
    });

    it('3D: four references with exact ranges recover (x, y, z) to 1e-6 (closed form and LM)', async () => {
        const refs = () => [
            beacon('a', new Absolute3DPosition(0, 0, 0)),
            beacon('b', new Absolute3DPosition(10, 0, 0.5)),
            beacon('c', new Absolute3DPosition(3, 8, 0)),
            beacon('d', new Absolute3DPosition(4, 3, 3)),
        ];
        for (const method of ['linear', 'nonlinear'] as const) {
            const { push } = await harness(new MultilaterationNode({ method }));
            for (const [x, y, z] of [
                [4.2, 3.1, 1.2],
                [1, 1, -2],
                [7, 6, 2.5],
            ]) {
                const p = (await push(rangedFrame(new Absolute3DPosition(x, y, z), refs())))!.source!.getPosition() as Absolute3DPosition;
                expect(p).to.be.instanceOf(Absolute3DPosition);
                expect(p.x).to.be.closeTo(x, 1e-6);
                expect(p.y).to.be.closeTo(y, 1e-6);
                expect(p.z).to.be.closeTo(z, 1e-6);
            }
        }
    });

    it('geographical: three references, exact (straight-line) ranges, solved in ENU, recover the position to 1e-6 m', async () => {
        const vub = new GeographicalPosition(50.82075, 4.39234);
        const refs = () => [
            beacon('a', vub.destination(0, 80)),
            beacon('b', vub.destination(120, 95)),
            beacon('c', vub.destination(250, 70)),
        ];
        const { push } = await harness(new MultilaterationNode());
        for (const [bearing, distance] of [
            [30, 20],
            [200, 45],
            [90, 0],
        ]) {
            const truth = vub.destination(bearing, distance);
            const p = (await push(rangedFrame(truth, refs())))!.source!.getPosition() as GeographicalPosition;
            expect(p).to.be.instanceOf(GeographicalPosition);
            const error = p.toVector3().distanceTo(truth.toVector3());
            expect(error).to.be.below(1e-6);
            expect(p.altitude).to.be.closeTo(0, 1e-6);
        }
    });

    it('references missing from the frame come from the DataObjectService, looked up once per frame', async () => {
        const node = new MultilaterationNode({ objectFilter: (o) => o.uid.startsWith('phone') });
        const { model, push } = await harness(node);
        const service = model.findDataService(DataObject)!;
        for (const b of b2()) await service.insert(b.uid, b);
        let lookups = 0;
        const original = service.findByUID.bind(service);
        service.findByUID = (uid: string) => {
            lookups++;
            return original(uid);
        };
        const frame = new DataFrame();
        for (const [uid, x, y] of [
            ['phone-1', 1, 2],
            ['phone-2', 5, 5],
        ] as const) {
            const phone = new DataObject(uid);
            for (const b of b2())
                phone.addRelativePosition(new RelativeDistance(b.uid, b.getPosition()!.distanceTo(new Absolute2DPosition(x, y))));
            frame.addObject(phone);
        }
        const out = (await push(frame))!;
        expect(lookups).to.equal(3); // three beacons, two objects: one lookup per beacon
        const p1 = out.getObjectByUID('phone-1')!.getPosition() as Absolute2DPosition;
        const p2 = out.getObjectByUID('phone-2')!.getPosition() as Absolute2DPosition;
        expect([p1.x, p1.y, p2.x, p2.y].map((v) => +v.toFixed(6))).to.deep.equal([1, 2, 5, 5]);
    });

    it("results take the first reference's length unit; ranges convert from theirs", async () => {
        const refs = [
            beacon('a', new Absolute2DPosition(0, 0, LengthUnit.CENTIMETER)),
            beacon('b', new Absolute2DPosition(1000, 0, LengthUnit.CENTIMETER)),
            beacon('c', new Absolute2DPosition(300, 800, LengthUnit.CENTIMETER)),
        ];
        const phone = new DataObject('phone');
        const truth = new Absolute2DPosition(420, 310, LengthUnit.CENTIMETER);
        refs.forEach((b) =>
            phone.addRelativePosition(new RelativeDistance(b.uid, b.getPosition()!.distanceTo(truth) * 10, LengthUnit.MILLIMETER)),
        );
        const frame = new DataFrame(phone);
        refs.forEach((b) => frame.addObject(b));
        const { push } = await harness(new MultilaterationNode());
        const p = (await push(frame))!.source!.getPosition() as Absolute2DPosition;
        expect(p.unit).to.equal(LengthUnit.CENTIMETER);
        expect(p.x).to.be.closeTo(420, 1e-6);
        expect(p.y).to.be.closeTo(310, 1e-6);
    });

    it('weighted Levenberg-Marquardt with noisy ranges from 6 references beats the linearised solution', async () => {
        const rng = new Random(20240601);
        const refs = [
            [0, 0],
            [20, 0],
            [20, 15],
            [0, 15],
            [10, -3],
            [-4, 8],
        ].map(([x, y], i) => beacon(`r${i}`, new Absolute2DPosition(x, y)));
        const linear = await harness(new MultilaterationNode({ method: 'linear' }));
        const nonlinear = await harness(new MultilaterationNode({ method: 'nonlinear' }));
        const errors = { linear: [] as number[], nonlinear: [] as number[] };
        for (let trial = 0; trial < 200; trial++) {
            const truth = new Absolute2DPosition(rng.uniform(1, 19), rng.uniform(1, 14));
            // heteroscedastic: sigma grows with distance (as RSSI ranging does), 10% of it
            const dist = refs.map((b) => b.getPosition()!.distanceTo(truth));
            const sigma = dist.map((d) => 0.1 * d + 0.05);
            const noise = sigma.map((s) => rng.gaussian(s));
            for (const [name, h] of [
                ['linear', linear],
                ['nonlinear', nonlinear],
            ] as const) {
                const out = await h.push(
                    rangedFrame(
                        truth,
                        refs,
                        (i) => noise[i],
                        (i) => sigma[i],
                    ),
                );
                errors[name].push(out!.source!.getPosition()!.distanceTo(truth));
            }
        }
        const mean = (a: number[]) => a.reduce((s, v) => s + v, 0) / a.length;
        const lin = mean(errors.linear),
            lm = mean(errors.nonlinear);
        expect(lm).to.be.below(lin);
        expect(lm).to.be.below(0.9 * lin); // clearly better, not by luck
        expect(errors.nonlinear.every(Number.isFinite)).to.equal(true);
    });

    describe('weighted least squares on inconsistent ranges with unequal sigmas', () => {
        // No point fits these four ranges. They are built so that the optimum of the weighted cost
        // sum(((|p - p_i| - r_i) / sigma_i)^2) is exactly (4, 3): seen from (4, 3) the references
        // lie along the axes, and on each axis the residuals e_i = |p - p_i| - r_i balance with the
        // weights 1 / sigma_i^2 (100 * 0.05 = 25 * 0.2 along x, 4 * -0.2 = 16 * -0.05 along y), so
        // the gradient vanishes there. Unweighted, or weighted 1 / sigma_i^4, the optimum lies elsewhere.
        const optimum = { x: 4, y: 3 };
        const data = [
            { x: -1, y: 3, e: 0.05, sigma: 0.1 },
            { x: 10, y: 3, e: 0.2, sigma: 0.2 },
            { x: 4, y: -1, e: -0.2, sigma: 0.5 },
            { x: 4, y: 10, e: -0.05, sigma: 0.25 },
        ];
        const refs = data.map((d) => ({
            x: d.x,
            y: d.y,
            z: 0,
            range: Math.hypot(optimum.x - d.x, optimum.y - d.y) - d.e,
            sigma: d.sigma,
        }));

        it('Multilateration.nonlinear finds the weighted optimum', () => {
            const start = Multilateration.linear(refs, 2)!;
            expect(Math.hypot(start.x - 4, start.y - 3)).to.be.above(0.01); // the linearised solution is not it
            const { point, rms, converged } = Multilateration.nonlinear(refs, 2, start);
            expect(converged).to.equal(true);
            expect(point.x).to.be.closeTo(4, 1e-7);
            expect(point.y).to.be.closeTo(3, 1e-7);
            expect(rms).to.be.closeTo(Math.sqrt((0.05 ** 2 + 0.2 ** 2 + 0.2 ** 2 + 0.05 ** 2) / 4), 1e-7);
            const normalized = Multilateration.normalizedResiduals(refs, point);
            [0.5, 1, -0.4, -0.2].forEach((v, i) => expect(normalized[i]).to.be.closeTo(v, 1e-6));
        });

        it('MultilaterationNode takes sigma from the range accuracy and reports the accuracy floor', async () => {
            const beacons = data.map((d, i) => beacon(`w${i}`, new Absolute2DPosition(d.x, d.y)));
            const phone = new DataObject('phone');
            refs.forEach((r, i) => {
                const rel = new RelativeDistance(beacons[i].uid, r.range, LengthUnit.METER);
                rel.accuracy = r.sigma;
                phone.addRelativePosition(rel);
            });
            const frame = new DataFrame(phone);
            beacons.forEach((b) => frame.addObject(b));
            const { push } = await harness(new MultilaterationNode({ method: 'nonlinear' }));
            const p = (await push(frame))!.source!.getPosition() as Absolute2DPosition;
            expect(p.x).to.be.closeTo(4, 1e-7);
            expect(p.y).to.be.closeTo(3, 1e-7);
            // the RMS (0.146 m) is below the accuracy scale sqrt(n / sum(1 / sigma^2)) = 0.166 m
            expect(p.accuracy.valueOf()).to.be.closeTo(Math.sqrt(4 / (100 + 25 + 4 + 16)), 1e-12);
        });
    });

    it('the accuracy is the residual RMS, never below the range accuracy scale', async () => {
        const { push } = await harness(new MultilaterationNode());
        // exact ranges, accuracy 0.25 m each: residuals 0, so the accuracy is the input scale 0.25
        const p = (await push(
            rangedFrame(
                new Absolute2DPosition(4, 3),
                b2(),
                () => 0,
                () => 0.25,
            ),
        ))!.source!.getPosition()!;
        expect(p.accuracy.valueOf()).to.be.closeTo(0.25, 1e-9);
        // four references, one range 2 m too long, tiny accuracies: the accuracy is the residual RMS
        const refs = [...b2(), beacon('d', new Absolute2DPosition(8, 9))];
        const frame = rangedFrame(
            new Absolute2DPosition(4, 3),
            refs,
            (i) => (i === 3 ? 2 : 0),
            () => 0.001,
        );
        const q = (await push(frame))!.source!.getPosition()!;
        const rels = frame.source!.getRelativePositions<RelativeDistance>();
        const local = refs.map((b, i) => ({ ...b.getPosition()!.toVector3(), range: rels[i].referenceValue, sigma: 0.001 }));
        const rms = Multilateration.rms(local, q.toVector3());
        expect(rms).to.be.above(0.1);
        expect(q.accuracy.valueOf()).to.be.closeTo(rms, 1e-9);
    });

    it("keeps the previous orientation and velocity; the timestamp is the newest range's", async () => {
        const { push } = await harness(new MultilaterationNode());
        const frame = rangedFrame(new Absolute2DPosition(2, 2), b2());
        const previous = new Absolute2DPosition(0, 0);
        previous.orientation = Orientation.fromEuler({ yaw: 30, unit: AngleUnit.DEGREE });
        frame.source!.setPosition(previous);
        frame.source!.getRelativePositions().forEach((r, i) => (r.timestamp = 1000 + i));
        const p = (await push(frame))!.source!.getPosition()!;
        expect(p.orientation!.toYawPitchRoll(AngleUnit.DEGREE).yaw).to.be.closeTo(30, 1e-9);
        expect(p.timestamp).to.equal(1002);
    });

    it('outlierThreshold drops a bad range and solves exactly with the rest', async () => {
        const refs = [...b2(), beacon('d', new Absolute2DPosition(8, 9)), beacon('e', new Absolute2DPosition(-3, 4))];
        const plain = await harness(new MultilaterationNode());
        const robust = await harness(new MultilaterationNode({ outlierThreshold: 3 }));
        const truth = new Absolute2DPosition(4, 3);
        const noisy = (i: number) => (i === 1 ? 3 : 0);
        const bad = (await plain.push(rangedFrame(truth, refs, noisy, () => 0.05)))!.source!.getPosition()!;
        const good = (await robust.push(rangedFrame(truth, refs, noisy, () => 0.05)))!.source!.getPosition()!;
        expect(bad.distanceTo(truth)).to.be.above(0.1);
        expect(good.distanceTo(truth)).to.be.below(1e-6);
    });

    it('maxRange ignores far references; maxReferences keeps the nearest; bounds hold the solution', async () => {
        const refs = [...b2(), beacon('far', new Absolute2DPosition(100, 100))];
        const { push } = await harness(new MultilaterationNode({ maxRange: 50 }));
        // the far range is wildly wrong but above maxRange: ignored
        const p = (await push(rangedFrame(new Absolute2DPosition(4, 3), refs, (i) => (i === 3 ? 40 : 0))))!.source!.getPosition()!;
        expect(p.distanceTo(new Absolute2DPosition(4, 3))).to.be.below(1e-6);
        const nearest = await harness(new MultilaterationNode({ maxReferences: 3 }));
        const q = (await nearest.push(rangedFrame(new Absolute2DPosition(4, 3), refs, (i) => (i === 3 ? 40 : 0))))!.source!.getPosition()!;
        expect(q.distanceTo(new Absolute2DPosition(4, 3))).to.be.below(1e-6);
        const boxed = await harness(new MultilaterationNode({ bounds: [new Absolute2DPosition(0, 0), new Absolute2DPosition(5, 2)] }));
        const r = (await boxed.push(rangedFrame(new Absolute2DPosition(4, 3), b2())))!.source!.getPosition() as Absolute2DPosition;
        expect(r.x).to.be.within(0, 5);
        expect(r.y).to.be.within(0, 2);
        expect(r.y).to.be.closeTo(2, 1e-9);
    });

    describe('fewer references than dimensions + 1: the fallback, flagged in the accuracy', () => {
        // two circles of radius 5 around (0, 0) and (8, 0) cross at (4, 3) and (4, -3)
        const pair = () => [beacon('a', new Absolute2DPosition(0, 0)), beacon('b', new Absolute2DPosition(8, 0))];
        const withPrevious = (frame: DataFrame, x: number, y: number) => {
            frame.source!.setPosition(new Absolute2DPosition(x, y));
            return frame;
        };
        // the range accuracy through the crossing geometry: sqrt((σ₁² + σ₂²) / sin²θ), θ between the unit vectors
        const dop = Math.sqrt((0.1 ** 2 + 0.1 ** 2) / (1 - (0.8 * -0.8 + 0.6 * 0.6) ** 2));

        it('two crossing circles: the crossing nearest to the previous position, with the propagated range accuracy', async () => {
            const { push, warnings } = await harness(new MultilaterationNode());
            for (const [py, y] of [
                [2, 3],
                [-1, -3],
            ]) {
                const frame = withPrevious(
                    rangedFrame(
                        new Absolute2DPosition(4, y),
                        pair(),
                        () => 0,
                        () => 0.1,
                    ),
                    3.5,
                    py,
                );
                const p = (await push(frame))!.source!.getPosition() as Absolute2DPosition;
                expect(p.x).to.be.closeTo(4, 1e-9);
                expect(p.y).to.be.closeTo(y, 1e-9);
                expect(p.accuracy.valueOf()).to.be.closeTo(dop, 1e-9);
            }
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.match(/2 usable references, fewer than the 3 that fix a 2D position: the crossing nearest/);
        });

        it('two crossing circles and no previous position: the midpoint, its accuracy covering both crossings', async () => {
            const { push } = await harness(new MultilaterationNode());
            const p = (await push(
                rangedFrame(
                    new Absolute2DPosition(4, 3),
                    pair(),
                    () => 0,
                    () => 0.1,
                ),
            ))!.source!.getPosition()!;
            expect(p.distanceTo(new Absolute2DPosition(4, 0))).to.be.below(1e-9);
            expect(p.accuracy.valueOf()).to.be.closeTo(3 + dop, 1e-9);
            expect(p.accuracy.valueOf()).to.be.above(p.distanceTo(new Absolute2DPosition(4, 3)));
        });

        it('circles that do not cross: the weighted point between them on the line of centres; touching ones: the tangent point', async () => {
            const { push } = await harness(new MultilaterationNode());
            const solve = async (r: [number, number], sigma: [number, number], far = 10) => {
                const phone = new DataObject('phone');
                const refs = [beacon('a', new Absolute2DPosition(0, 0)), beacon('b', new Absolute2DPosition(far, 0))];
                refs.forEach((b, i) => {
                    const rel = new RelativeDistance(b.uid, r[i]);
                    rel.accuracy = sigma[i];
                    phone.addRelativePosition(rel);
                });
                const frame = new DataFrame(phone);
                refs.forEach((b) => frame.addObject(b));
                return (await push(frame))!.source!.getPosition() as Absolute2DPosition;
            };
            // apart, equal accuracies: the middle of the gap; residuals 2 m each
            const apart = await solve([3, 3], [0.1, 0.1]);
            expect(apart.x).to.be.closeTo(5, 1e-9);
            expect(apart.y).to.equal(0);
            expect(apart.accuracy.valueOf()).to.be.closeTo(2 + Math.sqrt(2 * 0.1 * 3), 1e-9);
            // apart, the first range three times as accurate: (3·0.09 + 7·0.01) / 0.1 = 3.4
            const weighted = await solve([3, 3], [0.1, 0.3]);
            expect(weighted.x).to.be.closeTo(3.4, 1e-9);
            // the second circle inside the first: beyond the second centre, between the two circles
            const inside = await solve([10, 3], [0.1, 0.1], 2);
            expect(inside.x).to.be.closeTo(7.5, 1e-9);
            expect(inside.y).to.equal(0);
            // touching circles (4 + 6 = 10): the tangent point, residuals 0
            const tangent = await solve([4, 6], [0.1, 0.1]);
            expect(tangent.x).to.be.closeTo(4, 1e-9);
            expect(tangent.y).to.be.closeTo(0, 1e-9);
            expect(tangent.accuracy.valueOf()).to.be.closeTo(Math.sqrt(2 * 0.1 * 6), 1e-6); // √(2σr): a range error of σ moves a tangent point that far
        });

        it("one reference: its position, its range plus the range and the reference's own accuracy as the accuracy", async () => {
            const { push } = await harness(new MultilaterationNode());
            const reference = new Absolute2DPosition(2, 3);
            reference.accuracy = 0.2;
            const frame = rangedFrame(
                new Absolute2DPosition(2, 7),
                [beacon('a', reference)],
                () => 0,
                () => 0.5,
            );
            const p = (await push(frame))!.source!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([2, 3]);
            expect(p.accuracy.valueOf()).to.be.closeTo(4 + 0.5 + 0.2, 1e-12);
            // upstream's case: range 10 and both accuracies left at their default of 1 m give 12
            const bare = new DataObject('phone');
            bare.addRelativePosition(new RelativeDistance('b', 10));
            const plain = new DataObject('b').setPosition(new Absolute2DPosition(5, 4));
            const q = (await push(new DataFrame(bare).addObject(plain)))!.source!.getPosition()!;
            expect(q.accuracy.valueOf()).to.equal(12);
            expect(DataSerializer.serialize(plain.getPosition()!), 'the reference is not given a default accuracy').to.not.have.property(
                'accuracy',
            );
        });

        it('3D: three spheres meet in two mirror points, the previous position picks one; two spheres give a circle', async () => {
            const refs = () => [
                beacon('a', new Absolute3DPosition(0, 0, 0)),
                beacon('b', new Absolute3DPosition(10, 0, 0)),
                beacon('c', new Absolute3DPosition(0, 10, 0)),
            ];
            const { push } = await harness(new MultilaterationNode());
            for (const z of [2, -2]) {
                const frame = rangedFrame(
                    new Absolute3DPosition(3, 4, z),
                    refs(),
                    () => 0,
                    () => 0.05,
                );
                frame.source!.setPosition(new Absolute3DPosition(3, 4, Math.sign(z)));
                const p = (await push(frame))!.source!.getPosition() as Absolute3DPosition;
                expect([p.x, p.y, p.z].map((v) => +v.toFixed(9))).to.deep.equal([3, 4, z]);
                expect(p.accuracy.valueOf()).to.be.below(1);
            }
            // two spheres around (0,0,0) and (10,0,0) through (3, 4, 2): the circle x = 3, radius √20;
            // the previous position (3, 0, 5) picks its point (3, 0, √20)
            const frame = rangedFrame(new Absolute3DPosition(3, 4, 2), refs().slice(0, 2));
            frame.source!.setPosition(new Absolute3DPosition(3, 0, 5));
            const q = (await push(frame))!.source!.getPosition() as Absolute3DPosition;
            expect([q.x, q.y, q.z].map((v) => +v.toFixed(9))).to.deep.equal([3, 0, +Math.sqrt(20).toFixed(9)]);
        });

        it('geographical: two references and the previous position give the crossing to a millimetre', async () => {
            const vub = new GeographicalPosition(50.82075, 4.39234);
            const refs = [beacon('a', vub.destination(0, 50)), beacon('b', vub.destination(90, 60))];
            const truth = vub.destination(45, 20);
            const frame = rangedFrame(truth, refs);
            frame.source!.setPosition(truth.destination(0, 3));
            const { push } = await harness(new MultilaterationNode());
            const p = (await push(frame))!.source!.getPosition() as GeographicalPosition;
            expect(p).to.be.instanceOf(GeographicalPosition);
            expect(p.distanceTo(truth)).to.be.below(1e-3);
        });

        it('honest accuracy: over 500 seeded noisy trials it tracks the actual error, with and without a previous position', () => {
            const rng = new Random(5);
            for (const withPrior of [false, true]) {
                let covered = 0,
                    error = 0,
                    accuracy = 0;
                const N = 500;
                for (let i = 0; i < N; i++) {
                    const truth = { x: rng.uniform(-5, 15), y: rng.uniform(-8, 8), z: 0 };
                    const refs = [
                        [0, 0],
                        [10, 0],
                    ].map(([x, y]) => ({
                        x,
                        y,
                        z: 0,
                        range: Math.max(0, Math.hypot(truth.x - x, truth.y - y) + rng.gaussian(0.1)),
                        sigma: 0.1,
                    }));
                    const prior = withPrior ? { x: truth.x + rng.gaussian(0.5), y: truth.y + rng.gaussian(0.5), z: 0 } : undefined;
                    const s = MultilaterationFallback.solve(refs, 2, prior)!;
                    const e = Math.hypot(s.point.x - truth.x, s.point.y - truth.y);
                    if (e <= s.accuracy) covered++;
                    error += e / N;
                    accuracy += s.accuracy / N;
                }
                // without a previous position the accuracy covers the unchosen crossing nearly always;
                // with one it is an RMS-like figure (as the full solve's), neither confident nor vague
                if (!withPrior) expect(covered / N).to.be.above(0.9);
                expect(accuracy).to.be.within(error, 1.5 * error);
            }
        });

        it('minReferences: dimensions + 1 passes such frames on unchanged, as does having fewer than the minimum', async () => {
            const strict = await harness(new MultilaterationNode({ minReferences: 3 }));
            for (let i = 0; i < 3; i++) {
                const out = await strict.push(rangedFrame(new Absolute2DPosition(1, 1), b2().slice(0, 2)));
                expect(out, 'the push completes and the frame arrives').to.not.equal(undefined);
                expect(out!.source!.getPosition()).to.equal(undefined);
            }
            expect(strict.warnings).to.have.length(1);
            expect(strict.warnings[0]).to.match(/2 usable references, 3 are needed/);
            const three = await harness(new MultilaterationNode({ dimensions: 3, minReferences: 4 }));
            expect((await three.push(rangedFrame(new Absolute2DPosition(1, 1), b2())))!.source!.getPosition()).to.equal(undefined);
            expect(three.warnings[0]).to.match(/4 are needed/);
            const two = await harness(new MultilaterationNode({ minReferences: 2 }));
            expect((await two.push(rangedFrame(new Absolute2DPosition(1, 1), b2().slice(0, 1))))!.source!.getPosition()).to.equal(
                undefined,
            );
            expect(two.warnings[0]).to.match(/1 usable references, 2 are needed/);
        });
    });

    describe('bad input: the frame passes on unchanged with one warning per cause, never a NaN position', () => {
        it('NaN, infinite and negative ranges are ignored (with enough others the position is still exact)', async () => {
            const refs = [...b2(), beacon('d', new Absolute2DPosition(8, 9))];
            const { push, warnings } = await harness(new MultilaterationNode({ minReferences: 3 }));
            const frame = rangedFrame(new Absolute2DPosition(4, 3), refs);
            frame.source!.getRelativePosition<RelativeDistance>('d', RelativeDistance)!.referenceValue = NaN;
            const p = (await push(frame))!.source!.getPosition()!;
            expect(p.distanceTo(new Absolute2DPosition(4, 3))).to.be.below(1e-6);
            for (const bad of [-1, Infinity, NaN]) {
                const f = rangedFrame(new Absolute2DPosition(4, 3), b2());
                f.source!.getRelativePosition<RelativeDistance>('b', RelativeDistance)!.referenceValue = bad;
                const out = (await push(f))!;
                expect(out.source!.getPosition()).to.equal(undefined);
            }
            expect(warnings.filter((w) => /invalid range/.test(w))).to.have.length(1);
            expect(warnings.filter((w) => /usable references/.test(w))).to.have.length(1);
        });

        it('colinear references (rank-deficient geometry) in 2D: their weighted centroid with an accuracy that covers the ranges', async () => {
            // references at x = -1, 0, 1 on the x axis, the phone at (0, 2): ranges sqrt(5), 2, sqrt(5), each with an accuracy of 0.5 m
            const line = [-1, 0, 1].map((x, i) => beacon(`l${i}`, new Absolute2DPosition(x, 0)));
            const { push, warnings } = await harness(new MultilaterationNode());
            for (let i = 0; i < 2; i++) {
                const p = (await push(
                    rangedFrame(
                        new Absolute2DPosition(0, 2),
                        line,
                        () => 0,
                        () => 0.5,
                    ),
                ))!.source!.getPosition() as Absolute2DPosition;
                // weights 1/d^2 = 1/5, 1/4, 1/5: the centroid is (0, 0); the spread sum w (|c - a|^2 + d^2) / sum w = (2 (1/5)(1 + 5) + (1/4) 4) / (13/20) = 68/13
                expect(p.x).to.be.closeTo(0, 1e-12);
                expect(p.y).to.be.closeTo(0, 1e-12);
                expect(p.accuracy.valueOf()).to.be.closeTo(Math.sqrt(68 / 13 + 0.25), 1e-12);
                // honest: the phone is 2 m away, within one accuracy (2.34 m)
                expect(p.distanceTo(new Absolute2DPosition(0, 2))).to.be.below(p.accuracy.valueOf());
            }
            expect(warnings).to.have.length(2);
            expect(warnings[0]).to.match(/colinear.*weighted centroid/);
            expect(warnings[1]).to.match(/do not fix a position: the weighted centroid/);
            // degenerate: 'unchanged' passes such frames on without a position
            const strict = await harness(new MultilaterationNode({ degenerate: 'unchanged' }));
            expect((await strict.push(rangedFrame(new Absolute2DPosition(0, 2), line)))!.source!.getPosition()).to.equal(undefined);
            expect(strict.warnings).to.have.length(1);
            expect(strict.warnings[0]).to.match(/colinear.*frame passed on unchanged/);
        });

        it('coplanar references in 3D: the centroid on their plane; solved in 2D they fix the position', async () => {
            const plane = [
                [0, 0],
                [10, 0],
                [0, 10],
                [10, 10],
            ].map(([x, y], i) => beacon(`p${i}`, new Absolute3DPosition(x, y, 3)));
            const ceiling = await harness(new MultilaterationNode());
            const c = (await ceiling.push(
                rangedFrame(new Absolute3DPosition(3, 4, 1), plane),
            ))!.source!.getPosition() as Absolute3DPosition;
            expect(c.z).to.be.closeTo(3, 1e-12);
            expect(c.distanceTo(new Absolute3DPosition(3, 4, 1))).to.be.below(c.accuracy.valueOf());
            expect(ceiling.warnings[0]).to.match(/coplanar.*dimensions: 2/);
            // the documented fix: solve in 2D
            const flat = await harness(new MultilaterationNode({ dimensions: 2 }));
            const p = (await flat.push(rangedFrame(new Absolute3DPosition(3, 4, 3), plane)))!.source!.getPosition() as Absolute3DPosition;
            expect([p.x, p.y, p.z].map((v) => +v.toFixed(6))).to.deep.equal([3, 4, 3]);
        });

        it('unknown references, objects without ranges, mixed geographical and cartesian references', async () => {
            const { push, warnings } = await harness(new MultilaterationNode());
            const frame = rangedFrame(new Absolute2DPosition(1, 1), b2());
            frame.source!.addRelativePosition(new RelativeDistance('ghost', 3));
            expect((await push(frame))!.source!.getPosition()!.distanceTo(new Absolute2DPosition(1, 1))).to.be.below(1e-6);
            expect((await push(new DataFrame(new DataObject('lonely'))))!.source!.getPosition()).to.equal(undefined);
            const mixed = rangedFrame(new Absolute2DPosition(1, 1), [...b2(), beacon('g', new GeographicalPosition(50, 4))]);
            expect((await push(mixed))!.source!.getPosition()).to.equal(undefined);
            expect(warnings.map((w) => w.replace(/^.*?": /, '').split(' ')[0])).to.deep.equal(['ignoring', 'object', 'geographical']);
        });
    });
});

import { expect } from 'chai';
import {
    Absolute2DPosition,
    AngleUnit,
    DataFrame,
    DataObject,
    GeographicalPosition,
    LinearVelocity,
    Orientation,
    RelativeAngle,
    Triangulation,
    TriangulationNode,
    TriangulationOptions,
} from '../../src';
import { harness } from './helpers';

/** A node that lists the causes it warned about. */
class ProbeNode extends TriangulationNode {
    public causes(): string[] {
        return Array.from(this.warned).sort();
    }
}

const beacon = (uid: string, x: number, y: number) => new DataObject(uid).setPosition(new Absolute2DPosition(x, y));

/**
 * The robot at (x, y) with heading h (rad) sees each beacon at angle bearing - h (radians), plus
 * `offset[i]`; with `known` its previous position carries the orientation `known` (yaw, rad).
 */
function angleFrame(
    x: number,
    y: number,
    h: number,
    refs: DataObject[],
    opts: { known?: number; sigma?: number; offset?: number[] } = {},
): DataFrame {
    const robot = new DataObject('robot');
    if (opts.known !== undefined) {
        const p = new Absolute2DPosition(0, 0);
        p.orientation = Orientation.fromEuler({ yaw: opts.known, pitch: 0, roll: 0, unit: AngleUnit.RADIAN });
        robot.setPosition(p);
    }
    refs.forEach((b, i) => {
        const v = b.getPosition()!.toVector3();
        const angle = Triangulation.wrap(Math.atan2(v.y - y, v.x - x) - h + (opts.offset?.[i] ?? 0));
        const rel = new RelativeAngle(b.uid, angle, AngleUnit.RADIAN);
        if (opts.sigma !== undefined) rel.accuracy = opts.sigma;
        robot.addRelativePosition(rel);
    });
    const frame = new DataFrame(robot);
    refs.forEach((b) => frame.addObject(b));
    return frame;
}

const yawOf = (frame: DataFrame) => frame.source!.getPosition()!.orientation!.toYawPitchRoll(AngleUnit.RADIAN).yaw;

describe('TriangulationNode options and edge cases, exactly', () => {
    it('an angle to an unknown reference is ignored with a warning; the others still fix the pose', async () => {
        const node = new ProbeNode();
        const { push, warnings } = await harness(node);
        const frame = angleFrame(1, 1, 0.3, [beacon('a', 3, 1), beacon('b', 1, 4), beacon('c', -2, 1)]);
        frame.source!.addRelativePosition(new RelativeAngle('ghost', 0.5, AngleUnit.RADIAN));
        const p = (await push(frame))!.source!.getPosition() as Absolute2DPosition;
        expect(p.x).to.be.closeTo(1, 1e-9);
        expect(p.y).to.be.closeTo(1, 1e-9);
        expect(warnings).to.have.length(1);
        expect(warnings[0]).to.contain('ignoring an angle to "ghost": no such object with a position');
        expect(node.causes()).to.deep.equal(['unknown-reference']);
    });

    it('angles to unknown references only: too few usable references, not a mix of kinds', async () => {
        const { push, warnings } = await harness(new TriangulationNode());
        const robot = new DataObject('robot');
        robot.addRelativePosition(new RelativeAngle('ghost', 0.5, AngleUnit.RADIAN));
        expect((await push(new DataFrame(robot)))!.source!.getPosition()).to.equal(undefined);
        expect(warnings[1]).to.contain('object "robot" has 0 usable angles of arrival, 2 are needed: frame passed on unchanged');
    });

    it('contradictions: the causes of an ignored bearing and of one that remains', async () => {
        const refs = () => [beacon('a', 3, 1), beacon('b', 1, 4), beacon('c', -2, 1), beacon('d', 5, 5)];
        const four = new ProbeNode();
        await (await harness(four)).push(angleFrame(1, 1, 0.3, refs(), { offset: [0, Math.PI, 0, 0] }));
        expect(four.causes()).to.deep.equal(['inconsistent-bearing']);
        for (const [onInconsistent, cause] of [
            ['accuracy', 'contradiction'],
            ['unchanged', 'contradiction-unchanged'],
        ] as const) {
            const three = new ProbeNode({ onInconsistent });
            await (await harness(three)).push(angleFrame(1, 1, 0.3, refs().slice(0, 3), { offset: [0, Math.PI, 0] }));
            expect(three.causes()).to.deep.equal([cause]);
        }
    });

    it("method 'linear' with four references: ToTal on the first three (a fourth, wrong bearing does not count)", async () => {
        const refs = [beacon('a', 3, 1), beacon('b', 1, 4), beacon('c', -2, 1), beacon('d', 5, 5)];
        const { push } = await harness(new TriangulationNode({ method: 'linear' }));
        const out = (await push(angleFrame(1, 1, 0.3, refs, { offset: [0, 0, 0, 0.2] })))!;
        const p = out.source!.getPosition() as Absolute2DPosition;
        expect(p.x).to.be.closeTo(1, 1e-9);
        expect(p.y).to.be.closeTo(1, 1e-9);
        expect(yawOf(out)).to.be.closeTo(0.3, 1e-9);
    });

    it('geographical and cartesian references mixed: unchanged with a warning', async () => {
        const node = new ProbeNode();
        const { push, warnings } = await harness(node);
        const g = new DataObject('g').setPosition(new GeographicalPosition(50, 4));
        const frame = angleFrame(1, 1, 0.3, [beacon('a', 3, 1), beacon('b', 1, 4), beacon('c', -2, 1)]);
        frame.addObject(g);
        frame.source!.addRelativePosition(new RelativeAngle('g', 0.5, AngleUnit.RADIAN));
        expect((await push(frame))!.source!.getPosition()).to.equal(undefined);
        expect(warnings).to.have.length(1);
        expect(warnings[0]).to.contain('geographical and cartesian reference positions cannot be combined: frame passed on unchanged');
        expect(node.causes()).to.deep.equal(['mixed-references']);
    });

    it('NaN angles, too few references, no heading: each its own cause', async () => {
        const node = new ProbeNode();
        const { push } = await harness(node);
        // three references, one of them NaN: two usable angles and no heading to use them with
        const frame = angleFrame(1, 1, 0.3, [beacon('a', 3, 1), beacon('b', 1, 4), beacon('c', -2, 1)]);
        frame.source!.getRelativePosition<RelativeAngle>('c', RelativeAngle)!.referenceValue = NaN;
        expect((await push(frame))!.source!.getPosition()).to.equal(undefined);
        expect(node.causes()).to.deep.equal(['invalid-angle', 'no-heading']);
        expect(
            (await push(angleFrame(1, 1, 0.3, [beacon('a', 3, 1)], { known: 0.3 })))!.source!.getPosition()!.toVector3().length(),
        ).to.equal(0);
        expect(node.causes()).to.deep.equal(['invalid-angle', 'no-heading', 'too-few-references']);
        expect(node.causes()).to.deep.equal(['invalid-angle', 'no-heading', 'too-few-references']);
    });

    it('estimateHeading false with three references: the known heading is kept, the position fitted to it', async () => {
        const refs = [beacon('a', 3, 1), beacon('b', 1, 4), beacon('c', -2, 1)];
        // the previous orientation says 0.2, the bearings were taken at 0.3
        const { push } = await harness(new TriangulationNode({ estimateHeading: false, method: 'linear' }));
        const out = (await push(angleFrame(1, 1, 0.3, refs, { known: 0.2 })))!;
        expect(yawOf(out)).to.be.closeTo(0.2, 1e-12);
        const p = out.source!.getPosition() as Absolute2DPosition;
        expect(Math.hypot(p.x - 1, p.y - 1)).to.be.above(0.1);
        // by default the heading is estimated: the true 0.3
        const free = await harness(new TriangulationNode());
        expect(yawOf((await free.push(angleFrame(1, 1, 0.3, refs, { known: 0.2 })))!)).to.be.closeTo(0.3, 1e-9);
    });

    it('angle accuracies of 0 are taken as 1e-12 rad: the exact pose with a tiny accuracy', async () => {
        const refs = [beacon('a', 3, 1), beacon('b', 1, 4), beacon('c', -2, 1), beacon('d', 5, 5)];
        const { push } = await harness(new TriangulationNode());
        const p = (await push(angleFrame(1, 1, 0.3, refs, { sigma: 0 })))!.source!.getPosition() as Absolute2DPosition;
        expect(p.x).to.be.closeTo(1, 1e-9);
        expect(p.y).to.be.closeTo(1, 1e-9);
        expect(p.accuracy.valueOf()).to.be.below(1e-9);
    });

    describe('the accuracy', () => {
        it('the geometry bound when it is larger: three references around the object, σ 0.1 rad, √2 · 0.1 m', async () => {
            // references at (1, 0), (0, 1), (-1, 0) from the object at the origin: positionError sqrt(2) σ
            // (see Triangulation.spec); the RMS share, max(0, σ) times the mean distance 1, is only 0.1
            const refs = [beacon('a', 1, 0), beacon('b', 0, 1), beacon('c', -1, 0)];
            const { push, warnings } = await harness(new TriangulationNode());
            const p = (await push(angleFrame(0, 0, 0, refs, { sigma: 0.1 })))!.source!.getPosition()!;
            expect(p.accuracy.valueOf()).to.be.closeTo(Math.SQRT2 * 0.1, 1e-9);
            expect(warnings).to.deep.equal([]);
        });

        it('the angle scale times the mean distance when that is larger: known heading, five references, 0.28 m', async () => {
            // references at distance 1 on the axes and one at (0, 10): mean distance 14 / 5 = 2.8; σ 0.1 rad
            // on every angle gives the scale sqrt(5 / (5 / 0.01)) = 0.1; the geometry bound is below 0.1
            // (all shifted by (2, 1))
            const refs = [beacon('a', 3, 1), beacon('b', 2, 2), beacon('c', 1, 1), beacon('d', 2, 0), beacon('e', 2, 11)];
            const { push, warnings } = await harness(new TriangulationNode({ estimateHeading: false }));
            const out = (await push(angleFrame(2, 1, 0.4, refs, { sigma: 0.1, known: 0.4 })))!;
            const p = out.source!.getPosition()!;
            expect(p.toVector3().distanceTo(new Absolute2DPosition(2, 1).toVector3())).to.be.below(1e-9);
            expect(p.accuracy.valueOf()).to.be.closeTo(0.28, 1e-9);
            expect(warnings).to.deep.equal([]);
        });

        it('residuals larger than the accuracies claim scale the geometry bound up by rms / σ', async () => {
            // a known heading and three references at distance 1: the geometry bound sqrt(1.5) σ is above σ times the distance
            const refs = [beacon('a', 1, 0), beacon('b', 0, 1), beacon('c', -1, 0)];
            const { push } = await harness(new TriangulationNode({ estimateHeading: false, inconsistencyThreshold: 1 }));
            const out = (await push(angleFrame(0, 0, 0, refs, { sigma: 0.001, known: 0, offset: [0.02, 0, 0] })))!;
            const p = out.source!.getPosition()!;
            const local = refs.map((b, i) => ({
                x: b.getPosition()!.toVector3().x,
                y: b.getPosition()!.toVector3().y,
                angle: out.source!.getRelativePosition<RelativeAngle>(b.uid, RelativeAngle)!.angleIn(AngleUnit.RADIAN),
                sigma: 0.001,
                i,
            }));
            const pose = { x: p.toVector3().x, y: p.toVector3().y, heading: 0 };
            const rms = Triangulation.rms(local, pose);
            expect(rms).to.be.above(0.002); // well above σ
            const meanDistance = local.reduce((s, m) => s + Math.hypot(m.x - pose.x, m.y - pose.y), 0) / 3;
            const geometric = Triangulation.positionError(local, pose, false) * (rms / 0.001);
            expect(geometric).to.be.above(rms * meanDistance);
            expect(p.accuracy.valueOf()).to.be.closeTo(geometric, 1e-9);
        });

        it('contradicting bearings: max(rms, 1) times the mean distance, or the geometry bound', async () => {
            const refs = [beacon('a', 3, 1), beacon('b', 1, 4), beacon('c', -2, 1)];
            const { push, warnings } = await harness(new TriangulationNode());
            const out = (await push(angleFrame(1, 1, 0.3, refs, { sigma: 0.01, offset: [0, 0, Math.PI] })))!;
            const p = out.source!.getPosition()!;
            const v = p.toVector3();
            const yaw = yawOf(out);
            const local = refs.map((b) => ({
                x: b.getPosition()!.toVector3().x,
                y: b.getPosition()!.toVector3().y,
                angle: out.source!.getRelativePosition<RelativeAngle>(b.uid, RelativeAngle)!.angleIn(AngleUnit.RADIAN),
                sigma: 0.01,
            }));
            const pose = { x: v.x, y: v.y, heading: yaw };
            const rms = Triangulation.rms(local, pose);
            const meanDistance = local.reduce((s, m) => s + Math.hypot(m.x - pose.x, m.y - pose.y), 0) / 3;
            const geometric = Triangulation.positionError(local, pose, true) * Math.max(1, rms / 0.01);
            expect(p.accuracy.valueOf()).to.be.closeTo(Math.max(Math.max(rms, 1) * meanDistance, geometric), 1e-9);
            expect(p.accuracy.valueOf()).to.be.at.least(meanDistance);
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.contain('the direct solution, with an accuracy of at least the distance to the references');
        });
    });

    it('consistent bearings from four references: none is dropped, no warning; the newest timestamp, the velocity kept', async () => {
        const refs = [beacon('a', 3, 1), beacon('b', 1, 4), beacon('c', -2, 1), beacon('d', 5, 5)];
        const { push, warnings } = await harness(new TriangulationNode());
        const frame = angleFrame(1, 1, 0.3, refs, { sigma: 0.01 });
        const previous = new Absolute2DPosition(0, 0);
        previous.velocity.linear = new LinearVelocity(0.5, 0, 0);
        frame.source!.setPosition(previous);
        frame.source!.getRelativePositions().forEach((r, i) => (r.timestamp = [1003, 1001, 1004, 1002][i]));
        const p = (await push(frame))!.source!.getPosition()!;
        expect(p.toVector3().distanceTo(new Absolute2DPosition(1, 1).toVector3())).to.be.below(1e-9);
        expect(p.timestamp).to.equal(1004);
        expect(p.velocity.linear.toArray()).to.deep.equal([0.5, 0, 0]);
        expect(warnings).to.deep.equal([]);
    });

    describe('another triple when the first three leave the position open', () => {
        // the object at (0, -1) lies on the circle through (1, 0), (0, 1) and (-1, 0): ToTal on them fails
        const circle = () => [beacon('a', 1, 0), beacon('b', 0, 1), beacon('c', -1, 0)];

        it('a fourth reference off the circle: the pose from a triple with it', async () => {
            for (const method of ['linear', 'nonlinear'] as TriangulationOptions['method'][]) {
                const { push, warnings } = await harness(new TriangulationNode({ method }));
                const out = (await push(angleFrame(0, -1, 0.5, [...circle(), beacon('d', 3, 3)])))!;
                const p = out.source!.getPosition() as Absolute2DPosition;
                expect(p.x).to.be.closeTo(0, 1e-9);
                expect(p.y).to.be.closeTo(-1, 1e-9);
                expect(yawOf(out)).to.be.closeTo(0.5, 1e-9);
                expect(warnings).to.deep.equal([]);
            }
        });

        it('all four on that circle: no triple fixes it, unchanged with a warning', async () => {
            const node = new ProbeNode();
            const { push, warnings } = await harness(node);
            const out = (await push(angleFrame(0, -1, 0.5, [...circle(), beacon('d', Math.SQRT1_2, Math.SQRT1_2)])))!;
            expect(out.source!.getPosition()).to.equal(undefined);
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.contain('the angles of arrival do not determine a position');
            expect(node.causes()).to.deep.equal(['degenerate-geometry']);
        });
    });
});

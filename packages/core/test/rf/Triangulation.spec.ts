import { expect } from 'chai';
import { BearingMeasurement, Triangulation } from '../../src';

/** The bearing measurements an object at (x, y) with heading h sees from references at `points`. */
function seen(x: number, y: number, h: number, points: number[][], sigmas: number[] = points.map(() => 0.01)): BearingMeasurement[] {
    return points.map(([px, py], i) => ({ x: px, y: py, angle: Triangulation.wrap(Math.atan2(py - y, px - x) - h), sigma: sigmas[i] }));
}

const four = [
    [3, 1],
    [1, 4],
    [-2, 1],
    [5, 5],
];

describe('Triangulation (the static solvers), exactly', () => {
    it('wrap maps angles to (-π, π]: -π and 3π become π', () => {
        expect(Triangulation.wrap(-Math.PI)).to.equal(Math.PI);
        expect(Triangulation.wrap(3 * Math.PI)).to.equal(Math.PI);
        expect(Triangulation.wrap(Math.PI)).to.equal(Math.PI);
        expect(Triangulation.wrap(-Math.PI / 2)).to.equal(-Math.PI / 2);
    });

    it('rms: of rays by default, of bearing lines (modulo π) with lines', () => {
        // the object at (0, 0) heading 0; references at (1, 0) and (0, 2) measured 0.1 and π/2 + 3 off
        const refs = [
            { x: 1, y: 0, angle: -0.1, sigma: 1 },
            { x: 0, y: 2, angle: Math.PI / 2 - 3, sigma: 1 },
        ];
        const pose = { x: 0, y: 0, heading: 0 };
        // residuals 0.1 and 3 (rays); 0.1 and 3 - π (lines)
        expect(Triangulation.rms(refs, pose)).to.be.closeTo(Math.sqrt((0.01 + 9) / 2), 1e-12);
        expect(Triangulation.rms(refs, pose, true)).to.be.closeTo(Math.sqrt((0.01 + (3 - Math.PI) ** 2) / 2), 1e-12);
        // a heading of 0.5 turns every predicted angle by -0.5, from a pose at (0, 1): to (1, 0) is -π/4, to (0, 2) π/2
        const moved = { x: 0, y: 1, heading: 0.5 };
        const expected = Math.sqrt(((-Math.PI / 4 - 0.5 + 0.1) ** 2 + (Math.PI / 2 - 0.5 - (Math.PI / 2 - 3)) ** 2) / 2);
        expect(Triangulation.rms(refs, moved)).to.be.closeTo(expected, 1e-12);
    });

    it('headingAt is the circular mean weighted by 1/σ²', () => {
        // from (0, 0): (1, 0) says heading 0, (0, 1) with angle π/2 - 0.2 says heading 0.2; σ 1 and 0.5 give weights 1 and 4
        const refs = [
            { x: 1, y: 0, angle: 0, sigma: 1 },
            { x: 0, y: 1, angle: Math.PI / 2 - 0.2, sigma: 0.5 },
        ];
        expect(Triangulation.headingAt(refs, 0, 0)).to.be.closeTo(Math.atan2(4 * Math.sin(0.2), 1 + 4 * Math.cos(0.2)), 1e-12);
    });

    it('total takes exactly three references', () => {
        const refs = seen(1, 1, 0.3, four);
        expect(Triangulation.total(refs)).to.equal(undefined);
        expect(Triangulation.total(refs.slice(0, 2))).to.equal(undefined);
        const pose = Triangulation.total(refs.slice(0, 3))!;
        expect(pose.x).to.be.closeTo(1, 1e-9);
        expect(pose.y).to.be.closeTo(1, 1e-9);
        expect(pose.heading).to.be.closeTo(0.3, 1e-9);
    });

    describe('refine', () => {
        it('from a nearby start it finds the exact pose, with or without the heading', () => {
            const refs = seen(1, 1, 0.3, four);
            const pose = Triangulation.refine(refs, { x: 1.2, y: 0.9, heading: 0.25 }, true);
            expect(pose.x).to.be.closeTo(1, 1e-9);
            expect(pose.y).to.be.closeTo(1, 1e-9);
            expect(pose.heading).to.be.closeTo(0.3, 1e-9);
            const known = Triangulation.refine(refs, { x: 1.2, y: 0.9, heading: 0.3 }, false);
            expect(known.x).to.be.closeTo(1, 1e-9);
            expect(known.y).to.be.closeTo(1, 1e-9);
            expect(known.heading).to.equal(0.3);
        });

        it('maxIterations 0 or a huge tolerance leave the start', () => {
            const refs = seen(1, 1, 0.3, four);
            const start = { x: 1.2, y: 0.9, heading: 0.25 };
            for (const options of [{ maxIterations: 0 }, { tolerance: 1e6 }]) {
                const pose = Triangulation.refine(refs, start, true, options);
                expect([pose.x, pose.y, pose.heading]).to.deep.equal([1.2, 0.9, 0.25]);
            }
            // one iteration moves, but not yet to the pose
            const one = Triangulation.refine(refs, start, true, { maxIterations: 1 });
            expect(Math.hypot(one.x - 1.2, one.y - 0.9)).to.be.above(1e-6);
            expect(Math.hypot(one.x - 1, one.y - 1)).to.be.above(1e-9);
        });

        it('radius and headingRadius bound the pose around the start, also with a known heading', () => {
            const refs = seen(1, 1, 0.3, four);
            const start = { x: 1.5, y: 0.5, heading: 0 };
            const both = Triangulation.refine(refs, start, true, { radius: 0.1, headingRadius: 0.05 });
            expect(Math.abs(both.x - 1.5)).to.be.at.most(0.1 + 1e-12);
            expect(Math.abs(both.y - 0.5)).to.be.at.most(0.1 + 1e-12);
            expect(Math.abs(both.heading)).to.be.at.most(0.05 + 1e-12);
            // only the heading bounded: the position is free, the heading held at the bound nearest 0.3
            const heading = Triangulation.refine(refs, start, true, { headingRadius: 0.05 });
            expect(heading.heading).to.be.closeTo(0.05, 1e-12);
            expect(Math.hypot(heading.x - 1.5, heading.y - 0.5)).to.be.above(0.1);
            const known = Triangulation.refine(refs, { ...start, heading: 0.3 }, false, { radius: 0.1 });
            expect(Math.abs(known.x - 1.5)).to.be.at.most(0.1 + 1e-12);
            expect(Math.abs(known.y - 0.5)).to.be.at.most(0.1 + 1e-12);
            expect(known.x).to.be.closeTo(1.4, 1e-9);
            expect(known.y).to.be.closeTo(0.6, 1e-9);
        });
    });

    describe('positionError: sqrt(Cxx + Cyy) of (JᵀWJ)⁻¹', () => {
        it('known heading, references at (2, 0) and (1, 1) from the origin with σ 0.5 and 1', () => {
            // rows (dy/d², -dx/d²): (0, -1/2) weight 4 and (1/2, -1/2) weight 1:
            // F = [[1/4, -1/4], [-1/4, 1 + 1/4]], det 1/4, C = [[5, 1], [1, 1]]: sqrt(6)
            const refs = [
                { x: 2, y: 0, angle: 0, sigma: 0.5 },
                { x: 1, y: 1, angle: Math.PI / 4, sigma: 1 },
            ];
            expect(Triangulation.positionError(refs, { x: 0, y: 0, heading: 0 }, false)).to.be.closeTo(Math.sqrt(6), 1e-12);
        });

        it('with the heading: three references at distance 1 around the origin', () => {
            // references at (1, 0), (0, 1), (-1, 0) with σ 1: rows (0, -1, -1), (1, 0, -1), (0, 1, -1)
            // F = [[1, 0, -1], [0, 2, 0], [-1, 0, 3]]; its inverse has Cxx = 6/4 and Cyy = 1/2: sqrt(2)
            const refs = [
                { x: 1, y: 0, angle: 0, sigma: 1 },
                { x: 0, y: 1, angle: 0, sigma: 1 },
                { x: -1, y: 0, angle: 0, sigma: 1 },
            ];
            expect(Triangulation.positionError(refs, { x: 0, y: 0, heading: 0 }, true)).to.be.closeTo(Math.sqrt(2), 1e-12);
        });

        it('Infinity where the geometry does not fix the position: references on one ray, or at the pose', () => {
            const ray = [
                { x: 1, y: 0, angle: 0, sigma: 1 },
                { x: 2, y: 0, angle: 0, sigma: 1 },
            ];
            expect(Triangulation.positionError(ray, { x: 0, y: 0, heading: 0 }, false)).to.equal(Infinity);
            expect(Triangulation.positionError(ray, { x: 1, y: 0, heading: 0 }, false)).to.equal(Infinity);
        });
    });
});

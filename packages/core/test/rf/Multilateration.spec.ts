import { expect } from 'chai';
import { Multilateration, MultilaterationFallback } from '../../src';
import { CEILING, ceilingCost, ceilingOptimumByScan } from '../math/ceiling';

const m = (x: number, y: number, z: number, range: number, sigma = 0.1) => ({ x, y, z, range, sigma });

describe('Multilateration and MultilaterationFallback (the static solvers), exactly', () => {
    describe('Multilateration', () => {
        it('geometryConditioning is 0 with fewer references than dimensions', () => {
            expect(Multilateration.geometryConditioning([m(0, 0, 0, 1), m(4, 1, 2, 1)], 3)).to.equal(0);
        });

        it('linear in 2D reduces the ranges to the plane at planeZ, for references at different heights', () => {
            // the object at (4, 3) on the plane z = 1; references at heights 0, 1 and 3
            const refs = [
                [0, 0, 0],
                [10, 0, 1],
                [0, 10, 3],
            ].map(([x, y, z]) => m(x, y, z, Math.hypot(4 - x, 3 - y, 1 - z)));
            const p = Multilateration.linear(refs, 2, 1)!;
            expect(p.x).to.be.closeTo(4, 1e-9);
            expect(p.y).to.be.closeTo(3, 1e-9);
            expect(p.z).to.equal(1);
        });

        it('linear weights each equation by 1 / (2 max(r, σ) σ)', () => {
            // inconsistent ranges to the corners of a 10 m square with σ 0.1, 0.2, 0.3, 0.4: the least-squares
            // solution of the weighted rows -2 w (pᵢ - p̄)·p = w (rᵢ² - |pᵢ|² - c̄) (normal equations, solved by hand in double precision)
            const refs = [m(0, 0, 0, 5.5, 0.1), m(10, 0, 0, 6.5, 0.2), m(0, 10, 0, 8.5, 0.3), m(10, 10, 0, 7.5, 0.4)];
            const p = Multilateration.linear(refs, 2)!;
            expect(p.x).to.be.closeTo(4.555143797395993, 1e-9);
            expect(p.y).to.be.closeTo(3.433237945342702, 1e-9);
        });

        it('nonlinear in 3D from a start 2 m off finds the exact point', () => {
            const truth = [2, 3, 4];
            const refs = [
                [0, 0, 0],
                [10, 0, 0],
                [0, 10, 0],
                [0, 0, 10],
                [10, 10, 10],
            ].map(([x, y, z]) => m(x, y, z, Math.hypot(truth[0] - x, truth[1] - y, truth[2] - z)));
            const { point, converged, rms } = Multilateration.nonlinear(refs, 3, { x: 3, y: 2, z: 5 });
            expect(converged).to.equal(true);
            expect(point.x).to.be.closeTo(2, 1e-9);
            expect(point.y).to.be.closeTo(3, 1e-9);
            expect(point.z).to.be.closeTo(4, 1e-9);
            expect(rms).to.be.below(1e-9);
        });

        it('nonlinear in 3D with the references at one height (ranges 1 to points 10 m apart) reaches the least-squares optimum from each of four starts', () => {
            // the everyday ceiling case: the optimum, from a brute-force scan of the cost, lies in the references' plane
            const optimum = ceilingOptimumByScan();
            const refs = CEILING.map(([x, y, z]) => m(x, y, z, 1, 1));
            for (const [x, y, z] of [
                [3, 3, 0.1],
                [5, 5, 0.5],
                [1, 1, 1],
                [4, 2, 0.01],
            ]) {
                const { point, converged, iterations } = Multilateration.nonlinear(refs, 3, { x, y, z });
                const found = [point.x, point.y, point.z];
                const at = `from (${x}, ${y}, ${z}): (${found.join(', ')}) after ${iterations} iterations`;
                expect(ceilingCost(found) - optimum.cost, at).to.be.below(1e-10 * optimum.cost);
                for (let i = 0; i < 3; i++) expect(Math.abs(found[i]), at).to.be.closeTo(optimum.p[i], 1e-5);
                expect(converged, at).to.equal(true);
            }
        });

        it('nonlinear: maxIterations 0 or a huge tolerance stop at the start', () => {
            const refs = [m(0, 0, 0, 5), m(10, 0, 0, 5), m(0, 10, 0, 5)];
            for (const options of [{ maxIterations: 0 }, { tolerance: 1e6 }]) {
                const r = Multilateration.nonlinear(refs, 2, { x: 1, y: 2, z: 0 }, options);
                expect([r.point.x, r.point.y, r.point.z]).to.deep.equal([1, 2, 0]);
            }
            expect(Multilateration.nonlinear(refs, 2, { x: 1, y: 2, z: 0 }, { maxIterations: 0 }).iterations).to.equal(0);
            // one iteration: moved, not converged
            const one = Multilateration.nonlinear(refs, 2, { x: 1, y: 2, z: 0 }, { maxIterations: 1 });
            expect(one.iterations).to.equal(1);
            expect(one.converged).to.equal(false);
            expect(one.point.x).to.not.equal(1);
        });

        it('grownClosedForm stops after 900 steps (k = 899) when the ranges never meet by then', () => {
            // ranges 0, 1, 0 grown by 1 mm 899 times: 0.899, 1.899, 0.899; the radical centre is
            // x = (100 + r₀² - r₁²) / 20 = (100 - 2.798) / 20 = 4.8601, y = (100 + r₀² - r₂²) / 20 = 5
            const p = Multilateration.grownClosedForm([m(0, 0, 0, 0), m(10, 0, 0, 1), m(0, 10, 0, 0)], 0.001)!;
            expect(p.x).to.be.closeTo(4.8601, 1e-9);
            expect(p.y).to.be.closeTo(5, 1e-9);
        });

        it('rms and normalizedResiduals count the heights', () => {
            // from (0, 0, 3) to a reference at (0, 0, 1): 2 m, the range 1 m: residual 1 m, σ 0.5: 2
            const refs = [m(0, 0, 1, 1, 0.5)];
            expect(Multilateration.rms(refs, { x: 0, y: 0, z: 3 })).to.equal(1);
            expect(Multilateration.normalizedResiduals(refs, { x: 0, y: 0, z: 3 })).to.deep.equal([2]);
        });
    });

    describe('MultilaterationFallback.solve', () => {
        it('no references, or more than dims: undefined', () => {
            expect(MultilaterationFallback.solve([], 2)).to.equal(undefined);
            expect(MultilaterationFallback.solve([m(0, 0, 0, 1), m(1, 0, 0, 1), m(0, 1, 0, 1)], 2)).to.equal(undefined);
        });

        it('one reference: its position; the range (horizontal in 2D) plus σ plus a usable own accuracy', () => {
            // 5 m to a reference 3 m above the plane: 4 m on it
            const flat = MultilaterationFallback.solve([m(1, 2, 3, 5, 0.5)], 2)!;
            expect(flat.kind).to.equal('single');
            expect(flat.point).to.deep.equal({ x: 1, y: 2, z: 0 });
            expect(flat.accuracy).to.equal(4.5);
            expect(flat.spread).to.equal(4);
            // on the plane at z = 1 the reference is 2 m above: sqrt(25 - 4)
            expect(MultilaterationFallback.solve([m(1, 2, 3, 5, 0.5)], 2, undefined, 1)!.spread).to.be.closeTo(Math.sqrt(21), 1e-12);
            // in 3D the range stays 5
            const space = MultilaterationFallback.solve([m(1, 2, 3, 5, 0.5)], 3)!;
            expect(space.point).to.deep.equal({ x: 1, y: 2, z: 3 });
            expect(space.accuracy).to.equal(5.5);
            // the own accuracy counts only when it is a positive finite number
            for (const [own, accuracy] of [
                [0.25, 4.75],
                [NaN, 4.5],
                [Infinity, 4.5],
                [-1, 4.5],
                [undefined, 4.5],
            ] as [number | undefined, number][]) {
                expect(MultilaterationFallback.solve([{ ...m(1, 2, 3, 5, 0.5), positionAccuracy: own }], 2)!.accuracy).to.equal(accuracy);
            }
        });

        it('two references at one point: no line between them; the point itself, ambiguous', () => {
            const s = MultilaterationFallback.solve([m(2, 2, 0, 3), m(2, 2, 0, 5)], 2)!;
            expect(s.kind).to.equal('ambiguous');
            expect(s.point).to.deep.equal({ x: 2, y: 2, z: 0 });
            // the candidates: the circle of radius sqrt((9 + 25) / 2) = sqrt(17) around it
            expect(s.spread).to.be.closeTo(Math.sqrt(17), 1e-12);
        });

        it('circles along the y axis: the candidates lie along x, residuals 0', () => {
            // radius 5 around (0, 0) and (0, 8): crossings (±3, 4); no previous position: the midpoint (0, 4)
            const s = MultilaterationFallback.solve([m(0, 0, 0, 5), m(0, 8, 0, 5)], 2)!;
            expect(s.kind).to.equal('ambiguous');
            expect(s.point.x).to.be.closeTo(0, 1e-12);
            expect(s.point.y).to.be.closeTo(4, 1e-12);
            // accuracy = 0 (residual at a crossing) + 3 (ambiguity) + σ √((1 + 1) / sin²θ), the crossing seen under
            // unit vectors (3, 4)/5 and (3, -4)/5: cos θ = -7/25, sin θ = 24/25
            expect(s.accuracy).to.be.closeTo(3 + (0.1 * Math.SQRT2 * 25) / 24, 1e-9);
        });

        it('circles on a diagonal: the candidates at the right distance from the centre', () => {
            // radius 13 around (0, 0) and (6, 8) (10 apart): centre (3, 4), half chord 12, crossings (3, 4) ± 12 (0.8, -0.6)
            const s = MultilaterationFallback.solve([m(0, 0, 0, 13), m(6, 8, 0, 13)], 2)!;
            expect(s.spread).to.be.closeTo(12, 1e-9);
            // at (12.6, -3.2) the unit vectors have cos θ = 119/169, sin θ = 120/169
            expect(s.accuracy).to.be.closeTo(12 + (0.1 * Math.SQRT2 * 169) / 120, 1e-9);
            const near = MultilaterationFallback.solve([m(0, 0, 0, 13), m(6, 8, 0, 13)], 2, { x: 12, y: -3, z: 0 })!;
            expect(near.kind).to.equal('intersection');
            expect(near.point.x).to.be.closeTo(12.6, 1e-9);
            expect(near.point.y).to.be.closeTo(-3.2, 1e-9);
        });

        it('a previous position at (or within 1e-9 of) the centre of the candidates picks none: ambiguous', () => {
            // radius 5 around (0, 0) and (8, 0): centre (4, 0), crossings (4, ±3)
            const refs = [m(0, 0, 0, 5), m(8, 0, 0, 5)];
            for (const previous of [
                { x: 4, y: 0, z: 0 },
                { x: 4, y: 2e-9, z: 0 },
            ]) {
                const s = MultilaterationFallback.solve(refs, 2, previous)!;
                expect(s.kind).to.equal('ambiguous');
                expect(s.point.x).to.be.closeTo(4, 1e-12);
                expect(s.point.y).to.be.closeTo(0, 1e-12);
            }
        });

        it('touching circles meet in one point, an exact crossing (not a closest approach)', () => {
            // radius 4 around (0, 0) and 6 around (10, 0): h² = 0 exactly at (4, 0)
            const s = MultilaterationFallback.solve([m(0, 0, 0, 4), m(10, 0, 0, 6)], 2)!;
            expect(s.kind).to.equal('ambiguous');
            expect(s.spread).to.equal(0);
            expect(s.point).to.deep.equal({ x: 4, y: 0, z: 0 });
        });

        it('circles apart: the closest approach; the second inside the first, with unequal σ', () => {
            const apart = MultilaterationFallback.solve([m(0, 0, 0, 3), m(10, 0, 0, 3)], 2)!;
            expect(apart.kind).to.equal('closest-approach');
            expect(apart.point.x).to.be.closeTo(5, 1e-12);
            // radius 10 around (0, 0), 3 around (2, 0), σ 0.1 and 0.2 (variances 0.01, 0.04):
            // t = (r₁ v₂ + (d + r₂) v₁) / (v₁ + v₂) = (10·0.04 + 5·0.01) / 0.05 = 9
            const inside = MultilaterationFallback.solve([m(0, 0, 0, 10, 0.1), m(2, 0, 0, 3, 0.2)], 2)!;
            expect(inside.kind).to.equal('closest-approach');
            expect(inside.point.x).to.be.closeTo(9, 1e-12);
            expect(inside.point.y).to.equal(0);
        });

        it('3D: three spheres without a common point: a closest approach by least squares from their centre, in their plane', () => {
            // unit spheres around (0, 0, 0), (10, 0, 0), (0, 10, 0): symmetric under x <-> y and z <-> -z
            const refs = [m(0, 0, 0, 1), m(10, 0, 0, 1), m(0, 10, 0, 1)];
            const s = MultilaterationFallback.solve(refs, 3)!;
            expect(s.kind).to.equal('closest-approach');
            expect(s.spread).to.equal(0);
            expect(s.point.z).to.be.closeTo(0, 1e-12);
            expect(s.point.x).to.be.closeTo(s.point.y, 1e-9);
            // not the point on the line between the first two centres (the two-reference case)
            expect(s.point.y).to.be.above(1);
        });
    });
});

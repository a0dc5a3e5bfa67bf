// The backend-free geometry: Point2, Vec2, Homography, assertQuadrilateral, solveHomography.
import { expect } from 'chai';
import { DegenerateWarpError, Homography, OpenCVError, Point2, Vec2, solveHomography } from '../src';
import { assertQuadrilateral } from '../src/geometry/assertQuadrilateral';

const square = [
    { x: 0, y: 0 },
    { x: 10, y: 0 },
    { x: 10, y: 10 },
    { x: 0, y: 10 },
];

function thrown(f: () => unknown): Error {
    try {
        f();
    } catch (e) {
        return e as Error;
    }
    return expect.fail('should throw');
}

describe('geometry (no backend)', () => {
    it('Point2 and Vec2: set, copy, clone, distance, equality, arithmetic', () => {
        const p = new Point2(3, 4);
        expect(p.distanceTo({ x: 0, y: 0 })).to.equal(5);
        expect(p.distanceTo({ x: 6, y: 8 })).to.equal(5);
        expect(p.equals({ x: 3, y: 4 })).to.equal(true);
        expect(p.equals({ x: 3, y: 5 })).to.equal(false);
        expect(p.equals({ x: 2, y: 4 })).to.equal(false);
        const q = p.clone();
        expect(q).to.be.instanceOf(Point2);
        expect(q).to.not.equal(p);
        expect([q.x, q.y]).to.deep.equal([3, 4]);
        expect(new Point2().copy({ x: 1, y: 2 })).to.deep.include({ x: 1, y: 2 });
        expect([new Point2().x, new Point2().y]).to.deep.equal([0, 0]);
        const v = new Vec2(1, 2).add({ x: 3, y: 5 });
        expect([v.x, v.y]).to.deep.equal([4, 7]);
        v.sub({ x: 1, y: 3 });
        expect([v.x, v.y]).to.deep.equal([3, 4]);
        expect(v.length()).to.equal(5);
        v.multiplyScalar(-2);
        expect([v.x, v.y]).to.deep.equal([-6, -8]);
        expect(v.clone()).to.be.instanceOf(Vec2);
    });

    it('Homography: 9 coefficients, apply with the perspective division, invert, toRows', () => {
        expect(() => new Homography([1, 2, 3])).to.throw(RangeError, 'a homography has 9 coefficients, got 3');
        const h = new Homography([2, 0, 1, 0, 3, 2, 0.5, 0.25, 1]);
        const p = h.apply({ x: 2, y: 4 });
        // w = 0.5 * 2 + 0.25 * 4 + 1 = 3
        expect([p.x, p.y]).to.deep.equal([5 / 3, 14 / 3]);
        const back = h.invert().apply(p);
        expect(back.x).to.be.closeTo(2, 1e-12);
        expect(back.y).to.be.closeTo(4, 1e-12);
        const product = h.invert().matrix;
        const m = h.matrix;
        for (let r = 0; r < 3; r++) {
            for (let c = 0; c < 3; c++) {
                let s = 0;
                for (let k = 0; k < 3; k++) s += m[r * 3 + k] * product[k * 3 + c];
                expect(s).to.be.closeTo(r === c ? 1 : 0, 1e-12);
            }
        }
        // a last coefficient other than 1 (every cofactor of the inverse is checked through the product)
        const g = new Homography([2, 1, 1, 0.5, 3, 2, 0.5, 0.25, 2]);
        const gi = g.invert().matrix;
        for (let r = 0; r < 3; r++) {
            for (let c = 0; c < 3; c++) {
                let s = 0;
                for (let k = 0; k < 3; k++) s += g.matrix[r * 3 + k] * gi[k * 3 + c];
                expect(s).to.be.closeTo(r === c ? 1 : 0, 1e-12);
            }
        }
        expect(h.toRows()).to.deep.equal([
            [2, 0, 1],
            [0, 3, 2],
            [0.5, 0.25, 1],
        ]);
        expect(() => new Homography([1, 2, 3, 2, 4, 6, 0, 0, 1]).invert()).to.throw(RangeError, 'the homography is singular');
        expect(() => new Homography([NaN, 0, 0, 0, 1, 0, 0, 0, 1]).invert()).to.throw(RangeError, 'the homography is singular');
    });

    it('assertQuadrilateral names the input and the offending corners', () => {
        const cases: [unknown, string][] = [
            [undefined, 'src must be 4 points, got undefined'],
            [square.slice(0, 3), 'src must be 4 points, got 3 points'],
            [[square[0], null, square[2], square[3]], 'src[1] is not a finite point (null)'],
            [[square[0], square[1], { x: NaN, y: 1 }, square[3]], 'src[2] is not a finite point ((NaN, 1))'],
            [[square[0], square[1], square[2], { x: 1, y: Infinity }], 'src[3] is not a finite point ((1, Infinity))'],
            [[square[0], { x: 5, y: 0 }, square[1], square[2]], 'src points 0, 1, 2 are collinear or repeated ((0, 0), (5, 0), (10, 0))'],
            [[square[0], square[1], square[2], { x: 5, y: 5 }], 'src points 2, 3, 0 are collinear or repeated ((10, 10), (5, 5), (0, 0))'],
            [
                [square[0], square[1], square[3], square[2]],
                'src is not a convex quadrilateral in corner order ((0, 0), (10, 0), (0, 10), (10, 10))',
            ],
        ];
        for (const [points, message] of cases) {
            const e = thrown(() => assertQuadrilateral(points as any, 'src'));
            expect(e, message).to.be.instanceOf(DegenerateWarpError);
            expect(e).to.be.instanceOf(OpenCVError);
            expect(e.message).to.equal(message);
            expect(e.name).to.equal('DegenerateWarpError');
            expect((e as DegenerateWarpError).input).to.equal('src');
        }
        // a tiny quadrilateral is not degenerate: the tolerance scales with its extent
        expect(() =>
            assertQuadrilateral(
                square.map((p) => ({ x: p.x * 1e-6, y: p.y * 1e-6 })),
                'dst',
            ),
        ).to.not.throw();
        expect(() => assertQuadrilateral(square, 'dst')).to.not.throw();
    });

    it('solveHomography maps the corners exactly and names a degenerate input', () => {
        const dst = [
            { x: 100, y: 50 },
            { x: 400, y: 80 },
            { x: 380, y: 300 },
            { x: 90, y: 260 },
        ];
        const h = solveHomography(square, dst);
        square.forEach((p, i) => {
            const q = h.apply(p);
            expect(q.x).to.be.closeTo(dst[i].x, 1e-9);
            expect(q.y).to.be.closeTo(dst[i].y, 1e-9);
        });
        expect(h.matrix[8]).to.equal(1);
        // a first column of zeros at the top: the pivot must be searched below
        const rotated = solveHomography([square[3], square[0], square[1], square[2]], dst);
        [square[3], square[0], square[1], square[2]].forEach((p, i) => {
            expect(rotated.apply(p).x).to.be.closeTo(dst[i].x, 1e-9);
        });
        expect((thrown(() => solveHomography(square.slice(0, 2), dst)) as DegenerateWarpError).input).to.equal('src');
        expect((thrown(() => solveHomography(square, dst.slice(1))) as DegenerateWarpError).input).to.equal('dst');
    });

    it('OpenCVError keeps a given cause, and has none without one', () => {
        const cause = new Error('inner');
        expect(new DegenerateWarpError('m', 'src', { cause }).cause).to.equal(cause);
        expect('cause' in new DegenerateWarpError('m', 'src', {})).to.equal(false);
        expect('cause' in new DegenerateWarpError('m', 'src')).to.equal(false);
    });
});

import { expect } from 'chai';
import * as THREE from 'three';
import { averageQuaternions, fitSimilarity2D, Quaternion } from '../../src';

const close = (a: ArrayLike<number>, b: ArrayLike<number>, eps = 1e-12) => {
    expect(a.length).to.equal(b.length);
    for (let i = 0; i < a.length; i++) expect(a[i], `element ${i}`).to.be.closeTo(b[i], eps);
};
const q = (x: number, y: number, z: number, w: number) => new THREE.Quaternion(x, y, z, w);
const s45 = Math.sin(Math.PI / 4);

describe('averageQuaternions and fitSimilarity2D', () => {
    describe('averageQuaternions', () => {
        it('no quaternion is the identity; one is returned normalised as a new Quaternion', () => {
            const none = averageQuaternions([]);
            expect(none).to.be.instanceOf(Quaternion);
            expect(none.toArray()).to.deep.equal([0, 0, 0, 1]);
            const input = q(0, 0, 3, 4);
            const one = averageQuaternions([input]);
            expect(one).to.be.instanceOf(Quaternion).and.not.equal(input);
            close(one.toArray(), [0, 0, 0.6, 0.8]);
            expect(input.toArray()).to.deep.equal([0, 0, 3, 4]);
        });

        it('the mean of yaws 0 and 90 degrees is a yaw of 45 degrees, whatever sign or length they come in', () => {
            // for two unit quaternions with a positive dot product the top eigenvector of
            // q1 q1^T + q2 q2^T is (q1 + q2) / |q1 + q2|: half of the angle, about the same axis
            const mid = [0, 0, Math.sin(Math.PI / 8), Math.cos(Math.PI / 8)];
            close(averageQuaternions([q(0, 0, 0, 1), q(0, 0, s45, s45)]).toArray(), mid);
            close(averageQuaternions([q(0, 0, 0, 1), q(0, 0, -s45, -s45)]).toArray(), mid); // -q is the same rotation
            close(averageQuaternions([q(0, 0, 0, 2), q(0, 0, 3 * s45, 3 * s45)]).toArray(), mid); // lengths do not weigh
            close(averageQuaternions([q(0, 0, 0, 1), q(0, 0, s45, s45)], [2, 2]).toArray(), mid);
        });

        it('weights pull the mean: yaws 0 and 90 degrees weighted 1 and 3', () => {
            // in the (z, w) plane M = 1 * (0,1)(0,1)^T + 3 * (s,s)(s,s)^T = [[1.5, 1.5], [1.5, 2.5]]:
            // largest eigenvalue 2 + sqrt(2.5), eigenvector (1.5, 0.5 + sqrt(2.5))
            const e = [1.5, 0.5 + Math.sqrt(2.5)];
            const n = Math.hypot(e[0], e[1]);
            close(averageQuaternions([q(0, 0, 0, 1), q(0, 0, s45, s45)], [1, 3]).toArray(), [0, 0, e[0] / n, e[1] / n]);
            // the other way round the mean moves towards the identity: (1.5, 0.5 + sqrt 2.5) swapped to w and z
            const back = averageQuaternions([q(0, 0, s45, s45), q(0, 0, 0, 1)], [1, 3]);
            // M = [[0.5, 0.5], [0.5, 3.5]] in (z, w): eigenvalue 2 + sqrt(2.5), eigenvector (0.5, 1.5 + sqrt(2.5))
            const f = [0.5, 1.5 + Math.sqrt(2.5)];
            const m = Math.hypot(f[0], f[1]);
            close(back.toArray(), [0, 0, f[0] / m, f[1] / m]);
        });

        it('the result has the sign of the first quaternion', () => {
            close(averageQuaternions([q(0, 0, 0, -1), q(0, 0, 0, -1)]).toArray(), [0, 0, 0, -1]);
            close(averageQuaternions([q(0, 0, 0, 1), q(0, 0, 0, 1)]).toArray(), [0, 0, 0, 1]);
            close(averageQuaternions([q(0, 0, -s45, -s45), q(0, 0, 0, 1)]).toArray(), [
                0,
                0,
                -Math.sin(Math.PI / 8),
                -Math.cos(Math.PI / 8),
            ]);
        });

        it('the sign of the first quaternion that is not orthogonal to the mean', () => {
            // weights 0, 1, 0: M = (1,0,0,0)(1,0,0,0)^T, whose top eigenvector is +-(1,0,0,0); the first
            // quaternion (the identity) is orthogonal to it, so the second (-1,0,0,0) gives the sign,
            // and the third (1,0,0,0) is not looked at
            const avg = averageQuaternions([q(0, 0, 0, 1), q(-1, 0, 0, 0), q(1, 0, 0, 0)], [0, 1, 0]);
            expect(avg.toArray().map((v) => v + 0)).to.deep.equal([-1, 0, 0, 0]); // + 0: -0 as 0
            const flipped = averageQuaternions([q(0, 0, 0, 1), q(1, 0, 0, 0), q(-1, 0, 0, 0)], [0, 1, 0]);
            expect(flipped.toArray().map((v) => v + 0)).to.deep.equal([1, 0, 0, 0]);
        });

        it('without a positive weight the mean is the identity', () => {
            // M = 0: every vector is an eigenvector of the eigenvalue 0, none is a mean
            expect(averageQuaternions([q(0, 0, 0, 1), q(0, 0, 1, 0)], [0, 0]).toArray()).to.deep.equal([0, 0, 0, 1]);
            expect(averageQuaternions([q(0, 0, s45, s45), q(1, 0, 0, 0)], [-1, -2]).toArray()).to.deep.equal([0, 0, 0, 1]);
        });

        it('the largest eigenvalue is found on every axis', () => {
            close(averageQuaternions([q(1, 0, 0, 0), q(1, 0, 0, 0)]).toArray(), [1, 0, 0, 0]);
            close(averageQuaternions([q(0, 1, 0, 0), q(0, -1, 0, 0)]).toArray(), [0, 1, 0, 0]);
            close(averageQuaternions([q(0, 0, -1, 0), q(0, 0, 1, 0)]).toArray(), [0, 0, -1, 0]);
            // 180 degrees about x and about y with equal weights: M = diag(1, 1, 0, 0) has two equal
            // largest eigenvalues, and the first axis is taken
            close(averageQuaternions([q(1, 0, 0, 0), q(0, 1, 0, 0)], [1, 1]).toArray(), [1, 0, 0, 0]);
            // three times about y against once about x: M = diag(1, 3, 0, 0), so about y
            close(averageQuaternions([q(0, 1, 0, 0), q(1, 0, 0, 0)], [3, 1]).toArray(), [0, 1, 0, 0]);
        });

        it('about the x axis too: rolls of 0 and 90 degrees average to 45', () => {
            close(averageQuaternions([q(0, 0, 0, 1), q(s45, 0, 0, s45)]).toArray(), [Math.sin(Math.PI / 8), 0, 0, Math.cos(Math.PI / 8)]);
        });

        it('a zero quaternion adds nothing', () => {
            close(averageQuaternions([q(0, 0, s45, s45), q(0, 0, 0, 0)]).toArray(), [0, 0, s45, s45]);
        });
    });

    describe('fitSimilarity2D', () => {
        it('the documented example: a quarter turn, scale 2, offset (5, 5)', () => {
            const t = fitSimilarity2D(
                [
                    { x: 0, y: 0 },
                    { x: 1, y: 0 },
                ],
                [
                    { x: 5, y: 5 },
                    { x: 5, y: 7 },
                ],
            );
            expect(t.rotation).to.be.closeTo(Math.PI / 2, 1e-12);
            expect(t.scale).to.be.closeTo(2, 1e-12);
            expect(t.tx).to.be.closeTo(5, 1e-12);
            expect(t.ty).to.be.closeTo(5, 1e-12);
            expect(t.rms).to.be.closeTo(0, 1e-12);
        });

        it('recovers an exact transform of four points off the origin', () => {
            // target = 0.5 R(-60 degrees) source + (3, -1)
            const rot = -Math.PI / 3,
                sc = 0.5,
                c = Math.cos(rot) * sc,
                s = Math.sin(rot) * sc;
            const source = [
                { x: 2, y: 1 },
                { x: 4, y: 1 },
                { x: 2, y: 5 },
                { x: 7, y: 3 },
            ];
            const target = source.map((p) => ({ x: c * p.x - s * p.y + 3, y: s * p.x + c * p.y - 1 }));
            const t = fitSimilarity2D(source, target);
            expect(t.rotation).to.be.closeTo(rot, 1e-12);
            expect(t.scale).to.be.closeTo(sc, 1e-12);
            expect(t.tx).to.be.closeTo(3, 1e-12);
            expect(t.ty).to.be.closeTo(-1, 1e-12);
            expect(t.rms).to.be.closeTo(0, 1e-12);
        });

        it('the least-squares fit of points that do not match exactly, with its rms', () => {
            // source (0,0), (1,0), (2,0); target (0,0), (1,1), (2,0). Centroids (1, 0) and (1, 1/3);
            // a = sum(x u + y v) = 2, b = sum(x v - y u) = 0, ss = 2: rotation 0, scale 1, offset (0, 1/3).
            // The fitted points (0,1/3), (1,1/3), (2,1/3) miss by 1/3, 2/3, 1/3: rms = sqrt(6/9 / 3)
            const t = fitSimilarity2D(
                [
                    { x: 0, y: 0 },
                    { x: 1, y: 0 },
                    { x: 2, y: 0 },
                ],
                [
                    { x: 0, y: 0 },
                    { x: 1, y: 1 },
                    { x: 2, y: 0 },
                ],
            );
            expect(t.rotation).to.equal(0);
            expect(t.scale).to.be.closeTo(1, 1e-12);
            expect(t.tx).to.be.closeTo(0, 1e-12);
            expect(t.ty).to.be.closeTo(1 / 3, 1e-12);
            expect(t.rms).to.be.closeTo(Math.sqrt(2) / 3, 1e-12);
        });

        it('uses as many pairs as the shorter list; needs two pairs of distinct source points', () => {
            const t = fitSimilarity2D(
                [
                    { x: 0, y: 0 },
                    { x: 1, y: 0 },
                    { x: 100, y: 100 },
                ],
                [
                    { x: 1, y: 1 },
                    { x: 2, y: 1 },
                ],
            );
            expect([t.rotation, +t.scale.toFixed(12), +t.tx.toFixed(12), +t.ty.toFixed(12), +t.rms.toFixed(12)]).to.deep.equal([
                0, 1, 1, 1, 0,
            ]);
            expect(() => fitSimilarity2D([{ x: 0, y: 0 }], [{ x: 1, y: 1 }])).to.throw(
                RangeError,
                'fitSimilarity2D needs at least 2 point pairs (got 1)',
            );
            expect(() =>
                fitSimilarity2D(
                    [
                        { x: 1, y: 1 },
                        { x: 1, y: 1 },
                    ],
                    [
                        { x: 0, y: 0 },
                        { x: 1, y: 0 },
                    ],
                ),
            ).to.throw(RangeError, 'fitSimilarity2D needs at least 2 distinct source points');
        });
    });
});

import { expect } from 'chai';
import {
    Absolute2DPosition,
    DataFrame,
    DataObject,
    InvalidValueError,
    PathLossCalibration,
    RelativeDistance,
    RelativeRSSI,
    RelativeRSSIProcessing,
} from '../../src';
import { harness } from './helpers';

/** `count` samples of each of the (distance, rssi) pairs. */
const repeat = (pairs: [number, number][], count: number) =>
    pairs.flatMap(([distance, rssi]) => Array.from({ length: count }, () => ({ distance, rssi })));

describe('path-loss fits and RSSI ranging, exactly', () => {
    describe('the least-squares fit of rssi = A - 10 n log10(d)', () => {
        it('A, n and the residual standard deviation sqrt(ss / (count - 2)); non-finite samples are skipped', () => {
            // at 1 m: -40 and -42 (mean -41); at 10 m: -60 and -62 (mean -61): A = -41, n = 2, residuals ±1: sqrt(4 / 2)
            const samples = [
                { distance: 1, rssi: -40 },
                { distance: 1, rssi: -42 },
                { distance: 10, rssi: -60 },
                { distance: 10, rssi: -62 },
                { distance: 10, rssi: NaN },
                { distance: Infinity, rssi: -70 },
            ];
            for (const fit of [PathLossCalibration.fit(samples), RelativeRSSIProcessing.fitPathLoss(samples)]) {
                expect(fit.calibratedRSSI).to.be.closeTo(-41, 1e-12);
                expect(fit.environmentFactor).to.be.closeTo(2, 1e-12);
                expect(fit.stdDev).to.be.closeTo(Math.SQRT2, 1e-12);
                expect(fit.count).to.equal(4);
            }
        });

        it('two samples at two distances suffice; one distance, or distances too close, throw errors that name the caller', () => {
            const two = PathLossCalibration.fit([
                { distance: 1, rssi: -40 },
                { distance: 10, rssi: -60 },
            ]);
            expect(two.environmentFactor).to.be.closeTo(2, 1e-12);
            expect(two.stdDev).to.equal(0);
            const one = [
                { distance: 3, rssi: -50 },
                { distance: 3, rssi: -52 },
            ];
            expect(() => PathLossCalibration.fit(one)).to.throw(
                InvalidValueError,
                'the path-loss fit needs samples at two or more distinct distances',
            );
            expect(() => RelativeRSSIProcessing.fitPathLoss(one)).to.throw(
                InvalidValueError,
                'fitPathLoss needs samples at two or more distinct distances',
            );
            // x = -10 log10(d) 1.41421356e-6 apart: the determinant (Δx)² = 2e-12 is below 1e-12 n² = 4e-12
            const close = [
                { distance: 1, rssi: -50 },
                { distance: Math.pow(10, 1.41421356e-7), rssi: -51 },
            ];
            expect(() => PathLossCalibration.fit(close)).to.throw(InvalidValueError);
        });

        it('fitFixedExponent: A is the mean of rssi + 10 n log10(max(d, minDistance)), skipping non-finite samples', () => {
            // n = 2: -60 + 0, -70 + 20, -85 + 40 at 1, 10 and 100 m (0.01 m is fitted at 0.1 m: -40 - 20)
            const fit = PathLossCalibration.fitFixedExponent(
                [
                    { distance: 1, rssi: -60 },
                    { distance: 10, rssi: -70 },
                    { distance: 100, rssi: -85 },
                    { distance: 0.01, rssi: -40 },
                    { distance: NaN, rssi: -1 },
                    { distance: 1, rssi: Infinity },
                ],
                2,
            );
            const ys = [-60, -50, -45, -60];
            const A = ys.reduce((a, b) => a + b, 0) / 4;
            expect(fit.calibratedRSSI).to.be.closeTo(A, 1e-12);
            expect(fit.environmentFactor).to.equal(2);
            expect(fit.stdDev).to.be.closeTo(Math.sqrt(ys.reduce((s, y) => s + (y - A) ** 2, 0) / 3), 1e-12);
            expect(fit.count).to.equal(4);
            expect(() => PathLossCalibration.fitFixedExponent([{ distance: NaN, rssi: -60 }], 2)).to.throw(
                InvalidValueError,
                'fitFixedExponent needs at least one finite sample',
            );
        });
    });

    describe('fitPerReference', () => {
        // n exactly 2 (A = -40 dBm): -40 at 1 m, -60 at 10 m; n exactly 6: -40 and -100
        const n2 = repeat(
            [
                [1, -40],
                [10, -60],
            ],
            15,
        );
        const n6 = repeat(
            [
                [1, -40],
                [10, -100],
            ],
            15,
        );

        it('an exponent on either bound of the range is in range', () => {
            for (const exponentRange of [
                [2, 5],
                [1.5, 2],
                [2, 2],
            ] as [number, number][]) {
                const b = PathLossCalibration.fitPerReference(new Map([['b', n2]]), { exponentRange }).references.get('b')!;
                expect(b.source).to.equal('reference');
                expect(b.environmentFactor).to.equal(2);
            }
        });

        it('an exponent above the range: the global fit by default and with outOfRange global, its own clamped fit with clamp', () => {
            const samples = new Map([
                ['a', n2],
                ['b', n6],
            ]);
            for (const outOfRange of [undefined, 'global'] as const) {
                const { global, references } = PathLossCalibration.fitPerReference(samples, { outOfRange });
                const b = references.get('b')!;
                expect(b.source).to.equal('global');
                expect(b.reason).to.equal('out-of-range');
                expect(b.unconstrained!.environmentFactor).to.be.closeTo(6, 1e-12);
                expect(b.environmentFactor).to.equal(global.environmentFactor);
            }
            const clamped = PathLossCalibration.fitPerReference(samples, { outOfRange: 'clamp' }).references.get('b')!;
            expect(clamped.source).to.equal('clamped');
            expect(clamped.reason).to.equal('out-of-range');
            expect(clamped.environmentFactor).to.equal(5);
            // A is the mean of rssi + 50 log10(d): (-40 + 0 - 100 + 50) / 2 = -45
            expect(clamped.calibratedRSSI).to.be.closeTo(-45, 1e-12);
        });

        it('counts only finite samples against minSamples; one distance only gives the global fit', () => {
            const short = [...n2.slice(1), { distance: 1, rssi: NaN }]; // 29 finite of 30
            const flat = repeat([[3, -50]], 30);
            const { references } = PathLossCalibration.fitPerReference(
                new Map([
                    ['a', n2],
                    ['short', short],
                    ['flat', flat],
                ]),
            );
            expect(references.get('short')!.reason).to.equal('too-few-samples');
            expect(references.get('flat')!.source).to.equal('global');
            expect(references.get('flat')!.reason).to.equal('too-few-samples');
            expect(references.get('a')!.source).to.equal('reference');
        });

        it('minDistance: nearer samples are fitted at it', () => {
            // -40 at 0.5 m fitted at 1 m, -60 at 10 m: n = 2, A = -40
            const b = PathLossCalibration.fitPerReference(
                new Map([
                    [
                        'b',
                        repeat(
                            [
                                [0.5, -40],
                                [10, -60],
                            ],
                            15,
                        ),
                    ],
                ]),
                { minDistance: 1 },
            ).references.get('b')!;
            expect(b.environmentFactor).to.be.closeTo(2, 1e-12);
            expect(b.calibratedRSSI).to.be.closeTo(-40, 1e-12);
        });

        it('invalid ranges and policies are InvalidValueErrors', () => {
            const samples = new Map([['a', n2]]);
            expect(() => PathLossCalibration.fitPerReference(samples, { exponentRange: [3, 2] })).to.throw(
                InvalidValueError,
                'invalid exponentRange [3, 2]: needs 0 < min <= max',
            );
            expect(() => PathLossCalibration.fitPerReference(samples, { outOfRange: 'bogus' as 'clamp' })).to.throw(
                InvalidValueError,
                `invalid outOfRange "bogus": 'global' or 'clamp'`,
            );
        });
    });

    describe('RelativeRSSIProcessing', () => {
        it('the defaults of the static model: A = -59 dBm, n = 2', () => {
            expect(RelativeRSSIProcessing.distance(-79)).to.be.closeTo(10, 1e-12);
            expect(RelativeRSSIProcessing.rssi(10)).to.be.closeTo(-79, 1e-12);
        });

        function rssiFrame(rssi: number, reference: DataObject): DataFrame {
            const phone = new DataObject('phone');
            phone.addRelativePosition(new RelativeRSSI(reference.uid, rssi));
            return new DataFrame(phone).addObject(reference);
        }
        const distanceOf = (frame: DataFrame) => frame.source!.getRelativePosition<RelativeDistance>('b', RelativeDistance);

        it('the environmentFactor option; a reference factor of 0 or below is not used', async () => {
            // A = -59, n = 3: -79 dBm is 10^(20 / 30) m
            const { push } = await harness(new RelativeRSSIProcessing({ environmentFactor: 3 }));
            for (const factor of [undefined, 0, -1]) {
                const b = new DataObject('b').setPosition(new Absolute2DPosition(0, 0));
                if (factor !== undefined) (b as DataObject & { environmentFactor: number }).environmentFactor = factor;
                const d = distanceOf((await push(rssiFrame(-79, b)))!)!;
                expect(d.referenceValue).to.be.closeTo(Math.pow(10, 20 / 30), 1e-12);
            }
        });

        it('a NaN RSSI is skipped with a warning (cause invalid-rssi)', async () => {
            const node = new (class extends RelativeRSSIProcessing {
                public causes = () => Array.from(this.warned);
            })();
            const { push, warnings } = await harness(node);
            const out = (await push(rssiFrame(NaN, new DataObject('b').setPosition(new Absolute2DPosition(0, 0)))))!;
            expect(distanceOf(out)).to.equal(undefined);
            expect(warnings[0]).to.contain('ignoring an invalid RSSI NaN from "b"');
            expect(node.causes()).to.deep.equal(['invalid-rssi']);
        });

        it('an RSSI so weak that the distance overflows gives no distance', async () => {
            const { push } = await harness(new RelativeRSSIProcessing());
            const out = (await push(rssiFrame(-1e4, new DataObject('b').setPosition(new Absolute2DPosition(0, 0)))))!;
            expect(distanceOf(out)).to.equal(undefined);
        });
    });
});

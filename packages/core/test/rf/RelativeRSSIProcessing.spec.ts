import { expect } from 'chai';
import {
    PathLossCalibration,
    Absolute2DPosition,
    DataFrame,
    DataObject,
    LengthUnit,
    MultilaterationNode,
    RelativeDistance,
    RelativeRSSI,
    RelativeRSSIProcessing,
    ModelBuilder,
    CallbackSinkNode,
    DataSerializer,
    InvalidValueError,
} from '../../src';
import { harness, Random } from './helpers';

class Beacon extends DataObject {
    public calibratedRSSI?: number;
    public environmentFactor?: number;
}

describe('RelativeRSSIProcessing', () => {
    it('log-distance path loss: d = 10^((A - rssi) / (10 n))', () => {
        expect(RelativeRSSIProcessing.distance(-59, -59, 2)).to.equal(1);
        expect(RelativeRSSIProcessing.distance(-79, -59, 2)).to.be.closeTo(10, 1e-12);
        expect(RelativeRSSIProcessing.distance(-99, -59, 2)).to.be.closeTo(100, 1e-10);
        expect(RelativeRSSIProcessing.distance(-89, -59, 3)).to.be.closeTo(10, 1e-12);
        expect(RelativeRSSIProcessing.distance(-65, -59, 2)).to.be.closeTo(1.9952623149688795, 1e-12);
        expect(RelativeRSSIProcessing.distance(-50, -59, 2)).to.be.closeTo(0.35481338923357547, 1e-12);
        expect(RelativeRSSIProcessing.rssi(10, -59, 2)).to.be.closeTo(-79, 1e-12);
        // sigma_d = d ln(10) sigma / (10 n): 10 m, 4 dB, n = 2 -> 4.60517 m
        expect(RelativeRSSIProcessing.distanceStdDev(10, 4, 2)).to.be.closeTo(4.605170185988092, 1e-12);
        expect(RelativeRSSIProcessing.distanceStdDev(1, 4, 2)).to.be.closeTo(0.4605170185988092, 1e-12);
    });

    it('adds a RelativeDistance per RSSI, with the per-reference calibratedRSSI / environmentFactor when present', async () => {
        const { model, push, warnings } = await harness(
            new RelativeRSSIProcessing({ calibratedRSSI: -60, environmentFactor: 2, rssiStdDev: 2 }),
        );
        const phone = new DataObject('phone');
        phone.addRelativePosition(new RelativeRSSI('plain', -80));
        phone.addRelativePosition(new RelativeRSSI('calibrated', -80));
        phone.addRelativePosition(new RelativeRSSI('stored', -75));
        phone.addRelativePosition(new RelativeRSSI('broken', NaN));
        const calibrated = new Beacon('calibrated');
        calibrated.calibratedRSSI = -70;
        calibrated.environmentFactor = 2.5;
        const frame = new DataFrame(phone).addObject(calibrated);
        // 'stored' is only in the DataObjectService
        const stored = new Beacon('stored');
        stored.calibratedRSSI = -55;
        await model.findDataService(DataObject)!.insert('stored', stored);
        const out = await push(frame);
        const d = (uid: string) => out!.source!.getRelativePosition<RelativeDistance>(uid, RelativeDistance)!;
        expect(d('plain').referenceValue).to.be.closeTo(10, 1e-12); // (-60 + 80) / 20
        expect(d('calibrated').referenceValue).to.be.closeTo(Math.pow(10, 10 / 25), 1e-12); // 2.5119 m
        expect(d('stored').referenceValue).to.be.closeTo(10, 1e-12); // (-55 + 75) / 20
        expect(d('broken')).to.equal(undefined);
        expect(d('plain').accuracy.valueOf()).to.be.closeTo((10 * Math.LN10 * 2) / 20, 1e-12); // 2.3026 m
        expect(d('plain').unit).to.equal(LengthUnit.METER);
        expect(warnings).to.have.length(1);
        expect(warnings[0]).to.match(/invalid RSSI NaN/);
        await push(new DataFrame(new DataObject('nothing'))); // no RSSI: nothing to do, no warning
        expect(warnings).to.have.length(1);
    });

    it('fitPathLoss recovers A and n from calibration samples (the offline stage)', () => {
        const rng = new Random(3);
        const exact = [1, 2, 3, 5, 8].map((d) => ({ distance: d, rssi: RelativeRSSIProcessing.rssi(d, -62, 2.4) }));
        const fit = RelativeRSSIProcessing.fitPathLoss(exact);
        expect(fit.calibratedRSSI).to.be.closeTo(-62, 1e-9);
        expect(fit.environmentFactor).to.be.closeTo(2.4, 1e-9);
        expect(fit.stdDev).to.be.closeTo(0, 1e-9);
        const noisy = Array.from({ length: 5000 }, () => {
            const d = rng.uniform(0.5, 15);
            return { distance: d, rssi: RelativeRSSIProcessing.rssi(d, -62, 2.4) + rng.gaussian(4) };
        });
        const f2 = RelativeRSSIProcessing.fitPathLoss(noisy);
        expect(f2.calibratedRSSI).to.be.closeTo(-62, 0.5);
        expect(f2.environmentFactor).to.be.closeTo(2.4, 0.1);
        expect(f2.stdDev).to.be.closeTo(4, 0.2);
        expect(() => RelativeRSSIProcessing.fitPathLoss([{ distance: 1, rssi: -60 }])).to.throw(InvalidValueError);
    });

    describe('PathLossCalibration.fitPerReference: a physical fit per reference', () => {
        // 40 noise-free samples at 1..40 m of a reference with A = -60 dBm, n = 2.7
        const exact = (A: number, n: number, count: number, from = 1) =>
            Array.from({ length: count }, (_, i) => ({ distance: from + i, rssi: RelativeRSSIProcessing.rssi(from + i, A, n) }));

        it('recovers a known exponent 2.7 from a reference with enough samples', () => {
            const { global, references } = PathLossCalibration.fitPerReference(new Map([['b1', exact(-60, 2.7, 40)]]));
            const b1 = references.get('b1')!;
            expect(b1.source).to.equal('reference');
            expect(b1.environmentFactor).to.be.closeTo(2.7, 1e-9);
            expect(b1.calibratedRSSI).to.be.closeTo(-60, 1e-9);
            expect(b1.count).to.equal(40);
            expect(global.clamped).to.equal(false);
            expect(global.environmentFactor).to.be.closeTo(2.7, 1e-9);
        });

        it('a reference with fewer than minSamples samples gets the global fit', () => {
            // b1 and b2 follow A = -60, n = 2.7 (80 samples); b3 has 5 samples of n = 4 and A = -50
            const { global, references } = PathLossCalibration.fitPerReference(
                new Map([
                    ['b1', exact(-60, 2.7, 40)],
                    ['b2', exact(-60, 2.7, 40, 2)],
                    ['b3', exact(-50, 4, 5)],
                ]),
                { minSamples: 30 },
            );
            const b3 = references.get('b3')!;
            expect(b3.source).to.equal('global');
            expect(b3.reason).to.equal('too-few-samples');
            expect(b3.environmentFactor).to.equal(global.environmentFactor);
            expect(b3.calibratedRSSI).to.equal(global.calibratedRSSI);
            expect(references.get('b1')!.environmentFactor).to.be.closeTo(2.7, 1e-9);
            // the pooled fit of 85 samples (in range, pulled a little by b3): n = 2.8607, A = -57.849 dBm
            expect(global.environmentFactor).to.be.closeTo(2.860654800087639, 1e-9);
            expect(global.calibratedRSSI).to.be.closeTo(-57.8488626098538, 1e-9);
            expect(global.count).to.equal(85);
        });

        it('a data set whose unconstrained fit is negative gets an exponent in range', () => {
            // RSSI rising with distance: rssi = -70 + 10 log10(d), i.e. n = -1 (30 samples at 1, 10, 100 m)
            const rising = [1, 10, 100].flatMap((d) => Array.from({ length: 10 }, () => ({ distance: d, rssi: -70 + 10 * Math.log10(d) })));
            expect(RelativeRSSIProcessing.fitPathLoss(rising).environmentFactor).to.be.closeTo(-1, 1e-9);
            expect(PathLossCalibration.fit(rising).environmentFactor).to.be.closeTo(-1, 1e-9);
            const alone = PathLossCalibration.fitPerReference(new Map([['b1', rising]]));
            // the global fit is clamped to n = 1.5 and A refitted: mean(-70 + 15 log10 d + 10 log10 d) = mean(-70, -45, -20) = -45
            expect(alone.global.clamped).to.equal(true);
            expect(alone.global.environmentFactor).to.equal(1.5);
            expect(alone.global.calibratedRSSI).to.be.closeTo(-45, 1e-9);
            expect(alone.references.get('b1')!.environmentFactor).to.equal(1.5);
            expect(alone.references.get('b1')!.reason).to.equal('out-of-range');
            expect(alone.references.get('b1')!.unconstrained!.environmentFactor).to.be.closeTo(-1, 1e-9);
            // beside a physical reference, the negative one is replaced by the (in-range) global fit
            const mixed = PathLossCalibration.fitPerReference(
                new Map([
                    ['good', exact(-60, 2.7, 100)],
                    ['bad', rising],
                ]),
            );
            const bad = mixed.references.get('bad')!;
            expect(bad.source).to.equal('global');
            expect(bad.environmentFactor).to.equal(mixed.global.environmentFactor);
            expect(bad.environmentFactor).to.be.within(1.5, 5);
            expect(mixed.references.get('good')!.environmentFactor).to.be.closeTo(2.7, 1e-9);
            // or, with outOfRange: 'clamp', its own fit at n = 1.5: A = -45 as above
            const clamped = PathLossCalibration.fitPerReference(
                new Map([
                    ['good', exact(-60, 2.7, 100)],
                    ['bad', rising],
                ]),
                { outOfRange: 'clamp' },
            ).references.get('bad')!;
            expect(clamped.source).to.equal('clamped');
            expect(clamped.environmentFactor).to.equal(1.5);
            expect(clamped.calibratedRSSI).to.be.closeTo(-45, 1e-9);
            expect(() => PathLossCalibration.fitPerReference(new Map([['b1', rising]]), { exponentRange: [0, 5] })).to.throw(InvalidValueError);
        });
    });

    it('RSSI ranging followed by multilateration recovers the position with noise-free RSSI', async () => {
        const beacons = [
            [0, 0],
            [8, 0],
            [0, 6],
            [8, 6],
        ].map(([x, y], i) => new DataObject(`b${i}`).setPosition(new Absolute2DPosition(x, y)));
        const phone = new DataObject('phone');
        const truth = new Absolute2DPosition(2.5, 4);
        for (const b of beacons)
            phone.addRelativePosition(new RelativeRSSI(b.uid, RelativeRSSIProcessing.rssi(b.getPosition()!.distanceTo(truth), -59, 2)));
        const frame = new DataFrame(phone);
        beacons.forEach((b) => frame.addObject(b));
        let result: Absolute2DPosition | undefined;
        const model = await ModelBuilder.create()
            .from()
            .via(new RelativeRSSIProcessing())
            .via(new MultilaterationNode())
            .to(new CallbackSinkNode((f) => void (result = (f as DataFrame).source!.getPosition() as Absolute2DPosition)))
            .build();
        await model.push(frame);
        await model.whenIdle();
        expect(result!.x).to.be.closeTo(2.5, 1e-6);
        expect(result!.y).to.be.closeTo(4, 1e-6);
        await model.destroy();
    });

    it('RelativeRSSI serialises with its own type name', () => {
        const json = DataSerializer.serialize(new RelativeRSSI('b', -70)) as any;
        expect(json.__type).to.equal('RelativeRSSI');
        const back = DataSerializer.deserialize(json) as RelativeRSSI;
        expect(back).to.be.instanceOf(RelativeRSSI);
        expect(back.rssi).to.equal(-70);
        expect(back.referenceObjectUID).to.equal('b');
    });
});

import { expect } from 'chai';
import {
    FrameMergeNode,
    ObjectMergeNode,
    SourceMergeNode,
    MergeShape,
    MergeNode,
    FrameCloneNode,
    CloneNode,
    FrameDelayNode,
    DelayNode,
    PropertyFilterProcessingNode,
    PropertyFilterNode,
    RelativeAngularVelocity,
    RelativeLinearVelocity,
    AngularVelocity,
    LinearVelocity,
    MemoryQueryEvaluator,
    UUID,
    cloneDeep,
    deepClone,
    TemperatureUnit,
    Unit,
    DataSerializer,
    DataObject,
    DataFrame,
    InvalidValueError,
    generateUUID,
    RelativeDistance,
} from '../../src';
import { positioned } from '../shapes/helpers';
import { mergeModel } from './helpers';


describe('compat (upstream 1.x names)', () => {
    it('renamed classes are the same classes', () => {
        expect(FrameCloneNode).to.equal(CloneNode);
        expect(FrameDelayNode).to.equal(DelayNode);
        expect(PropertyFilterProcessingNode).to.equal(PropertyFilterNode);
        expect(MergeShape).to.equal(FrameMergeNode);
        expect(cloneDeep).to.equal(deepClone);
        expect(new FrameMergeNode(() => 1)).to.be.instanceOf(MergeNode);
    });

    it('FrameMergeNode merges the frames with the same merge key: (0,0) and (4,0) at accuracy 1 give (2,0)', async () => {
        const { model, time, out } = await mergeModel(
            new FrameMergeNode(
                (f: DataFrame) => f.source!.uid,
                (_f, o) => o.sourceNode,
                { timeout: 50, maxCount: 2 },
            ),
        );
        await model.findNodeByName('a')!.push(positioned('obj', 0, 0, 1, 0));
        await model.findNodeByName('b')!.push(positioned('other', 9, 9, 1, 0));
        await model.findNodeByName('b')!.push(positioned('obj', 4, 0, 1, 0));
        await model.whenIdle();
        // 'obj' is complete with two contributors (maxCount); 'other' waits for its timeout
        expect(out.map((f) => f.source!.uid)).to.eql(['obj']);
        expect(out[0].source!.position!.toVector3().x).to.be.closeTo(2, 1e-12);
        await time.advance(50);
        await model.whenIdle();
        expect(out.map((f) => f.source!.uid)).to.eql(['obj', 'other']);
        expect(out[1].source!.position!.toVector3().x).to.equal(9);
        await model.destroy();
    });

    it('ObjectMergeNode and SourceMergeNode group by the source uid', async () => {
        for (const node of [new ObjectMergeNode(), new SourceMergeNode(100)]) {
            const { model, out } = await mergeModel(node);
            await model.findNodeByName('a')!.push(positioned('obj', 1, 1, 1, 0));
            await model.findNodeByName('b')!.push(positioned('obj', 3, 5, 1, 0));
            await model.whenIdle();
            expect(out).to.have.length(1);
            expect(out[0].source!.position!.toVector3().toArray()).to.eql([2, 3, 0]);
            await model.destroy();
        }
    });

    it("ObjectMergeNode with an objectFilter merges the selected objects of frames from different sources (upstream's scanner merge)", async () => {
        // each beacon's frame has the beacon as source and the phone with one range; the phone is merged
        const node = new ObjectMergeNode((f: DataFrame) => f.source!.uid, {
            objectFilter: (o: DataObject, f?: DataFrame) => o.uid !== f!.source!.uid,
            timeout: 100,
        });
        const { model, out } = await mergeModel(node);
        const scan = (beacon: string, range: number): DataFrame => {
            const phone = new DataObject('phone');
            phone.addRelativePosition(new RelativeDistance(beacon, range));
            const f = new DataFrame(new DataObject(beacon));
            f.addObject(phone);
            return f;
        };
        await model.findNodeByName('a')!.push(scan('beacon-a', 1.5));
        expect(out).to.have.length(0);
        await model.findNodeByName('b')!.push(scan('beacon-b', 2.5));
        await model.whenIdle();
        expect(out).to.have.length(1);
        const phone = out[0].getObjectByUID('phone')!;
        expect(phone.getRelativePositions().map((r) => [r.referenceObjectUID, r.referenceValue])).to.have.deep.members([
            ['beacon-a', 1.5],
            ['beacon-b', 2.5],
        ]);
        await model.destroy();
    });

    it('FrameMergeNode without a merge key function is a typed error', () => {
        expect(() => new FrameMergeNode(undefined as any)).to.throw(InvalidValueError, /merge key function/);
    });

    it('RelativeAngularVelocity and RelativeLinearVelocity round-trip through the serializer', () => {
        const w = new RelativeAngularVelocity('beacon', new AngularVelocity(0, 0, 0.5));
        const back = DataSerializer.deserialize<RelativeAngularVelocity>(DataSerializer.serialize(w));
        expect(back).to.be.instanceOf(RelativeAngularVelocity);
        expect(back.referenceValue).to.be.instanceOf(AngularVelocity);
        expect(back.referenceValue.z).to.equal(0.5);
        expect(back.referenceObjectUID).to.equal('beacon');
        const v = DataSerializer.deserialize<RelativeLinearVelocity>(
            DataSerializer.serialize(new RelativeLinearVelocity('b', new LinearVelocity(1.5, 0, 0))),
        );
        expect(v.referenceValue).to.be.instanceOf(LinearVelocity);
        expect(v.referenceValue.x).to.equal(1.5);
    });

    it('MemoryQueryEvaluator.evaluate is matchesQuery', () => {
        const a = new DataObject('a', 'Maxim');
        expect(MemoryQueryEvaluator.evaluate(a, { displayName: 'Maxim' })).to.equal(true);
        expect(MemoryQueryEvaluator.evaluate(a, { displayName: 'Beat' })).to.equal(false);
    });

    it('UUID parses RFC 4122 strings and returns undefined for anything else', () => {
        const s = generateUUID();
        expect(UUID.fromString(s)!.toString()).to.equal(s);
        expect(UUID.fromString(s.toUpperCase())!.toString()).to.equal(s);
        expect(UUID.fromString('Maxim Van de Wynckel')).to.equal(undefined);
        expect(UUID.fromString('123e4567-e89b-12d3-a456-42661417400')).to.equal(undefined); // one digit short
        expect(UUID.generate().toString()).to.match(/^[0-9a-f-]{36}$/);
    });

    it("TemperatureUnit.CELCIUS and the alias 'celcius' are CELSIUS (no unit is named 'celcius')", () => {
        expect(TemperatureUnit.CELCIUS).to.equal(TemperatureUnit.CELSIUS);
        expect(Unit.findByName('celcius')).to.equal(TemperatureUnit.CELSIUS);
        expect(Unit.findByName('celcius', 'length')).to.equal(undefined);
        expect(TemperatureUnit.CELSIUS.name).to.equal('celsius');
    });

    it('TemperatureUnit.RANKINE: 491.67 °R is 0 °C, 0 °R is 0 K', () => {
        expect(TemperatureUnit.RANKINE.convert(491.67, TemperatureUnit.CELSIUS)).to.be.closeTo(0, 1e-9);
        expect(TemperatureUnit.RANKINE.convert(0, TemperatureUnit.KELVIN)).to.equal(0);
        expect(TemperatureUnit.FAHRENHEIT.convert(32, TemperatureUnit.RANKINE)).to.be.closeTo(491.67, 1e-9);
    });
});

describe('compat: TimeService.initialize', () => {
    let saved: any;
    beforeEach(() => (saved = (require('../../src') as any).TimeService.default));
    afterEach(() => ((require('../../src') as any).TimeService.default = saved));

    it('sets the process default clock to a wall clock in the unit, milliseconds by default', () => {
        const { TimeService, TimeUnit, InvalidValueError } = require('../../src');
        const ms = TimeService.initialize();
        expect(TimeService.default).to.equal(ms);
        expect(ms.unit).to.equal(TimeUnit.MILLISECOND);
        expect(Math.abs(TimeService.now() - Date.now())).to.be.below(1000);
        const s = TimeService.initialize(TimeUnit.SECOND);
        expect(s.unit).to.equal(TimeUnit.SECOND);
        expect(Math.abs(TimeService.now() - Date.now() / 1000)).to.be.below(1);
        expect(() => TimeService.initialize('ms')).to.throw(InvalidValueError, /TimeUnit/);
    });
});

import { expect } from 'chai';
import {
    AngleUnit,
    CallbackNode,
    DataFrame,
    DataObject,
    DataObjectService,
    DataSerializer,
    DataServiceProxy,
    DeserializationError,
    FrameMergeNode,
    InvalidValueError,
    LengthUnit,
    MemoryDataService,
    ModelBuilder,
    ObjectMergeNode,
    ReferenceSpace,
    RelativeAngularVelocity,
    RelativeLinearVelocity,
    SensorObject,
    SerializableMember,
    SerializableMemberFunction,
    SerializableObject,
    SerializationError,
    Service,
    SourceMergeNode,
    TimeService,
    TimeUnit,
    UUID,
    generateUUID,
} from '../../src';
import { positioned } from '../shapes/helpers';
import { mergeModel } from './helpers';


@SerializableObject({ name: 'CompatRule' })
class Rule {
    @SerializableMember({ type: Number })
    public limit = 2;
    @SerializableMemberFunction()
    public test = (x: number) => x > this.limit;
}

describe('compat (upstream 1.x names): behaviour behind the old names', () => {
    describe('merge nodes', () => {
        it('FrameMergeNode: one slot per pushing node by default; `expected` (the new name of maxCount) completes a group', async () => {
            const { model, out } = await mergeModel(
                new FrameMergeNode((f: DataFrame) => f.source!.uid, undefined, { timeout: 50, expected: 2 }),
            );
            await model.findNodeByName('a')!.push(positioned('obj', 0, 0, 1, 0));
            await model.findNodeByName('b')!.push(positioned('obj', 4, 0, 1, 0));
            await model.whenIdle();
            expect(out).to.have.length(1);
            expect(out[0].source!.position!.toVector3().x).to.be.closeTo(2, 1e-12);
            await model.destroy();
            // one contributor completes a group of expected 1 at once
            const one = await mergeModel(new FrameMergeNode((f: DataFrame) => f.source!.uid, undefined, { timeout: 50, expected: 1 }));
            await one.model.findNodeByName('a')!.push(positioned('obj', 3, 0, 1, 0));
            await one.model.whenIdle();
            expect(one.out).to.have.length(1);
            await one.model.destroy();
        });

        it('a frame whose merge key is null or undefined passes on at once, unchanged', async () => {
            for (const key of [null, undefined]) {
                const { model, out } = await mergeModel(new FrameMergeNode(() => key, undefined, { timeout: 50, maxCount: 2 }));
                const frame = positioned('obj', 3, 0, 1, 0);
                await model.findNodeByName('a')!.push(frame);
                await model.whenIdle();
                expect(out).to.deep.equal([frame]);
                await model.destroy();
            }
        });

        it('ObjectMergeNode and SourceMergeNode pass a frame without a source on at once', async () => {
            for (const node of [new ObjectMergeNode(), new SourceMergeNode(50)]) {
                const { model, out } = await mergeModel(node);
                const frame = new DataFrame();
                await model.findNodeByName('a')!.push(frame);
                await model.whenIdle();
                expect(out).to.deep.equal([frame]);
                await model.destroy();
            }
        });

        it('SourceMergeNode(timeout, unit): a lone frame waits that long, in that unit', async () => {
            for (const [node, wait] of [
                [new SourceMergeNode(30), 30],
                [new SourceMergeNode(2, TimeUnit.SECOND), 2000],
            ] as const) {
                const { model, time, out } = await mergeModel(node);
                await model.findNodeByName('a')!.push(positioned('obj', 1, 1, 1, 0));
                await time.advance(wait - 1);
                await model.whenIdle();
                expect(out).to.have.length(0);
                await time.advance(1);
                await model.whenIdle();
                expect(out).to.have.length(1);
                await model.destroy();
            }
        });
    });

    it('relative velocities refer to no object by default', () => {
        expect(new RelativeAngularVelocity().referenceObjectUID).to.equal('');
        expect(new RelativeLinearVelocity().referenceObjectUID).to.equal('');
    });

    it('UUID.fromString takes strings only (not an object that prints as one)', () => {
        const uuid = generateUUID();
        expect(UUID.fromString({ toString: () => uuid } as any)).to.equal(undefined);
    });

    it('unit.prefixType is unit.prefixes', () => {
        expect(LengthUnit.METER.prefixType).to.equal(LengthUnit.METER.prefixes);
        expect(LengthUnit.METER.prefixType).to.be.a('string');
    });

    describe('TimeService.initialize', () => {
        let saved: TimeService;
        beforeEach(() => (saved = TimeService.default));
        afterEach(() => (TimeService.default = saved));

        it('microseconds come from the microtime clock (finer than Date.now() times 1000)', () => {
            const service = TimeService.initialize(TimeUnit.MICROSECOND);
            expect(service.unit).to.equal(TimeUnit.MICROSECOND);
            const reads = [1, 2, 3, 4].map(() => TimeService.now());
            expect(reads.some((t) => t % 1000 !== 0)).to.equal(true);
            expect(Math.abs(reads[0] / 1000 - Date.now())).to.be.below(1000);
        });
    });

    describe('DataSerializer', () => {
        it('a function member is not written, a document with one is refused, and the class gives it back', () => {
            const rule = new Rule();
            rule.limit = 5;
            const json: any = DataSerializer.serialize(rule);
            expect(json).to.not.have.property('test');
            const back = DataSerializer.deserialize<Rule>(json);
            expect([back.test(4), back.test(6)]).to.deep.equal([false, true]);
            expect(() => DataSerializer.deserialize({ ...json, test: 'x => true' })).to.throw(DeserializationError);
        });

        it('clone: a deep copy, as another registered type when asked; an unregistered type is a SerializationError', () => {
            const object = new DataObject('phone', 'Phone');
            const copy = DataSerializer.clone(object);
            expect(copy).to.not.equal(object);
            expect(copy).to.be.instanceOf(DataObject);
            expect([copy.uid, copy.displayName]).to.deep.equal(['phone', 'Phone']);
            const sensor = DataSerializer.clone(object, SensorObject);
            expect(sensor).to.be.instanceOf(SensorObject);
            expect([sensor.uid, sensor.displayName]).to.deep.equal(['phone', 'Phone']);
            expect(() => DataSerializer.clone(5 as any, DataObject)).to.throw(
                DeserializationError,
                'Expected an object of type DataObject, got number at $',
            );
            class Unregistered {}
            expect(() => DataSerializer.clone(object, Unregistered)).to.throw(
                SerializationError,
                'Type Unregistered is not registered as serialisable',
            );
        });
    });

    it('DataServiceProxy: methods bound to the service (also taken off the proxy), classes and values as they are', async () => {
        const service = new DataObjectService(new MemoryDataService(DataObject));
        const proxy = new Proxy(service, new DataServiceProxy());
        const { insert, findAll } = proxy;
        await insert('x', new DataObject('x'));
        expect((await findAll()).map((o) => o.uid)).to.deep.equal(['x']);
        expect(proxy.dataType).to.equal(DataObject);
        expect(proxy.uid).to.equal(service.uid);
    });

    describe('ReferenceSpace', () => {
        it('rotation({ x, y, z }) refuses null, non-finite angles, other keys, a unit that is not an AngleUnit and a function', () => {
            const bad: unknown[] = [
                null,
                { x: 0, y: NaN, z: NaN },
                { x: 0, y: 0, z: 1, w: 1 },
                { x: 0, y: 0, z: 1, unit: 'degree' },
                Object.assign(() => 0, { x: 0, y: 0, z: 1 }),
            ];
            for (const rotation of bad)
                expect(() => new ReferenceSpace().rotation(rotation as any)).to.throw(InvalidValueError, 'Invalid rotation');
            const space = new ReferenceSpace().rotation({ x: 0, y: 0, z: 90, order: 'ZYX', unit: AngleUnit.DEGREE });
            expect(space.rotationQuaternion.angleTo(new ReferenceSpace().rotation(0, 0, Math.PI / 2).rotationQuaternion)).to.be.closeTo(
                0,
                1e-12,
            );
        });

        it('update refuses a cyclic parent chain, naming the space where it closes', async () => {
            const service = new DataObjectService(new MemoryDataService(ReferenceSpace));
            const a = new ReferenceSpace();
            const b = new ReferenceSpace();
            a.parentUID = b.uid;
            b.parentUID = a.uid;
            await service.insertObject(a);
            await service.insertObject(b);
            const e = await a.update(service).then(
                () => undefined,
                (x) => x,
            );
            expect(e).to.be.instanceOf(InvalidValueError);
            expect(e.message).to.equal(`Reference space ${a.uid} has a cyclic parent chain (at ${a.uid})`);
        });
    });

    it("service.logger: an assigned logger is the service's own field (replaced again, listed, removed back to the model's)", async () => {
        const service = new Service(); // upstream's Service is not abstract, nor is this one
        const logs: string[] = [];
        const model = await ModelBuilder.create().addService(service).from().to().build();
        model.logger = (_level, message) => void logs.push(`model: ${message}`);
        service.logger = (_level: string, message: string) => void logs.push(`first: ${message}`);
        service.logger = (_level: string, message: string) => void logs.push(`second: ${message}`);
        service.logger('info', 'a');
        expect(Object.keys(service)).to.include('logger');
        delete (service as any).logger;
        service.logger('info', 'b');
        expect(logs).to.deep.equal(['second: a', 'model: b']);
        await model.destroy();
    });

    it("model.emit('destroy') tells a failed destroy through the model's logger", async () => {
        const service = new Service();
        service.on('destroy', () => {
            throw new Error('stuck');
        });
        const model = await ModelBuilder.create().addService(service).from().to().build();
        const logs: unknown[][] = [];
        const logged = new Promise<void>((resolve) => {
            model.logger = (level, message) => {
                logs.push([level, message]);
                resolve();
            };
        });
        expect(model.emit('destroy')).to.equal(true);
        await logged;
        expect(logs).to.deep.equal([['error', 'destroy failed: Error: stuck']]);
    });

    it("node.setNodeData / getNodeData by an object's uid", async () => {
        const node = new CallbackNode(() => undefined);
        const model = await ModelBuilder.create().from().via(node).to().build();
        await node.setNodeData('tablet', { count: 1 });
        expect(await node.getNodeData(new DataObject('tablet'))).to.deep.equal({ count: 1 });
        expect(await node.getNodeData('tablet')).to.deep.equal({ count: 1 });
        await model.destroy();
    });
});

import { expect } from 'chai';
import {
    ModelBuilder,
    Model,
    DataObject,
    SensorObject,
    Accelerometer,
    DataObjectService,
    MemoryDataService,
    NodeDataService,
    InvalidValueError,
    GraphValidationError,
} from '../../src';

class Camera extends SensorObject {}

describe('ModelBuilder events and service lookups', () => {
    it('prebuild gets the builder before anything is built; postbuild the built model', async () => {
        const seen: string[] = [];
        const builder = ModelBuilder.create();
        builder
            .on('prebuild', (b) => {
                expect(b).to.equal(builder);
                seen.push('prebuild');
            })
            .on('postbuild', async (model) => {
                expect(model).to.be.instanceOf(Model);
                expect(model.isBuilt).to.equal(true);
                seen.push('postbuild');
            })
            .from()
            .to();
        const model = await builder.build();
        expect(seen).to.eql(['prebuild', 'postbuild']);
        await model.destroy();
    });

    it('a prebuild listener that throws fails the build with its error; unknown events are typed errors', async () => {
        const err = await ModelBuilder.create()
            .on('prebuild', () => {
                throw new GraphValidationError('not today');
            })
            .from()
            .to()
            .build()
            .then(
                () => undefined,
                (e) => e,
            );
        expect(err).to.be.instanceOf(GraphValidationError);
        expect(err.message).to.equal('not today');
        expect(() => (ModelBuilder.create() as any).on('built', () => undefined)).to.throw(InvalidValueError, /prebuild/);
    });

    it('addServices adds each; findDataService takes a data service class too', async () => {
        const a = new DataObjectService(new MemoryDataService(DataObject));
        const b = new DataObjectService(new MemoryDataService(Accelerometer));
        const model = await ModelBuilder.create().addServices(a, b).from().to().build();
        expect(model.findAllServices(DataObjectService)).to.eql([a, b]);
        expect(model.findDataService(DataObjectService)).to.equal(a);
        expect(model.findDataService(NodeDataService)).to.be.instanceOf(NodeDataService);
        expect(model.findDataService(Accelerometer)).to.equal(b);
        await model.destroy();
    });

    it('findAllDataServices: the most specific type first, then by priority', async () => {
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        const sensors = new DataObjectService(new MemoryDataService(SensorObject)).setPriority(1);
        const low = new DataObjectService(new MemoryDataService(Accelerometer)).setPriority(10).setUID('low');
        const high = new DataObjectService(new MemoryDataService(Accelerometer)).setPriority(20).setUID('high');
        const model = await ModelBuilder.create().addService(objects, low, sensors, high).from().to().build();
        expect(model.findAllDataServices(Accelerometer).map((s) => s.uid)).to.eql(['high', 'low', sensors.uid, objects.uid]);
        expect(model.findAllDataServices(Camera)).to.eql([sensors, objects]);
        expect(high.priority).to.equal(20);
        expect(objects.priority).to.equal(0);
        await model.destroy();
    });
});

describe('Node.isAvailable, setOptions, getOptions', () => {
    it('isAvailable is false while concurrency is used up; setOptions renames and changes limits', async () => {
        const { CallbackNode, DataFrame, ModelBuilder: MB } = await import('../../src');
        let release!: () => void;
        const node = new CallbackNode(() => new Promise<void>((r) => (release = r)), undefined, { concurrency: 1, uid: 'n' });
        expect(node.isAvailable()).to.equal(true);
        const model = await MB.create().from().via(node).to().build();
        const push = node.push(new DataFrame());
        expect(node.isAvailable()).to.equal(false);
        release();
        await push;
        expect(node.isAvailable()).to.equal(true);
        expect(() => node.setOptions({ uid: 'other' })).to.throw(InvalidValueError, /uid/);
        expect(() => node.setOptions({ name: 'renamed' })).to.throw(InvalidValueError, /built model/);
        node.setOptions({ concurrency: 2 });
        expect(node.getOptions().concurrency).to.equal(2);
        await model.destroy();
        const free = new CallbackNode(() => undefined, undefined, { uid: 'test' });
        free.setOptions({ name: 'abc' });
        expect(free.name).to.equal('abc');
        expect(free.getOptions()).to.include({ uid: 'test', name: 'abc' });
    });
});

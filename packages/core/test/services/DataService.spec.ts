import { expect } from 'chai';
import {
    DataFrame, DataFrameService, DataObject, DataObjectService, MemoryDataService, ModelBuilder, ReferenceSpace,
    Absolute2DPosition, ReferenceSpaceConversionNode, CallbackSinkNode,
} from '../../src';

describe('DataService', () => {
    it('emits insert with the stored value and delete with the uid; names its data type', async () => {
        const service = new DataObjectService(new MemoryDataService(DataObject));
        expect(service.dataType).to.equal(DataObject);
        const events: string[] = [];
        service.on('insert', (uid: string, o: DataObject) => events.push(`insert ${uid} ${o.displayName}`));
        service.on('delete', (uid: string) => events.push(`delete ${uid}`));
        const stored = await service.insertObject(new DataObject('a', 'Alice'));
        expect(stored.uid).to.equal('a');
        await service.delete('a');
        await service.delete('never');
        expect(events).to.deep.equal(['insert a Alice', 'delete a', 'delete never']);
        expect(await service.count()).to.equal(0);
    });

    it('DataObjectService finds by parent and display name; DataFrameService by an inclusive time range, oldest first', async () => {
        const objects = new DataObjectService();
        const child = new DataObject('c', 'Child');
        child.parentUID = 'p';
        await objects.insertObject(child);
        await objects.insertObject(new DataObject('p', 'Parent'));
        expect((await objects.findByParentUID('p')).map((o) => o.uid)).to.deep.equal(['c']);
        expect((await objects.findByDisplayName('Parent')).map((o) => o.uid)).to.deep.equal(['p']);
        const frames = new DataFrameService();
        for (const t of [30, 10, 20, 40]) {
            const f = new DataFrame(new DataObject(`s${t}`));
            f.createdTimestamp = t;
            await frames.insert(f.uid, f);
        }
        const range = await frames.findByTimeRange(20, 30);
        expect(range.map((f) => f.createdTimestamp)).to.deep.equal([20, 30]);
        expect(range[0]).to.be.instanceOf(DataFrame);
        expect(range[0].source!.uid).to.equal('s20');
        expect((await frames.findByTimeRange(0, 100)).map((f) => f.createdTimestamp)).to.deep.equal([10, 20, 30, 40]);
    });

    it('a fresh model\'s DataObjectService holds no data objects: the global space lives in the space service', async () => {
        const model = await ModelBuilder.create().from().to().build();
        const objects = model.findDataService(DataObject)!;
        expect(await objects.count()).to.equal(0);
        expect(await objects.findAll()).to.deep.equal([]);
        expect(await objects.findByUID(model.referenceSpace.uid)).to.equal(undefined);
        // spaces have a service of their own, which has the global space
        const spaces = model.findDataService(ReferenceSpace)!;
        expect(spaces).to.not.equal(objects);
        expect(spaces.dataType).to.equal(ReferenceSpace);
        expect(model.findAllServices(DataObjectService)).to.deep.equal([objects]);
        expect(await spaces.count()).to.equal(1);
        expect((await spaces.findByUID(model.referenceSpace.uid))!.uid).to.equal('global');
        // a pushed object is counted, and only that
        await model.push(new DataFrame(new DataObject('phone')));
        await model.whenIdle();
        expect(await objects.count()).to.equal(1);
        expect((await objects.findAll()).map((o) => o.uid)).to.deep.equal(['phone']);
        await model.destroy();
    });

    it('a space stored by a sink goes to the space service, where a conversion node finds it by uid', async () => {
        const room = new ReferenceSpace(undefined, 'room').translation(1, 0, 0);
        const out: DataFrame[] = [];
        const setup = await ModelBuilder.create().from().to().build();
        await setup.push(new DataFrame(room));
        await setup.whenIdle();
        expect(await setup.findDataService(DataObject)!.count()).to.equal(0);
        expect(await setup.findDataService(ReferenceSpace)!.count()).to.equal(2);
        await setup.destroy();
        const model = await ModelBuilder.create()
            .from()
            .via(new ReferenceSpaceConversionNode('global', { direction: 'to' }))
            .to(new CallbackSinkNode((f) => { out.push(f as DataFrame); }))
            .build();
        await model.push(new DataFrame(new DataObject('p').setPosition(new Absolute2DPosition(2, 3))));
        await model.whenIdle();
        expect(out[0].source!.position!.referenceSpaceUID).to.equal('global');
        await model.destroy();
    });
});

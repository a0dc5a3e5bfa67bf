import { expect } from 'chai';
import {
    createChangeLog,
    getChangeLog,
    ChangeLog,
    CHANGELOG_METADATA_KEY,
    DataObject,
    Absolute2DPosition,
    DataSerializer,
    DataObjectService,
    MemoryDataService,
    InvalidValueError,
} from '../../src';

describe('change logs', () => {
    it('merges writes per property and drops a change back to the original', () => {
        const o = createChangeLog(new DataObject('phone', 'Maxim'));
        o.displayName = 'A';
        o.displayName = 'B';
        expect(getChangeLog(o)!.getLatestChanges()).to.eql([{ property: 'displayName', oldValue: 'Maxim', newValue: 'B' }]);
        o.displayName = 'Maxim';
        expect(getChangeLog(o)!.getLatestChanges()).to.eql([]);
        o.displayName = 'Maxim';
        expect((o as any)[CHANGELOG_METADATA_KEY]).to.be.instanceOf(ChangeLog);
        expect((o as any)[CHANGELOG_METADATA_KEY].getLatestChanges()).to.eql([]);
    });

    it('added and deleted properties', () => {
        const o = createChangeLog(new DataObject('phone'));
        o.displayName = 'Maxim';
        o.parentUID = 'user';
        o.parentUID = undefined;
        const log = getChangeLog(o)!;
        expect(log.getAddedProperties().map((c) => c.property)).to.eql(['displayName']);
        expect(log.getDeletedProperties()).to.eql([]);
        const p = createChangeLog(new DataObject('x', 'name'));
        delete (p as any).displayName;
        expect(getChangeLog(p)!.getDeletedProperties()).to.eql([{ property: 'displayName', oldValue: 'name', newValue: undefined }]);
    });

    it('nested objects and arrays have their own log and report to the parent by path', () => {
        const object = new DataObject('phone');
        object.setPosition(new Absolute2DPosition(1, 2));
        const o = createChangeLog(object);
        (o.position as Absolute2DPosition).x = 10;
        expect(getChangeLog(o.position)!.getLatestChanges()).to.eql([{ property: 'x', oldValue: 1, newValue: 10 }]);
        expect(getChangeLog(o)!.getLatestChanges()).to.eql([{ property: 'position.x', oldValue: 1, newValue: 10 }]);
        const list = createChangeLog({ members: [] as string[] });
        list.members.push('a');
        expect(getChangeLog(list)!.getLatestChanges()).to.eql([{ property: 'members.0', oldValue: undefined, newValue: 'a' }]);
        expect(object.position!.toVector3().x).to.equal(10); // the view writes through
    });

    it('the view is the same object for classes, serialisation and Maps; writes to the original are not seen', () => {
        const object = new DataObject('phone', 'Maxim');
        const o = createChangeLog(object);
        expect(o).to.be.instanceOf(DataObject);
        expect(createChangeLog(o)).to.equal(o);
        expect(createChangeLog(object)).to.equal(o);
        o.displayName = 'Beat';
        const back = DataSerializer.deserialize<DataObject>(DataSerializer.serialize(o));
        expect(back.displayName).to.equal('Beat');
        const withMap = createChangeLog({ features: new Map([['a', 1]]), when: new Date(0) });
        let n = 0;
        withMap.features.forEach(() => n++);
        expect(n).to.equal(1);
        expect(withMap.when.getTime()).to.equal(0);
        object.displayName = 'direct';
        expect(getChangeLog(o)!.getLatestChanges()[0].newValue).to.equal('Beat');
        getChangeLog(o)!.reset();
        expect(getChangeLog(o)!.getLatestChanges()).to.eql([]);
        expect(getChangeLog(object)).to.equal(undefined);
        expect(getChangeLog(5)).to.equal(undefined);
        expect(() => createChangeLog(5 as any)).to.throw(InvalidValueError);
    });
});

describe('data object binding', () => {
    it('save stores the object and emits update with the previous version; a changed uid moves it', async () => {
        const service = new DataObjectService(new MemoryDataService(DataObject));
        await service.emitAsync('build');
        const object = new DataObject('a', 'Maxim');
        const binding = object.bind(service);
        const updates: Array<[string | undefined, string | undefined]> = [];
        binding.on('update', (stored: DataObject, previous?: DataObject) => updates.push([stored.displayName, previous?.displayName]));
        await binding.save();
        object.displayName = 'Beat';
        await binding.save();
        expect(updates).to.eql([
            ['Maxim', undefined],
            ['Beat', 'Maxim'],
        ]);
        object.uid = 'b';
        await binding.save();
        expect(await service.findByUID('a')).to.equal(undefined);
        expect((await service.findByUID('b'))!.displayName).to.equal('Beat');
        await binding.delete();
        expect(await service.count()).to.equal(0);
        expect(() => object.bind(undefined as any)).to.throw(InvalidValueError, /data service/);
    });
});

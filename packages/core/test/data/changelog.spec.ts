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
    it('sorts modified, added and deleted properties apart', () => {
        const o = createChangeLog({ kept: 1, modified: 'a', removed: 'r' } as Record<string, unknown>);
        o.modified = 'b';
        o.added = 'x';
        o.removed = undefined;
        const log = getChangeLog(o)!;
        expect(log.getLatestChanges().map((c) => c.property)).to.eql(['modified', 'added', 'removed']);
        expect(log.getAddedProperties()).to.eql([{ property: 'added', oldValue: undefined, newValue: 'x' }]);
        expect(log.getDeletedProperties()).to.eql([{ property: 'removed', oldValue: 'r', newValue: undefined }]);
    });

    it('reads primitives, null and symbol-keyed values through the view as they are', () => {
        const sym = Symbol('inner');
        const inner = { deep: 1 };
        const o = createChangeLog({ n: 5, s: 'text', nothing: null, [sym]: inner } as any);
        expect(o.n).to.equal(5);
        expect(o.s).to.equal('text');
        expect(o.nothing).to.equal(null);
        expect(o[sym]).to.equal(inner); // not a view: symbol keys are not logged
        o[sym] = { deep: 2 };
        expect(getChangeLog(o)!.getLatestChanges()).to.eql([]);
        expect(o[sym].deep).to.equal(2);
    });

    it('a write three levels down is logged at every level with its path from there', () => {
        const o = createChangeLog({ a: { b: { c: 1 } } });
        const b = o.a.b;
        o.a.b.c = 2;
        expect(getChangeLog(o)!.getLatestChanges()).to.eql([{ property: 'a.b.c', oldValue: 1, newValue: 2 }]);
        expect(getChangeLog(o.a)!.getLatestChanges()).to.eql([{ property: 'b.c', oldValue: 1, newValue: 2 }]);
        expect(getChangeLog(b)!.getLatestChanges()).to.eql([{ property: 'c', oldValue: 1, newValue: 2 }]);
    });

    it('a refused write or delete (frozen object) throws and logs nothing', () => {
        const o = createChangeLog(Object.freeze({ x: 1 }) as { x: number });
        expect(() => {
            o.x = 2;
        }).to.throw(TypeError);
        expect(() => delete (o as any).x).to.throw(TypeError);
        expect(o.x).to.equal(1);
        expect(getChangeLog(o)!.getLatestChanges()).to.eql([]);
    });

    it('deleting an inherited or an undefined property logs nothing', () => {
        class WithDefault {
            public inherited = 'own';
        }
        (WithDefault.prototype as any).onPrototype = 'proto';
        const o = createChangeLog(Object.assign(new WithDefault(), { empty: undefined }) as any);
        expect(delete o.onPrototype).to.equal(true);
        expect(o.onPrototype).to.equal('proto');
        delete o.empty;
        expect(getChangeLog(o)!.getLatestChanges()).to.eql([]);
        const sym = Symbol('own');
        o[sym] = 1; // symbol keys are not logged, neither written nor deleted
        delete o[sym];
        expect(getChangeLog(o)!.getLatestChanges()).to.eql([]);
        delete o.inherited;
        expect(getChangeLog(o)!.getDeletedProperties()).to.eql([{ property: 'inherited', oldValue: 'own', newValue: undefined }]);
    });

    it('createChangeLog names what it was given instead of an object; getChangeLog of nothing is undefined', () => {
        expect(() => createChangeLog(null as any)).to.throw(InvalidValueError, 'createChangeLog needs an object, got null');
        expect(() => createChangeLog('text' as any)).to.throw(InvalidValueError, 'createChangeLog needs an object, got string');
        expect(getChangeLog(null)).to.equal(undefined);
        expect(getChangeLog(undefined)).to.equal(undefined);
        expect(getChangeLog({ [CHANGELOG_METADATA_KEY]: 'not a log' })).to.equal(undefined);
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

describe('data object binding: what reaches the service', () => {
    async function bound(): Promise<{ service: DataObjectService<DataObject>; deleted: string[] }> {
        const service = new DataObjectService(new MemoryDataService(DataObject));
        await service.emitAsync('build');
        const deleted: string[] = [];
        service.on('delete', (uid: string) => deleted.push(uid));
        return { service, deleted };
    }

    it('saving again under the same uid deletes nothing; after a uid change only the old uid is deleted', async () => {
        const { service, deleted } = await bound();
        const object = new DataObject('a');
        const binding = object.bind(service);
        await binding.save();
        await binding.save();
        expect(deleted).to.eql([]);
        object.uid = 'b';
        await binding.save();
        expect(deleted).to.eql(['a']);
    });

    it('delete removes the uid it was saved under and emits delete with the object', async () => {
        const { service, deleted } = await bound();
        const object = new DataObject('a');
        const binding = object.bind(service);
        await binding.save();
        object.uid = 'renamed-not-saved';
        const events: DataObject[] = [];
        binding.on('delete', (o: DataObject) => events.push(o));
        await binding.delete();
        expect(deleted).to.eql(['a']);
        expect(events).to.eql([object]);
        expect(await service.count()).to.equal(0);
        // never saved: its own uid
        await new DataObject('never').bind(service).delete();
        expect(deleted).to.eql(['a', 'never']);
    });

    it('bind refuses a service without insert or findByUID, naming what it got', () => {
        const object = new DataObject('a');
        expect(() => object.bind({ findByUID: () => undefined } as any)).to.throw(InvalidValueError, 'got [object Object]');
        expect(() => object.bind({ insert: () => undefined } as any)).to.throw(InvalidValueError, /needs a data service/);
    });
});

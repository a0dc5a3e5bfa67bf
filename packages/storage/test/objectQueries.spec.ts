import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { DataObject, DataObjectService, Absolute2DPosition, Absolute3DPosition, DataFrame } from '@openhps/core';
import { SQLiteDataServiceDriver } from '../src';

const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-objq-spec-'));
// made again if a run before removed it (Stryker runs the specs again in one process)
before(() => fs.mkdirSync(dir, { recursive: true }));
after(() => fs.rmSync(dir, { recursive: true, force: true }));

describe('SQLite: findByPosition, findBefore/findAfter, RegExp and $elemMatch queries', () => {
    it('give the same answers as in memory', async () => {
        const driver = new SQLiteDataServiceDriver<string, DataObject>(DataObject, { file: path.join(dir, 'objects.db') });
        const s = new DataObjectService(driver);
        await s.emitAsync('build');
        for (const [uid, t, p] of [
            ['beacon-1', 1000, new Absolute2DPosition(5, 6)],
            ['beacon-2', 2000, new Absolute3DPosition(5, 6, 2)],
            ['phone', 3000, undefined],
        ] as const) {
            const o = new DataObject(uid);
            o.createdTimestamp = t;
            if (p) o.setPosition(p);
            await s.insertObject(o);
        }
        expect((await s.findByPosition(new Absolute2DPosition(5, 6))).map((o) => o.uid)).to.eql(['beacon-1']);
        expect((await s.findByPosition(new Absolute2DPosition(5, 6), 3)).map((o) => o.uid)).to.eql(['beacon-1', 'beacon-2']);
        expect((await s.findBefore(2500)).map((o) => o.uid)).to.eql(['beacon-1', 'beacon-2']);
        expect((await s.findAfter(1000)).map((o) => o.uid)).to.eql(['beacon-2', 'phone']);
        expect((await s.findAll({ uid: /^beacon-/ })).map((o) => o.uid).sort()).to.eql(['beacon-1', 'beacon-2']);
        await driver.close();

        const frames = new SQLiteDataServiceDriver<string, DataFrame>(DataFrame, { file: path.join(dir, 'frames.db') });
        const f1 = new DataFrame(new DataObject('x'));
        const f2 = new DataFrame(new DataObject('y'));
        await frames.insert(f1.uid, f1);
        await frames.insert(f2.uid, f2);
        const hit = await frames.findAll({ _objects: { $elemMatch: { uid: 'y' } } });
        expect(hit.map((f) => f.uid)).to.eql([f2.uid]);
        await frames.close();
    });
});

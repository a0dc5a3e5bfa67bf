import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import Database from 'better-sqlite3';
import { DataFrame, DataObject, NodeData } from '@openhps/core';
import { SQLiteDataServiceDriver } from '../src';
import { dataServiceDriverSpec } from './shared/dataServiceDriverSpec';

const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-sqlite-spec-'));
// made again if a run before removed it (Stryker runs the specs again in one process)
before(() => fs.mkdirSync(dir, { recursive: true }));
let n = 0;
after(() => fs.rmSync(dir, { recursive: true, force: true }));

dataServiceDriverSpec('SQLiteDataServiceDriver', (type) => new SQLiteDataServiceDriver(type, { file: path.join(dir, `spec-${++n}.db`) }));

describe('SQLiteDataServiceDriver: the file', () => {
    it('keeps a table per data type in one WAL file, and everything survives a reopen', async () => {
        const file = path.join(dir, `types-${++n}.db`);
        const objects = new SQLiteDataServiceDriver(DataObject, { file });
        const frames = new SQLiteDataServiceDriver(DataFrame, { file });
        const state = new SQLiteDataServiceDriver(NodeData, { file });
        await objects.insert('a', new DataObject('a', 'Alice'));
        const frame = new DataFrame(new DataObject('src'));
        await frames.insert(frame.uid, frame);
        await state.insert('n:a', new NodeData('n', 'a', { k: [1, 2] }));
        for (const d of [objects, frames, state]) await d.close();

        const raw = new Database(file, { readonly: true });
        expect(raw.pragma('journal_mode', { simple: true })).to.equal('wal');
        const tables = (raw.prepare(`SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name`).all() as { name: string }[]).map((r) => r.name);
        expect(tables).to.deep.equal(['data_frame', 'data_object', 'node_data']);
        const indexes = (raw.prepare(`SELECT name FROM sqlite_master WHERE type = 'index' AND tbl_name = 'data_object'`).all() as { name: string }[]).map((r) => r.name);
        expect(indexes.join(' ')).to.match(/displayName/).and.match(/parentUID/).and.match(/position_timestamp/);
        raw.close();

        const again = new SQLiteDataServiceDriver(DataObject, { file });
        const frames2 = new SQLiteDataServiceDriver(DataFrame, { file });
        try {
            expect((await again.findByUID('a'))!.displayName).to.equal('Alice');
            const f = await frames2.findByUID(frame.uid);
            expect(f).to.be.instanceOf(DataFrame);
            expect(f!.source!.uid).to.equal('src');
        } finally {
            await again.close();
            await frames2.close();
        }
    });

    it('can share one open connection between drivers (which then leave it open)', async () => {
        const db = new Database(path.join(dir, `shared-${++n}.db`));
        try {
            const one = new SQLiteDataServiceDriver(DataObject, { file: 'unused', database: db, table: 'one' });
            const two = new SQLiteDataServiceDriver(DataObject, { file: 'unused', database: db, table: 'two' });
            await one.insert('a', new DataObject('a'));
            await two.insert('b', new DataObject('b'));
            await one.close();
            expect(db.open).to.equal(true);
            expect((await two.findAll()).map((o) => o.uid)).to.deep.equal(['b']);
            await two.close();
            expect((db.prepare('SELECT count(*) AS n FROM one').get() as { n: number }).n).to.equal(1);
        } finally {
            db.close();
        }
    });

    it('works on an in-memory database', async () => {
        const d = new SQLiteDataServiceDriver(DataObject, { file: ':memory:' });
        await d.insert('a', new DataObject('a'));
        expect(await d.count()).to.equal(1);
        await d.close();
    });
});

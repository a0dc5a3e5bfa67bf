import { expect } from 'chai';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { MemoryDataService, NodeData, QueryError, FilterQuery, MAX_QUERY_DEPTH } from '@openhps/core';
import { SQLiteDataServiceDriver } from '../src';

const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-untrusted-'));
// made again if a run before removed it (Stryker runs the specs again in one process)
before(() => fs.mkdirSync(dir, { recursive: true }));
after(() => fs.rmSync(dir, { recursive: true, force: true }));

/** `{ $or: [{ $or: [ ... { uid: 'x' } ] }] }`, `depth` levels of `$or`. */
function nestedOr(depth: number): FilterQuery {
    let q: FilterQuery = { uid: 'x' };
    for (let i = 0; i < depth; i++) q = { $or: [q] };
    return q;
}

describe('storage with untrusted queries', () => {
    it('SQLite compares integers beyond 2^53 exactly, as the memory driver does', async () => {
        const sqlite = new SQLiteDataServiceDriver(NodeData, { file: path.join(dir, 'big.db') });
        const memory = new MemoryDataService(NodeData);
        const base = 2 ** 53;
        const values = [base, base + 2, base + 4, 2 ** 60, 2 ** 60 + 256, 2 ** 62, -(2 ** 60), 2 ** 64, 1e21];
        try {
            for (const [i, v] of values.entries()) {
                await sqlite.insert(`n:${i}`, new NodeData('n', `${i}`, { v }));
                await memory.insert(`n:${i}`, new NodeData('n', `${i}`, { v }));
            }
            const queries: FilterQuery[] = [
                { 'data.v': { $gt: 2 ** 60 } },
                { 'data.v': { $gte: 2 ** 60 } },
                { 'data.v': 2 ** 60 + 256 },
                { 'data.v': { $lt: -(2 ** 59) } },
                { 'data.v': { $in: [2 ** 60, 2 ** 62, 2 ** 64] } },
                { 'data.v': { $ne: 2 ** 60 } },
                { 'data.v': { $gt: base + 2 } },
                { 'data.v': { $gte: 2 ** 64 } },
            ];
            const uids = (list: NodeData[]) => list.map((d) => d.objectUID).sort();
            const got: Record<string, string[]> = {};
            for (const q of queries) {
                const s = uids(await sqlite.findAll(q));
                expect(s, JSON.stringify(q)).to.deep.equal(uids(await memory.findAll(q)));
                got[JSON.stringify(q)] = s;
            }
            // the numbers themselves, not only agreement
            expect(got[JSON.stringify({ 'data.v': { $gt: 2 ** 60 } })]).to.deep.equal(['4', '5', '7', '8']);
            expect(got[JSON.stringify({ 'data.v': 2 ** 60 + 256 })]).to.deep.equal(['4']);
            expect(got[JSON.stringify({ 'data.v': { $in: [2 ** 60, 2 ** 62, 2 ** 64] } })]).to.deep.equal(['3', '5', '7']);
            expect(await sqlite.count({ 'data.v': { $gte: 2 ** 60, $lte: 2 ** 60 } })).to.equal(1);
        } finally {
            await sqlite.close();
        }
    });

    it(`$or nested deeper than ${MAX_QUERY_DEPTH} levels is a QueryError (memory and SQLite), not a RangeError`, async () => {
        const sqlite = new SQLiteDataServiceDriver(NodeData, { file: path.join(dir, 'or.db') });
        const memory = new MemoryDataService(NodeData);
        try {
            await sqlite.insert('n:x', new NodeData('n', 'x', { v: 1 }));
            await memory.insert('n:x', new NodeData('n', 'x', { v: 1 }));
            for (const depth of [MAX_QUERY_DEPTH + 1, 100000]) {
                await expect(memory.findAll(nestedOr(depth))).to.be.rejectedWith(
                    QueryError,
                    `$or nests deeper than ${MAX_QUERY_DEPTH} levels`,
                );
                await expect(sqlite.findAll(nestedOr(depth))).to.be.rejectedWith(
                    QueryError,
                    `$or nests deeper than ${MAX_QUERY_DEPTH} levels`,
                );
                await expect(sqlite.count(nestedOr(depth))).to.be.rejectedWith(QueryError);
            }
            // at the limit, it runs
            expect(await memory.count(nestedOr(MAX_QUERY_DEPTH))).to.equal(0);
            expect(await sqlite.count(nestedOr(MAX_QUERY_DEPTH))).to.equal(0);
            expect(await sqlite.count({ $or: [{ $and: [{ 'data.v': 1 }] }] })).to.equal(1);
        } finally {
            await sqlite.close();
        }
    });
});

import { expect } from 'chai';
import { Absolute2DPosition, DataObject, DataObjectService, MemoryDataService, QueryError } from '../../src';

/** Objects a..e at x = 1, 2, 2, 3 and one without a position; names are strings to compare too. */
async function store(): Promise<DataObjectService> {
    const service = new DataObjectService(new MemoryDataService(DataObject));
    const place = (uid: string, name: string, x?: number, t?: number) => {
        const o = new DataObject(uid, name);
        if (x !== undefined) {
            const p = new Absolute2DPosition(x, 10 * x);
            p.timestamp = t ?? 0;
            o.setPosition(p);
        }
        return service.insertObject(o);
    };
    await place('a', 'alpha', 1, 100);
    await place('b', 'beta', 2, 200);
    await place('c', 'bravo', 2, 300);
    await place('d', 'delta', 3, 400);
    await place('e', 'echo');
    return service;
}

const uids = (objects: DataObject[]) => objects.map((o) => o.uid);

describe('MemoryDataService queries (core)', () => {
    it('every comparison operator on its boundary value (x = 2)', async () => {
        const s = await store();
        const at = async (query: any) => uids(await s.findAll(query));
        expect(await at({ 'position.x': { $lt: 2 } })).to.deep.equal(['a']);
        expect(await at({ 'position.x': { $lte: 2 } })).to.deep.equal(['a', 'b', 'c']);
        expect(await at({ 'position.x': { $gt: 2 } })).to.deep.equal(['d']);
        expect(await at({ 'position.x': { $gte: 2 } })).to.deep.equal(['b', 'c', 'd']);
        expect(await at({ 'position.x': { $eq: 2 } })).to.deep.equal(['b', 'c']);
        expect(await at({ 'position.x': 2 })).to.deep.equal(['b', 'c']);
        // $ne and $nin include the object without a position
        expect(await at({ 'position.x': { $ne: 2 } })).to.deep.equal(['a', 'd', 'e']);
        expect(await at({ 'position.x': { $in: [2, 3] } })).to.deep.equal(['b', 'c', 'd']);
        expect(await at({ 'position.x': { $nin: [2, 3] } })).to.deep.equal(['a', 'e']);
        expect(await at({ 'position.x': { $exists: true } })).to.deep.equal(['a', 'b', 'c', 'd']);
        expect(await at({ 'position.x': { $exists: false } })).to.deep.equal(['e']);
        // a range closed on one side, open on the other
        expect(await at({ 'position.timestamp': { $gt: 100, $lte: 300 } })).to.deep.equal(['b', 'c']);
        expect(await at({ 'position.timestamp': { $gte: 100, $lt: 300 } })).to.deep.equal(['a', 'b']);
        expect(uids(await s.findByPositionTimestamp(200, 400))).to.deep.equal(['b', 'c', 'd']);
    });

    it('strings compare in code-unit order on their boundary; numbers never compare with strings', async () => {
        const s = await store();
        const at = async (query: any) => uids(await s.findAll(query));
        expect(await at({ displayName: { $lt: 'beta' } })).to.deep.equal(['a']);
        expect(await at({ displayName: { $lte: 'beta' } })).to.deep.equal(['a', 'b']);
        expect(await at({ displayName: { $gt: 'delta' } })).to.deep.equal(['e']);
        expect(await at({ displayName: { $gte: 'delta' } })).to.deep.equal(['d', 'e']);
        expect(await at({ displayName: { $gt: 'b', $lt: 'c' } })).to.deep.equal(['b', 'c']);
        for (const op of ['$lt', '$lte', '$gt', '$gte']) {
            expect(await at({ 'position.x': { [op]: '2' } }), `${op} '2'`).to.deep.equal([]);
            expect(await at({ displayName: { [op]: 5 } }), `${op} 5`).to.deep.equal([]);
        }
        expect(await at({ 'position.x': { $in: ['2'] } })).to.deep.equal([]);
        expect(await at({ 'position.x': '2' })).to.deep.equal([]);
    });

    it('$and, $or and several fields: every condition must hold', async () => {
        const s = await store();
        const at = async (query: any) => uids(await s.findAll(query));
        expect(await at({ $or: [{ 'position.x': { $lt: 2 } }, { displayName: 'delta' }] })).to.deep.equal(['a', 'd']);
        expect(await at({ $and: [{ 'position.x': { $gte: 2 } }, { displayName: { $lt: 'c' } }] })).to.deep.equal(['b', 'c']);
        expect(await at({ 'position.x': 2, displayName: 'bravo' })).to.deep.equal(['c']);
        expect(await at({ $or: [{ uid: 'zzz' }] })).to.deep.equal([]);
        expect(await at({ $or: [{ uid: 'a' }], $and: [{ uid: 'b' }] })).to.deep.equal([]);
    });

    it('count, findOne, deleteAll and sorted, limited findAll use the same conditions', async () => {
        const s = await store();
        expect(await s.count()).to.equal(5);
        expect(await s.count({ 'position.x': { $lte: 2 } })).to.equal(3);
        expect((await s.findOne({ 'position.x': { $gt: 1 } }))!.uid).to.equal('b');
        expect(await s.findOne({ 'position.x': { $gt: 3 } })).to.equal(undefined);
        const desc = await s.findAll({ 'position.x': { $exists: true } }, { sort: [['position.x', -1], ['displayName', 1]], limit: 3 });
        expect(uids(desc)).to.deep.equal(['d', 'b', 'c']);
        const asc = await s.findAll(undefined, { sort: [['displayName', -1]] });
        expect(uids(asc)).to.deep.equal(['e', 'd', 'c', 'b', 'a']);
        await s.deleteAll({ 'position.x': { $lt: 2 } });
        expect(uids(await s.findAll())).to.deep.equal(['b', 'c', 'd', 'e']);
        await s.deleteAll();
        expect(await s.count()).to.equal(0);
    });

    it('reads are copies: changing a found object does not change the store', async () => {
        const s = await store();
        const a = (await s.findByUID('a'))!;
        expect(a).to.be.instanceOf(DataObject);
        (a.getPosition() as Absolute2DPosition).x = 99;
        a.displayName = 'changed';
        const again = (await s.findByUID('a'))!;
        expect((again.getPosition() as Absolute2DPosition).x).to.equal(1);
        expect(again.displayName).to.equal('alpha');
        expect(await s.findByUID('nope')).to.equal(undefined);
    });

    it('equality on objects and arrays compares by value; a condition object without operators is such a value', async () => {
        const d = new MemoryDataService<string, any>(Object);
        await d.insert('r1', { uid: 'r1', data: { a: 1, b: [1, 2] }, tags: ['x', 'y'], parent: { child: null } });
        await d.insert('r2', { uid: 'r2', data: { a: 2 }, tags: [], parent: null });
        await d.insert('r3', { uid: 'r3', data: {}, tags: ['x'] });
        const at = async (query: any) => (await d.findAll(query)).map((r) => r.uid);
        expect(await at({ data: { a: 1, b: [1, 2] } })).to.deep.equal(['r1']);
        expect(await at({ data: { $eq: { a: 2 } } })).to.deep.equal(['r2']);
        expect(await at({ data: {} })).to.deep.equal(['r3']); // {} is a value, not an empty operator list
        expect(await at({ tags: ['x', 'y'] })).to.deep.equal(['r1']);
        expect(await at({ tags: { $in: [[], ['x']] } })).to.deep.equal(['r2', 'r3']);
        expect(await at({ tags: { $ne: ['x'] } })).to.deep.equal(['r1', 'r2']);
        expect(await at({ 'data.a': { $gte: 1 } })).to.deep.equal(['r1', 'r2']);
        expect(await at({ 'data.b': { $exists: true } })).to.deep.equal(['r1']);
        // a path through null or a missing step is undefined
        expect(await at({ 'parent.child': { $exists: true } })).to.deep.equal(['r1']);
        expect(await at({ 'parent.child.x': { $exists: false } })).to.deep.equal(['r1', 'r2', 'r3']);
        expect(await at({ 'parent.child': null })).to.deep.equal(['r1']);
        expect(await at({ missing: { $exists: false } })).to.deep.equal(['r1', 'r2', 'r3']);
        expect(await at({ 'data.a': { $gt: 0 }, uid: { $ne: 'r1' } })).to.deep.equal(['r2']);
        // an object mixing operators and fields is a value, not a condition
        await d.insert('r4', { uid: 'r4', data: { $gt: 1, a: 2 } });
        expect(await at({ data: { $gt: 1, a: 2 } })).to.deep.equal(['r4']);
        // NaN equals nothing (not null, as its JSON text would); booleans are not ordered
        await d.insert('r5', { uid: 'r5', n: NaN, flag: true });
        expect(await at({ n: null })).to.deep.equal([]);
        expect(await at({ n: { $eq: NaN } })).to.deep.equal([]);
        expect(await at({ flag: { $gt: false } })).to.deep.equal([]);
        expect(await at({ flag: true })).to.deep.equal(['r5']);
    });

    it('validates the whole query even when no stored value reaches a condition', async () => {
        const empty = new DataObjectService(new MemoryDataService(DataObject));
        await expect(empty.findAll({ uid: { $near: 1 } } as any)).to.be.rejectedWith(QueryError, 'Unknown query operator "$near" on "uid"');
        await expect(empty.count({ $or: [{ uid: 'a' }, { uid: { $size: 1 } }] } as any)).to.be.rejectedWith(QueryError, '"$size" on "uid"');
        await expect(empty.findAll({ $and: [5] } as any)).to.be.rejectedWith(QueryError, 'A query must be an object');
        await expect(empty.findAll({ $or: [null] } as any)).to.be.rejectedWith(QueryError, 'A query must be an object');
        const s = await store();
        // the first object fails the first condition, so matching alone would never see the bad operator
        await expect(s.findAll({ uid: 'zzz', displayName: { $like: 'a' } } as any)).to.be.rejectedWith(QueryError, '"$like" on "displayName"');
    });

    it('rejects unknown operators and bad shapes with a QueryError naming them, in every method', async () => {
        const s = await store();
        const bad: [object, RegExp][] = [
            [{ 'position.x': { $near: 1 } }, /Unknown query operator "\$near" on "position.x"/],
            [{ $where: 'x' }, /Unknown query operator "\$where"/],
            [{ $or: { uid: 'a' } }, /\$or needs an array of queries/],
            [{ $and: [{ uid: { $regex: 'a' } }] }, /Unknown query operator "\$regex" on "uid"/],
            [{ uid: { $in: 'a' } }, /\$in on "uid" needs an array/],
            [{ uid: { $nin: 'a' } }, /\$nin on "uid" needs an array/],
        ];
        for (const [query, message] of bad) {
            await expect(s.findAll(query as any)).to.be.rejectedWith(QueryError, message);
            await expect(s.count(query as any)).to.be.rejectedWith(QueryError, message);
            await expect(s.deleteAll(query as any)).to.be.rejectedWith(QueryError, message);
        }
        await expect(s.findAll([] as any)).to.be.rejectedWith(QueryError, 'A query must be an object');
        expect(await s.count()).to.equal(5);
    });
});

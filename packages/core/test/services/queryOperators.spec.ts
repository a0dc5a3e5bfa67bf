import { expect } from 'chai';
import {
    matchesQuery,
    validateQuery,
    QueryError,
    DataObject,
    DataFrame,
    MemoryDataService,
    DataObjectService,
    MAX_QUERY_DEPTH,
} from '../../src';

describe('query: regular expressions and $elemMatch', () => {
    it('a RegExp value matches strings, also with the g flag on every call', () => {
        const re = /wync/g;
        const a = new DataObject('mvdewync');
        const b = new DataObject('bsigner');
        for (let i = 0; i < 3; i++) {
            expect(matchesQuery(a, { uid: re })).to.equal(true);
            expect(matchesQuery(b, { uid: re })).to.equal(false);
        }
        expect(matchesQuery({ n: 5 }, { n: /5/ })).to.equal(false); // only strings match
    });

    it("$elemMatch: some element of an array, or of a frame's object Map, matches", () => {
        const f1 = new DataFrame();
        f1.addObject(new DataObject('a')).addObject(new DataObject('b'));
        const f2 = new DataFrame(new DataObject('c'));
        const q = { _objects: { $elemMatch: { uid: 'a' } } };
        expect(matchesQuery(f1, q)).to.equal(true);
        expect(matchesQuery(f2, q)).to.equal(false);
        expect(matchesQuery({ xs: [1, 5, 9] }, { xs: { $elemMatch: { $gt: 8 } } })).to.equal(true);
        expect(matchesQuery({ xs: [1, 5] }, { xs: { $elemMatch: { $gt: 8 } } })).to.equal(false);
        expect(matchesQuery({ xs: 'abc' }, { xs: { $elemMatch: { $eq: 'a' } } })).to.equal(false);
    });

    it('validateQuery checks inside $elemMatch', () => {
        expect(() => validateQuery({ xs: { $elemMatch: { $near: 1 } } })).to.throw(QueryError, /\$near/);
        expect(() => validateQuery({ xs: { $elemMatch: 3 } })).to.throw(QueryError, /needs a query object/);
    });

    it('a data service finds by RegExp', async () => {
        const service = new DataObjectService(new MemoryDataService(DataObject));
        await service.emitAsync('build');
        await service.insert('beacon-1', new DataObject('beacon-1'));
        await service.insert('phone', new DataObject('phone'));
        await service.insert('beacon-2', new DataObject('beacon-2'));
        const found = await service.findAll({ uid: /^beacon-/ });
        expect(found.map((o) => o.uid).sort()).to.eql(['beacon-1', 'beacon-2']);
    });

    it('$and / $or nest exactly MAX_QUERY_DEPTH levels; one more is a QueryError', () => {
        const nested = (levels: number, op: '$and' | '$or' = '$and'): any => {
            let q: any = { n: 1 };
            for (let i = 0; i < levels; i++) q = { [op]: [q] };
            return q;
        };
        expect(MAX_QUERY_DEPTH).to.equal(32);
        expect(() => validateQuery(nested(MAX_QUERY_DEPTH))).to.not.throw();
        expect(matchesQuery({ n: 1 }, nested(MAX_QUERY_DEPTH, '$or'))).to.equal(true);
        expect(() => validateQuery(nested(MAX_QUERY_DEPTH + 1))).to.throw(QueryError, /^\$and nests deeper than 32 levels$/);
        expect(() => validateQuery(nested(MAX_QUERY_DEPTH + 1, '$or'))).to.throw(QueryError, /^\$or nests deeper than 32 levels$/);
        expect(() => validateQuery(nested(10000))).to.throw(QueryError, /nests deeper/);
    });

    it('$eq compares objects and arrays by value, and null matches neither NaN nor 0', () => {
        expect(matchesQuery({ v: { a: 1, b: [2] } }, { v: { $eq: { a: 1, b: [2] } } })).to.equal(true);
        expect(matchesQuery({ v: { a: 1 } }, { v: { $eq: { a: 2 } } })).to.equal(false);
        expect(matchesQuery({ v: [1, 2] }, { v: { $eq: [1, 2] } })).to.equal(true);
        expect(matchesQuery({ v: NaN }, { v: { $eq: null } })).to.equal(false);
        expect(matchesQuery({ v: 0 }, { v: { $eq: null } })).to.equal(false);
    });
});

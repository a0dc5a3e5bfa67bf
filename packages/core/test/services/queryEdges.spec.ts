import { expect } from 'chai';
import { getPath, matchesQuery, validateQuery, QueryError } from '../../src';

describe('query: paths, equality and shapes at their edges', () => {
    it('getPath of a missing object is undefined, with or without dots', () => {
        expect(getPath(null, 'a')).to.equal(undefined);
        expect(getPath(undefined, 'a')).to.equal(undefined);
        expect(getPath(null, 'a.b')).to.equal(undefined);
        expect(getPath({ a: null }, 'a.b')).to.equal(undefined);
        expect(matchesQuery(null, { a: { $exists: false } })).to.equal(true);
    });

    it('getPath splits at every dot, a leading one too (the empty key first)', () => {
        const obj = { '': { a: 2 }, '.a': 1 };
        expect(getPath(obj, '.a')).to.equal(2);
        expect(getPath({ a: { '': 3 } }, 'a.')).to.equal(3);
        expect(getPath({ a: 4 }, 'a')).to.equal(4);
    });

    it('null as a plain value is an equality test, not an operator object', () => {
        expect(matchesQuery({ a: null }, { a: null })).to.equal(true);
        expect(matchesQuery({ a: 0 }, { a: null })).to.equal(false);
        expect(() => validateQuery({ a: null })).to.not.throw();
    });

    it('undefined as a plain value matches a missing field', () => {
        expect(matchesQuery({}, { a: undefined })).to.equal(true);
        expect(matchesQuery({ a: 1 }, { a: undefined })).to.equal(false);
        expect(() => validateQuery({ a: undefined })).to.not.throw();
    });

    it('two values equal by JSON text are not equal unless both are objects', () => {
        // JSON.stringify(Infinity) and JSON.stringify(-Infinity) are both "null"
        expect(matchesQuery({ x: Infinity }, { x: -Infinity })).to.equal(false);
        expect(matchesQuery({ x: Infinity }, { x: { $eq: -Infinity } })).to.equal(false);
        expect(matchesQuery({ x: NaN }, { x: null })).to.equal(false);
        // a Date's JSON is its ISO string in quotes, the same as the string's
        const iso = '1970-01-01T00:00:00.000Z';
        expect(matchesQuery({ t: iso }, { t: new Date(0) })).to.equal(false);
        expect(matchesQuery({ t: new Date(0) }, { t: iso })).to.equal(false);
        // an invalid Date's JSON is "null", like null's
        expect(matchesQuery({ t: null }, { t: new Date(NaN) })).to.equal(false);
        expect(matchesQuery({ t: new Date(NaN) }, { t: null })).to.equal(false);
        // two objects are compared by their JSON
        expect(matchesQuery({ t: new Date(0) }, { t: new Date(0) })).to.equal(true);
        expect(matchesQuery({ p: { x: 1, y: [2] } }, { p: { x: 1, y: [2] } })).to.equal(true);
        expect(matchesQuery({ p: { x: 1, y: [2] } }, { p: { x: 1, y: [3] } })).to.equal(false);
    });

    it('$elemMatch of null is refused with its own message', () => {
        expect(() => validateQuery({ xs: { $elemMatch: null } })).to.throw(QueryError, '$elemMatch on "xs" needs a query object');
        expect(() => validateQuery({ xs: { $elemMatch: [1] } })).to.throw(QueryError, '$elemMatch on "xs" needs a query object');
    });

    it('matchesQuery on an unvalidated query with an unknown operator throws a QueryError naming it', () => {
        expect(() => matchesQuery({ a: 1 }, { a: { $near: 1 } })).to.throw(QueryError, 'Unknown query operator "$near" on "a"');
    });

    it('$elemMatch looks into a Set', () => {
        expect(matchesQuery({ s: new Set([1, 9]) }, { s: { $elemMatch: { $gt: 8 } } })).to.equal(true);
        expect(matchesQuery({ s: new Set([1, 5]) }, { s: { $elemMatch: { $gt: 8 } } })).to.equal(false);
        expect(matchesQuery({ s: new Set([{ uid: 'a' }]) }, { s: { $elemMatch: { uid: 'a' } } })).to.equal(true);
        expect(matchesQuery({ m: new Map([['k', 9]]) }, { m: { $elemMatch: { $eq: 9 } } })).to.equal(true);
    });
});

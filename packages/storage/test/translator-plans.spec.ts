import { expect } from 'chai';
import { QueryTranslator, SQLiteDialect } from '../src';
import type { SQLQueryPlan } from '../src';
import { TestRecord } from './shared/TestRecord';

// The exact plans of QueryTranslator with SQLite's dialect: what goes into the SQL text, what
// is bound, what is left to run in process, and how a sort is written.
const d = new SQLiteDialect();
const V = (...k: string[]) => `json_extract(doc, '$${k.map((x) => `."${x}"`).join('')}')`;
const T = (...k: string[]) => `json_type(doc, '$${k.map((x) => `."${x}"`).join('')}')`;
const NUM = "IN ('integer','real')";
/** the two ORDER BY terms of a field not known to be numeric */
const RANK = (dir: string, ...k: string[]) => [
    `CASE ${T(...k)} WHEN 'integer' THEN 1 WHEN 'real' THEN 1 WHEN 'text' THEN 2 WHEN 'false' THEN 3 WHEN 'true' THEN 3 WHEN 'object' THEN 4 WHEN 'array' THEN 4 ELSE 0 END ${dir}`,
    `${V(...k)} ${dir}`,
];

/** a fresh translator per test (its path resolver caches, and Stryker runs the specs again) */
function records(columns?: ConstructorParameters<typeof QueryTranslator>[2]): QueryTranslator {
    return new QueryTranslator(d, TestRecord, columns);
}

function plan(query: any, options?: any): SQLQueryPlan {
    return records().translate(query, options);
}

describe('QueryTranslator: exact plans (SQLite)', () => {
    it('without a query or options: everything, in insertion order, and no limit keys', () => {
        for (const q of [undefined, null, {}]) {
            expect(plan(q), String(q)).to.deep.equal({ where: '1', orderBy: 'rowid', params: [], residual: undefined, sortInProcess: undefined });
        }
    });

    it('limits: a whole number from 0 goes into the SQL, anything else is applied in process', () => {
        expect(plan({}, { limit: 0 })).to.include({ limit: 0 }).and.not.have.property('limitInProcess');
        expect(plan({}, { limit: 3 })).to.include({ limit: 3 }).and.not.have.property('limitInProcess');
        expect(plan({}, { limit: -1 })).to.include({ limitInProcess: -1 }).and.not.have.property('limit');
        expect(plan({}, { limit: 1.5 })).to.include({ limitInProcess: 1.5 }).and.not.have.property('limit');
        expect(plan({ tags: ['a'] }, { limit: 2 })).to.include({ limitInProcess: 2 }).and.not.have.property('limit');
    });

    it('NaN: equal to nothing, unequal to everything, never ordered, dropped from $in', () => {
        expect(plan({ n: NaN })).to.deep.include({ where: '(0)', params: [] });
        expect(plan({ n: { $eq: NaN } })).to.deep.include({ where: '(0)', params: [] });
        expect(plan({ n: { $ne: NaN } })).to.deep.include({ where: '(1)', params: [] });
        for (const op of ['$lt', '$lte', '$gt', '$gte']) expect(plan({ n: { [op]: NaN } }), op).to.deep.include({ where: '(0)', params: [] });
        expect(plan({ n: { $in: [NaN, 1] } })).to.deep.include({ where: `(${V('n')} IN (@p1) AND ${T('n')} ${NUM})`, params: [1] });
        expect(plan({ n: { $in: [NaN] } })).to.deep.include({ where: '(0)', params: [] });
        expect(plan({ n: { $nin: [NaN] } })).to.deep.include({ where: '(1)', params: [] });
    });

    it('residuals: one condition as it is, several under $and; lists with an object stay in process', () => {
        expect(plan({ tags: ['a'] }).residual).to.deep.equal({ tags: ['a'] });
        expect(plan({ tags: ['a'], 'data.0': 1 })).to.deep.include({ where: '1', residual: { $and: [{ tags: ['a'] }, { 'data.0': 1 }] } });
        expect(plan({ any: { $in: [1, { a: 1 }] } })).to.deep.include({ where: '1', residual: { any: { $in: [1, { a: 1 }] } } });
        expect(plan({ any: { $nin: [{ a: 1 }, 'x'] } })).to.deep.include({ where: '1', residual: { any: { $nin: [{ a: 1 }, 'x'] } } });
        // an object with a key that is not an operator is a value to compare with, not operators
        expect(plan({ n: { $eq: 1, x: 2 } })).to.deep.include({ where: '1', params: [], residual: { n: { $eq: 1, x: 2 } } });
    });

    it('a sort direction other than 1 or -1 is left to the in-process sort', () => {
        expect(plan({}, { sort: [['n', 2]] })).to.deep.include({ orderBy: 'rowid', sortInProcess: [['n', 2]] });
        expect(plan({}, { sort: [['n', 0]] })).to.deep.include({ orderBy: 'rowid', sortInProcess: [['n', 0]] });
        expect(plan({}, { sort: [['n', -1]] })).to.deep.include({ orderBy: [...RANK('DESC', 'n'), 'rowid'].join(', '), sortInProcess: undefined });
    });

    it('a field every matching row has as a number sorts with one index-friendly term', () => {
        const numeric = (q: any, ...k: string[]) => expect(plan(q, { sort: [[k.join('.'), 1]] }).orderBy, JSON.stringify(q)).to.equal(`${V(...k)} ASC, rowid`);
        const ranked = (q: any, ...k: string[]) =>
            expect(plan(q, { sort: [[k.join('.'), 1]] }).orderBy, JSON.stringify(q)).to.equal([...RANK('ASC', ...k), 'rowid'].join(', '));
        numeric({ n: 5 }, 'n');
        numeric({ n: { $eq: 5 } }, 'n');
        numeric({ n: { $gt: 1 } }, 'n');
        numeric({ n: { $in: [1, 2] } }, 'n');
        numeric({ 'data.a': 5 }, 'data', 'a');
        numeric({ 'data.a': { $lte: 5 } }, 'data', 'a');
        numeric({ 'data.a': { $in: [5] } }, 'data', 'a');
        ranked({}, 'n');
        ranked({ n: { $ne: 5 } }, 'n');
        ranked({ n: NaN }, 'n');
        ranked({ n: 'a' }, 'n');
        ranked({ n: { $gt: 'a' } }, 'n');
        ranked({ n: { $nin: [1, 2] } }, 'n');
        ranked({ n: { $in: [1, 'a'] } }, 'n');
        ranked({ n: { $in: ['a', 'b'] } }, 'n');
        ranked({ n: { $exists: true } }, 'n');
        ranked({ name: 5 }, 'n'); // another field
    });

    it('field: the document keys, and the typed column of a path that has one', () => {
        const t = records({ 'data.a': { sql: 'a_col', type: 'number' } });
        expect(t.field('data.a')).to.deep.equal({ keys: ['data', 'a'], column: { sql: 'a_col', type: 'number' } });
        expect(t.field('data.b')).to.deep.equal({ keys: ['data', 'b'] });
        expect(t.field('data')).to.deep.equal({ keys: ['data'] });
        expect(t.field('data.a-b')).to.equal(undefined);
    });
});

describe('SQLiteDialect: exact SQL', () => {
    const bind = (v: unknown) => `?${String(v)}`;
    it('$in with numbers only, strings only, and mixed scalars', () => {
        expect(d.in({ keys: ['n'] }, [1, 2], bind)).to.equal(`${V('n')} IN (?1, ?2) AND ${T('n')} ${NUM}`);
        expect(d.in({ keys: ['n'] }, ['a'], bind)).to.equal(`${V('n')} IN (?a) AND ${T('n')} = 'text'`);
        expect(d.in({ keys: ['n'] }, [null], bind)).to.equal(`${T('n')} IN ('null')`);
        expect(d.in({ keys: ['n'] }, [1, 'a', true, false, null], bind)).to.equal(
            `(${V('n')} IN (?1) AND ${T('n')} ${NUM}) OR (${V('n')} IN (?a) AND ${T('n')} = 'text') OR (${T('n')} IN ('true', 'false', 'null'))`,
        );
    });

    it('ORDER BY terms: ascending and descending, ranked by JSON type unless numeric', () => {
        expect(d.orderBy({ keys: ['a', 'b'] }, 1, true)).to.deep.equal([`${V('a', 'b')} ASC`]);
        expect(d.orderBy({ keys: ['a', 'b'] }, -1, true)).to.deep.equal([`${V('a', 'b')} DESC`]);
        expect(d.orderBy({ keys: ['n'] }, 1, false)).to.deep.equal(RANK('ASC', 'n'));
        expect(d.path(['position', 'x'])).to.equal(`'$."position"."x"'`);
    });
});

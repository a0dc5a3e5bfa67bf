import { expect } from 'chai';
import { DataObject, QueryError } from '@openhps/core';
import { PostgresDataServiceDriver, StorageError } from '../src';

/** The driver's error mapping, as its operations apply it (no server is needed to construct the driver). */
class Probe extends PostgresDataServiceDriver<string, DataObject> {
    public map(e: unknown, uid?: string): Error {
        return this.toStorageError(e, uid);
    }
}

const probe = new Probe(DataObject, { schema: 'site', table: 'objects' });

function mapped(e: unknown, uid?: string): StorageError {
    const s = probe.map(e, uid);
    expect(s).to.be.instanceOf(StorageError);
    return s as StorageError;
}

/** what pg throws: an Error with the SQLSTATE (or node's errno name) as `code` */
function pgError(code: string | undefined, message = `failed with ${code}`): Error {
    return Object.assign(new Error(message), code === undefined ? {} : { code });
}

describe('PostgresDataServiceDriver: SQLSTATE and connection errors as StorageError codes', () => {
    it('maps each SQLSTATE class and code it knows, keeps the code, and names the table', () => {
        const cases: [string, string][] = [
            ['ECONNREFUSED', 'CONNECTION'],
            ['ENOTFOUND', 'CONNECTION'],
            ['EAI_AGAIN', 'CONNECTION'], // a DNS lookup that failed for now
            ['08006', 'CONNECTION'],
            ['08P01', 'CONNECTION'],
            ['28P01', 'CONNECTION'],
            ['28000', 'CONNECTION'],
            ['3D000', 'CONNECTION'],
            ['57P01', 'CONNECTION'],
            ['57P03', 'CONNECTION'],
            ['55P03', 'LOCKED'],
            ['40P01', 'LOCKED'],
            ['40001', 'LOCKED'],
            ['25006', 'READ_ONLY'],
            ['42P01', 'SCHEMA'],
            ['3F000', 'SCHEMA'],
            ['XX001', 'CORRUPT_DATABASE'],
            ['XX002', 'CORRUPT_DATABASE'],
            ['23505', 'QUERY'],
            ['42601', 'QUERY'],
            ['22P02', 'QUERY'],
            // codes that only contain a known class somewhere else
            ['22008', 'QUERY'],
            ['22028', 'QUERY'],
            ['2257P', 'QUERY'],
            ['XECONN', 'QUERY'],
            ['Econn', 'QUERY'],
            ['E', 'QUERY'],
        ];
        for (const [dbCode, code] of cases) {
            const cause = pgError(dbCode);
            const s = mapped(cause, 'u1');
            expect(s.code, dbCode).to.equal(code);
            expect(s.dbCode).to.equal(dbCode);
            expect(s.cause).to.equal(cause);
            expect(s.uid).to.equal('u1');
            expect(s.table).to.equal('site.objects');
            expect(s.message).to.equal(`PostgreSQL (site.objects): failed with ${dbCode}`);
        }
    });

    it('without a code: connection failures by their message, anything else QUERY', () => {
        expect(mapped(pgError(undefined, 'Connection terminated unexpectedly')).code).to.equal('CONNECTION');
        expect(mapped(pgError(undefined, 'timeout exceeded when trying to connect')).code).to.equal('CONNECTION');
        expect(mapped(pgError(undefined, 'could not connect to server')).code).to.equal('CONNECTION');
        const other = mapped(pgError(undefined, 'something else'));
        expect(other.code).to.equal('QUERY');
        expect(other.dbCode).to.equal(undefined);
        expect(other.uid).to.equal(undefined);
        // with a code, the message does not decide
        expect(mapped(pgError('23505', 'duplicate key: cannot connect the rows')).code).to.equal('QUERY');
    });

    it('a refused dual-stack connect (an AggregateError): the first error code of its parts, named in the message', () => {
        const refused = new AggregateError([new Error('no code'), pgError('ECONNREFUSED'), pgError('ETIMEDOUT')], '');
        const s = mapped(refused);
        expect(s.code).to.equal('CONNECTION');
        expect(s.dbCode).to.equal('ECONNREFUSED');
        expect(s.message).to.equal('PostgreSQL (site.objects): ECONNREFUSED');
        const some = mapped(Object.assign(new AggregateError([{ code: 17 }, null, { code: '08001' }] as any[], 'all failed')));
        expect(some.dbCode).to.equal('08001');
        expect(some.message).to.equal('PostgreSQL (site.objects): all failed');
        expect(mapped(new AggregateError([], '')).dbCode).to.equal(undefined);
    });

    it('something thrown that is not an error: QUERY with its text; OpenHPS errors pass through', () => {
        expect(mapped('boom').message).to.equal('PostgreSQL (site.objects): boom');
        expect(mapped('boom').code).to.equal('QUERY');
        expect(mapped(null).message).to.equal('PostgreSQL (site.objects): null');
        expect(mapped(undefined).message).to.equal('PostgreSQL (site.objects): undefined');
        expect(mapped({ code: 5, message: 'numeric code' }).dbCode).to.equal(undefined);
        const q = new QueryError('bad');
        expect(probe.map(q)).to.equal(q);
        const s = new StorageError('LOCKED', 'x');
        expect(probe.map(s)).to.equal(s);
    });
});

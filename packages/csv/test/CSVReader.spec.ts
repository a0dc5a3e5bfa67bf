// CSVReader on its own: options, conversions, limits, close and reset (every file in a fresh
// temporary directory, made per test by tmpFile/tmpDir).
import { expect } from 'chai';
import * as fs from 'fs';
import * as path from 'path';
import { CsvError } from 'csv-parse';
import { InvalidValueError } from '@openhps/core';
import { CSVError, CSVReader, CSVReaderOptions, CSVReadResult } from '../src';
import { tmpDir, tmpFile, cleanup } from './fixtures';

async function readAll(reader: CSVReader): Promise<CSVReadResult[]> {
    const out: CSVReadResult[] = [];
    for (let r = await reader.next(); r; r = await reader.next()) out.push(r);
    return out;
}

/** Rows as they are, errors as [line, code, fatal]. */
async function read(content: string | Buffer, options: CSVReaderOptions = {}): Promise<unknown[]> {
    const results = await readAll(new CSVReader(tmpFile('a.csv', content), options));
    return results.map((r) => (r.error ? [r.error.line, r.error.code, r.fatal] : r.row));
}

describe('CSVReader', () => {
    after(cleanup);

    describe('constructor checks', () => {
        it('rejects headers that are not an array of strings, with its message', () => {
            expect(() => new CSVReader('a.csv', { headers: 'x' as any })).to.throw(
                InvalidValueError,
                'CSV "a.csv": headers must be an array of strings',
            );
            expect(() => new CSVReader('a.csv', { headers: ['x', 1] as any })).to.throw(
                InvalidValueError,
                'CSV "a.csv": headers must be an array of strings',
            );
            expect(() => new CSVReader('a.csv', { headers: ['x', 'y'] })).to.not.throw();
        });

        it('rejects an unknown type and a typed column that is not a header, naming them', () => {
            expect(() => new CSVReader('a.csv', { types: { x: 'float' as any } })).to.throw(
                InvalidValueError,
                'CSV "a.csv": unknown type "float" for column "x"',
            );
            expect(() => new CSVReader('a.csv', { headers: ['a', 'b'], types: { c: 'number' } })).to.throw(
                InvalidValueError,
                'CSV "a.csv": types names column "c", which is not one of the headers (a, b)',
            );
        });

        it('takes typed columns by index only (digits) in a file without header', () => {
            for (const column of ['x', '1x', 'x1']) {
                expect(() => new CSVReader('a.csv', { header: false, types: { [column]: 'number' } })).to.throw(
                    InvalidValueError,
                    `CSV "a.csv": a file without header has typed columns by index ({ 0: 'number' }), not "${column}"`,
                );
            }
            expect(() => new CSVReader('a.csv', { header: false, types: { 12: 'number' } })).to.not.throw();
        });

        it("names the file in csv-parse's refusals", () => {
            expect(() => new CSVReader('a.csv', { delimiter: '' })).to.throw(InvalidValueError, /^CSV "a\.csv": Invalid option delimiter/);
        });

        it('checks maxRecordSize and maxFields: non-negative integers, 0 allowed', () => {
            for (const bad of [-1, 1.5]) {
                expect(() => new CSVReader('a.csv', { maxRecordSize: bad })).to.throw(
                    InvalidValueError,
                    `CSV "a.csv": maxRecordSize must be a non-negative integer, got ${bad}`,
                );
                expect(() => new CSVReader('a.csv', { maxFields: bad })).to.throw(
                    InvalidValueError,
                    'maxFields must be a non-negative integer',
                );
            }
            expect(() => new CSVReader('a.csv', { maxRecordSize: 0, maxFields: 0 })).to.not.throw();
        });
    });

    describe('options', () => {
        it('applies csv-parse options given in parse when the named option is not set', async () => {
            expect(await read('a;b\n1;2\n', { parse: { delimiter: ';' } })).to.deep.equal([{ a: '1', b: '2' }]);
            expect(await read("a,b\n'1,2',3\n", { parse: { quote: "'" } })).to.deep.equal([{ a: '1,2', b: '3' }]);
            expect(await read('a,b\n"1\\"2",3\n', { parse: { escape: '\\' } })).to.deep.equal([{ a: '1"2', b: '3' }]);
            expect(await read('a,b\n# note\n1,2\n', { parse: { comment: '#' } })).to.deep.equal([{ a: '1', b: '2' }]);
            expect(await read('a\n\n1\n', { parse: { skip_empty_lines: false } })).to.deep.equal([{ a: '' }, { a: '1' }]);
            expect(await read('a,b\n 1 , 2 \n', { parse: { trim: true } })).to.deep.equal([{ a: '1', b: '2' }]);
            expect(await read('junk\na,b\n1,2\n', { parse: { from_line: 2 } })).to.deep.equal([{ a: '1', b: '2' }]);
            expect(await read(Buffer.from('a\n\xe9\n', 'latin1'), { parse: { encoding: 'latin1' } })).to.deep.equal([{ a: 'é' }]);
        });

        it('the named options win over parse', async () => {
            expect(await read('a;b\n1;2\n', { delimiter: ';', parse: { delimiter: '|' } })).to.deep.equal([{ a: '1', b: '2' }]);
            expect(await read('a,b\n"1\\"2",3\n', { escape: '\\', parse: { escape: '"' } })).to.deep.equal([{ a: '1"2', b: '3' }]);
            expect(await read('a,b\n 1 , 2 \n', { trim: true, parse: { trim: false } })).to.deep.equal([{ a: '1', b: '2' }]);
            expect(await read('a,b\n 1 , 2 \n', { trim: false, parse: { trim: true } })).to.deep.equal([{ a: ' 1 ', b: ' 2 ' }]);
            expect(await read('junk\na,b\n1,2\n', { fromLine: 2, parse: { from_line: 1 } })).to.deep.equal([{ a: '1', b: '2' }]);
            expect(await read(Buffer.from('a\n\xe9\n', 'latin1'), { encoding: 'latin1', parse: { encoding: 'utf8' } })).to.deep.equal([
                { a: 'é' },
            ]);
            expect(await read('a\n\n1\n', { skipEmptyLines: true, parse: { skip_empty_lines: false } })).to.deep.equal([{ a: '1' }]);
        });

        it('skips empty lines by default, without an error for them', async () => {
            expect(await read('a,b\n\n1,2\n\n\n3,4\n')).to.deep.equal([
                { a: '1', b: '2' },
                { a: '3', b: '4' },
            ]);
        });

        it('relaxColumnCount: true accepts rows with more and with fewer fields; more and less only their own kind', async () => {
            const file = 'a,b\n1,2,3\n4\n5,6\n';
            expect(await read(file, { relaxColumnCount: true })).to.deep.equal([
                { a: '1', b: '2' },
                { a: '4', b: undefined },
                { a: '5', b: '6' },
            ]);
            expect(await read(file, { relaxColumnCount: 'more' })).to.deep.equal([
                { a: '1', b: '2' },
                [3, 'CSV_COLUMN_COUNT', false],
                { a: '5', b: '6' },
            ]);
            expect(await read(file, { relaxColumnCount: 'less' })).to.deep.equal([
                [2, 'CSV_COLUMN_COUNT', false],
                { a: '4', b: undefined },
                { a: '5', b: '6' },
            ]);
        });

        it('a missing field of a typed column stays undefined (relaxColumnCount)', async () => {
            expect(await read('a,b\n1\n', { relaxColumnCount: true, types: { a: 'number', b: 'number' } })).to.deep.equal([
                { a: 1, b: undefined },
            ]);
        });

        it('reads highWaterMark bytes at a time', async () => {
            const file = tmpFile('big.csv', 'i\n' + Array.from({ length: 20000 }, (_, i) => i).join('\n') + '\n');
            const reader = new CSVReader(file, { highWaterMark: 100 });
            expect(reader.bytesRead).to.equal(0); // nothing opened yet
            expect((await reader.next())!.row).to.deep.equal({ i: '0' });
            expect(reader.bytesRead).to.equal(100);
            reader.close();
        });
    });

    describe('typed columns', () => {
        it('reads the booleans true/1/yes and false/0/no in any case and with spaces, and refuses others', async () => {
            const values = ['true', '1', 'YES', ' yes ', 'False', '0', 'no', ' NO '];
            expect(await read(`b\n${values.join('\n')}\nmaybe\n`, { types: { b: 'boolean' } })).to.deep.equal([
                ...[true, true, true, true, false, false, false, false].map((b) => ({ b })),
                [10, 'CSV_TYPE', false],
            ]);
            const results = await readAll(new CSVReader(tmpFile('b.csv', 'b\nmaybe\n'), { types: { b: 'boolean' } }));
            expect(results[0].error!.message).to.match(/:2: column "b": "maybe" is not a boolean$/);
        });

        it('an integer column refuses fractions; a field of spaces is empty', async () => {
            const file = tmpFile('i.csv', 'i,n\n2.5,1\n3,  \n');
            const results = await readAll(new CSVReader(file, { types: { i: 'integer', n: 'number' } }));
            expect(results[0].error).to.include({ line: 2, code: 'CSV_TYPE', column: 'i' });
            expect(results[0].error!.message).to.equal(`${file}:2: column "i": "2.5" is not an integer`);
            expect(results[1].row).to.deep.equal({ i: 3, n: undefined });
        });

        it('a converter that throws gives CSV_TYPE with its message and cause', async () => {
            const file = tmpFile('c.csv', 'c\nx\n');
            const failure = new Error('no x here');
            const results = await readAll(
                new CSVReader(file, {
                    types: {
                        c: () => {
                            throw failure;
                        },
                    },
                }),
            );
            expect(results[0].error!.message).to.equal(`${file}:2: column "c": no x here`);
            expect(results[0].error!.cause).to.equal(failure);
            const thrown = await readAll(
                new CSVReader(file, {
                    types: {
                        c: () => {
                            throw 'plain';
                        },
                    },
                }),
            );
            expect(thrown[0].error!.message).to.equal(`${file}:2: column "c": plain`);
            const nothing = await readAll(
                new CSVReader(file, {
                    types: {
                        c: () => {
                            throw undefined;
                        },
                    },
                }),
            );
            expect(nothing[0].error!.message).to.equal(`${file}:2: column "c": undefined`);
        });

        it('info.fields keeps the unconverted fields of a file without header', async () => {
            const results = await readAll(new CSVReader(tmpFile('a.csv', '1,x\n'), { header: false, types: { 0: 'number' } }));
            expect(results[0].row).to.deep.equal([1, 'x']);
            expect(results[0].info!.fields).to.deep.equal(['1', 'x']);
        });
    });

    describe('headers', () => {
        it('keeps its own copy of headers and of the header it hands out', async () => {
            const headers = ['a', 'b'];
            const reader = new CSVReader(tmpFile('a.csv', '1,2\n3,4\n'), { headers });
            headers[0] = 'changed';
            reader.header!.push('c');
            expect(reader.header).to.deep.equal(['a', 'b']);
            const first = (await reader.next())!;
            first.info!.header!.push('d');
            expect(first.row).to.deep.equal({ a: '1', b: '2' });
            expect((await reader.next())!.row).to.deep.equal({ a: '3', b: '4' });
            // reset() takes the headers as they are then, and copies them again
            reader.reset();
            headers[1] = 'later';
            expect((await reader.next())!.row).to.deep.equal({ changed: '1', b: '2' });
            reader.close();
        });

        it('has no header before reading a file without header row or headers', () => {
            expect(new CSVReader('a.csv', { header: false }).header).to.equal(undefined);
        });

        it('names the missing typed column and the header in CSV_HEADER', async () => {
            const file = tmpFile('a.csv', 'x,y\n1,2\n');
            const results = await readAll(new CSVReader(file, { types: { z: 'number' } }));
            expect(results).to.have.length(1);
            expect(results[0].fatal).to.equal(true);
            expect(results[0].error!.message).to.equal(`${file}:1: types names column "z", which the header does not have (x, y)`);
        });
    });

    describe('errors of the file and of the syntax', () => {
        it('check() refuses a directory, naming the file', async () => {
            const dir = tmpDir();
            const error = await new CSVReader(dir).check().then(
                () => expect.fail('check should fail'),
                (e: unknown) => e as CSVError,
            );
            expect(error).to.include({ file: dir, code: 'CSV_FILE', line: undefined });
            expect(error.message).to.equal(`${dir}: cannot read the file: ${dir} is not a file`);
        });

        it('reading a directory without check() gives one fatal CSV_FILE error, then nothing', async () => {
            const dir = tmpDir();
            const reader = new CSVReader(dir);
            const result = (await reader.next())!;
            expect(result.fatal).to.equal(true);
            expect(result.error).to.include({ file: dir, code: 'CSV_FILE' });
            expect(result.error!.message).to.match(/cannot read the file: EISDIR/);
            expect((result.error!.cause as NodeJS.ErrnoException).code).to.equal('EISDIR');
            expect(await reader.next()).to.equal(undefined);
            expect(reader.done).to.equal(true);
        });

        it('a parse error keeps csv-parse error as its cause; done only once every result is handed out', async () => {
            const reader = new CSVReader(tmpFile('a.csv', 'a,b\n1,2\n3,4"x\n5,6"y\n'));
            expect(reader.done).to.equal(false);
            const done: boolean[] = [];
            const results: CSVReadResult[] = [];
            for (let r = await reader.next(); r; r = await reader.next()) {
                results.push(r);
                done.push(reader.done);
            }
            expect(results.map((r) => r.error?.line ?? r.row)).to.deep.equal([{ a: '1', b: '2' }, 3, 4]);
            expect(done).to.deep.equal([false, false, true]);
            expect(results.map((r) => r.fatal)).to.deep.equal([undefined, false, false]);
            expect(results[1].error!.code).to.equal('CSV_PARSE');
            expect(results[1].error!.cause).to.be.instanceOf(CsvError);
            expect(await reader.next()).to.equal(undefined);
            expect(await reader.next()).to.equal(undefined);
        });
    });

    describe('limits', () => {
        it('maxFields ends the reading at the row that passes it, on the line where that row starts', async () => {
            const file = tmpFile('a.csv', 'a,b\n1,2\n"x\ny",2,3,4,5\n6,7\n');
            const results = await readAll(new CSVReader(file, { maxFields: 3 }));
            expect(results.map((r) => (r.error ? [r.error.line, r.error.code, r.fatal] : r.row))).to.deep.equal([
                { a: '1', b: '2' },
                [3, 'CSV_LIMIT', true],
            ]);
            expect(results[1].error!.message).to.equal(`${file}:3: a row has more than 3 fields (maxFields); the file is not read further`);
            // exactly maxFields fields are allowed; 0 is no limit
            expect(await read('a,b,c\n1,2,3\n', { maxFields: 3 })).to.deep.equal([{ a: '1', b: '2', c: '3' }]);
            const wide = Array.from({ length: 12000 }, (_, i) => i);
            expect((await read(`${wide.join(',')}\n`, { maxFields: 0, header: false }))[0]).to.have.length(12000);
            expect(await read(`${wide.join(',')}\n`, { header: false })).to.deep.equal([[1, 'CSV_LIMIT', true]]);
        });

        it('maxRecordSize names the line where the row starts; the limit is read again after reset()', async () => {
            const file = tmpFile('a.csv', `a,b\n1,2\n"x\n${'y'.repeat(100)}",3\n5,6\n`);
            const reader = new CSVReader(file, { maxRecordSize: 50 });
            for (let run = 0; run < 2; run++) {
                const results = await readAll(reader);
                expect(results.map((r) => (r.error ? [r.error.line, r.error.code, r.fatal] : r.row))).to.deep.equal([
                    { a: '1', b: '2' },
                    [3, 'CSV_LIMIT', true],
                ]);
                expect(results[1].error!.message).to.equal(
                    `${file}:3: a row is larger than 50 characters (maxRecordSize); the file is not read further`,
                );
                reader.reset();
            }
            // the limit on the last row
            expect(await read(`a\n1\n${'y'.repeat(100)}\n`, { maxRecordSize: 50 })).to.deep.equal([{ a: '1' }, [3, 'CSV_LIMIT', true]]);
        });
    });

    describe('close', () => {
        it('close() ends the reading: done at once, further rows undefined, also for a read in progress', async () => {
            const file = tmpFile('a.csv', 'i\n' + Array.from({ length: 1000 }, (_, i) => i).join('\n') + '\n');
            const reader = new CSVReader(file);
            expect((await reader.next())!.row).to.deep.equal({ i: '0' });
            reader.close();
            expect(reader.done).to.equal(true);
            expect(await reader.next()).to.equal(undefined);

            const pending = new CSVReader(file);
            const first = pending.next();
            pending.close();
            expect(await first).to.equal(undefined);
            expect(pending.done).to.equal(true);
        });
    });

    it('CSVError: a file-wide error has no line; the code defaults to CSV_PARSE', () => {
        const e = new CSVError('broken', 'f.csv');
        expect(e.message).to.equal('f.csv: broken');
        expect(e.line).to.equal(undefined);
        expect(e.code).to.equal('CSV_PARSE');
        expect(new CSVError('broken', 'f.csv', 0).message).to.equal('f.csv:0: broken');
        expect(e).to.include({ file: 'f.csv', column: undefined });
        expect(new CSVError('x', 'f.csv', 2, { column: 'c', code: 'CSV_TYPE' })).to.include({ column: 'c', code: 'CSV_TYPE', line: 2 });
    });

    it('reads a file given by a relative path against the working directory of construction', async () => {
        const file = tmpFile('rel.csv', 'a\n1\n');
        const reader = new CSVReader(path.relative(process.cwd(), file));
        expect(reader.path).to.equal(file);
        expect(reader.file).to.equal(path.relative(process.cwd(), file));
        expect((await readAll(reader)).map((r) => r.row)).to.deep.equal([{ a: '1' }]);
        expect(fs.existsSync(file)).to.equal(true);
    });
});

// CSVWriter on its own: header checks, options, the order of reserved places, open/close, append
// (every file in a fresh temporary directory, made per test by tmpDir/tmpFile).
import { expect } from 'chai';
import * as fs from 'fs';
import * as path from 'path';
import { InvalidValueError } from '@openhps/core';
import { CSVError, CSVWriter, CSVWriterOptions, escapeFormula, unescapeFormula } from '../src';
import { tmpDir, tmpFile, cleanup } from './fixtures';

const header = [{ id: 'n', title: 'number' }, { id: 'text' }];

/** Write the records with a new writer into a new file and return the file's text. */
async function written(records: Record<string, unknown>[], options: CSVWriterOptions = {}): Promise<string> {
    const file = path.join(tmpDir(), 'out.csv');
    const writer = new CSVWriter(file, header, options);
    await writer.write(records);
    await writer.close();
    return fs.readFileSync(file, 'utf8');
}

async function rejection(p: Promise<unknown>): Promise<CSVError> {
    return p.then(
        () => expect.fail('should reject'),
        (e: unknown) => e as CSVError,
    );
}

describe('CSVWriter', () => {
    after(cleanup);

    it('refuses a bad header item or delimiter, and csv-stringify options it refuses, naming the file', () => {
        expect(() => new CSVWriter('a.csv', [])).to.throw(
            InvalidValueError,
            'CSV "a.csv": the header must be a non-empty array of { id, title }',
        );
        expect(() => new CSVWriter('a.csv', 'n' as any)).to.throw(InvalidValueError, 'the header must be a non-empty array');
        for (const item of [null, 'n', { id: 1 }, { id: 'n', title: 2 }]) {
            expect(() => new CSVWriter('a.csv', [item as any])).to.throw(
                InvalidValueError,
                `CSV "a.csv": every header item needs a string id (and title), got ${JSON.stringify(item)}`,
            );
        }
        expect(() => new CSVWriter('a.csv', [{ id: 'n' }, { id: 'm', title: 'M' }])).to.not.throw();
        expect(() => new CSVWriter('a.csv', header, { delimiter: 5 as any })).to.throw(
            InvalidValueError,
            'CSV "a.csv": the delimiter must be a non-empty string, got 5',
        );
        expect(() => new CSVWriter('a.csv', header, { stringify: { record_delimiter: 5 as any } })).to.throw(
            InvalidValueError,
            /^CSV "a\.csv": Invalid Option: record_delimiter must be a buffer or a string/,
        );
    });

    it('writes with recordDelimiter and quoted, named or through stringify; the named options win', async () => {
        expect(await written([{ n: 1, text: 'a' }], { recordDelimiter: '\r\n' })).to.equal('number,text\r\n1,a\r\n');
        expect(await written([{ n: 1, text: 'a' }], { stringify: { record_delimiter: 'windows' } })).to.equal('number,text\r\n1,a\r\n');
        expect(await written([{ n: 1, text: 'a' }], { recordDelimiter: 'unix', stringify: { record_delimiter: 'windows' } })).to.equal(
            'number,text\n1,a\n',
        );
        expect(await written([{ n: 1, text: 'a' }], { quoted: true })).to.equal('"number","text"\n"1","a"\n');
        expect(await written([{ n: 1, text: 'a' }], { stringify: { quoted: true } })).to.equal('"number","text"\n"1","a"\n');
        expect(await written([{ n: 1, text: 'a' }], { quoted: false, stringify: { quoted: true } })).to.equal('number,text\n1,a\n');
        expect(await written([{ n: 1, text: 'a' }], { header: false })).to.equal('1,a\n');
    });

    it('writes a null record as an empty row and refuses a string record, formula-like or not', async () => {
        expect(await written([null as any, { n: 2 }])).to.equal('number,text\n,\n2,\n');
        const file = path.join(tmpDir(), 'out.csv');
        const writer = new CSVWriter(file, header);
        for (const bad of ['=x', 'x']) {
            const error = await rejection(writer.write([bad as any]));
            expect(error).to.include({ file, code: 'CSV_RECORD' });
            expect(error.message).to.equal(`${file}: cannot write a record: Invalid Record: expect an array or an object, got "${bad}"`);
        }
        await writer.write({ n: 1, text: 'a' });
        await writer.close();
        expect(fs.readFileSync(file, 'utf8')).to.equal('number,text\n1,a\n');
        expect(writer.rowsWritten).to.equal(1);
    });

    it('escapeFormula and unescapeFormula leave non-strings, numbers and text without the quote alone', () => {
        expect(escapeFormula(-Infinity)).to.equal(-Infinity);
        const array = ["'", '=x'];
        expect(unescapeFormula(array)).to.equal(array);
        expect(unescapeFormula('x=1')).to.equal('x=1');
        expect(unescapeFormula("'-1.5")).to.equal("'-1.5");
        expect(unescapeFormula("'")).to.equal("'");
        expect(unescapeFormula("'+x")).to.equal('+x');
    });

    it('isOpen, open after close, write after close, close without open, flush without writes', async () => {
        const file = path.join(tmpDir(), 'out.csv');
        const writer = new CSVWriter(file, header);
        await writer.flush();
        expect(writer.isOpen).to.equal(false);
        await writer.open();
        expect(writer.isOpen).to.equal(true);
        await writer.close();
        expect(writer.isOpen).to.equal(false);
        await writer.close();
        const open = await rejection(writer.open());
        expect(open).to.include({ file, code: 'CSV_FILE', line: undefined });
        expect(open.message).to.equal(`${file}: the file was closed`);
        for (const records of [[], [{ n: 1 }]]) {
            const write = await rejection(writer.write(records));
            expect(write).to.include({ file, code: 'CSV_FILE' });
            expect(write.message).to.equal(`${file}: the file was closed`);
        }
        expect(fs.readFileSync(file, 'utf8')).to.equal('number,text\n');

        // an empty write opens nothing
        const empty = new CSVWriter(path.join(tmpDir(), 'empty.csv'), header);
        await empty.write([]);
        expect(fs.existsSync(empty.path)).to.equal(false);
        expect(empty.isOpen).to.equal(false);

        const never = new CSVWriter(path.join(tmpDir(), 'never.csv'), header);
        await never.close();
        expect(fs.existsSync(never.path)).to.equal(false);
        await expect(never.write({ n: 1 })).to.be.rejectedWith(CSVError, 'the file was closed');
    });

    it('a filled place cannot be filled again or cancelled; a cancelled one resolves its fill and is skipped', async () => {
        const file = path.join(tmpDir(), 'out.csv');
        const writer = new CSVWriter(file, header);
        const first = writer.reserve();
        const second = writer.reserve();
        const third = writer.reserve();
        const done = second.fill([{ n: 2 }]);
        second.fill([{ n: 22 }]);
        second.cancel();
        third.cancel();
        const cancelled = third.fill([{ n: 3 }]);
        first.fill([{ n: 1 }]);
        await done;
        await cancelled;
        await writer.close();
        expect(fs.readFileSync(file, 'utf8')).to.equal('number,text\n1,\n2,\n');
        expect(writer.rowsWritten).to.equal(2);
    });

    it('refuses a file whose directory is a file, with CSV_FILE', async () => {
        const notDir = tmpFile('plain.txt', 'x');
        const writer = new CSVWriter(path.join(notDir, 'out.csv'), header);
        const error = await rejection(writer.open());
        expect(error).to.include({ code: 'CSV_FILE' });
        expect(error.message).to.equal(`${writer.file}: cannot write the file: "${notDir}" is not a directory`);
        const dir = tmpDir();
        const isDir = await rejection(new CSVWriter(dir, header).open());
        expect(isDir.code).to.equal('CSV_FILE');
        expect(isDir.message).to.match(/cannot open the file for writing: EISDIR/);
        expect((isDir.cause as NodeJS.ErrnoException).code).to.equal('EISDIR');
    });

    it('appends on a new line after every kind of row separator (and adds the separator when it is missing)', async () => {
        const cases: [string, CSVWriterOptions, string][] = [
            ['number,text\r', {}, 'number,text\r2,\n'],
            ['number,text\r\n', { recordDelimiter: 'windows' }, 'number,text\r\n2,\r\n'],
            ['number,text', { recordDelimiter: 'windows' }, 'number,text\r\n2,\r\n'],
            ['number,text', { stringify: { record_delimiter: 'windows' } }, 'number,text\r\n2,\r\n'],
            ['number,text', { recordDelimiter: 'mac' }, 'number,text\r2,\r'],
            ['number,text', { recordDelimiter: 'unix' }, 'number,text\n2,\n'],
            ['number,text', { recordDelimiter: ';;' }, 'number,text;;2,;;'],
            ['number,text;;', { recordDelimiter: ';;' }, 'number,text;;2,;;'],
            ['number,text', { recordDelimiter: 'ascii' }, 'number,text\u001e2,\u001e'],
            ['number,text\u001e', { recordDelimiter: 'ascii' }, 'number,text\u001e2,\u001e'],
            ['number,text\u2028', { recordDelimiter: 'unicode' }, 'number,text\u20282,\u2028'],
            ['number,text', { recordDelimiter: 'unicode' }, 'number,text\u20282,\u2028'],
            ['number,text\n', { recordDelimiter: 'windows' }, 'number,text\n2,\r\n'],
            ['n', { stringify: { record_delimiter: Buffer.from('|') } }, 'n|2,|'],
        ];
        for (const [before, options, after] of cases) {
            const file = tmpFile('out.csv', before);
            const writer = new CSVWriter(file, header, { ...options, append: true });
            await writer.write({ n: 2 });
            await writer.close();
            expect(fs.readFileSync(file, 'utf8'), JSON.stringify([before, options])).to.equal(after);
        }
    });
});

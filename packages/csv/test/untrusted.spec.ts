import { expect } from 'chai';
import * as fs from 'fs';
import { CSVError, CSVReader, CSVReadResult, CSVWriter, escapeFormula, unescapeFormula } from '../src';
import * as path from 'path';
import { tmpDir, cleanup } from './fixtures';

async function readAll(reader: CSVReader): Promise<CSVReadResult[]> {
    const out: CSVReadResult[] = [];
    for (let r = await reader.next(); r; r = await reader.next()) out.push(r);
    return out;
}

describe('CSV with untrusted input', function () {
    this.timeout(60000);
    let dir: string;
    before(() => (dir = tmpDir()));

    /** A file of `head`, then `chunks` times 8 MiB of the character `fill`, then `tail`. */
    function bigFile(name: string, head: string, fill: string, chunks: number, tail: string): string {
        const file = path.join(dir, name);
        const fd = fs.openSync(file, 'w');
        fs.writeSync(fd, head);
        const chunk = Buffer.alloc(8 * 1024 * 1024, fill);
        for (let i = 0; i < chunks; i++) fs.writeSync(fd, chunk);
        fs.writeSync(fd, tail);
        fs.closeSync(fd);
        return file;
    }
    after(() => cleanup());

    it('escapeFormula escapes = + - @ tab CR starts; numbers and numeric text stay as they are', () => {
        expect(escapeFormula('=HYPERLINK("x")')).to.equal(`'=HYPERLINK("x")`);
        expect(escapeFormula('+cmd')).to.equal(`'+cmd`);
        expect(escapeFormula('-2+3+cmd|')).to.equal(`'-2+3+cmd|`);
        expect(escapeFormula('@SUM(A1)')).to.equal(`'@SUM(A1)`);
        expect(escapeFormula('\t=1')).to.equal(`'\t=1`);
        expect(escapeFormula('\r=1')).to.equal(`'\r=1`);
        expect(escapeFormula('-1.5')).to.equal('-1.5');
        expect(escapeFormula('+3e-7')).to.equal('+3e-7');
        expect(escapeFormula(-1.5)).to.equal(-1.5);
        expect(escapeFormula('a=b')).to.equal('a=b');
        expect(unescapeFormula(`'=HYPERLINK("x")`)).to.equal('=HYPERLINK("x")');
        expect(unescapeFormula(`'plain`)).to.equal(`'plain`);
    });

    it('writes =HYPERLINK("x") escaped by default, reads it back as the original text; escapeFormulae: false writes it as it is', async () => {
        const file = path.join(dir, 'formula.csv');
        const writer = new CSVWriter(file, [{ id: 'label' }, { id: 'x' }]);
        await writer.write([
            { label: '=HYPERLINK("x")', x: -2 },
            { label: '@cmd', x: 1.5 },
            { label: 'ok', x: '-7' },
        ]);
        await writer.close();
        expect(fs.readFileSync(file, 'utf8')).to.equal(`label,x\n"'=HYPERLINK(""x"")",-2\n'@cmd,1.5\nok,-7\n`);
        const rows = (await readAll(new CSVReader(file, { types: { x: 'number' } }))).map((r) => r.row);
        expect(rows).to.deep.equal([
            { label: '=HYPERLINK("x")', x: -2 },
            { label: '@cmd', x: 1.5 },
            { label: 'ok', x: -7 },
        ]);
        const raw = (await readAll(new CSVReader(file, { escapeFormulae: false }))).map((r) => r.row);
        expect(raw[0]).to.deep.equal({ label: `'=HYPERLINK("x")`, x: '-2' });

        const plain = path.join(dir, 'plain.csv');
        const w2 = new CSVWriter(plain, [{ id: 'label' }], { escapeFormulae: false });
        await w2.write({ label: '=HYPERLINK("x")' });
        await w2.close();
        expect(fs.readFileSync(plain, 'utf8')).to.equal('label\n"=HYPERLINK(""x"")"\n');
    });

    it('a 200 MB line of commas gives a fatal CSVError CSV_LIMIT (maxFields) and the process lives', async () => {
        const file = bigFile('commas.csv', 'a,b\n1,2\n', ',', 25, '\n3,4\n');
        expect(fs.statSync(file).size).to.be.greaterThan(200 * 1000 * 1000);
        const heapBefore = process.memoryUsage().heapUsed;
        const reader = new CSVReader(file);
        const results = await readAll(reader);
        // the reading stops at the row that passed the limit: a few 64 KiB chunks, not the rest of its 200 MB
        expect(reader.bytesRead).to.be.below(1024 * 1024);
        expect(results).to.have.length(2);
        expect(results[0].row).to.deep.equal({ a: '1', b: '2' });
        const error = results[1].error!;
        expect(error).to.be.instanceOf(CSVError);
        expect(error.code).to.equal('CSV_LIMIT');
        expect(error.line).to.equal(3);
        expect(results[1].fatal).to.equal(true);
        expect(error.message).to.contain('more than 10000 fields (maxFields)');
        expect((process.memoryUsage().heapUsed - heapBefore) / 1024 / 1024).to.be.lessThan(100);
        fs.unlinkSync(file);
    });

    it('a 40 MB row past maxRecordSize: the rows before it are handed out, then CSV_LIMIT, and the rest is not read', async () => {
        const file = bigFile('long-row.csv', 'a,b\n1,2\n3,4\n', 'x', 5, ',5\n6,7\n');
        const reader = new CSVReader(file); // maxRecordSize: 1 MiB by default
        const results = await readAll(reader);
        expect(results.map((r) => r.row ?? r.error!.code)).to.deep.equal([{ a: '1', b: '2' }, { a: '3', b: '4' }, 'CSV_LIMIT']);
        expect(results[2].fatal).to.equal(true);
        expect(results[2].error!.line).to.equal(4);
        // the limit is passed 1 MiB into the row: the reading ends a chunk or two later, not 40 MB later
        expect(reader.bytesRead).to.be.below(2 * 1024 * 1024);
        fs.unlinkSync(file);
    });

    it('a row larger than maxRecordSize gives a fatal CSVError CSV_LIMIT', async () => {
        const file = path.join(dir, 'wide.csv');
        fs.writeFileSync(file, `a,b\n1,2\n${'x'.repeat(5000)},3\n5,6\n`);
        const results = await readAll(new CSVReader(file, { maxRecordSize: 4096 }));
        expect(results.map((r) => r.row ?? r.error!.code)).to.deep.equal([{ a: '1', b: '2' }, 'CSV_LIMIT']);
        expect(results[1].error!.message).to.contain('larger than 4096 characters (maxRecordSize)');
        expect(results[1].fatal).to.equal(true);
        // a row within the limits is read
        const ok = await readAll(new CSVReader(file, { maxRecordSize: 8192, maxFields: 2 }));
        expect(ok.map((r) => r.row)).to.deep.equal([
            { a: '1', b: '2' },
            { a: 'x'.repeat(5000), b: '3' },
            { a: '5', b: '6' },
        ]);
        expect(() => new CSVReader(file, { maxFields: -1 })).to.throw(/maxFields must be a non-negative integer/);
    });
});

// What the csv nodes do when something fails under them, or while the model goes away: a next node
// or an error listener that throws, rows finished after destroy(), timed ticks that find the previous
// row busy, a read error and a passed limit in the reader, a full disk (/dev/full) under the writer,
// files left open. Real files in temporary folders.
import { expect } from 'chai';
import * as fs from 'fs';
import * as path from 'path';
import { once } from 'events';
import { ModelBuilder, DataFrame, DataObject, CallbackSinkNode, CallbackNode, VirtualTimeService, PushOptions } from '@openhps/core';
import { CSVDataSink, CSVDataSource, CSVDataObjectService, CSVReader, CSVWriter, CSVError, CSVRow, CSVRowInfo } from '../src';
import { tmpDir, tmpFile, cleanup } from './fixtures';

/** A frame whose object is named by the row's `id` column. */
class RowFrame extends DataFrame {
    constructor(
        public row: CSVRow,
        public info: CSVRowInfo,
    ) {
        super(new DataObject(String(row.id)));
    }
}

/** A promise with its resolve at hand. */
function gate(): { promise: Promise<void>; open: () => void } {
    let open!: () => void;
    const promise = new Promise<void>((resolve) => (open = resolve));
    return { promise, open };
}

/** A turn of the event loop (every promise chained so far has settled). */
const turn = () => new Promise<void>((r) => setImmediate(r));

/** How many descriptors of this process are open on the file. */
function openDescriptors(file: string): number {
    let n = 0;
    for (const fd of fs.readdirSync('/proc/self/fd')) {
        try {
            if (fs.readlinkSync(`/proc/self/fd/${fd}`) === file) n++;
        } catch {
            // closed while listing (the descriptor of readdirSync itself)
        }
    }
    return n;
}

/** The file stream of a reader (to wait for its descriptor to close). */
const streamOf = (reader: CSVReader) => (reader as unknown as { _stream?: fs.ReadStream })._stream;

/** source -> a sink that records the uid of each frame's source, on `time` if given; the model's errors recorded. */
async function uidModel(source: CSVDataSource<RowFrame>, time?: VirtualTimeService) {
    const uids: string[] = [];
    const builder = ModelBuilder.create();
    if (time) builder.addService(time);
    const model = await builder
        .from(source)
        .to(new CallbackSinkNode((f) => void uids.push((f as RowFrame).source!.uid)))
        .build();
    const errors: unknown[] = [];
    model.on('error', (e: unknown) => errors.push(e));
    return { model, uids, errors };
}

describe('csv failures', () => {
    after(cleanup);

    describe('CSVDataSource', () => {
        it('merges the frames of an array pushed as fast as consumed with the stored objects', async () => {
            const file = tmpFile('a.csv', 'id\nA\nB\n');
            const frames: RowFrame[] = [];
            const source = new CSVDataSource<RowFrame>(file, (row, info) => [new RowFrame(row, info)]);
            const model = await ModelBuilder.create()
                .from(source)
                .to(new CallbackSinkNode((f) => void frames.push(...((Array.isArray(f) ? f : [f]) as RowFrame[])), { persistence: false }))
                .build();
            const stored = model.findDataService(DataObject)!;
            await stored.insert('A', new DataObject('A', 'stored A'));
            await stored.insert('B', new DataObject('B', 'stored B'));
            const ended = new Promise<void>((r) => source.once('end', r));
            source.start();
            await ended;
            await model.whenIdle();
            expect(frames.map((f) => [f.source!.uid, f.source!.displayName])).to.deep.equal([
                ['A', 'stored A'],
                ['B', 'stored B'],
            ]);
            await model.destroy();
        });

        it('reports a next node that fails a frame pushed as fast as consumed once, and goes on with the next rows', async () => {
            const file = tmpFile('a.csv', 'id\nA\nB\nC\n');
            const calls: unknown[] = [];
            class Source extends CSVDataSource<RowFrame> {
                protected onDownstreamError(error: unknown): void {
                    calls.push(error);
                    super.onDownstreamError(error);
                }
            }
            const source = new Source(file, (row, info) => new RowFrame(row, info));
            const seen: string[] = [];
            const model = await ModelBuilder.create()
                .from(source)
                .to(
                    new CallbackSinkNode((f) => {
                        const uid = (f as RowFrame).source!.uid;
                        seen.push(uid);
                        if (uid === 'B') throw new Error('B is refused');
                    }),
                )
                .build();
            const errors: unknown[] = [];
            model.on('error', (e: unknown) => errors.push(e));
            let ends = 0;
            source.on('end', () => ends++);
            const ended = new Promise<void>((r) => source.once('end', r));
            source.start();
            await ended;
            await model.whenIdle();
            expect(seen).to.deep.equal(['A', 'B', 'C']);
            expect(errors).to.have.length(1);
            expect((errors[0] as Error).message).to.match(/ failed on frame [0-9a-f-]+: B is refused$/);
            // the node's error reached onDownstreamError once, through the sink's push (as Node documents)
            expect(calls).to.have.length(1);
            expect(calls[0]).to.equal(errors[0]);
            expect(ends).to.equal(1);
            expect(source.isRunning).to.equal(false);
            await model.destroy();
        });

        it('resolves a pull once the frame is passed on, not once the next node handled it (also after pushing as fast as consumed)', async () => {
            const file = tmpFile('a.csv', 'id\nA\nB\n');
            let release = gate();
            const handled: string[] = [];
            const source = new CSVDataSource<RowFrame>(file, (row, info) => new RowFrame(row, info));
            const model = await ModelBuilder.create()
                .from(source)
                .via(
                    new CallbackNode(async (f) => {
                        await release.promise;
                        handled.push((f as RowFrame).source!.uid);
                        return f;
                    }),
                )
                .to(new CallbackSinkNode(() => undefined))
                .build();
            await model.pull();
            expect(handled).to.deep.equal([]);
            release.open();
            await model.whenIdle();
            expect(handled).to.deep.equal(['A']);
            // as fast as consumed to the end, then from the top by pulls again
            const ended = new Promise<void>((r) => source.once('end', r));
            source.start();
            await ended;
            await model.whenIdle();
            expect(handled).to.deep.equal(['A', 'B']);
            await source.reset();
            release = gate();
            await model.pull();
            expect(handled).to.deep.equal(['A', 'B']);
            release.open();
            await model.whenIdle();
            expect(handled).to.deep.equal(['A', 'B', 'A']);
            await model.destroy();
        });

        it('reports an error listener that throws while a timed row is read, and goes on with the next row', async () => {
            const file = tmpFile('a.csv', 'id,v\nA,1\nB\nC,3\n');
            const time = new VirtualTimeService();
            const source = new CSVDataSource<RowFrame>(file, (row, info) => new RowFrame(row, info), { autoPush: true, interval: 10 });
            const { model, uids: frames, errors } = await uidModel(source, time);
            source.once('error', () => {
                throw new Error('the listener failed');
            });
            await time.advance(100);
            expect(frames).to.deep.equal(['A', 'C']);
            expect(errors.map((e) => (e as Error).message)).to.deep.equal(['the listener failed']);
            expect(source.isEnded).to.equal(true);
            await model.destroy();
        });

        it('reports an error listener that throws while a row is read as fast as consumed, and stops pushing', async () => {
            const file = tmpFile('a.csv', 'id,v\nA,1\nB\nC,3\n');
            const source = new CSVDataSource<RowFrame>(file, (row, info) => new RowFrame(row, info));
            const { model, uids: frames, errors } = await uidModel(source);
            source.once('error', () => {
                throw new Error('the listener failed');
            });
            source.start();
            // the loop stops at the row whose report threw (the file is read meanwhile)
            while (source.isRunning) await turn();
            await model.whenIdle();
            expect(frames).to.deep.equal(['A']);
            expect(errors.map((e) => (e as Error).message)).to.deep.equal(['the listener failed']);
            expect(source.isRunning).to.equal(false);
            expect(source.isEnded).to.equal(false);
            await model.destroy();
        });

        for (const onError of ['skip', 'stop'] as const) {
            it(`reports nothing for a row that fails after destroy() (onError: '${onError}'), and emits no end`, async () => {
                const file = tmpFile('a.csv', 'id\nA\nB\n');
                const entered = gate();
                const release = gate();
                const source = new CSVDataSource<RowFrame>(
                    file,
                    async (row) => {
                        entered.open();
                        await release.promise;
                        throw new Error(`row ${row.id} failed`);
                    },
                    { onError },
                );
                const model = await ModelBuilder.create()
                    .from(source)
                    .to(new CallbackSinkNode(() => undefined))
                    .build();
                const errors: unknown[] = [];
                model.on('error', (e: unknown) => errors.push(e));
                source.on('error', (e: unknown) => errors.push(e));
                let ends = 0;
                source.on('end', () => ends++);
                const pulled = source.onPull();
                await entered.promise;
                await model.destroy();
                release.open();
                expect(await pulled).to.equal(undefined);
                await turn();
                expect(errors).to.deep.equal([]);
                expect(ends).to.equal(0);
                expect(source.isEnded).to.equal(true);
            });
        }

        it('reports nothing for a frame read as fast as consumed that is pushed after destroy()', async () => {
            const file = tmpFile('a.csv', 'id\nA\nB\n');
            const entered = gate();
            const release = gate();
            const source = new CSVDataSource<RowFrame>(file, async (row, info) => {
                entered.open();
                await release.promise;
                return new RowFrame(row, info);
            });
            const frames: unknown[] = [];
            const model = await ModelBuilder.create()
                .from(source)
                .to(new CallbackSinkNode((f) => void frames.push(f)))
                .build();
            const errors: unknown[] = [];
            model.on('error', (e: unknown) => errors.push(e));
            source.on('error', (e: unknown) => errors.push(e));
            source.start();
            await entered.promise;
            await model.destroy();
            release.open();
            await turn();
            await turn();
            expect(errors).to.deep.equal([]);
            expect(frames).to.deep.equal([]);
            expect(source.isRunning).to.equal(false);
        });

        it('skips the timed ticks that find the previous row still being read', async () => {
            const file = tmpFile('a.csv', 'id\nA\nB\nC\nD\n');
            const time = new VirtualTimeService();
            const release = gate();
            const read: string[] = [];
            const source = new CSVDataSource<RowFrame>(
                file,
                async (row, info) => {
                    read.push(String(row.id));
                    if (row.id === 'A') await release.promise;
                    return new RowFrame(row, info);
                },
                { autoPush: true, interval: 10 },
            );
            const { model, uids: frames, errors } = await uidModel(source, time);
            // a real-time clock does not wait for the source: the ticks at 10 and 20 come while A is read
            time.untrack(source);
            await time.advance(0, undefined, { idle: false });
            while (read.length === 0) await turn();
            await time.advance(20, undefined, { idle: false });
            expect(source.pendingCount()).to.be.greaterThan(0);
            release.open();
            await time.whenIdle();
            await model.whenIdle();
            expect(read).to.deep.equal(['A']);
            expect(frames).to.deep.equal(['A']);
            await time.advance(10);
            while (source.pendingCount() > 0) await turn();
            await model.whenIdle();
            expect(frames).to.deep.equal(['A', 'B']);
            expect(errors).to.deep.equal([]);
            await model.destroy();
        });
    });

    describe('CSVDataObjectService', () => {
        it("closes the file when onError: 'stop' rejects load() in the middle of a large file", async () => {
            const rows = ['id,x', 'A,1', 'B'];
            for (let i = 0; i < 100_000; i++) rows.push(`R${i},${i}`);
            const file = fs.realpathSync(tmpFile('objects.csv', rows.join('\n') + '\n'));
            class Service extends CSVDataObjectService<DataObject> {
                public get fileReader(): CSVReader {
                    return this.reader;
                }
            }
            const service = new Service(file, (row) => new DataObject(String(row.id)), { onError: 'stop' });
            await service.emitAsync('build').catch(() => undefined);
            const reload = service.load();
            const error = await reload.then(
                () => expect.fail('should reject'),
                (e: unknown) => e as CSVError,
            );
            expect([error.code, error.line, error.message]).to.deep.equal(['CSV_COLUMN_COUNT', 3, `${file}:3: expected 2 fields, found 1`]);
            const reader = service.fileReader;
            expect(reader.done).to.equal(true);
            expect(reader.bytesRead).to.be.lessThan(fs.statSync(file).size);
            const stream = streamOf(reader)!;
            expect(stream.destroyed).to.equal(true);
            if (!stream.closed) await once(stream, 'close');
            expect(openDescriptors(file)).to.equal(0);
        });
    });

    describe('CSVReader', () => {
        /** Every result of the reader, errors as [code, line, fatal]. */
        async function results(reader: CSVReader): Promise<unknown[]> {
            const out: unknown[] = [];
            for (let r = await reader.next(); r !== undefined; r = await reader.next()) {
                out.push(r.error ? [r.error.code, r.error.line, r.fatal] : r.row);
            }
            return out;
        }

        it('reports nothing of the rows after the one that passed maxFields, and reads no further chunk', async () => {
            // lines 3 and 5 have broken quotes; the parser holds lines 5 to about 5800 (the 64 KiB it
            // has) when the row of line 4 passes the limit, and the cut there leaves an unclosed quote
            const rows = ['a,b', '1,2', 'p"y,0', '1,' + 'x,'.repeat(5000), '"q"x,1'];
            for (let i = 0; i < 200_000; i++) rows.push(`${i},${i}`);
            const file = tmpFile('big.csv', rows.join('\n') + '\n');
            const reader = new CSVReader(file, { maxFields: 100 });
            expect(await results(reader)).to.deep.equal([{ a: '1', b: '2' }, ['CSV_PARSE', 3, false], ['CSV_LIMIT', 4, true]]);
            // a chunk (64 KiB), perhaps the next one already asked for, of a 2.6 MB file
            expect(reader.bytesRead)
                .to.be.at.least(64 * 1024)
                .and.at.most(128 * 1024);
            expect(fs.statSync(file).size).to.be.greaterThan(2_500_000);
        });

        it('reports nothing of the rows after a header that does not fit', async () => {
            // lines 2 and 4 are broken, and the parser has read them when the header row is checked
            const file = tmpFile('a.csv', 'a,b\n"q"x,1\n1,2\nx"y,3\n');
            const reader = new CSVReader(file, { types: { c: 'number' } });
            expect(await results(reader)).to.deep.equal([['CSV_HEADER', 1, true]]);
        });

        it('reports the broken row read just before the file fails, then the file error', async () => {
            const head = 'a,b\n1,2\n"q"x,3\n';
            const file = tmpFile('a.csv', head + '4,5\n6,7\n');
            const reader = new CSVReader(file, { highWaterMark: Buffer.byteLength(head) });
            const first = await reader.next();
            expect(first?.row).to.deep.equal({ a: '1', b: '2' });
            // the disk fails before the second chunk (the parser has seen the broken row of line 3)
            streamOf(reader)!.destroy(Object.assign(new Error('EIO: i/o error, read'), { code: 'EIO' }));
            const rest: unknown[] = [];
            for (let r = await reader.next(); r !== undefined; r = await reader.next()) {
                rest.push([r.error!.code, r.error!.line, r.fatal, r.error!.message]);
            }
            expect(rest).to.deep.equal([
                [
                    'CSV_PARSE',
                    3,
                    false,
                    `${file}:3: Invalid Closing Quote: got "x" at line 3 instead of delimiter, record delimiter, trimable character (if activated) or comment`,
                ],
                ['CSV_FILE', undefined, true, `${file}: cannot read the file: EIO: i/o error, read`],
            ]);
            expect(reader.done).to.equal(true);
        });
    });

    describe('CSVWriter on a full disk (/dev/full: every write fails with ENOSPC)', () => {
        const header = [{ id: 'n', title: 'number' }];
        const full = '/dev/full';

        it('fails open() when the header cannot be written, and closes the file', async () => {
            const before = openDescriptors(full);
            for (const append of [false, true]) {
                const writer = new CSVWriter(full, header, { append });
                const error = await writer.open().then(
                    () => expect.fail('should reject'),
                    (e: unknown) => e as CSVError,
                );
                expect(error).to.be.instanceOf(CSVError);
                expect([error.code, error.line, error.message]).to.deep.equal([
                    'CSV_FILE',
                    undefined,
                    `${full}: cannot write the header: ENOSPC: no space left on device, write`,
                ]);
                expect((error.cause as NodeJS.ErrnoException).code).to.equal('ENOSPC');
                expect(writer.isOpen).to.equal(false);
                expect(openDescriptors(full)).to.equal(before);
                await writer.close();
            }
        });

        it('rejects every place of a batch whose write fails, counts no row, and closes the file on close()', async () => {
            const before = openDescriptors(full);
            const writer = new CSVWriter(full, header, { header: false });
            await writer.open();
            expect(writer.isOpen).to.equal(true);
            expect(openDescriptors(full)).to.equal(before + 1);
            const first = writer.reserve();
            const second = writer.reserve();
            // the second place is filled first: both are written in one batch, once the first is filled
            const filled = second.fill([{ n: 2 }, { n: 3 }]);
            const outcomes = await Promise.allSettled([first.fill([{ n: 1 }]), filled]);
            const errors = outcomes.map((o) => (o.status === 'rejected' ? (o.reason as CSVError) : undefined));
            expect(errors[0]).to.be.instanceOf(CSVError);
            expect(errors[1]).to.equal(errors[0]);
            expect([errors[0]!.code, errors[0]!.message]).to.deep.equal([
                'CSV_FILE',
                `${full}: cannot write the file: ENOSPC: no space left on device, write`,
            ]);
            expect((errors[0]!.cause as NodeJS.ErrnoException).code).to.equal('ENOSPC');
            expect(writer.rowsWritten).to.equal(0);
            // the writer goes on: the next write is tried (and fails) too
            const third = await writer.write({ n: 4 }).then(
                () => undefined,
                (e: unknown) => e as CSVError,
            );
            expect(third?.message).to.equal(`${full}: cannot write the file: ENOSPC: no space left on device, write`);
            await writer.close();
            expect(writer.isOpen).to.equal(false);
            expect(openDescriptors(full)).to.equal(before);
        });
    });

    describe('CSVDataSink', () => {
        it('hands the push options on to onPush', async () => {
            const file = path.join(tmpDir(), 'out.csv');
            const seen: PushOptions[] = [];
            class Sink extends CSVDataSink {
                public async onPush(frame: DataFrame | DataFrame[], options?: PushOptions): Promise<void> {
                    seen.push({ ...options });
                    return super.onPush(frame, options);
                }
            }
            const sink = new Sink(file, [{ id: 'uid', title: 'uid' }], (f: DataFrame) => ({ uid: f.source!.uid }));
            const via = new CallbackNode((f) => f);
            const model = await ModelBuilder.create().from().via(via).to(sink).build();
            await model.push(new DataFrame(new DataObject('A')));
            await model.destroy();
            expect(seen).to.have.length(1);
            expect(seen[0].lastNode).to.equal(via.uid);
            expect(fs.readFileSync(file, 'utf8')).to.equal('uid\nA\n');
        });
    });
});

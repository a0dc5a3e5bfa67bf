// The options, messages and error policies of CSVDataSource, CSVDataSink and CSVDataObjectService
// (every file in a fresh temporary directory, made per test by tmpDir/tmpFile).
import { expect } from 'chai';
import * as fs from 'fs';
import * as path from 'path';
import {
    ModelBuilder,
    DataFrame,
    DataObject,
    CallbackSinkNode,
    CallbackNode,
    VirtualTimeService,
    InvalidValueError,
    MemoryDataService,
    TimeUnit,
} from '@openhps/core';
import { CSVDataObjectService, CSVDataSink, CSVDataSource, CSVError, CSVRow, CSVRowInfo } from '../src';
import { tmpDir, tmpFile, cleanup } from './fixtures';

class RowFrame extends DataFrame {
    constructor(public row: CSVRow) {
        super(new DataObject('phone'));
    }
}

const toFrame = (row: CSVRow) => new RowFrame(row);

describe('CSV nodes: options and errors', () => {
    after(cleanup);

    describe('CSVDataSource', () => {
        async function harness(file: string, callback: (row: CSVRow, info: CSVRowInfo) => any, options = {}, time?: VirtualTimeService) {
            const frames: RowFrame[] = [];
            const errors: CSVError[] = [];
            const source = new CSVDataSource<RowFrame>(file, callback, options);
            const builder = ModelBuilder.create();
            if (time) builder.addService(time);
            const model = await builder
                .from(source)
                .to(new CallbackSinkNode((f) => void frames.push(...((Array.isArray(f) ? f : [f]) as RowFrame[]))))
                .build();
            model.on('error', (e: CSVError) => errors.push(e));
            return { model, source, frames, errors };
        }

        it('names the file in its constructor errors; onError skip is valid', () => {
            expect(() => new CSVDataSource('a.csv', undefined as any)).to.throw(
                InvalidValueError,
                'CSVDataSource "a.csv": the row callback must be a function',
            );
            expect(() => new CSVDataSource('a.csv', toFrame, { interval: -1 })).to.throw(
                InvalidValueError,
                'CSVDataSource "a.csv": interval must be a positive number, got -1',
            );
            expect(() => new CSVDataSource('a.csv', toFrame, { onError: 'retry' as any })).to.throw(
                InvalidValueError,
                "CSVDataSource \"a.csv\": onError must be 'skip' or 'stop', got retry",
            );
            expect(() => new CSVDataSource('a.csv', toFrame, { onError: 'skip' })).to.not.throw();
        });

        it('pushes nothing, and reports nothing, for a row whose callback returns null or an empty array', async () => {
            const file = tmpFile('a.csv', 'x\nnull\nempty\n1\n');
            const h = await harness(file, (row) => (row.x === 'null' ? null : row.x === 'empty' ? [] : toFrame(row)));
            const frame = await h.source.onPull();
            expect((frame as RowFrame).row).to.deep.equal({ x: '1' });
            expect(h.errors).to.deep.equal([]);
            await h.model.destroy();
        });

        it('says what the row callback returned instead of a frame, and why it failed', async () => {
            const file = tmpFile('a.csv', 'x\nobject\nnull\nstring\nbare\nthrow\nthrowString\nthrowNull\n');
            const h = await harness(file, (row) => {
                switch (row.x) {
                    case 'object':
                        return new DataObject('o');
                    case 'null':
                        return [toFrame(row), null];
                    case 'string':
                        return 'text';
                    case 'bare':
                        return Object.create(null);
                    case 'throw':
                        throw new Error('cannot read it');
                    case 'throwNull':
                        throw null;
                    default:
                        throw 'plain';
                }
            });
            expect(await h.source.onPull()).to.equal(undefined);
            expect(h.errors.map((e) => e.message)).to.deep.equal([
                `${file}:2: the row callback returned a DataObject instead of a DataFrame`,
                `${file}:3: the row callback returned null instead of a DataFrame`,
                `${file}:4: the row callback returned text instead of a DataFrame`,
                `${file}:5: the row callback returned a object instead of a DataFrame`,
                `${file}:6: the row callback failed: cannot read it`,
                `${file}:7: the row callback failed: plain`,
                `${file}:8: the row callback failed: null`,
            ]);
            expect(h.errors.map((e) => e.code)).to.deep.equal(Array(7).fill('CSV_ROW'));
            await h.model.destroy();
        });

        it("onError: 'stop' ends the source at a callback that throws or returns no frame", async () => {
            for (const bad of ['throw', 'number']) {
                const file = tmpFile('a.csv', `x\n${bad}\n1\n`);
                const h = await harness(
                    file,
                    (row) => {
                        if (row.x === 'throw') throw new Error('no');
                        return row.x === 'number' ? 42 : toFrame(row);
                    },
                    { onError: 'stop' },
                );
                let ends = 0;
                h.source.on('end', () => ends++);
                expect(await h.source.onPull()).to.equal(undefined);
                expect(h.source.isEnded).to.equal(true);
                expect(ends).to.equal(1);
                expect(h.errors).to.have.length(1);
                await h.model.destroy();
            }
        });

        it('start() outside a model throws; reset() of an autoPush source outside a model does not start it', async () => {
            const file = tmpFile('a.csv', 'x\n1\n');
            const source = new CSVDataSource(file, toFrame, { autoPush: true });
            expect(() => source.start()).to.throw(
                InvalidValueError,
                `CSVDataSource "${source.name}" can only push by itself in a built model`,
            );
            await source.reset();
            expect(source.isRunning).to.equal(false);
        });

        it('reset() of a pulled source does not make it push by itself', async () => {
            const file = tmpFile('a.csv', 'x\n1\n2\n');
            const h = await harness(file, toFrame);
            await h.model.pull();
            await h.model.whenIdle();
            await h.source.reset();
            await h.model.whenIdle();
            await new Promise<void>((r) => setImmediate(r));
            expect(h.frames.map((f) => f.row.x)).to.deep.equal(['1']);
            expect(h.source.isRunning).to.equal(false);
            await h.model.destroy();
        });

        it('intervalUnit, a second start() while running, stop() before the first row, start() at the end', async () => {
            const file = tmpFile('a.csv', 'x\n1\n2\n3\n');
            const time = new VirtualTimeService();
            const at: number[] = [];
            const h = await harness(
                file,
                (row) => {
                    at.push(time.now());
                    return toFrame(row);
                },
                { autoPush: true, interval: 1, intervalUnit: TimeUnit.SECOND },
                time,
            );
            h.source.stop();
            expect(time.pendingTimers).to.equal(0);
            h.source.start();
            h.source.start();
            await time.advance(5000);
            expect(at).to.deep.equal([0, 1000, 2000]);
            expect(h.frames.map((f) => f.row.x)).to.deep.equal(['1', '2', '3']);
            expect(h.errors).to.deep.equal([]);
            expect(h.source.isEnded).to.equal(true);
            h.source.start();
            expect(h.source.isRunning).to.equal(false);
            await h.model.destroy();
        });

        it('destroying the model stops the timer and ends the source', async () => {
            const file = tmpFile('a.csv', 'x\n1\n2\n3\n');
            const time = new VirtualTimeService();
            const h = await harness(file, toFrame, { autoPush: true, interval: 10 }, time);
            await time.advance(5);
            await h.model.destroy();
            expect(h.source.isEnded).to.equal(true);
            expect(h.source.isRunning).to.equal(false);
            expect(time.pendingTimers).to.equal(0);
        });

        it('as fast as consumed on a VirtualTimeService: every row, arrays of frames too, before time moves on', async () => {
            const n = 50;
            const file = tmpFile('a.csv', `i\n${Array.from({ length: n }, (_, i) => i).join('\n')}\n`);
            const time = new VirtualTimeService();
            const at: number[] = [];
            const h = await harness(
                file,
                (row) => {
                    at.push(time.now());
                    return [toFrame(row), toFrame({ i: `${row.i}b` })];
                },
                { autoPush: true },
                time,
            );
            const ended = new Promise<void>((resolve) => h.source.on('end', resolve));
            await time.advance(100);
            await ended;
            await h.model.whenIdle();
            expect(at).to.deep.equal(Array(n).fill(0));
            expect(h.frames.map((f) => f.row.i)).to.deep.equal(Array.from({ length: n }, (_, i) => [`${i}`, `${i}b`]).flat());
            expect(h.errors).to.deep.equal([]);
            expect(h.source.isRunning).to.equal(false);
            expect(h.source.pendingCount()).to.equal(0);
            await h.model.destroy();
        });

        it('stop() stops pushing as fast as consumed; start() goes on with the next row', async () => {
            const n = 200;
            const file = tmpFile('a.csv', `i\n${Array.from({ length: n }, (_, i) => i).join('\n')}\n`);
            const frames: number[] = [];
            const source = new CSVDataSource<RowFrame>(file, toFrame, { autoPush: true });
            const model = await ModelBuilder.create()
                .from(source)
                .via(
                    new CallbackNode(async (frame) => {
                        await new Promise<void>((r) => setImmediate(r));
                        return frame;
                    }),
                )
                .to(new CallbackSinkNode((f) => void frames.push(Number((f as RowFrame).row.i))))
                .build();
            const errors: unknown[] = [];
            model.on('error', (e: unknown) => errors.push(e));
            while (frames.length < 10) await new Promise<void>((r) => setImmediate(r));
            source.stop();
            await model.whenIdle();
            for (let k = 0; k < 20; k++) await new Promise<void>((r) => setImmediate(r));
            const stopped = frames.length;
            expect(stopped).to.be.lessThan(15);
            expect(source.isRunning).to.equal(false);
            const ended = new Promise<void>((resolve) => source.on('end', resolve));
            source.start();
            await ended;
            await model.whenIdle();
            expect(frames).to.deep.equal(Array.from({ length: n }, (_, i) => i));
            expect(errors).to.deep.equal([]);
            expect(source.isRunning).to.equal(false);
            await model.destroy();
        });
    });

    describe('CSVDataSink', () => {
        const header = [{ id: 'n' }];

        it('names the file for a missing callback; keeps its queue options (overflow queue by default)', () => {
            expect(() => new CSVDataSink('a.csv', header, undefined as any)).to.throw(
                InvalidValueError,
                'CSVDataSink "a.csv": the write callback must be a function',
            );
            const sink = new CSVDataSink(path.join(tmpDir(), 'out.csv'), header, (f) => ({ n: f.uid }), { concurrency: 2 });
            expect(sink.options).to.include({ overflow: 'queue', concurrency: 2 });
            expect(sink.header).to.deep.equal([{ id: 'n', title: 'n' }]);
        });

        it('writes nothing for null, and rejects records that are not objects, saying what they were', async () => {
            const file = path.join(tmpDir(), 'out.csv');
            const outs: unknown[] = [null, { n: 1 }, 5, [[1]], [null], 'text'];
            const model = await ModelBuilder.create()
                .from()
                .to(new CSVDataSink(file, header, ((f: DataFrame & { i: number }) => outs[f.i]) as any))
                .build();
            model.on('error', () => undefined);
            const results = await Promise.allSettled(
                outs.map((_, i) => {
                    const frame = new DataFrame(new DataObject('x')) as DataFrame & { i: number };
                    frame.i = i;
                    return model.push(frame);
                }),
            );
            await model.destroy();
            expect(results.map((r) => r.status)).to.deep.equal(['fulfilled', 'fulfilled', 'rejected', 'rejected', 'rejected', 'rejected']);
            const messages = results.filter((r): r is PromiseRejectedResult => r.status === 'rejected').map((r) => r.reason.cause.message);
            expect(messages).to.deep.equal([
                `${file}: the write callback returned 5 instead of a record object`,
                `${file}: the write callback returned [1] instead of a record object`,
                `${file}: the write callback returned null instead of a record object`,
                `${file}: the write callback returned "text" instead of a record object`,
            ]);
            expect(fs.readFileSync(file, 'utf8')).to.equal('n\n1\n');
        });

        it('says why the write callback failed (an Error or a thrown value)', async () => {
            const file = path.join(tmpDir(), 'out.csv');
            const model = await ModelBuilder.create()
                .from()
                .to(
                    new CSVDataSink(file, header, (f: DataFrame) => {
                        if (f.source!.uid === 'error') throw new Error('no position');
                        if (f.source!.uid === 'null') throw null;
                        throw 'plain';
                    }),
                )
                .build();
            model.on('error', () => undefined);
            const results = await Promise.allSettled(
                ['error', 'plain', 'null'].map((uid) => model.push(new DataFrame(new DataObject(uid)))),
            );
            await model.destroy();
            expect(results.map((r) => (r as PromiseRejectedResult).reason.cause.message)).to.deep.equal([
                `${file}: the write callback failed: no position`,
                `${file}: the write callback failed: plain`,
                `${file}: the write callback failed: null`,
            ]);
            expect((results[0] as PromiseRejectedResult).reason.cause).to.include({ code: 'CSV_RECORD' });
        });
    });

    describe('CSVDataObjectService', () => {
        const toObject = (row: CSVRow) => new DataObject(row.id);

        it('names the file in its constructor errors; onError skip is valid', () => {
            expect(() => new CSVDataObjectService('a.csv', undefined as any)).to.throw(
                InvalidValueError,
                'CSVDataObjectService "a.csv": the row callback must be a function',
            );
            expect(() => new CSVDataObjectService('a.csv', toObject, { onError: 'retry' as any })).to.throw(
                InvalidValueError,
                "CSVDataObjectService \"a.csv\": onError must be 'skip' or 'stop', got retry",
            );
            expect(() => new CSVDataObjectService('a.csv', toObject, { onError: 'skip' })).to.not.throw();
        });

        it('builds its driver once, before the first object is stored', async () => {
            const file = tmpFile('a.csv', 'id\nA\n');
            const events: string[] = [];
            const driver = new MemoryDataService(DataObject);
            driver.on('build', () => void events.push('build'));
            const insert = driver.insert.bind(driver);
            driver.insert = (uid: string, object: DataObject) => {
                events.push(`insert ${uid}`);
                return insert(uid, object);
            };
            const service = new CSVDataObjectService(file, toObject, { driver });
            const model = await ModelBuilder.create().addService(service).from().to().build();
            expect(events).to.deep.equal(['build', 'insert A']);
            await model.destroy();
        });

        it('stores nothing, and reports nothing, for undefined and null; reports what else it got', async () => {
            const file = tmpFile('a.csv', 'id\nA\nundefined\nnull\nnumber\nthrow\nthrowString\nthrowNull\nB\n');
            const errors: CSVError[] = [];
            const service = new CSVDataObjectService(file, (row) => {
                switch (row.id) {
                    case 'undefined':
                        return undefined;
                    case 'null':
                        return null;
                    case 'number':
                        return 42 as any;
                    case 'throw':
                        throw new Error('no id');
                    case 'throwString':
                        throw 'plain';
                    case 'throwNull':
                        throw null;
                    default:
                        return toObject(row);
                }
            });
            service.on('error', (e: CSVError) => errors.push(e));
            const model = await ModelBuilder.create().addService(service).from().to().build();
            expect(service.loadedCount).to.equal(2);
            expect(errors.map((e) => [e.message, e.code])).to.deep.equal([
                [`${file}:5: the row callback returned 42 instead of a DataObject`, 'CSV_ROW'],
                [`${file}:6: the row callback failed: no id`, 'CSV_ROW'],
                [`${file}:7: the row callback failed: plain`, 'CSV_ROW'],
                [`${file}:8: the row callback failed: null`, 'CSV_ROW'],
            ]);
            await model.destroy();
        });

        it("onError: 'stop' rejects load() at a callback that throws", async () => {
            const file = tmpFile('a.csv', 'id\nA\nthrow\nB\n');
            const service = new CSVDataObjectService(
                file,
                (row) => {
                    if (row.id === 'throw') throw new Error('no id');
                    return toObject(row);
                },
                { onError: 'stop' },
            );
            await expect(service.load()).to.be.rejectedWith(CSVError, `${file}:3: the row callback failed: no id`);
        });

        it('load() outside a model, with a malformed row and nobody listening, loads the other rows', async () => {
            const file = tmpFile('a.csv', 'id,x\nA,1\nB\nC,2\n');
            const service = new CSVDataObjectService(file, toObject);
            expect(await service.load()).to.equal(2);
            expect((await service.findAll()).map((o) => o.uid).sort()).to.deep.equal(['A', 'C']);
        });

        it('a fatal error ends load() even with onError skip', async () => {
            const file = tmpFile('a.csv', 'id\nA\n');
            const service = new CSVDataObjectService(file, toObject, { types: { z: 'number' } });
            await expect(service.load()).to.be.rejectedWith(CSVError, /types names column "z"/);
        });
    });
});

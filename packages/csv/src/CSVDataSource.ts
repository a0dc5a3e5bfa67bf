import {
    DataFrame,
    SourceNode,
    SourceNodeOptions,
    PushOptions,
    TimeUnit,
    VirtualTimeService,
    ActivityTracker,
    InvalidValueError,
} from '@openhps/core';
import { CSVError } from './CSVError';
import { CSVReader } from './CSVReader';
import type { CSVReaderOptions, CSVRow, CSVRowInfo } from './CSVReaderOptions';

/**
 * Turns a row into a frame. Return `undefined` (or `null`) to push nothing for the row: the
 * source then moves on to the next one. Throwing (or rejecting) makes the row malformed.
 */
export type CSVRowCallback<Out extends DataFrame> = (
    row: CSVRow,
    info: CSVRowInfo,
) => Out | Out[] | undefined | null | Promise<Out | Out[] | undefined | null>;

/** Options of a {@link CSVDataSource}: how to read the file, how to push, what to do with bad rows. */
export interface CSVDataSourceOptions extends SourceNodeOptions, CSVReaderOptions {
    /**
     * Push the rows by itself once the model is ready, instead of waiting for pulls. With
     * `interval`, one row every interval (the first one immediately, on the model's
     * TimeService); without, each row as soon as the nodes after the source have handled the
     * previous one ("as fast as consumed"). Default `false`: one row per pull.
     *
     * On a `VirtualTimeService` the clock waits for the source's reads and pushes, so timed rows
     * are exact, and without `interval` the whole file is pushed before virtual time moves on.
     */
    autoPush?: boolean;
    /** Time between two pushed rows with `autoPush`, in `intervalUnit`. Default: none (as fast as consumed). */
    interval?: number;
    /** Unit of `interval`. Default `TimeUnit.MILLISECOND`. */
    intervalUnit?: TimeUnit;
    /**
     * What a malformed row does (wrong field count, a typed field that does not convert, broken
     * quotes, a row callback that throws). It is always reported as a {@link CSVError} `error`
     * event (on the node, and on the model, whose logger prints it when nobody listens); then
     * `'skip'` goes on with the next row, `'stop'` ends the source as if the file ended there.
     * Default `'skip'`.
     */
    onError?: 'skip' | 'stop';
}

/**
 * A source that reads a CSV file row by row and turns each row into a frame with a callback.
 * The file is streamed through csv-parse (never loaded whole), so files of any size work.
 *
 * - **Pull** (default): every pull pushes the frame of the next row; at the end of the file a
 *   pull pushes nothing (`onPull` resolves `undefined`) and the source emits `end` once.
 * - **autoPush**: the source pushes by itself from the moment the model is ready, at a fixed
 *   `interval` on the model's TimeService (so it runs on a `VirtualTimeService` too), or as fast
 *   as the next nodes handle the frames. `stop()` and `start()` pause and resume it.
 * - {@link reset} rewinds to the first row.
 * - Malformed rows raise a {@link CSVError} naming file and line; see `onError`.
 *
 * Events besides those of every node: `end` (the last row was read, or the source stopped
 * on an error).
 *
 * @example
 * ```ts
 * const source = new CSVDataSource('scans.csv', (row) => {
 *     const phone = new DataObject('phone');
 *     phone.setPosition(new Absolute2DPosition(row.x, row.y, LengthUnit.CENTIMETER));
 *     return new DataFrame(phone);
 * }, { types: { x: 'number', y: 'number' }, delimiter: ';' });
 *
 * const model = await ModelBuilder.create().from(source).to(new CallbackSinkNode(...)).build();
 * await model.pull(); // the first row
 * ```
 * @example
 * ```ts
 * // a row every 50 ms of model time
 * new CSVDataSource('trace.csv', toFrame, { autoPush: true, interval: 50 });
 * ```
 */
export class CSVDataSource<Out extends DataFrame = DataFrame> extends SourceNode<Out> implements ActivityTracker {
    declare public options: CSVDataSourceOptions;
    /** The file, as given. */
    public readonly file: string;
    protected rowCallback: CSVRowCallback<Out>;
    protected reader: CSVReader;
    private _lock: Promise<unknown> = Promise.resolve();
    private _ended = false;
    private _running = false;
    private _busy = 0;
    private _awaitDownstream = false;
    private _stopTimer?: () => void;
    private _firstTimer?: unknown;
    private _tracked?: VirtualTimeService;

    /**
     * @param file path of the CSV file; it must exist when the model is built
     * @param rowCallback turns a row (and where it comes from) into a frame, or `undefined` to skip the row
     * @param options reading, pushing and error options
     * @throws InvalidValueError for invalid options
     */
    constructor(file: string, rowCallback: CSVRowCallback<Out>, options: CSVDataSourceOptions = {}) {
        super(undefined, options);
        if (typeof rowCallback !== 'function') throw new InvalidValueError(`CSVDataSource "${file}": the row callback must be a function`);
        if (options.interval !== undefined && !(options.interval > 0)) {
            throw new InvalidValueError(`CSVDataSource "${file}": interval must be a positive number, got ${options.interval}`);
        }
        if (options.onError !== undefined && options.onError !== 'skip' && options.onError !== 'stop') {
            throw new InvalidValueError(`CSVDataSource "${file}": onError must be 'skip' or 'stop', got ${String(options.onError)}`);
        }
        this.file = file;
        this.rowCallback = rowCallback;
        this.reader = new CSVReader(file, options);
        this.on('build', () => this._build());
        this.on('ready', () => {
            if (this.options.autoPush) this.start();
        });
        this.on('destroy', () => this._destroy());
    }

    /** The column names, once the header row was read (or as given by `headers`). */
    public get header(): string[] | undefined {
        return this.reader.header;
    }

    /** Bytes of the file read so far: the reading runs at most a chunk or two ahead of the rows pushed. */
    public get bytesRead(): number {
        return this.reader.bytesRead;
    }

    /** Whether the end of the file was reached (or the source stopped on an error) since the last {@link reset}. */
    public get isEnded(): boolean {
        return this._ended;
    }

    /** Whether the source is pushing by itself (autoPush, started and not yet at the end). */
    public get isRunning(): boolean {
        return this._running;
    }

    /** @internal reads and pushes in progress, so a VirtualTimeService waits for them before moving time */
    public pendingCount(): number {
        return this._busy;
    }

    /**
     * The frame of the next row, or `undefined` at the end of the file. Malformed rows on the way
     * are reported (and skipped, or end the source: `onError`). Concurrent pulls get consecutive rows.
     */
    public onPull(): Promise<Out | Out[] | undefined> {
        return this._exclusive(() => this._nextFrame());
    }

    /**
     * Rewind to the first row. Rows being read finish first. An autoPush source that had
     * reached the end starts pushing again (when its model is running).
     *
     * @example
     * ```ts
     * while (!source.isEnded) await model.pull();
     * await source.reset();     // and again from the top
     * ```
     */
    public reset(): Promise<void> {
        return this._exclusive(async () => {
            this.reader.reset();
            this._ended = false;
        }).then(() => {
            if (this.options.autoPush && !this._running && this.model?.isBuilt && !this.isDestroyed) this.start();
        });
    }

    /**
     * Start pushing rows by itself (what `autoPush` does when the model is ready): every
     * `interval` on the model's TimeService, or as fast as consumed without one. Does nothing
     * when already running or at the end of the file.
     */
    public start(): void {
        if (this._running || this._ended || this.isDestroyed) return;
        const time = this.model?.timeService;
        if (!time) throw new InvalidValueError(`CSVDataSource "${this.name}" can only push by itself in a built model`);
        this._running = true;
        if (this.options.interval !== undefined) {
            const interval = this.options.interval;
            const unit = this.options.intervalUnit ?? TimeUnit.MILLISECOND;
            // the first row now, the next ones every interval (setInterval keeps them drift-free)
            this._firstTimer = time.setTimeout(() => {
                this._firstTimer = undefined;
                if (!this._running) return;
                this._tick();
                if (this._running) this._stopTimer = time.setInterval(() => this._tick(), interval, unit);
            }, 0);
        } else {
            this._loop().catch((e) => this._pushFailed(e));
        }
    }

    /** Stop pushing by itself (see {@link start}); the position in the file is kept. */
    public stop(): void {
        this._running = false;
        if (this._firstTimer !== undefined) this.model?.timeService.clearTimeout(this._firstTimer);
        this._firstTimer = undefined;
        this._stopTimer?.();
        this._stopTimer = undefined;
    }

    /**
     * Merge the frame's objects and pass it on. While pushing as fast as consumed, the push also
     * waits until the next nodes have handled the frame (their errors are reported as usual).
     */
    protected async handlePush(frame: Out | Out[], options: PushOptions): Promise<void> {
        if (!this._awaitDownstream) return super.handlePush(frame, options);
        // as fast as consumed: the push resolves when the next nodes have handled the frame
        if (Array.isArray(frame)) await Promise.all(frame.map((f) => this.prepare(f)));
        else await this.prepare(frame);
        // a next node's failure reached onDownstreamError (once) through its own push already
        await this.forwardAndWait(frame, options).catch(() => undefined);
    }

    /** One row at a time, in file order. */
    private _exclusive<T>(task: () => Promise<T>): Promise<T> {
        const run = this._lock.then(async () => {
            this._busy++;
            try {
                return await task();
            } finally {
                this._busy--;
            }
        });
        this._lock = run.catch(() => undefined);
        return run;
    }

    private async _nextFrame(): Promise<Out | Out[] | undefined> {
        while (!this._ended) {
            const result = await this.reader.next();
            if (result === undefined) {
                this._end();
                return undefined;
            }
            if (result.error) {
                this._report(result.error);
                if (result.fatal || this.options.onError === 'stop') this._end();
                continue;
            }
            let frame: Out | Out[] | undefined | null;
            try {
                frame = await this.rowCallback(result.row, result.info);
            } catch (e) {
                this._report(
                    new CSVError(`the row callback failed: ${(e as Error)?.message ?? e}`, this.file, result.info.line, {
                        code: 'CSV_ROW',
                        cause: e,
                    }),
                );
                if (this.options.onError === 'stop') this._end();
                continue;
            }
            if (frame === undefined || frame === null || (Array.isArray(frame) && frame.length === 0)) continue;
            const frames = Array.isArray(frame) ? frame : [frame];
            const bad = frames.find((f) => !(f instanceof DataFrame));
            if (bad !== undefined) {
                const what = bad === null || typeof bad !== 'object' ? String(bad) : `a ${(bad as object).constructor?.name ?? 'object'}`;
                this._report(
                    new CSVError(`the row callback returned ${what} instead of a DataFrame`, this.file, result.info.line, {
                        code: 'CSV_ROW',
                    }),
                );
                if (this.options.onError === 'stop') this._end();
                continue;
            }
            return frame;
        }
        return undefined;
    }

    /** Report a malformed row upstream: on this node, then on the model (its logger when nobody listens). */
    private _report(error: CSVError): void {
        if (!this.isDestroyed) this.emitUpstream('error', error);
    }

    /** A push of the source itself failed (errors further downstream are reported by the graph). */
    private _pushFailed(error: unknown): void {
        if (!this.isDestroyed) this.emitUpstream('error', error);
    }

    private _end(): void {
        if (this._ended) return;
        this._ended = true;
        this.reader.close();
        this.stop();
        this.emit('end');
    }

    /** One timed row (autoPush with interval); a tick that finds the previous row still busy is skipped. */
    private _tick(): void {
        if (!this._running || this._busy > 0) return;
        this._busy++;
        this.onPull()
            .then((frame) => (frame === undefined ? undefined : this.push(frame)))
            .catch((e) => this._pushFailed(e))
            .finally(() => this._busy--);
    }

    /** Rows as fast as consumed (autoPush without interval). */
    private async _loop(): Promise<void> {
        this._busy++;
        this._awaitDownstream = true;
        try {
            while (this._running && !this.isDestroyed) {
                const frame = await this.onPull();
                if (frame === undefined) break;
                await this.push(frame).catch((e) => this._pushFailed(e));
            }
        } finally {
            this._awaitDownstream = false;
            this._running = false;
            this._busy--;
        }
    }

    private async _build(): Promise<void> {
        await this.reader.check();
        const time = this.model?.timeService;
        if (time instanceof VirtualTimeService) {
            time.track(this);
            this._tracked = time;
        }
    }

    private _destroy(): void {
        this.stop();
        this.reader.close();
        this._ended = true;
        this._tracked?.untrack(this);
        this._tracked = undefined;
    }
}

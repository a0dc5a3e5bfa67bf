import * as fs from 'fs';
import * as path from 'path';
import type { Options as StringifyOptions, Input as StringifyInput } from 'csv-stringify';
import { InvalidValueError } from '@openhps/core';
import { CSVError } from './CSVError';

// csv-stringify's synchronous API; its subpath has no types under `moduleResolution: node`.
const { stringify } = require('csv-stringify/sync') as { stringify: (input: StringifyInput, options?: StringifyOptions) => string };

/** A column of a written CSV file: the key of the record field (`id`) and its header title (default the id). */
export interface CSVHeaderItem {
    id: string;
    title?: string;
}

/** A row to write: field values by column id. Missing, `undefined` and `null` fields are written empty. */
export type CSVRecord = Record<string, unknown>;

/** Options for writing a CSV file, shared by {@link CSVDataSink}. */
export interface CSVWriterOptions {
    /**
     * Append to an existing file instead of replacing it. The header row is then only written
     * when the file is new or empty. Default `false`: the file is truncated when it is opened.
     */
    append?: boolean;
    /** Field separator. Default `','`. */
    delimiter?: string;
    /** Write a header row (the titles). Default `true`. */
    header?: boolean;
    /** Row separator: a string, or `'unix'` (`\n`), `'windows'` (`\r\n`). Default `'\n'`. */
    recordDelimiter?: string;
    /** Quote every non-empty field, not only the ones that need it. Default `false`. */
    quoted?: boolean;
    /**
     * Escape text that a spreadsheet would run as a formula: a string field that starts with
     * `=`, `+`, `-`, `@`, a tab or a carriage return is written with a leading `'`
     * (`=HYPERLINK("x")` becomes `'=HYPERLINK("x")`). Numbers, and strings that are plain
     * numbers (`-1.5`), stay as they are. A {@link CSVReader} with the same option (its default)
     * reads the original text back. Default `true`; `false` writes every value unchanged.
     */
    escapeFormulae?: boolean;
    /**
     * Further csv-stringify options (`cast` for dates and booleans, `quote`, `escape`, `bom`, ...).
     * The options above win; `columns` and `header` are the writer's own.
     */
    stringify?: StringifyOptions;
}

/** A string a spreadsheet would read as a formula (or that starts with a tab or CR). */
const FORMULA_START = /^[=+\-@\t\r]/;
/** A plain number written as text: not a formula, left alone. */
const NUMERIC = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;

/**
 * The text a spreadsheet shows for `value` without running it: a leading `'` before a
 * formula-like start (see {@link CSVWriterOptions.escapeFormulae}); other values unchanged.
 *
 * @example
 * ```ts
 * escapeFormula('=HYPERLINK("x")'); // '\'=HYPERLINK("x")'
 * escapeFormula('-1.5');            // '-1.5'
 * ```
 */
export function escapeFormula<T>(value: T): T | string {
    return typeof value === 'string' && FORMULA_START.test(value) && !NUMERIC.test(value) ? `'${value}` : value;
}

/**
 * The inverse of {@link escapeFormula}: the leading `'` before a formula-like start is removed.
 */
export function unescapeFormula<T>(value: T): T | string {
    return typeof value === 'string' &&
        value.length > 1 &&
        value[0] === "'" &&
        FORMULA_START.test(value.slice(1)) &&
        !NUMERIC.test(value.slice(1))
        ? value.slice(1)
        : value;
}

/**
 * A place in the file reserved for the rows of one write (see {@link CSVWriter.reserve}). Rows
 * are written in the order places were reserved, whatever order they are filled in.
 */
export interface CSVWriteSlot {
    /** Give the rows of this place; resolves when they are written (rejects with a CSVError). */
    fill(records: CSVRecord[]): Promise<void>;
    /** Give up this place: nothing is written for it and later places are not held up. */
    cancel(): void;
}

interface Slot extends CSVWriteSlot {
    state: 'pending' | 'ready' | 'cancelled' | 'done';
    records?: CSVRecord[];
    settled: Promise<void>;
    resolve(): void;
    reject(e: unknown): void;
}

/**
 * Writes the rows of a CSV file with csv-stringify, strictly in order and without ever
 * interleaving two writes: each write first reserves its place ({@link reserve}), and places are
 * written in reservation order, in batches (one file write for every place ready at that moment),
 * one batch at a time. Nothing is lost on a burst, and {@link close} writes everything reserved
 * before closing the file. Used by {@link CSVDataSink}.
 *
 * @example
 * ```ts
 * const writer = new CSVWriter('out.csv', [{ id: 't', title: 'time' }, { id: 'x' }], { delimiter: ';' });
 * await writer.open();               // fails here if the directory does not exist
 * await writer.write([{ t: 0, x: 1.5 }, { t: 1, x: 'a;b' }]);
 * await writer.close();
 * ```
 */
export class CSVWriter {
    /** The file, as given. */
    public readonly file: string;
    /** The absolute path of the file (resolved when the writer was created). */
    public readonly path: string;
    /** The columns. */
    public readonly header: ReadonlyArray<Readonly<CSVHeaderItem>>;
    protected options: CSVWriterOptions;
    private _stringifyOptions: StringifyOptions;
    private _handle?: fs.promises.FileHandle;
    private _opening?: Promise<void>;
    private _slots: Slot[] = [];
    private _last?: Slot;
    private _pumping = false;
    private _closed = false;
    private _rows = 0;

    /**
     * @param file path of the CSV file (relative paths are resolved against the current directory now)
     * @param header the columns, in order
     * @param options how to write
     * @throws InvalidValueError for an empty or malformed header, or options csv-stringify rejects
     */
    constructor(file: string, header: CSVHeaderItem[], options: CSVWriterOptions = {}) {
        if (!Array.isArray(header) || header.length === 0)
            throw new InvalidValueError(`CSV "${file}": the header must be a non-empty array of { id, title }`);
        for (const h of header) {
            if (h === null || typeof h !== 'object' || typeof h.id !== 'string' || (h.title !== undefined && typeof h.title !== 'string')) {
                throw new InvalidValueError(`CSV "${file}": every header item needs a string id (and title), got ${JSON.stringify(h)}`);
            }
        }
        this.file = file;
        this.path = path.resolve(file);
        this.header = header.map((h) => ({ id: h.id, title: h.title ?? h.id }));
        this.options = options;
        const named: StringifyOptions = {};
        if (options.delimiter !== undefined) {
            if (typeof options.delimiter !== 'string' || options.delimiter.length === 0) {
                throw new InvalidValueError(
                    `CSV "${file}": the delimiter must be a non-empty string, got ${JSON.stringify(options.delimiter)}`,
                );
            }
            named.delimiter = options.delimiter;
        }
        if (options.recordDelimiter !== undefined) named.record_delimiter = options.recordDelimiter;
        if (options.quoted !== undefined) named.quoted = options.quoted;
        this._stringifyOptions = { ...(options.stringify ?? {}), ...named, columns: this.header.map((h) => h.id), header: false };
        try {
            stringify([], this._stringifyOptions);
        } catch (e) {
            throw new InvalidValueError(`CSV "${file}": ${(e as Error).message}`, e);
        }
    }

    /** Number of rows written so far (header excluded). */
    public get rowsWritten(): number {
        return this._rows;
    }

    /** Whether the file is open. */
    public get isOpen(): boolean {
        return this._handle !== undefined;
    }

    /**
     * Open the file (once; later calls wait for the first): check that its directory exists,
     * create or truncate it (or open it for appending) and write the header row.
     * @throws CSVError (`CSV_FILE`) when the directory does not exist or the file cannot be opened
     */
    public open(): Promise<void> {
        if (this._closed) return Promise.reject(new CSVError('the file was closed', this.file, undefined, { code: 'CSV_FILE' }));
        this._opening ??= this._open().catch((e) => {
            this._opening = undefined;
            throw e;
        });
        return this._opening;
    }

    /** Reserve the place of the next write. Fill or cancel it, or later places wait forever. */
    public reserve(): CSVWriteSlot {
        let resolve!: () => void;
        let reject!: (e: unknown) => void;
        const settled = new Promise<void>((res, rej) => {
            resolve = res;
            reject = rej;
        });
        settled.catch(() => undefined);
        const slot: Slot = {
            state: 'pending',
            settled,
            resolve,
            reject,
            fill: (records: CSVRecord[]) => {
                if (slot.state === 'pending') {
                    slot.state = 'ready';
                    slot.records = records;
                    this._pump();
                }
                return slot.settled;
            },
            cancel: () => {
                if (slot.state !== 'pending') return;
                slot.state = 'cancelled';
                this._pump();
            },
        };
        if (this._closed) {
            slot.state = 'done';
            reject(new CSVError('the file was closed', this.file, undefined, { code: 'CSV_FILE' }));
            return slot;
        }
        this._slots.push(slot);
        this._last = slot;
        return slot;
    }

    /** Write rows after everything written or reserved before. Resolves when they are in the file. */
    public write(records: CSVRecord | CSVRecord[]): Promise<void> {
        return this.reserve().fill(Array.isArray(records) ? records : [records]);
    }

    /** Resolve when everything reserved so far is written (or failed, or cancelled). */
    public async flush(): Promise<void> {
        const last = this._last;
        if (last) await last.settled.catch(() => undefined);
    }

    /** Write everything reserved so far, then close the file. Later writes are rejected. */
    public async close(): Promise<void> {
        await this.flush();
        if (this._closed) return;
        this._closed = true;
        await this._opening?.catch(() => undefined);
        const handle = this._handle;
        this._handle = undefined;
        if (handle) await handle.close();
    }

    private async _open(): Promise<void> {
        const dir = path.dirname(this.path);
        let stat: fs.Stats;
        try {
            stat = await fs.promises.stat(dir);
        } catch (e) {
            throw new CSVError(`cannot write the file: the directory "${dir}" does not exist`, this.file, undefined, {
                code: 'CSV_FILE',
                cause: e,
            });
        }
        if (!stat.isDirectory())
            throw new CSVError(`cannot write the file: "${dir}" is not a directory`, this.file, undefined, { code: 'CSV_FILE' });
        let handle: fs.promises.FileHandle;
        try {
            handle = await fs.promises.open(this.path, this.options.append ? 'a+' : 'w');
        } catch (e) {
            throw new CSVError(`cannot open the file for writing: ${(e as Error).message}`, this.file, undefined, {
                code: 'CSV_FILE',
                cause: e,
            });
        }
        try {
            let prefix = '';
            let empty = true;
            if (this.options.append) {
                const { size } = await handle.stat();
                empty = size === 0;
                if (!empty) {
                    // the rows go on a new line: add a row separator unless the file ends with one
                    const delimiter = Buffer.from(this._recordDelimiter());
                    const n = Math.min(delimiter.length, size);
                    const end = Buffer.alloc(n);
                    await handle.read(end, 0, n, size - n);
                    const last = end[n - 1];
                    if (last !== 0x0a && last !== 0x0d && !end.equals(delimiter)) prefix = delimiter.toString();
                }
            }
            const title: CSVRecord = {};
            for (const h of this.header) title[h.id] = h.title;
            const text = prefix + (empty && this.options.header !== false ? stringify([title], this._stringifyOptions) : '');
            if (text) await handle.write(text);
        } catch (e) {
            await handle.close().catch(() => undefined);
            throw new CSVError(`cannot write the header: ${(e as Error).message}`, this.file, undefined, { code: 'CSV_FILE', cause: e });
        }
        this._handle = handle;
    }

    /** The records with formula-like strings escaped (unless `escapeFormulae: false`). */
    private _escaped(records: CSVRecord[]): CSVRecord[] {
        if (this.options.escapeFormulae === false) return records;
        return records.map((record) => {
            if (record === null || typeof record !== 'object') return record;
            let copy: CSVRecord | undefined;
            for (const key of Object.keys(record)) {
                const escaped = escapeFormula(record[key]);
                if (escaped !== record[key]) (copy ??= { ...record })[key] = escaped;
            }
            return copy ?? record;
        });
    }

    /** The row separator as csv-stringify writes it (its names `unix`, `windows`, `mac`, `ascii`, `unicode` resolved). */
    private _recordDelimiter(): string {
        const d = this.options.recordDelimiter ?? this.options.stringify?.record_delimiter ?? '\n';
        const named: Record<string, string> = { unix: '\n', windows: '\r\n', mac: '\r', ascii: '\u001e', unicode: '\u2028' };
        const text = typeof d === 'string' ? d : Buffer.from(d).toString();
        return Object.prototype.hasOwnProperty.call(named, text) ? named[text] : text;
    }

    /** Whether the first reserved place can be written (filled or cancelled). */
    private _headReady(): boolean {
        return this._slots.length > 0 && this._slots[0].state !== 'pending';
    }

    /** Write the ready places at the head of the queue, one batch at a time. */
    private async _pump(): Promise<void> {
        if (this._pumping) return;
        this._pumping = true;
        try {
            while (this._headReady()) {
                const batch: Slot[] = [];
                while (this._headReady()) batch.push(this._slots.shift()!);
                let text = '';
                let rows = 0;
                const written: Slot[] = [];
                for (const slot of batch) {
                    if (slot.state === 'cancelled') {
                        slot.state = 'done';
                        slot.resolve();
                        continue;
                    }
                    try {
                        text += stringify(this._escaped(slot.records!), this._stringifyOptions);
                        rows += slot.records!.length;
                        written.push(slot);
                    } catch (e) {
                        slot.state = 'done';
                        slot.reject(
                            new CSVError(`cannot write a record: ${(e as Error).message}`, this.file, undefined, {
                                code: 'CSV_RECORD',
                                cause: e,
                            }),
                        );
                    }
                }
                try {
                    if (text.length > 0) {
                        if (!this._handle) await this.open();
                        await this._handle!.write(text);
                        this._rows += rows;
                    }
                    for (const slot of written) {
                        slot.state = 'done';
                        slot.resolve();
                    }
                } catch (e) {
                    const error =
                        e instanceof CSVError
                            ? e
                            : new CSVError(`cannot write the file: ${(e as Error).message}`, this.file, undefined, {
                                  code: 'CSV_FILE',
                                  cause: e,
                              });
                    for (const slot of written) {
                        slot.state = 'done';
                        slot.reject(error);
                    }
                }
            }
        } finally {
            this._pumping = false;
        }
    }
}

import * as fs from 'fs';
import * as path from 'path';
import { pipeline } from 'stream';
import { parse, normalize_options, Options as ParseOptions, Parser, CsvError, InfoRecord } from 'csv-parse';
import { InvalidValueError } from '@openhps/core';
import { CSVError } from './CSVError';
import { unescapeFormula } from './CSVWriter';
import type { CSVReadResult, CSVReaderOptions, CSVRow } from './CSVReaderOptions';
import { ConversionError, ParserApi, convert, newlines, parserApi, startLine } from './fields';

interface Parsed {
    fields: string[];
    line: number;
    errors: CSVError[];
    /** A row passed maxFields or maxRecordSize: reading ends with a CSV_LIMIT error. */
    limit?: CSVError;
}

/**
 * Reads a CSV file row by row with csv-parse on a file stream: one row per {@link next}, with
 * backpressure, so a file of any size is read in chunks of `highWaterMark` bytes and never
 * loaded whole. Maps header names, checks the field count, converts typed columns, and turns
 * every malformed row into a {@link CSVError} naming the file and line, after which reading
 * goes on with the next row. Used by {@link CSVDataSource} and {@link CSVDataObjectService}.
 *
 * @example
 * ```ts
 * const reader = new CSVReader('beacons.csv', { types: { X: 'number', Y: 'number' } });
 * for (let r = await reader.next(); r !== undefined; r = await reader.next()) {
 *   if (r.error) console.warn(r.error.message);
 *   else console.log(r.row.Beacon, r.row.X, r.row.Y, 'line', r.info.line);
 * }
 * ```
 */
export class CSVReader {
    /** The file, as given. */
    public readonly file: string;
    /** The absolute path of the file (resolved when the reader was created). */
    public readonly path: string;
    protected options: CSVReaderOptions;
    private _parserOptions: ParseOptions;
    private _headerRow: boolean;
    private _stream?: fs.ReadStream;
    private _iterator?: AsyncIterator<Parsed>;
    private _queue: CSVReadResult[] = [];
    private _skipped: CSVError[] = [];
    private _limit?: CSVError;
    private _limitSent = false;
    private _header?: string[];
    private _headerSeen = false;
    private _expected?: number;
    private _index = 0;
    private _done = false;
    private _closed = false;

    /**
     * @param file path of the CSV file (relative paths are resolved against the current directory now)
     * @param options how to read it
     * @throws InvalidValueError for options csv-parse rejects (an empty delimiter, ...) or types that name no column
     */
    constructor(file: string, options: CSVReaderOptions = {}) {
        this.file = file;
        this.path = path.resolve(file);
        this.options = options;
        this._headerRow = options.header ?? options.headers === undefined;
        if (options.headers !== undefined) {
            if (!Array.isArray(options.headers) || options.headers.some((h) => typeof h !== 'string')) {
                throw new InvalidValueError(`CSV "${file}": headers must be an array of strings`);
            }
            this._header = options.headers.slice();
        }
        const types = options.types ?? {};
        for (const [column, type] of Object.entries(types)) {
            if (typeof type !== 'function' && !['string', 'number', 'integer', 'boolean'].includes(type)) {
                throw new InvalidValueError(`CSV "${file}": unknown type "${String(type)}" for column "${column}"`);
            }
            if (this._header && !this._header.includes(column)) {
                throw new InvalidValueError(
                    `CSV "${file}": types names column "${column}", which is not one of the headers (${this._header.join(', ')})`,
                );
            }
            if (!this._header && !this._headerRow && !/^\d+$/.test(column)) {
                throw new InvalidValueError(
                    `CSV "${file}": a file without header has typed columns by index ({ 0: 'number' }), not "${column}"`,
                );
            }
        }
        this._parserOptions = this.parserOptions();
        try {
            normalize_options(this._parserOptions);
        } catch (e) {
            throw new InvalidValueError(`CSV "${file}": ${(e as Error).message}`, e);
        }
    }

    /** The column names (from the header row once it was read, or `headers`), if any. */
    public get header(): string[] | undefined {
        return this._header?.slice();
    }

    /** Bytes read from the file so far (reading runs at most a chunk or two ahead of the rows handed out). */
    public get bytesRead(): number {
        return this._stream?.bytesRead ?? 0;
    }

    /** Whether the end of the file (or a fatal error) was reached and every result handed out. */
    public get done(): boolean {
        return this._done && this._queue.length === 0;
    }

    /**
     * Check that the file exists and can be read.
     * @throws CSVError (`CSV_FILE`) when it cannot
     */
    public async check(): Promise<void> {
        try {
            const stat = await fs.promises.stat(this.path);
            if (!stat.isFile()) throw new Error(`${this.path} is not a file`);
            await fs.promises.access(this.path, fs.constants.R_OK);
        } catch (e) {
            throw new CSVError(`cannot read the file: ${(e as Error).message}`, this.file, undefined, { code: 'CSV_FILE', cause: e });
        }
    }

    /**
     * The next row, or the error of the next malformed row, or `undefined` at the end of the file.
     * A result with `fatal: true` (the file cannot be read, the header does not fit) is the last.
     */
    public async next(): Promise<CSVReadResult | undefined> {
        for (;;) {
            if (this._queue.length > 0) return this._queue.shift();
            if (this._done) return undefined;
            const iterator = this._iterator ?? this.open();
            let r: IteratorResult<Parsed>;
            try {
                r = await iterator.next();
            } catch (e) {
                if (this._closed) return undefined; // closed while reading: not an error
                this._fatal(
                    new CSVError(`cannot read the file: ${(e as Error).message}`, this.file, undefined, { code: 'CSV_FILE', cause: e }),
                );
                continue;
            }
            if (this._closed) return undefined;
            if (r.done) {
                for (const error of this._skipped.splice(0)) this._queue.push({ error, fatal: false });
                if (this._limit && !this._limitSent) {
                    this._limitSent = true;
                    this._fatal(this._limit);
                    continue;
                }
                this._done = true;
                this.close();
                continue;
            }
            for (const error of r.value.errors) this._queue.push({ error, fatal: false });
            const result = this.record(r.value);
            if (result) this._queue.push(result);
        }
    }

    /** Stop reading and release the file. Further calls to {@link next} resolve `undefined`. */
    public close(): void {
        const iterator = this._iterator;
        this._done = true;
        this._closed = true;
        if (iterator?.return) iterator.return().catch(() => undefined);
        this._stream?.destroy();
    }

    /** Rewind: close the file; the next call to {@link next} reads it again from the first row. */
    public reset(): void {
        this.close();
        this._iterator = undefined;
        this._stream = undefined;
        this._queue = [];
        this._skipped = [];
        this._limit = undefined;
        this._limitSent = false;
        this._header = this.options.headers?.slice();
        this._headerSeen = false;
        this._expected = undefined;
        this._index = 0;
        this._done = false;
        this._closed = false;
    }

    /** The csv-parse options: defaults, then `parse`, then the named options, then the reader's own. */
    protected parserOptions(): ParseOptions {
        const o = this.options;
        const named: ParseOptions = {};
        if (o.delimiter !== undefined) named.delimiter = o.delimiter;
        if (o.quote !== undefined) named.quote = o.quote;
        if (o.escape !== undefined) named.escape = o.escape;
        if (o.comment !== undefined) named.comment = o.comment;
        if (o.skipEmptyLines !== undefined) named.skip_empty_lines = o.skipEmptyLines;
        if (o.trim !== undefined) named.trim = o.trim;
        if (o.fromLine !== undefined) named.from_line = o.fromLine;
        if (o.encoding !== undefined) named.encoding = o.encoding;
        if (o.maxRecordSize !== undefined) {
            if (!Number.isInteger(o.maxRecordSize) || o.maxRecordSize < 0)
                throw new InvalidValueError(`CSV "${this.file}": maxRecordSize must be a non-negative integer, got ${o.maxRecordSize}`);
            named.max_record_size = o.maxRecordSize;
        }
        if (o.maxFields !== undefined && (!Number.isInteger(o.maxFields) || o.maxFields < 0))
            throw new InvalidValueError(`CSV "${this.file}": maxFields must be a non-negative integer, got ${o.maxFields}`);
        return {
            max_record_size: 1024 * 1024,
            delimiter: ',',
            skip_empty_lines: true,
            comment_no_infix: true,
            bom: true,
            ...(o.parse ?? {}),
            ...named,
            columns: false,
            cast: false,
            cast_date: false,
            info: false,
            raw: false,
            objname: undefined,
            relax_column_count: true,
            relax_column_count_less: undefined,
            relax_column_count_more: undefined,
            skip_records_with_error: true,
        };
    }

    /** Open the file stream and the parser. */
    protected open(): AsyncIterator<Parsed> {
        const parser: Parser = parse({
            ...this._parserOptions,
            on_record: (record: string[], context: InfoRecord): any => {
                if (this._limit) {
                    // everything after the row that passed a limit is not read: one marker, then nothing
                    if (this._limitSent) return null;
                    this._limitSent = true;
                    return { fields: [], line: this._limit.line ?? context.lines, errors: this._skipped.splice(0), limit: this._limit };
                }
                let count = 0;
                for (const field of record) if (field.length > 0) count += newlines(field);
                const parsed: Parsed = { fields: record, line: context.lines - count, errors: this._skipped.splice(0) };
                return parsed;
            },
            on_skip: (error: CsvError | undefined) => {
                // after the row that passed a limit nothing is read: errors of the rows the parser still holds neither
                if (!error || this._limit) return;
                if (error.code === 'CSV_MAX_RECORD_SIZE') {
                    // the parser's line is where the row passed the limit; the row may start lines before
                    const line = startLine(parserApi(parser), (error as any).lines);
                    this.passLimit(parser, () =>
                        this.limitError(
                            `a row is larger than ${this._parserOptions.max_record_size} characters (maxRecordSize)`,
                            line,
                            error,
                        ),
                    );
                    return;
                }
                const line = typeof (error as any).lines === 'number' ? (error as any).lines : undefined;
                this._skipped.push(new CSVError(error.message, this.file, line, { code: 'CSV_PARSE', cause: error }));
            },
        });
        this.limitFields(parser);
        const stream = fs.createReadStream(this.path, { highWaterMark: this.options.highWaterMark ?? 64 * 1024 });
        this._stream = stream;
        // errors reach the parser (pipeline destroys it with them) and so the iterator
        pipeline(stream, parser, () => undefined);
        this._iterator = parser[Symbol.asyncIterator]() as AsyncIterator<Parsed>;
        return this._iterator;
    }

    /**
     * Make the parser fail as soon as a row has more than `maxFields` fields. csv-parse has no
     * such option, so its field hook (`api.__onField`, csv-parse 5 and 6) is wrapped; when a
     * future csv-parse has no such hook, the count is checked once the row is complete.
     */
    private limitFields(parser: Parser): void {
        const max = this.options.maxFields ?? 10000;
        if (max === 0) return;
        const api = parserApi(parser);
        const onField = api?.__onField;
        if (!api || typeof onField !== 'function' || typeof api.__resetField !== 'function') return;
        // eslint-disable-next-line @typescript-eslint/no-this-alias
        const reader = this;
        api.__onField = function (this: ParserApi) {
            if ((this.state?.record?.length ?? 0) < max) return onField.call(this);
            // past the limit: the field is dropped (memory stays flat); the row ends the reading
            reader.passLimit(parser, () =>
                reader.limitError(`a row has more than ${max} fields (maxFields)`, startLine(this, this.info?.lines)),
            );
            this.__resetField!();
            return undefined;
        };
    }

    /**
     * The first row past a limit (`error` makes its error, once): reading ends there. No more of the
     * file reaches the parser, which parses what it holds (the rows before are handed out, the row
     * is cut) and ends. Without this the parser would read the rest of the row first, all of a 200 MB
     * line of commas. Deferred to the next tick: it runs from inside the parser's own write.
     */
    private passLimit(parser: Parser, error: () => CSVError): void {
        if (this._limit) return;
        this._limit = error();
        const stream = this._stream!;
        process.nextTick(() => {
            stream.unpipe(parser);
            stream.pause();
            if (!parser.writableEnded) parser.end();
        });
    }

    private limitError(what: string, line: unknown, cause?: unknown): CSVError {
        return new CSVError(`${what}; the file is not read further`, this.file, typeof line === 'number' ? line : undefined, {
            code: 'CSV_LIMIT',
            cause,
        });
    }

    /** Turn a parsed record into a row (undefined for the header row) or an error. */
    protected record(parsed: Parsed): CSVReadResult | undefined {
        const { fields, line } = parsed;
        const maxFields = this.options.maxFields ?? 10000;
        if (parsed.limit || (maxFields !== 0 && fields.length > maxFields)) {
            this._fatal(parsed.limit ?? this.limitError(`a row has more than ${maxFields} fields (maxFields)`, line));
            return undefined;
        }
        if (this._headerRow && !this._headerSeen) {
            this._headerSeen = true;
            if (this.options.headers === undefined) {
                this._header = fields.slice();
                for (const column of Object.keys(this.options.types ?? {})) {
                    if (!this._header.includes(column)) {
                        const error = new CSVError(
                            `types names column "${column}", which the header does not have (${this._header.join(', ')})`,
                            this.file,
                            line,
                            {
                                code: 'CSV_HEADER',
                                column,
                            },
                        );
                        this._skipped = []; // of rows after the header, which are not read
                        this._fatal(error);
                        return undefined;
                    }
                }
            }
            return undefined;
        }
        const index = this._index++;
        const header = this._header;
        if (this.options.escapeFormulae !== false) for (let i = 0; i < fields.length; i++) fields[i] = unescapeFormula(fields[i]);
        const expected = (this._expected ??= header ? header.length : fields.length);
        const relax = this.options.relaxColumnCount ?? false;
        if (fields.length !== expected) {
            const ok = relax === true || (relax === 'more' && fields.length > expected) || (relax === 'less' && fields.length < expected);
            if (!ok) {
                return {
                    error: new CSVError(`expected ${expected} fields, found ${fields.length}`, this.file, line, {
                        code: 'CSV_COLUMN_COUNT',
                    }),
                    fatal: false,
                };
            }
        }
        let row: CSVRow;
        if (header) {
            row = {};
            for (let i = 0; i < header.length; i++) row[header[i]] = fields[i];
        } else {
            row = fields.slice();
        }
        const types = this.options.types;
        if (types) {
            for (const column in types) {
                try {
                    row[column] = convert(row[column], types[column], column);
                } catch (e) {
                    const message = e instanceof ConversionError ? e.message : `column "${column}": ${(e as Error)?.message ?? e}`;
                    const cause = e instanceof ConversionError ? undefined : e;
                    return { error: new CSVError(message, this.file, line, { code: 'CSV_TYPE', column, cause }), fatal: false };
                }
            }
        }
        return { row, info: { file: this.file, line, index, fields, header: header?.slice() } };
    }

    private _fatal(error: CSVError): void {
        for (const skipped of this._skipped.splice(0)) this._queue.push({ error: skipped, fatal: false });
        this._queue.push({ error, fatal: true });
        this.close();
    }
}

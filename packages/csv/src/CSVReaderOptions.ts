import type { Options as ParseOptions } from 'csv-parse';
import type { CSVError } from './CSVError';

/**
 * How a typed column converts its field: `'string'` (as is), `'number'` (any finite number,
 * surrounding spaces allowed), `'integer'`, `'boolean'` (`true/false`, `1/0`, `yes/no`, any case),
 * or a function that converts the field and throws for a bad one. An empty field of a number,
 * integer or boolean column becomes `undefined`; a field that does not convert is a
 * {@link CSVError} (`CSV_TYPE`) and the row is malformed.
 */
export type CSVColumnType = 'string' | 'number' | 'integer' | 'boolean' | ((value: string, column: string) => unknown);

/**
 * A row as the row callback receives it: an object keyed by column name when the file has a
 * header row (or `headers` are given), otherwise an array of fields. Fields are strings, except
 * in typed columns (see {@link CSVReaderOptions.types}).
 */
export type CSVRow = Record<string, any>;

/** Where a row comes from, given to a row callback next to the row. */
export interface CSVRowInfo {
    /** The file, as given. */
    file: string;
    /** The line on which the row starts (1-based, comment and empty lines counted). */
    line: number;
    /** The index of the row among the file's data rows (0-based, header excluded). */
    index: number;
    /**
     * Every field of the row in file order, unconverted, also the ones beyond the header with
     * `relaxColumnCount`. Read a row whose unquoted commas shift its columns from the end here.
     */
    fields: string[];
    /** The column names (from the header row or `headers`), undefined for a file without them. */
    header: string[] | undefined;
}

/** Options for reading a CSV file, shared by {@link CSVDataSource} and {@link CSVDataObjectService}. */
export interface CSVReaderOptions {
    /**
     * Whether the first row of the file is a header row. Default `true`, or `false` when
     * `headers` are given. With both `header: true` and `headers`, the file's header row is
     * skipped and `headers` name the columns instead.
     */
    header?: boolean;
    /**
     * Column names, in file order. Rows become objects keyed by these names. Without a header
     * row and without `headers`, rows are arrays of fields.
     */
    headers?: string[];
    /** Field separator (one or more strings, e.g. `';'` or `['\t', ';']`). Default `','`. */
    delimiter?: string | string[];
    /** Quote character, or `false` to read quotes as ordinary characters. Default `'"'`. */
    quote?: string | false;
    /** Escape character inside quoted fields. Default `'"'` (a doubled quote). */
    escape?: string;
    /** Lines starting with this string are comments and skipped (e.g. `'#'`). Default: none. */
    comment?: string;
    /** Skip empty lines. Default `true` (an empty line would otherwise be a one-field row). */
    skipEmptyLines?: boolean;
    /** Trim spaces around fields (outside quotes). Default `false`. */
    trim?: boolean;
    /** Start reading at this line (1-based); earlier lines are ignored. Default 1. */
    fromLine?: number;
    /**
     * Accept rows whose field count differs from the header (or, without header, from the first
     * row): `true` for any difference, `'more'` for extra fields only, `'less'` for missing
     * fields only. Missing fields are `undefined`; extra fields are only in `info.fields`.
     * Default `false`: such a row is malformed ({@link CSVError} `CSV_COLUMN_COUNT`).
     */
    relaxColumnCount?: boolean | 'more' | 'less';
    /**
     * Typed columns, by column name (by index, `{ 0: 'number' }`, for a file without header).
     * Untyped columns stay strings. Default: none.
     */
    types?: Record<string, CSVColumnType>;
    /** Character encoding of the file. Default `'utf8'` (a byte order mark is removed). */
    encoding?: BufferEncoding;
    /**
     * Bytes read from the file at a time. Default 64 KiB. At most about one such chunk of
     * rows is held in memory: the file is streamed, never loaded whole.
     */
    highWaterMark?: number;
    /**
     * Largest row, in characters of its fields (csv-parse's `max_record_size`). A larger row
     * ends the reading with a fatal {@link CSVError} `CSV_LIMIT`. Default 1 MiB (1 048 576); 0: no limit.
     */
    maxRecordSize?: number;
    /**
     * Most fields in a row. A row with more ends the reading with a fatal {@link CSVError}
     * `CSV_LIMIT` as soon as the limit is passed (a 200 MB line of commas never becomes an
     * array of 200 million fields). Default 10 000; 0: no limit.
     */
    maxFields?: number;
    /**
     * Read back what a {@link CSVWriter} escaped: a field `'=...` (a `'` before `= + - @`, tab or
     * CR) is read as `=...`. Default `true`; `false` reads every field as it is.
     */
    escapeFormulae?: boolean;
    /**
     * Further csv-parse options (`relax_quotes`, `ltrim`, `to_line`, ...).
     * The options above win over these; `columns`, `cast`, `info`, `raw`, `objname`,
     * `on_record`, `on_skip`, `relax_column_count` and `skip_records_with_error` are the
     * reader's own and cannot be set here.
     */
    parse?: ParseOptions;
}

/** One result of {@link CSVReader.next}: a row, or a malformed row's error. */
export type CSVReadResult =
    | { row: CSVRow; info: CSVRowInfo; error?: undefined; fatal?: undefined }
    | { error: CSVError; fatal: boolean; row?: undefined; info?: undefined };

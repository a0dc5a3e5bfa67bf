import { OpenHPSError } from '@openhps/core';

/**
 * What went wrong with a CSV file:
 * - `CSV_FILE`: the file (or its directory) cannot be opened, read or written;
 * - `CSV_PARSE`: the CSV syntax is broken (an unclosed or misplaced quote), reported by csv-parse;
 * - `CSV_COLUMN_COUNT`: a row has more or fewer fields than the header;
 * - `CSV_TYPE`: a field of a typed column cannot be converted (`types: { x: 'number' }`);
 * - `CSV_HEADER`: the header row does not fit the options (a typed column it does not have);
 * - `CSV_ROW`: the row callback threw or returned something that is not a frame (or object);
 * - `CSV_RECORD`: a sink's write callback threw or returned something that is not a record;
 * - `CSV_LIMIT`: a row is larger than `maxRecordSize` or has more fields than `maxFields` (the
 *   file is not read further: the error is fatal).
 */
export type CSVErrorCode =
    'CSV_FILE' | 'CSV_PARSE' | 'CSV_COLUMN_COUNT' | 'CSV_TYPE' | 'CSV_HEADER' | 'CSV_ROW' | 'CSV_RECORD' | 'CSV_LIMIT';

/** Details of a {@link CSVError}. */
export interface CSVErrorDetails {
    /** What went wrong (default `CSV_PARSE`). */
    code?: CSVErrorCode;
    /** The column involved, by name (or by index for a file without header). */
    column?: string;
    /** The underlying error (from csv-parse, the file system or a callback). */
    cause?: unknown;
}

/**
 * An error in a CSV file read by a {@link CSVDataSource} or {@link CSVDataObjectService}, or
 * written by a {@link CSVDataSink}. It names the file and, for a row, the line (1-based, the
 * line on which the row starts, as csv-parse counts lines; comment and empty lines included).
 *
 * Sources report malformed rows as `error` events on the model (`model.on('error', ...)`) and go
 * on with the next row (`onError: 'skip'`, the default) or stop (`onError: 'stop'`).
 *
 * @example
 * ```ts
 * model.on('error', (e) => {
 *   if (e instanceof CSVError) console.warn(`${e.file}:${e.line} ${e.code}: ${e.message}`);
 * });
 * ```
 */
export class CSVError extends OpenHPSError {
    /** The file, as it was given to the node or service. */
    public readonly file: string;
    /** The line of the row (1-based), or undefined for an error about the whole file. */
    public readonly line: number | undefined;
    /** What went wrong. */
    public readonly code: CSVErrorCode;
    /** The column involved, if any. */
    public readonly column: string | undefined;

    /**
     * @param message what went wrong (the file and line are prefixed to it)
     * @param file the file
     * @param line the 1-based line of the row, if the error is about a row
     * @param details code, column and cause
     */
    constructor(message: string, file: string, line?: number, details: CSVErrorDetails = {}) {
        super(`${file}${line !== undefined ? `:${line}` : ''}: ${message}`, details.cause);
        this.file = file;
        this.line = line;
        this.code = details.code ?? 'CSV_PARSE';
        this.column = details.column;
    }
}

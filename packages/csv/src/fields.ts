import type { Parser } from 'csv-parse';
import type { CSVColumnType } from './CSVReaderOptions';

// What the CSVReader does with one field and with csv-parse's parser state: the type conversion
// of a typed column, and the line a row starts on.

const NEWLINE = /\r\n|\r|\n/g;

/** How many line breaks (CRLF, CR or LF) `text` holds. @internal */
export function newlines(text: string): number {
    return text.match(NEWLINE)?.length ?? 0;
}

/** The parts of csv-parse's internal parser state that the reader uses (csv-parse 5 and 6). @internal */
export type ParserApi = {
    __onField?: () => unknown;
    __resetField?: () => void;
    state?: { record?: unknown[]; field?: { toString(encoding: BufferEncoding): string } };
    info?: { lines?: number };
    options?: { encoding?: BufferEncoding | null };
};

/** csv-parse's internal state of `parser` (undefined if a csv-parse version has none). @internal */
export function parserApi(parser: Parser): ParserApi | undefined {
    return (parser as unknown as { api?: ParserApi }).api;
}

/**
 * The line on which the row being parsed starts, from the parser's current line: less the
 * newlines in the row's fields read so far, the current one included (quoted fields may hold newlines).
 * @internal
 */
export function startLine(api: ParserApi | undefined, lines: unknown): number | undefined {
    if (typeof lines !== 'number') return undefined;
    let count = 0;
    for (const field of api?.state?.record ?? []) if (typeof field === 'string') count += newlines(field);
    const field = api?.state?.field;
    if (field) count += newlines(field.toString(api?.options?.encoding ?? 'utf8'));
    return lines - count;
}

/** A field that does not convert to its column's type (wrapped into a CSVError with file and line). @internal */
export class ConversionError extends Error {}

/**
 * A field converted to its column's type (see {@link CSVColumnType}): an empty field of a number,
 * integer or boolean column is undefined; a field that does not convert throws a ConversionError.
 * @internal
 *
 * @example
 * ```ts
 * convert(' 2.5 ', 'number', 'X'); // 2.5
 * ```
 */
export function convert(value: unknown, type: CSVColumnType, column: string): unknown {
    if (typeof value !== 'string') return value;
    if (typeof type === 'function') return type(value, column);
    if (type === 'string') return value;
    const text = value.trim();
    if (text === '') return undefined;
    switch (type) {
        case 'number':
        case 'integer': {
            const n = Number(text);
            if (!Number.isFinite(n)) throw new ConversionError(`column "${column}": "${value}" is not a number`);
            if (type === 'integer' && !Number.isInteger(n)) throw new ConversionError(`column "${column}": "${value}" is not an integer`);
            return n;
        }
        case 'boolean': {
            const t = text.toLowerCase();
            if (t === 'true' || t === '1' || t === 'yes') return true;
            if (t === 'false' || t === '0' || t === 'no') return false;
            throw new ConversionError(`column "${column}": "${value}" is not a boolean`);
        }
    }
    return value;
}

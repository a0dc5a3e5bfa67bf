// The public API of @openhps/csv, listed by name: a new export is added here on purpose.
// Internals (marked internal in their doc comments) are left out, as they are of the declarations.
export { CSVError } from './CSVError';
export type { CSVErrorCode, CSVErrorDetails } from './CSVError';
export { CSVReader } from './CSVReader';
export type { CSVColumnType, CSVReadResult, CSVReaderOptions, CSVRow, CSVRowInfo } from './CSVReaderOptions';
export { CSVWriter, escapeFormula, unescapeFormula } from './CSVWriter';
export type { CSVHeaderItem, CSVRecord, CSVWriteSlot, CSVWriterOptions } from './CSVWriter';
export { CSVDataSource } from './CSVDataSource';
export type { CSVDataSourceOptions, CSVRowCallback } from './CSVDataSource';
export { CSVDataSink } from './CSVDataSink';
export type { CSVDataSinkOptions, CSVWriteCallback } from './CSVDataSink';
export { CSVDataObjectService } from './CSVDataObjectService';
export type { CSVDataObjectServiceOptions, CSVObjectCallback } from './CSVDataObjectService';

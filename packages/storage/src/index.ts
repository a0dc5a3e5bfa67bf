// The public API of @openhps/storage, listed by name: a new export is added here on purpose.
// Internals (marked internal in their doc comments) are left out, as they are of the declarations.
export { StorageError } from './StorageError';
export type { StorageErrorCode, StorageErrorDetails } from './StorageError';
export { SQLDataServiceDriver } from './SQLDataServiceDriver';
export type { StoredRow } from './SQLDataServiceDriver';
export type { SQLBind, SQLComparison, SQLDialect, SQLField, SQLScalar } from './query/SQLDialect';
export { DocumentPathResolver } from './query/DocumentPathResolver';
export { QueryTranslator } from './query/QueryTranslator';
export type { SQLQueryPlan } from './query/QueryTranslator';
export { SQLiteDialect } from './sqlite/SQLiteDialect';
export { SQLiteDataServiceDriver } from './sqlite/SQLiteDataServiceDriver';
export type { SQLiteDriverOptions } from './sqlite/SQLiteDataServiceDriver';
export { PostgresDialect } from './postgres/PostgresDialect';
export { PostgresDataServiceDriver } from './postgres/PostgresDataServiceDriver';
export type { PostgresColumn, PostgresDriverOptions } from './postgres/PostgresDataServiceDriver';
export { PostgresTrajectoryDriver } from './postgres/PostgresTrajectoryDriver';
export type { BoundingBox, PostgresTrajectoryDriverOptions, TrajectoryQueryOptions } from './postgres/PostgresTrajectoryDriver';

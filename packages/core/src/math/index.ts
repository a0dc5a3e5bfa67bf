export * from './base';
export * from './linalg';

import 'reflect-metadata';
export * from './utils';
export * from './units';
export * from './math';
export * from './serialization';
export * from './services';
export * from './data';
export * from './graph';
export * from './nodes';
export * from './model';
export * from './worker';
// upstream 1.x features that stand alone, and the deprecated names (in the browser: the upstream add-on)
export * from './web/upstream';

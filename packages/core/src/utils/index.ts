export * from './OpenHPSError';
export * from './errors';
export * from './EventEmitter';
export * from './uuid';
export * from './deepClone';
export * from './macrotask';

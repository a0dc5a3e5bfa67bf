export * from './Node';
export * from './options';
export * from './completion';

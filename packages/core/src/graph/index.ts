export * from './Node';
export * from './options';
export * from './completion';
export * from './overflow';

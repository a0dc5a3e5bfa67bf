export * from './base';
export * from './processing/rf';
export * from './processing/estimation';

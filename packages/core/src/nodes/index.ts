export * from './base';
export * from './processing/rf';

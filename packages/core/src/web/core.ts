/**
 * Entry of the browser bundle `dist/web/openhps-core.min.js` (global `OpenHPS`): everything of
 * the package index except the RF positioning algorithms and their linear algebra, which are the
 * add-on bundle `openhps-core-rf.min.js` (see ./rf.ts). Node.js and bundlers that tree-shake use
 * the package index, which has both.
 * @module
 */
import 'reflect-metadata';
export * from '../utils';
export * from '../units';
export * from '../math/base';
export * from '../serialization';
export * from '../services';
export * from '../data';
export * from '../graph';
export * from '../nodes/base';
export * from '../model';
export * from '../worker';

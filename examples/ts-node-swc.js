// Loads the TypeScript sources of `npm run demo` and the examples: ts-node without type checking
// (as `ts-node/register/transpile-only`), with SWC as its transpiler when @swc/core loads on this
// platform (the demo starts about 4 s sooner: TypeScript's own transpiler was a third of its CPU
// time), else TypeScript's. Both emit the same program here (decorators with metadata, no
// define semantics for fields, from tsconfig.base.json); the demo's outputs are byte-identical.
// The name contains "ts-node", so worker threads leave it out of their flags and compile for themselves.
'use strict';
let swc = false;
if (process.env.OPENHPS_TS_TRANSPILER !== 'typescript') {
    try {
        require('@swc/core');
        swc = true;
    } catch {
        /* no binary for this platform: TypeScript's transpiler */
    }
}
require('ts-node').register({ transpileOnly: true, ...(swc ? { swc: true } : {}) });

#!/usr/bin/env node
// `npm run typecheck` (part of `npm run lint`): type-checks everything the root tsconfig.json
// holds, specs, benchmarks and examples included, under the strict settings of the packages.
// mocha loads the specs with ts-node in transpile-only mode, so without this a type error in a
// spec fails nowhere.
//
// The paper's listings (*.listing.ts) are left out of the verdict: they compile as printed, under
// the non-strict configs of their own specs (test/listings/tsconfig.json and those beside them,
// checked by the "compile(s) with a real tsc" tests). A spec that imports a listing makes tsc
// read it here under the strict settings, so their lines are filtered out, not excluded.
'use strict';
const { spawnSync } = require('node:child_process');
const path = require('node:path');

const root = path.join(__dirname, '..');
const tsc = require.resolve('typescript/bin/tsc');
const run = spawnSync(process.execPath, [tsc, '-p', path.join(root, 'tsconfig.json'), '--noEmit', '--pretty', 'false'], {
    cwd: root,
    encoding: 'utf8',
    maxBuffer: 64 * 1024 * 1024,
});
if (run.error) throw run.error;
const lines = `${run.stdout}${run.stderr}`.split('\n').filter((l) => l.trim() !== '');
// an error line starts with its file: "path/file.ts(12,3): error TS2339: ..."; continuation lines follow it
const kept = [];
let keep = true;
for (const line of lines) {
    const m = /^(.+?)\(\d+,\d+\): error TS\d+/.exec(line);
    if (m) keep = !m[1].endsWith('.listing.ts');
    else if (/^error TS\d+/.test(line)) keep = true; // a config error, no file
    if (keep) kept.push(line);
}
const listings = lines.filter((l) => /\.listing\.ts\(\d+,\d+\): error/.test(l)).length;
if (kept.length > 0) {
    console.error(kept.join('\n'));
    console.error(`\ntypecheck: ${kept.filter((l) => /error TS\d+/.test(l)).length} type error(s) outside the listings`);
    process.exit(1);
}
if (run.status !== 0 && listings === 0) {
    console.error(`typecheck: tsc exited with ${run.status} and printed no error line`);
    process.exit(1);
}
console.log(`typecheck: no type errors (${listings} in listings, which compile under their own non-strict configs)`);

#!/usr/bin/env node
// `npm run mutate [-- <package>... | all] [stryker options]`: mutation testing with StrykerJS,
// one package at a time (default: core). Options after the package names go to `stryker run`,
// e.g. `npm run mutate -- core --mutate "packages/core/src/services/Query.ts" --concurrency 1`.
// `--spec <glob>[,<glob>]` runs only those spec files (quicker while working on one source file).
// Reports: reports/stryker/<package>/index.html; the score is printed in the terminal.
'use strict';
const { spawnSync } = require('child_process');
const fs = require('fs');
const path = require('path');

const root = path.join(__dirname, '..');
// packages/core is mutated in two runs (see stryker.config.mjs): "core" and "core:worker"
const all = fs
    .readdirSync(path.join(root, 'packages'))
    .filter((p) => fs.existsSync(path.join(root, 'packages', p, 'src')))
    .flatMap((p) => (p === 'core' ? ['core', 'core:worker'] : [p]));
const args = process.argv.slice(2);
const names = [];
while (args.length > 0 && !args[0].startsWith('-')) names.push(args.shift());
const packages = names.length === 0 ? ['core'] : names.includes('all') ? all : names;
for (const p of packages) {
    if (!all.includes(p)) {
        console.error(`mutate: no package "${p}" (one of: ${all.join(', ')}, all)`);
        process.exit(2);
    }
}

const env = { ...process.env };
const spec = args.indexOf('--spec');
if (spec >= 0) env.STRYKER_SPEC = args.splice(spec, 2)[1];

const stryker = path.join(root, 'node_modules', '@stryker-mutator', 'core', 'bin', 'stryker.js');
let failed = 0;
for (const p of packages) {
    console.log(`\n== mutation testing of packages/${p}`);
    const r = spawnSync(process.execPath, [stryker, 'run', 'stryker.config.mjs', ...args], {
        cwd: root,
        stdio: 'inherit',
        env: { ...env, STRYKER_PACKAGE: p },
    });
    if (r.status !== 0) failed++;
}
process.exit(failed === 0 ? 0 : 1);

#!/usr/bin/env node
// `node scripts/stryker/score.js reports/stryker/<package>/mutation.json [--files] [--survivors]`:
// the counts of a Stryker json report (mutants = killed + timed out + survived + no coverage;
// ignored, compile errors and runtime errors are listed apart), per file with --files, and the
// surviving and uncovered mutants (file:line:column, mutator, replacement) with --survivors.
'use strict';
const path = require('path');

const file = process.argv[2];
if (!file) {
    console.error('usage: node scripts/stryker/score.js <mutation.json> [--files] [--survivors]');
    process.exit(2);
}
const report = require(path.resolve(file));
const perFile = process.argv.includes('--files');
const survivors = process.argv.includes('--survivors');
const counted = ['Killed', 'Timeout', 'Survived', 'NoCoverage'];

function line(name, t) {
    const [k, to, s, nc] = counted.map((x) => t[x] || 0);
    const valid = k + to + s + nc;
    const other = Object.entries(t)
        .filter(([x]) => !counted.includes(x))
        .map(([x, n]) => ` ${x} ${n}`)
        .join('');
    const score = valid ? ((100 * (k + to)) / valid).toFixed(1) : '-';
    console.log(`${name}: mutants ${valid}, killed ${k}, timed out ${to}, survived ${s}, no coverage ${nc}, score ${score} %${other}`);
}

const total = {};
for (const [name, f] of Object.entries(report.files)) {
    const t = {};
    for (const m of f.mutants) {
        t[m.status] = (t[m.status] || 0) + 1;
        total[m.status] = (total[m.status] || 0) + 1;
        if (survivors && (m.status === 'Survived' || m.status === 'NoCoverage')) {
            const at = `${name}:${m.location.start.line}:${m.location.start.column}`;
            console.log(`  ${m.status} ${at} ${m.mutatorName} ${JSON.stringify(m.replacement ?? '').slice(0, 100)}`);
        }
    }
    if (perFile) line(name, t);
}
line('total', total);

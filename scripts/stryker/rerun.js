#!/usr/bin/env node
// `node --conditions=openhps-src scripts/stryker/rerun.js <spec glob>...` (or `npm run mutate:rerun -- <glob>...`):
// runs the specs twice in one process, as Stryker's mocha runner does (it loads the spec files
// once and runs them again for every mutant), and lists the tests that pass the first time and
// fail the second. Such a test fails under every mutant it covers, so Stryker counts those
// mutants as killed whatever they change: the score is too high. Typical causes: a class
// registered in a test under a fixed name (the process-wide registry keeps the first run's
// class), a module-level counter or cache that a test expects fresh, a listener added per run.
// Exit code 1 when there is such a test.
'use strict';
const path = require('path');
const Mocha = require('mocha');
const lookupFiles = require('mocha/lib/cli/lookup-files');
const { handleRequires } = require('mocha/lib/cli/run-helpers');

const root = path.join(__dirname, '..', '..');
process.chdir(root);

async function main() {
    const globs = process.argv.slice(2);
    if (globs.length === 0) {
        console.error('usage: rerun.js <spec glob>...');
        process.exit(2);
    }
    const files = globs.flatMap((g) => lookupFiles(g, ['.ts'], true)).map((f) => path.resolve(f));
    // the hooks of .mocharc.js, with SWC as ts-node's transpiler as under Stryker
    const plugins = await handleRequires([path.join(root, 'examples/ts-node-swc.js'), 'reflect-metadata', 'test/setup.ts', 'test/services/index.ts']);
    const mocha = new Mocha({ timeout: 20000, rootHooks: plugins.rootHooks, reporter: 'dot' });
    mocha.cleanReferencesAfterRun(false);
    files.forEach((f) => mocha.addFile(f));
    await mocha.loadFilesAsync();
    const run = () =>
        new Promise((resolve) => {
            const failed = new Map();
            const runner = mocha.run(() => resolve(failed));
            runner.on('fail', (test, err) => failed.set(test.fullTitle(), String(err && err.message).split('\n')[0]));
        });
    const first = await run();
    const second = await run();
    const onlySecond = [...second].filter(([title]) => !first.has(title));
    console.log(`\nfirst run: ${first.size} failing; second run: ${second.size} failing, ${onlySecond.length} of them only the second time`);
    for (const [title, message] of onlySecond) console.log(`  - ${title}\n      ${message}`);
    mocha.dispose();
    process.exit(onlySecond.length > 0 ? 1 : 0);
}

main().catch((e) => {
    console.error(e);
    process.exit(2);
});

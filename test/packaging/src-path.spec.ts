import { expect } from 'chai';
import { execFileSync } from 'child_process';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { CORE, ROOT, RF_MIN_BUNDLE, ensureWebBundle } from './bundle';

/**
 * Issue 24: the add-on bundles were built wrong (and `npm pack` of @openhps/core failed) in any
 * checkout whose path contains `src/` (such as ~/src/openhps): rollup.config.mjs keyed modules by
 * the first `src/` of their absolute path. This copies the core package to a checkout under
 * `…/src/openhps` and builds the RF add-on there with the package's own rollup config; the
 * bundle must be the one built in this checkout, byte for byte.
 */
describe('@openhps/core bundles from a checkout whose path contains src/', function () {
    this.timeout(600_000);
    let tmp: string;

    before(() => {
        ensureWebBundle(); // this checkout's bundles (and dist/cjs, dist/types) to compare with and build on
        tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-'));
    });

    after(() => {
        if (tmp) fs.rmSync(tmp, { recursive: true, force: true });
    });

    it('builds the RF add-on there exactly as here (it takes the core modules from the core bundle)', async () => {
        const checkout = path.join(tmp, 'src', 'openhps');
        const core = path.join(checkout, 'packages', 'core');
        fs.mkdirSync(path.join(checkout, 'scripts'), { recursive: true });
        fs.copyFileSync(path.join(ROOT, 'tsconfig.base.json'), path.join(checkout, 'tsconfig.base.json'));
        fs.copyFileSync(path.join(ROOT, 'scripts', 'esm-wrappers.js'), path.join(checkout, 'scripts', 'esm-wrappers.js'));
        for (const entry of ['package.json', 'rollup.config.mjs', 'tsconfig.build.json', 'src', 'dist'])
            fs.cpSync(path.join(CORE, entry), path.join(core, entry), { recursive: true });
        fs.rmSync(path.join(core, 'dist', 'web', 'openhps-core-rf.min.js'));
        fs.symlinkSync(fs.realpathSync(path.join(ROOT, 'node_modules')), path.join(checkout, 'node_modules'), 'dir');
        if (fs.existsSync(path.join(CORE, 'node_modules')))
            fs.symlinkSync(fs.realpathSync(path.join(CORE, 'node_modules')), path.join(core, 'node_modules'), 'dir');

        // the package's rollup config, only its RF add-on build (the core bundle is copied from here)
        const script = `
            const { rollup } = require('rollup');
            const { pathToFileURL } = require('url');
            (async () => {
                const configs = (await import(pathToFileURL('rollup.config.mjs').href)).default();
                const rf = configs.find((c) => c.input.endsWith('rf.ts'));
                const bundle = await rollup(rf);
                await bundle.write(rf.output.find((o) => o.file.endsWith('.min.js')));
                await bundle.close();
            })().catch((e) => { console.error(e.message); process.exit(1); });`;
        execFileSync(process.execPath, ['-e', script], { cwd: core, stdio: ['ignore', 'ignore', 'pipe'], timeout: 540_000 });

        const built = fs.readFileSync(path.join(core, 'dist', 'web', 'openhps-core-rf.min.js'), 'utf8');
        const here = fs.readFileSync(RF_MIN_BUNDLE, 'utf8');
        expect(built.length).to.equal(here.length);
        expect(built === here).to.equal(true);
    });
});

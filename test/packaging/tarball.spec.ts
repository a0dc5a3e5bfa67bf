/**
 * `npm pack` of @openhps/core installed into a scratch project in os.tmpdir(): both
 * `require('@openhps/core')` and `import { ModelBuilder } from '@openhps/core'` work, share one
 * module instance (the ESM entry is a wrapper over the CJS build), and the browser bundle ships
 * in the tarball. Installs the core's dependencies from the npm registry (or npm's cache).
 */
import { expect } from 'chai';
import { execFileSync } from 'child_process';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { CORE, ensureWebBundle } from './bundle';

const run = (cmd: string, args: string[], cwd: string) =>
    execFileSync(cmd, args, { cwd, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], timeout: 240_000 });

describe('@openhps/core packed tarball in a scratch project', function () {
    this.timeout(300_000);
    let dir: string;
    let files: string[];

    before(function () {
        ensureWebBundle(); // also builds dist/cjs, dist/types and dist/esm
        dir = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-pack-'));
        const packed = JSON.parse(run('npm', ['pack', '--json', '--pack-destination', dir], CORE))[0];
        files = packed.files.map((f: { path: string }) => f.path);
        fs.writeFileSync(path.join(dir, 'package.json'), JSON.stringify({ name: 'scratch', version: '1.0.0', private: true }));
        run('npm', ['install', '--no-audit', '--no-fund', '--ignore-scripts', '--omit=optional', `./${packed.filename}`], dir);
    });

    after(function () {
        if (dir && !process.env.OPENHPS_KEEP_SCRATCH) fs.rmSync(dir, { recursive: true, force: true });
    });

    it('ships the CJS, ESM, types and web builds, not tests or build info', function () {
        for (const f of [
            'dist/cjs/index.js',
            'dist/esm/index.mjs',
            'dist/types/index.d.ts',
            'dist/web/openhps-core.min.js',
            'dist/web/openhps-core.esm.js',
            'dist/web/openhps-core-rf.min.js',
            'dist/web/openhps-core-rf.esm.js',
            'dist/web/openhps-core-worker.min.js',
            'package.json',
        ]) {
            expect(files, f).to.include(f);
        }
        expect(files.filter((f) => /tsbuildinfo|^test\//.test(f))).to.deep.equal([]);
    });

    it("require('@openhps/core') builds and runs a model", function () {
        fs.writeFileSync(
            path.join(dir, 'cjs.js'),
            `const { ModelBuilder, DataFrame, DataObject, Absolute2DPosition } = require('@openhps/core');
ModelBuilder.create().from().to().build().then(async (model) => {
    const o = new DataObject('a'); o.setPosition(new Absolute2DPosition(1, 2));
    await model.push(new DataFrame(o));
    console.log(JSON.stringify({ main: require.resolve('@openhps/core'), x: o.getPosition().x }));
    await model.destroy();
});`,
        );
        const out = JSON.parse(run('node', ['cjs.js'], dir));
        expect(out.main).to.match(/dist[\\/]cjs[\\/]index\.js$/);
        expect(out.x).to.equal(1);
    });

    it("import { ModelBuilder } from '@openhps/core' works and shares the CJS module instance", function () {
        fs.writeFileSync(
            path.join(dir, 'esm.mjs'),
            `import { ModelBuilder, DataSerializer, Absolute2DPosition } from '@openhps/core';
import core from '@openhps/core';
import { createRequire } from 'module';
const cjs = createRequire(import.meta.url)('@openhps/core');
const model = await ModelBuilder.create().from().to().build();
const p = DataSerializer.deserialize(DataSerializer.serialize(new Absolute2DPosition(3, 4)));
console.log(JSON.stringify({
    url: import.meta.resolve('@openhps/core'),
    same: ModelBuilder === cjs.ModelBuilder && core === cjs,
    roundTrip: p instanceof cjs.Absolute2DPosition && p.y === 4,
}));
await model.destroy();`,
        );
        const out = JSON.parse(run('node', ['esm.mjs'], dir));
        expect(out.url).to.match(/dist\/esm\/index\.mjs$/);
        expect(out.same).to.equal(true);
        expect(out.roundTrip).to.equal(true);
    });

    it('exposes the browser bundles as @openhps/core/web and @openhps/core/web/rf', function () {
        const resolved = run('node', ['-p', "require.resolve('@openhps/core/web')"], dir).trim();
        expect(resolved).to.match(/dist[\\/]web[\\/]openhps-core\.min\.js$/);
        const rf = run('node', ['-p', "require.resolve('@openhps/core/web/rf')"], dir).trim();
        expect(rf).to.match(/dist[\\/]web[\\/]openhps-core-rf\.min\.js$/);
    });
});

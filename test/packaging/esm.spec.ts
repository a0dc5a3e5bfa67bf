/**
 * Every package has an ES module entry (`import`) and a CommonJS one (`require`) through its
 * `exports` map, and both give the same module instance (scripts/esm-wrappers.js), so a process
 * that mixes them still has one registry and one copy of every class. Run in a plain Node process
 * (no `openhps-src` condition), so the built `dist` entries are what is resolved.
 */
import { expect } from 'chai';
import { execFileSync } from 'child_process';
import * as fs from 'fs';
import * as path from 'path';

const ROOT = path.resolve(__dirname, '..', '..');
const PACKAGES = fs
    .readdirSync(path.join(ROOT, 'packages'))
    .filter((d) => fs.existsSync(path.join(ROOT, 'packages', d, 'package.json')))
    .map((d) => JSON.parse(fs.readFileSync(path.join(ROOT, 'packages', d, 'package.json'), 'utf8')) as { name: string; exports: any });

const SCRIPT = `
import { createRequire } from 'module';
const require = createRequire(process.cwd() + '/');
const out = {};
for (const name of JSON.parse(process.argv[1])) {
    const esm = await import(name);
    const cjs = require(name);
    const keys = Object.keys(cjs).filter((k) => k !== '__esModule');
    out[name] = {
        count: keys.length,
        missing: keys.filter((k) => !(k in esm)),
        extra: Object.keys(esm).filter((k) => k !== 'default' && !keys.includes(k)),
        different: keys.filter((k) => esm[k] !== cjs[k]),
        defaultIsCjs: esm.default === cjs,
        resolved: import.meta.resolve(name).replace(/^.*\\/packages\\//, 'packages/'),
    };
}
process.stdout.write('RESULT ' + JSON.stringify(out) + '\\n');
`;

describe('ES module entries of every package', function () {
    this.timeout(120_000);

    it('every exports map has import, require and types', function () {
        for (const p of PACKAGES) {
            const entry = p.exports['.'];
            expect(entry, p.name).to.include.keys('import', 'require', 'types');
            expect(entry.import, p.name).to.equal('./dist/esm/index.mjs');
        }
    });

    it('import and require give the same names and the same objects', function () {
        const names = PACKAGES.map((p) => p.name);
        const stdout = execFileSync(process.execPath, ['--input-type=module', '-e', SCRIPT, JSON.stringify(names)], {
            cwd: ROOT,
            encoding: 'utf8',
            env: { ...process.env, NODE_OPTIONS: '' },
        });
        const line = stdout.split('\n').find((l) => l.startsWith('RESULT '));
        expect(line, stdout).to.be.a('string');
        const result = JSON.parse(line!.slice(7));
        for (const name of names) {
            const r = result[name];
            expect(r.count, name).to.be.greaterThan(3);
            expect(r, name).to.deep.include({ missing: [], extra: [], different: [], defaultIsCjs: true });
            expect(r.resolved, name).to.match(/dist\/esm\/index\.mjs$/);
        }
    });
});

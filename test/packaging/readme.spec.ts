import { expect } from 'chai';
import { execFileSync } from 'child_process';
import * as fs from 'fs';
import * as path from 'path';

const ROOT = path.resolve(__dirname, '..', '..');

describe('package tarballs (issue 24)', function () {
    this.timeout(120_000);

    it('every package tarball has its README.md (npm pack --dry-run of all packages in one run)', () => {
        const packages = fs
            .readdirSync(path.join(ROOT, 'packages'))
            .filter((d) => fs.existsSync(path.join(ROOT, 'packages', d, 'package.json')));
        const npm = process.platform === 'win32' ? 'npm.cmd' : 'npm';
        const out = execFileSync(
            npm,
            ['pack', '--dry-run', '--json', '--ignore-scripts', ...packages.flatMap((p) => ['-w', `packages/${p}`])],
            {
                cwd: ROOT,
                encoding: 'utf8',
                stdio: ['ignore', 'pipe', 'ignore'],
            },
        );
        const packs: { name: string; files: { path: string }[] }[] = JSON.parse(out);
        expect(packs.length).to.equal(packages.length);
        const withReadme = packs.filter((p) => p.files.some((f) => f.path === 'README.md')).map((p) => p.name);
        expect(withReadme).to.deep.equal(packs.map((p) => p.name));
        for (const p of packages) {
            const readme = fs.readFileSync(path.join(ROOT, 'packages', p, 'README.md'), 'utf8');
            expect(readme.startsWith(`# @openhps/${p}`), `packages/${p}/README.md names its package`).to.equal(true);
        }
    });
});

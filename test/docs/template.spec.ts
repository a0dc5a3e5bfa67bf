import { expect } from 'chai';
import { execFileSync } from 'child_process';
import * as fs from 'fs';
import * as os from 'os';
import * as path from 'path';
import { includedExamples } from './markdown';

const ROOT = path.resolve(__dirname, '..', '..');
const CORE = path.join(ROOT, 'packages', 'core');
const PROJECT = path.join(ROOT, 'docs', 'examples', 'project');

/**
 * The project template of docs/getting-started.md, as a user gets it: its package.json and
 * tsconfig.json, `src/index.ts` the guide's first model, and @openhps/core as installed (the
 * built package: dist/esm, dist/cjs and the type declarations, not the sources). It type-checks
 * with tsc (strict) and runs with ts-node and with tsc + node, as an ES module project and as
 * a CommonJS one, printing the guide's documented output.
 */
describe('docs: the getting-started project template works as documented (ESM and CommonJS)', function () {
    this.timeout(300_000);
    let tmp: string;
    let expected: string;

    function project(name: string, type: 'module' | 'commonjs'): string {
        const dir = path.join(tmp, name);
        fs.mkdirSync(path.join(dir, 'src'), { recursive: true });
        fs.mkdirSync(path.join(dir, 'node_modules', '@openhps'), { recursive: true });
        fs.mkdirSync(path.join(dir, 'node_modules', '@types'), { recursive: true });
        const pkg = JSON.parse(fs.readFileSync(path.join(PROJECT, 'package.json'), 'utf8'));
        if (type === 'commonjs') {
            // what getting-started says to change for CommonJS
            delete pkg.type;
            pkg.scripts.start = 'ts-node src/index.ts';
        }
        fs.writeFileSync(path.join(dir, 'package.json'), JSON.stringify(pkg, null, 2));
        fs.copyFileSync(path.join(PROJECT, 'tsconfig.json'), path.join(dir, 'tsconfig.json'));
        fs.copyFileSync(path.join(ROOT, 'docs', 'examples', 'first-model.ts'), path.join(dir, 'src', 'index.ts'));
        const link = (target: string, at: string) => fs.symlinkSync(fs.realpathSync(target), path.join(dir, 'node_modules', at), 'dir');
        link(CORE, '@openhps/core');
        link(path.join(ROOT, 'node_modules', 'typescript'), 'typescript');
        link(path.join(ROOT, 'node_modules', 'ts-node'), 'ts-node');
        link(path.join(ROOT, 'node_modules', '@types', 'node'), '@types/node');
        return dir;
    }

    /** Run a package.json script's command as npm would (without npm: node and the local bins). */
    function run(dir: string, args: string[]): string {
        return execFileSync(process.execPath, args, { cwd: dir, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], timeout: 120_000 });
    }

    before(() => {
        // the package as published: its CommonJS build, type declarations and ES module wrapper
        execFileSync(process.execPath, [require.resolve('typescript/bin/tsc'), '-b', path.join(CORE, 'tsconfig.build.json')], {
            cwd: ROOT,
            stdio: 'ignore',
        });
        execFileSync(process.execPath, [path.join(ROOT, 'scripts', 'esm-wrappers.js'), CORE], { cwd: ROOT, stdio: 'ignore' });
        tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'openhps-template-'));
        const doc = fs.readFileSync(path.join(ROOT, 'docs', 'getting-started.md'), 'utf8');
        expected = includedExamples('docs/getting-started.md', doc).find((e) => e.file === 'docs/examples/first-model.ts')!.output!;
        expect(expected).to.contain('phone');
    });

    after(() => {
        if (tmp) fs.rmSync(tmp, { recursive: true, force: true });
    });

    const tsc = ['node_modules/typescript/bin/tsc'];
    for (const type of ['module', 'commonjs'] as const) {
        it(`${type}: npm run build (tsc, strict) and npm run serve (node dist/index.js)`, () => {
            const dir = project(`${type}-tsc`, type);
            run(dir, tsc);
            const js = fs.readFileSync(path.join(dir, 'dist', 'index.js'), 'utf8');
            expect(js.includes('require("@openhps/core")')).to.equal(type === 'commonjs');
            expect(run(dir, ['dist/index.js'])).to.equal(expected);
        });

        it(`${type}: npm start (ts-node)`, () => {
            const dir = project(`${type}-ts-node`, type);
            const start =
                type === 'module' ? ['--loader', 'ts-node/esm', 'src/index.ts'] : ['node_modules/ts-node/dist/bin.js', 'src/index.ts'];
            expect(run(dir, start)).to.equal(expected);
        });
    }
});

import { expect } from 'chai';
import { execFile, execFileSync } from 'child_process';
import * as fs from 'fs';
import * as path from 'path';
import { guides, includedExamples, looseTypeScriptBlocks } from './markdown';

const ROOT = path.resolve(__dirname, '..', '..');
const EXAMPLES = path.join(ROOT, 'docs', 'examples');
function run(file: string): Promise<{ code: number | null; stdout: string; stderr: string; timedOut: boolean }> {
    return new Promise((resolve) => {
        const child = execFile(
            process.execPath,
            ['--conditions=openhps-src', '-r', 'ts-node/register/transpile-only', file],
            { cwd: ROOT, timeout: 60_000, env: { ...process.env, TS_NODE_PROJECT: path.join(ROOT, 'tsconfig.json') } },
            (error, stdout, stderr) => {
                const timedOut = !!error && (error as any).killed === true;
                resolve({ code: error ? ((error as any).code ?? null) : 0, stdout, stderr, timedOut });
            },
        );
        child.stdin?.end();
    });
}

/** Run jobs with at most `parallel` at a time (the machine is small). */
async function pool<T, R>(items: T[], parallel: number, job: (item: T) => Promise<R>): Promise<R[]> {
    const results: R[] = new Array(items.length);
    let next = 0;
    await Promise.all(
        Array.from({ length: parallel }, async () => {
            while (next < items.length) {
                const i = next++;
                results[i] = await job(items[i]);
            }
        }),
    );
    return results;
}

describe('docs: every example in README.md and docs/*.md is a complete program, compiled (strict) and run', function () {
    this.timeout(240_000);
    const included = guides().flatMap((doc) => includedExamples(doc, fs.readFileSync(path.join(ROOT, doc), 'utf8')));

    it('has no TypeScript block that is not included from docs/examples', () => {
        const loose = guides().flatMap((doc) =>
            looseTypeScriptBlocks(fs.readFileSync(path.join(ROOT, doc), 'utf8')).map((first) => `${doc}: ${first}`),
        );
        expect(loose).to.deep.equal([]);
        expect(included.length).to.be.greaterThan(10);
    });

    it('prints each included block exactly as its file', () => {
        const drifted = included.filter(
            (e) => !fs.existsSync(path.join(ROOT, e.file)) || fs.readFileSync(path.join(ROOT, e.file), 'utf8') !== e.code,
        );
        expect(drifted.map((e) => `${e.doc}: ${e.file}`)).to.deep.equal([]);
    });

    it('includes every file of docs/examples in a guide', () => {
        const used = new Set(included.map((e) => path.normalize(e.file)));
        const files = fs.readdirSync(EXAMPLES).filter((f) => f.endsWith('.ts'));
        expect(files.filter((f) => !used.has(path.join('docs', 'examples', f)))).to.deep.equal([]);
    });

    it('compiles every example with tsc under docs/examples/tsconfig.json (strict, the recommended settings)', () => {
        const config = JSON.parse(fs.readFileSync(path.join(EXAMPLES, 'tsconfig.json'), 'utf8'));
        expect(config.compilerOptions).to.include({ strict: true, experimentalDecorators: true, emitDecoratorMetadata: true });
        // the project template's tsconfig (docs/getting-started.md) with only what points at this checkout added
        const template = JSON.parse(fs.readFileSync(path.join(EXAMPLES, 'project', 'tsconfig.json'), 'utf8')).compilerOptions;
        const omit = (o: Record<string, unknown>, keys: string[]) =>
            Object.fromEntries(Object.entries(o).filter(([k]) => !keys.includes(k)));
        const examplesOptions = omit(config.compilerOptions, ['noEmit', 'baseUrl', 'paths']);
        const templateOptions = omit(template, ['rootDir', 'outDir']);
        expect(examplesOptions).to.deep.equal(templateOptions);
        let output = '';
        try {
            execFileSync(
                process.execPath,
                [require.resolve('typescript/bin/tsc'), '-p', path.join(EXAMPLES, 'tsconfig.json'), '--pretty', 'false'],
                {
                    cwd: ROOT,
                    encoding: 'utf8',
                },
            );
        } catch (e: any) {
            output = `${e.stdout ?? ''}${e.stderr ?? ''}`;
        }
        // the paths map @openhps/* to this checkout's sources, which tsc checks with the examples'
        // settings too; a user compiles against the published declarations, so only the examples' own
        // errors count here (the packages are type-checked by their own tsconfigs)
        const errors = output.split('\n').filter((l) => l.startsWith('docs/examples/') || /^error/.test(l));
        expect(errors).to.deep.equal([]);
    });

    it('runs every example with a documented output: it exits by itself with code 0 and prints exactly that', async () => {
        const programs = included.filter((e) => e.output !== undefined && e.file.endsWith('.ts'));
        expect(programs.length).to.be.greaterThan(8);
        const results = await pool(programs, 2, async (e) => ({ e, r: await run(e.file) }));
        const wrong = results
            .filter(({ e, r }) => r.code !== 0 || r.stdout !== e.output)
            .map(
                ({ e, r }) =>
                    `${e.file}: ${r.timedOut ? 'did not exit within 60 s' : `exit code ${r.code}`}\n--- documented\n${e.output}--- printed\n${r.stdout}${r.stderr ? `--- stderr\n${r.stderr}` : ''}`,
            );
        expect(wrong, wrong.join('\n')).to.deep.equal([]);
    });
});

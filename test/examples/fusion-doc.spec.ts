import { expect } from 'chai';
import { execFile } from 'child_process';
import * as fs from 'fs';
import * as path from 'path';

const ROOT = path.resolve(__dirname, '..', '..');

/** docs/fusion.md shows docs/examples/fusion-basic.ts verbatim and what it prints. */
describe('docs/fusion.md: the worked example', function () {
    this.timeout(120_000);

    it('shows the example file exactly, and the output it prints', async () => {
        const doc = fs.readFileSync(path.join(ROOT, 'docs', 'fusion.md'), 'utf8');
        const m =
            /<!-- example: (docs\/examples\/fusion-basic\.ts) -->\n```ts\n([\s\S]*?)```\n<!-- output -->\n```text\n([\s\S]*?)```/.exec(doc);
        expect(m, 'the example and output blocks').to.not.equal(null);
        const file = path.join(ROOT, m![1]);
        expect(m![2]).to.equal(fs.readFileSync(file, 'utf8'));
        const stdout = await new Promise<string>((resolve, reject) =>
            execFile(
                process.execPath,
                ['--conditions=openhps-src', '-r', 'ts-node/register/transpile-only', '-r', 'reflect-metadata', file],
                { cwd: ROOT },
                (err, out, stderr) => (err ? reject(new Error(`${err.message}\n${stderr}`)) : resolve(out)),
            ),
        );
        expect(stdout).to.equal(m![3]);
    });
});

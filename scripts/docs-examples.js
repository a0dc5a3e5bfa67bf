#!/usr/bin/env node
// Refreshes the examples included in README.md and docs/*.md from docs/examples: after each
// `<!-- example: FILE -->` marker, the fenced block becomes the file's text and, where an
// `<!-- output -->` block follows, that block becomes what the program prints now.
// test/docs/examples.spec.ts checks that they agree; run this after changing an example, then
// read the diff. Usage: node scripts/docs-examples.js [file.md ...]
const fs = require('fs');
const path = require('path');
const { execFileSync } = require('child_process');

const root = path.resolve(__dirname, '..');
const docs = process.argv.slice(2);
const files = docs.length > 0 ? docs : ['README.md', ...fs.readdirSync(path.join(root, 'docs')).filter((f) => f.endsWith('.md')).map((f) => `docs/${f}`)];
const re = /<!-- example: (\S+) -->\n```(\w*)\n[\s\S]*?```\n(<!-- output -->\n```text\n[\s\S]*?```\n)?/g;

for (const doc of files) {
    const text = fs.readFileSync(path.join(root, doc), 'utf8');
    const updated = text.replace(re, (_all, file, lang, output) => {
        const code = fs.readFileSync(path.join(root, file), 'utf8');
        let out = `<!-- example: ${file} -->\n\`\`\`${lang}\n${code}\`\`\`\n`;
        if (output !== undefined) {
            const printed = execFileSync(process.execPath, ['--conditions=openhps-src', '-r', 'ts-node/register/transpile-only', file], {
                cwd: root,
                encoding: 'utf8',
                env: { ...process.env, TS_NODE_PROJECT: path.join(root, 'tsconfig.json') },
            });
            out += `<!-- output -->\n\`\`\`text\n${printed}\`\`\`\n`;
        }
        return out;
    });
    if (updated !== text) {
        fs.writeFileSync(path.join(root, doc), updated);
        console.log(`updated ${doc}`);
    }
}

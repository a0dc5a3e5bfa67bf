// The examples that README.md and docs/*.md include from docs/examples (see docs/live.md for the convention).
import * as fs from 'fs';
import * as path from 'path';

const ROOT = path.resolve(__dirname, '..', '..');
/** Guides not held to this rule (none). */
const SKIPPED = new Set<string>();

/** An example included in a guide: `<!-- example: FILE -->`, a fenced block, optionally `<!-- output -->` and a `text` block. */
export interface Included {
    doc: string;
    file: string;
    code: string;
    output?: string;
}

/** The guides that must follow the rule: README.md and docs/*.md. */
export function guides(): string[] {
    const docs = fs
        .readdirSync(path.join(ROOT, 'docs'))
        .filter((f) => f.endsWith('.md') && !SKIPPED.has(f))
        .map((f) => path.join('docs', f));
    return ['README.md', ...docs];
}

/** Every included example of a markdown text. */
export function includedExamples(doc: string, text: string): Included[] {
    const out: Included[] = [];
    const re = /<!-- example: (\S+) -->\n```\w*\n([\s\S]*?)```\n(?:<!-- output -->\n```text\n([\s\S]*?)```\n)?/g;
    for (const m of text.matchAll(re)) out.push({ doc, file: m[1], code: m[2], output: m[3] });
    return out;
}

/** The TypeScript blocks of a markdown text that are not included from a file. */
export function looseTypeScriptBlocks(text: string): string[] {
    const loose: string[] = [];
    const re = /(<!-- example: \S+ -->\n)?```(ts|typescript)\n([\s\S]*?)```/g;
    for (const m of text.matchAll(re)) if (!m[1]) loose.push(m[3].split('\n')[0]);
    return loose;
}

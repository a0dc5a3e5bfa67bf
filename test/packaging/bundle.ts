/**
 * The core's browser bundles (the core and the RF add-on) for tests: built on demand (`npm run build:web`, about a minute) when
 * it is missing or older than core's sources or rollup config, so `npm test` does not build it
 * unless a test needs it.
 */
import { execFileSync } from 'child_process';
import * as fs from 'fs';
import * as path from 'path';

/** The monorepo root. */
export const ROOT = path.resolve(__dirname, '..', '..');
/** packages/core */
export const CORE = path.join(ROOT, 'packages', 'core');
/** The minified UMD bundle. */
export const MIN_BUNDLE = path.join(CORE, 'dist', 'web', 'openhps-core.min.js');
/** The minified UMD add-on with the RF positioning algorithms. */
export const RF_MIN_BUNDLE = path.join(CORE, 'dist', 'web', 'openhps-core-rf.min.js');

function newest(dir: string): number {
    let t = 0;
    for (const entry of fs.readdirSync(dir, { withFileTypes: true })) {
        const p = path.join(dir, entry.name);
        t = Math.max(t, entry.isDirectory() ? newest(p) : fs.statSync(p).mtimeMs);
    }
    return t;
}

/** Whether the bundle is missing or older than its inputs. */
export function bundleIsStale(): boolean {
    for (const file of [MIN_BUNDLE, RF_MIN_BUNDLE]) if (!fs.existsSync(file) || !fs.existsSync(`${file}.map`)) return true;
    const inputs = Math.max(
        newest(path.join(CORE, 'src')),
        fs.statSync(path.join(CORE, 'rollup.config.mjs')).mtimeMs,
        fs.statSync(path.join(CORE, 'package.json')).mtimeMs,
    );
    return Math.min(fs.statSync(MIN_BUNDLE).mtimeMs, fs.statSync(RF_MIN_BUNDLE).mtimeMs) < inputs;
}

/** Build the bundle if needed; returns the path of the minified bundle. */
export function ensureWebBundle(): string {
    if (bundleIsStale()) {
        execFileSync('npm', ['run', 'build:web', '-w', '@openhps/core'], {
            cwd: ROOT,
            stdio: ['ignore', 'ignore', 'pipe'],
            timeout: 300_000,
        });
    }
    return MIN_BUNDLE;
}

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
/** The minified UMD add-on with WorkerNode on Web Workers. */
export const WORKER_MIN_BUNDLE = path.join(CORE, 'dist', 'web', 'openhps-core-worker.min.js');
/** The minified UMD add-on with the state estimator. */
export const FUSION_MIN_BUNDLE = path.join(CORE, 'dist', 'web', 'openhps-core-fusion.min.js');
export const UPSTREAM_MIN_BUNDLE = path.join(CORE, 'dist', 'web', 'openhps-core-upstream.min.js');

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
    const bundles = [MIN_BUNDLE, RF_MIN_BUNDLE, WORKER_MIN_BUNDLE, FUSION_MIN_BUNDLE];
    for (const file of bundles) if (!fs.existsSync(file) || !fs.existsSync(`${file}.map`)) return true;
    const inputs = Math.max(
        newest(path.join(CORE, 'src')),
        fs.statSync(path.join(CORE, 'rollup.config.mjs')).mtimeMs,
        fs.statSync(path.join(CORE, 'package.json')).mtimeMs,
    );
    return Math.min(...bundles.map((f) => fs.statSync(f).mtimeMs)) < inputs;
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

/**
 * A script for a global scope that has loaded both bundles (a page, a vm context): trilaterates a
 * phone at (4.2, 3.1) from exact ranges to three beacons in a model, with `TrilaterationNode` from
 * the add-on and everything else from the core bundle. Evaluates to a promise of the position.
 */
export const TRILATERATION_SCRIPT = `(async () => {
    const O = OpenHPS;
    const beacons = [['a', 0, 0], ['b', 10, 0], ['c', 3, 8]].map(([uid, x, y]) => new O.DataObject(uid).setPosition(new O.Absolute2DPosition(x, y)));
    const out = [];
    const model = await O.ModelBuilder.create()
        .from()
        .via(new O.TrilaterationNode())
        .to(new O.CallbackSinkNode((frame) => out.push(frame)))
        .build();
    const phone = new O.DataObject('phone');
    for (const b of beacons) {
        const p = b.getPosition();
        phone.addRelativePosition(new O.RelativeDistance(b.uid, Math.hypot(p.x - 4.2, p.y - 3.1), O.LengthUnit.METER));
    }
    const frame = new O.DataFrame(phone);
    beacons.forEach((b) => frame.addObject(b));
    await model.push(frame);
    await model.destroy();
    const p = out[0].source.getPosition();
    return { x: p.x, y: p.y, kind: p.constructor.name, extendsCore: O.MultilaterationNode.prototype instanceof O.ObjectProcessingNode };
})()`;

/**
 * The URLs of the OpenHPS UMD bundles loaded in this page, in load order: each bundle records
 * its own `document.currentScript.src` when it runs (rollup.config.mjs adds the line to every
 * UMD bundle). A Web Worker of a WorkerNode loads the same scripts, so it has the same classes.
 * @internal
 * @module
 */

const KEY = Symbol.for('@openhps/core/bundles');

/** The recorded bundle URLs (absolute), in load order. @internal */
export function bundleScripts(): string[] {
    const list = (globalThis as Record<symbol, string[] | undefined>)[KEY];
    return list ? list.slice() : [];
}

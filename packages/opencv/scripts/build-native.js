#!/usr/bin/env node
/*
 * Builds the optional native OpenCV backend (@u4/opencv4nodejs) against the system OpenCV
 * (Debian's libopencv-dev). Runs as the root package's `postinstall`, so a plain `npm ci` builds it.
 *
 * Why not the package's own install script: @u4/opencv4nodejs@7 (with @u4/opencv-build@1.1.1)
 * reads its settings only from environment variables, or from an `opencv4nodejs` section of the
 * package.json in the *current directory* — which, during `npm ci`, is the dependency's own folder,
 * so a section in our root package.json is ignored (UrielCh/opencv4nodejs#41; the fix,
 * UrielCh/npm-opencv-build#12, is not released). Without OPENCV4NODEJS_DISABLE_AUTOBUILD its install
 * script `git clone`s OpenCV and compiles it from source. So the root package.json denies that script
 * (allowScripts: false) and this script runs the same `node-gyp rebuild` with the settings from the
 * root package.json's `opencv4nodejs` section (the helper's documented keys) exported as the
 * environment variables the helper reads.
 *
 * Settings (root package.json "opencv4nodejs"), each overridable by its environment variable:
 *   disableAutoBuild  -> OPENCV4NODEJS_DISABLE_AUTOBUILD (must stay "1": never download/compile OpenCV)
 *   opencvIncludeDir  -> OPENCV_INCLUDE_DIR
 *   opencvLibDir      -> OPENCV_LIB_DIR
 *   opencvBinDir      -> OPENCV_BIN_DIR
 *   jobs              -> JOBS (parallel compile jobs)
 *   cxxflags          -> CXXFLAGS (default -O1; OPENHPS_NATIVE_CXXFLAGS overrides)
 * Other switches: OPENHPS_OPENCV_NATIVE=0 skips the build; OPENHPS_REQUIRE_NATIVE_OPENCV=1 turns a
 * failed or skipped build into a failed install (for CI); `--force` rebuilds even when up to date.
 *
 * Never downloads anything: node-gyp is given the local Node headers (npm's `nodedir`, or the
 * headers next to the running node), and auto build of OpenCV is disabled.
 */
'use strict';

const fs = require('fs');
const path = require('path');
const { spawnSync } = require('child_process');

const ROOT = path.resolve(__dirname, '..', '..', '..');
const PKG = '@u4/opencv4nodejs';
const required = process.env.OPENHPS_REQUIRE_NATIVE_OPENCV === '1';
const force = process.argv.includes('--force');

function log(msg) {
    process.stdout.write(`[@openhps/opencv native] ${msg}\n`);
}

function giveUp(msg) {
    const text = `native OpenCV backend NOT built: ${msg}; @openhps/opencv will use the WASM backend`;
    if (required) {
        process.stderr.write(`[@openhps/opencv native] ERROR ${text}\n`);
        process.exit(1);
    }
    process.stderr.write(`[@openhps/opencv native] WARNING ${text}\n`);
    process.exit(0);
}

if (process.env.OPENHPS_OPENCV_NATIVE === '0') giveUp('OPENHPS_OPENCV_NATIVE=0');

// The package's exports map hides package.json, so look for its folder the way Node would.
const pkgDir = [path.join(__dirname, '..'), ROOT]
    .map((dir) => path.join(dir, 'node_modules', ...PKG.split('/')))
    .find((dir) => fs.existsSync(path.join(dir, 'package.json')));
if (!pkgDir) giveUp(`${PKG} is not installed (optional dependency omitted?)`);
const pkgVersion = JSON.parse(fs.readFileSync(path.join(pkgDir, 'package.json'), 'utf8')).version;

const section = JSON.parse(fs.readFileSync(path.join(ROOT, 'package.json'), 'utf8')).opencv4nodejs || {};
const settings = {
    OPENCV4NODEJS_DISABLE_AUTOBUILD: process.env.OPENCV4NODEJS_DISABLE_AUTOBUILD || String(section.disableAutoBuild ?? '1'),
    OPENCV_INCLUDE_DIR: process.env.OPENCV_INCLUDE_DIR || section.opencvIncludeDir || '/usr/include/opencv4',
    OPENCV_LIB_DIR: process.env.OPENCV_LIB_DIR || section.opencvLibDir || '/usr/lib/x86_64-linux-gnu',
    OPENCV_BIN_DIR: process.env.OPENCV_BIN_DIR || section.opencvBinDir || '/usr/bin',
    JOBS: process.env.JOBS || String(section.jobs ?? '2'),
    // The binding is glue around the system's OpenCV, where the work happens: -O1 compiles it in
    // half the time of node-gyp's -O3 (43 s -> 21 s for cc/core/Mat.cc here), which is most of a
    // fresh machine's `npm ci`. Appended after node-gyp's flags, so it wins.
    CXXFLAGS: process.env.OPENHPS_NATIVE_CXXFLAGS || section.cxxflags || '-O1',
};
if (!/^(1|true|on|yes)$/i.test(settings.OPENCV4NODEJS_DISABLE_AUTOBUILD)) {
    giveUp('OPENCV4NODEJS_DISABLE_AUTOBUILD must be 1 (building OpenCV from source would download it)');
}
settings.OPENCV4NODEJS_DISABLE_AUTOBUILD = '1';
if (!fs.existsSync(path.join(settings.OPENCV_INCLUDE_DIR, 'opencv2', 'core.hpp'))) {
    giveUp(`no OpenCV headers in ${settings.OPENCV_INCLUDE_DIR} (install libopencv-dev)`);
}
if (!fs.existsSync(settings.OPENCV_LIB_DIR)) giveUp(`OPENCV_LIB_DIR ${settings.OPENCV_LIB_DIR} does not exist`);

// Local Node headers, so node-gyp never downloads them.
let nodedir = process.env.npm_config_nodedir;
if (!nodedir) {
    const prefix = path.resolve(path.dirname(process.execPath), '..');
    if (fs.existsSync(path.join(prefix, 'include', 'node', 'node.h'))) nodedir = prefix;
}
if (!nodedir) giveUp('no local Node headers found (set npm nodedir); refusing to let node-gyp download them');

const addon = path.join(pkgDir, 'build', 'Release', 'opencv4nodejs.node');
const stampFile = path.join(pkgDir, 'build', 'openhps-native.json');
let systemOpenCV = 'unknown';
try {
    const v = fs.readFileSync(path.join(settings.OPENCV_INCLUDE_DIR, 'opencv2', 'core', 'version.hpp'), 'utf8');
    const get = (k) => (new RegExp(`#define\\s+${k}\\s+(\\d+)`).exec(v) || [])[1];
    systemOpenCV = [get('CV_VERSION_MAJOR'), get('CV_VERSION_MINOR'), get('CV_VERSION_REVISION')].join('.');
} catch {
    /* no version header: the cache key just says unknown */
}
const stamp = JSON.stringify({ pkgVersion, abi: process.versions.modules, opencv: systemOpenCV, settings: { ...settings, JOBS: undefined } });
// A built addon is kept outside the checkout, so fresh clones on the same machine (CI, new
// sessions) copy it instead of compiling for minutes. Only the .node file is needed at run time.
const cacheRoot = process.env.OPENHPS_NATIVE_CACHE || path.join(process.env.XDG_CACHE_HOME || path.join(require('os').homedir(), '.cache'), 'openhps');
const cacheDir = path.join(cacheRoot, 'opencv4nodejs-' + require('crypto').createHash('sha1').update(stamp).digest('hex').slice(0, 16));
const cached = path.join(cacheDir, 'opencv4nodejs.node');

function loads() {
    // @u4/opencv-build logs its configuration when the addon loads: silence it, print only the version.
    const probe =
        `const {createRequire}=require('module');const r=createRequire(${JSON.stringify(path.join(pkgDir, 'package.json'))});` +
        `r('@u4/opencv-build').Log.silence=true;const cv=r(${JSON.stringify(pkgDir)});` +
        `process.stdout.write('\\nOPENCV_VERSION='+cv.version.major+'.'+cv.version.minor+'.'+cv.version.revision)`;
    const r = spawnSync(process.execPath, ['-e', probe], {
        cwd: ROOT,
        env: { ...process.env, ...settings },
        encoding: 'utf8',
    });
    const m = r.status === 0 ? /OPENCV_VERSION=(\S+)/.exec(r.stdout) : null;
    return m ? m[1] : undefined;
}

function saveToCache() {
    if (fs.existsSync(cached)) return;
    try {
        fs.mkdirSync(cacheDir, { recursive: true });
        fs.copyFileSync(addon, cached + '.tmp');
        fs.renameSync(cached + '.tmp', cached);
    } catch (e) {
        log(`could not cache the build in ${cacheDir}: ${e.message}`);
    }
}

if (!force && fs.existsSync(addon) && fs.existsSync(stampFile) && fs.readFileSync(stampFile, 'utf8') === stamp) {
    const v = loads();
    if (v) {
        log(`${PKG}@${pkgVersion} already built against OpenCV ${v} (use --force to rebuild)`);
        saveToCache();
        process.exit(0);
    }
}

if (!force && fs.existsSync(cached)) {
    fs.mkdirSync(path.dirname(addon), { recursive: true });
    fs.copyFileSync(cached, addon);
    fs.writeFileSync(stampFile, stamp);
    const v = loads();
    if (v) {
        log(`${PKG}@${pkgVersion} copied from the build cache ${cacheDir} (OpenCV ${v})`);
        process.exit(0);
    }
    log('the cached build does not load; rebuilding');
}

let nodeGyp;
try {
    nodeGyp = require.resolve('node-gyp/bin/node-gyp.js', { paths: [pkgDir] });
} catch {
    giveUp('node-gyp is not installed');
}
const started = Date.now();
log(`building ${PKG}@${pkgVersion} against ${settings.OPENCV_INCLUDE_DIR} with ${settings.JOBS} jobs (takes minutes)...`);
const r = spawnSync(process.execPath, [nodeGyp, 'rebuild', '--release', '--jobs', settings.JOBS, `--nodedir=${nodedir}`], {
    cwd: pkgDir,
    env: { ...process.env, ...settings },
    stdio: ['ignore', 'inherit', 'inherit'],
});
if (r.status !== 0) giveUp(`node-gyp rebuild failed (exit ${r.status})`);
fs.writeFileSync(stampFile, stamp);
const version = loads();
if (!version) giveUp('the built addon does not load');
saveToCache();
log(`built ${PKG}@${pkgVersion} against OpenCV ${version} in ${Math.round((Date.now() - started) / 1000)} s`);

// One mocha run for the whole monorepo. Sources are loaded through ts-node straight from
// packages/*/src (the "openhps-src" export condition), so every package sees one copy of core.
// `npx mocha path/to/file.spec.ts` runs only the files named on the command line.
// test/services finds or starts the PostgreSQL, MQTT broker, Chromium and ffmpeg the tests use and
// stops them after the run (OPENHPS_TEST_SERVICES=own: always the run's own; see its README).
const named = process.argv.slice(2).some((a) => /\.(ts|js)$/.test(a) || a.includes('*'));
module.exports = {
  require: ['ts-node/register/transpile-only', 'reflect-metadata', 'test/setup.ts', 'test/services/index.ts'],
  'node-option': ['conditions=openhps-src'],
  extension: ['ts'],
  spec: named ? [] : ['packages/*/test/**/*.spec.ts', 'test/**/*.spec.ts'],
  timeout: 20000,
  recursive: true,
  // exit when the run is done, after the root hooks have stopped the test services. At stop 34 an
  // EmbeddedBroker whose listen failed kept its aedes timers running (fixed, transports.spec), and
  // the process never returned after the summary; this keeps a leak of that kind from hanging CI.
  // To look for one: `npx mocha --no-exit <specs>` must return by itself.
  exit: true,
};

#!/usr/bin/env node
// `npm run demo`: runs the Sphero demonstrator (examples/sphero-demo) with the given flags.
const fs = require('fs');
const path = require('path');
const { spawn } = require('child_process');

const demo = path.join(__dirname, 'sphero-demo', 'src', 'cli.ts');
if (!fs.existsSync(demo)) {
    console.log('The Sphero demonstrator is not built yet (examples/sphero-demo).');
    process.exit(0);
}
const child = spawn(
    process.execPath,
    ['--conditions=openhps-src', '-r', path.join(__dirname, 'ts-node-swc.js'), demo, ...process.argv.slice(2)],
    { stdio: 'inherit', cwd: process.cwd() },
);
// Ctrl-C and kill reach the demo (a terminal signals both processes; the demo takes the first one)
for (const signal of ['SIGINT', 'SIGTERM']) process.on(signal, () => child.exitCode === null && child.kill(signal));
child.on('exit', (code, signal) => process.exit(code ?? (signal === 'SIGINT' ? 130 : 1)));

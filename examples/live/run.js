#!/usr/bin/env node
// `npm run example:live -- [--port N] [--duration S] [--seed N]`: the live view on a model of its own.
const path = require('path');
const { spawn } = require('child_process');

const root = path.resolve(__dirname, '../..');
const child = spawn(
    process.execPath,
    ['--conditions=openhps-src', '-r', path.join(__dirname, '..', 'ts-node-swc.js'), path.join(__dirname, 'src', 'main.ts'), ...process.argv.slice(2)],
    { cwd: root, stdio: 'inherit', env: { ...process.env, TS_NODE_PROJECT: path.join(root, 'tsconfig.json') } },
);
for (const signal of ['SIGINT', 'SIGTERM']) process.on(signal, () => child.exitCode === null && child.kill(signal));
child.on('exit', (code, signal) => process.exit(code ?? (signal === 'SIGINT' ? 130 : 1)));

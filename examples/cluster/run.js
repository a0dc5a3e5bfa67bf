#!/usr/bin/env node
// `npm run example:cluster`: see src/run.ts and README.md.
const path = require('path');
const { spawn } = require('child_process');
const root = path.resolve(__dirname, '../..');
const child = spawn(process.execPath, ['--conditions=openhps-src', '-r', path.join(__dirname, '..', 'ts-node-swc.js'), path.join(__dirname, 'src', 'run.ts')], {
    cwd: root,
    env: { ...process.env, TS_NODE_PROJECT: path.join(root, 'tsconfig.json') },
    stdio: 'inherit',
});
child.on('exit', (code) => (process.exitCode = code ?? 1));

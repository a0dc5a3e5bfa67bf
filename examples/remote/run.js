#!/usr/bin/env node

// Starts the computing model, then the producer, in two processes over Mosquitto (127.0.0.1:1883
// unless MQTT_URL is set). Exit code 0 when the producer got every frame acknowledged.
const path = require('path');
const { spawn } = require('child_process');
const root = path.resolve(__dirname, '../..');
const args = (f) => ['--conditions=openhps-src', '-r', path.join(__dirname, '..', 'ts-node-swc.js'), path.join(__dirname, 'src', f)];
const env = { ...process.env, TS_NODE_PROJECT: path.join(root, 'tsconfig.json') };
const computing = spawn(process.execPath, args('computing.ts'), { cwd: root, env, stdio: ['ignore', 'pipe', 'inherit'] });
computing.stdout.setEncoding('utf8');
let started = false;
computing.stdout.on('data', (text) => {
    process.stdout.write(text);
    if (!started && text.includes('computing model ready')) {
        started = true;
        const producer = spawn(process.execPath, args('producer.ts'), { cwd: root, env, stdio: 'inherit' });
        producer.on('exit', (code) => {
            computing.kill('SIGTERM');
            process.exitCode = code ?? 1;
        });
    }
});
computing.on('exit', (code) => {
    if (!started) process.exit(code ?? 1);
});

/**
 * What every launcher of test/services shares: free ports, server processes that never outlive
 * the test run, private directories in the temp folder, and the removal of what a killed run
 * left behind.
 */
import { ChildProcess, spawn } from 'child_process';
import * as fs from 'fs';
import * as net from 'net';
import * as os from 'os';
import * as path from 'path';
import { ServiceError } from './ServiceError';

/** Prefix of every private service directory in os.tmpdir(): `openhps-svc-<kind>-XXXXXX`. */
export const DIR_PREFIX = 'openhps-svc-';

/** A free TCP port on `host` (the kernel's choice for port 0). */
export function freePort(host = '127.0.0.1'): Promise<number> {
    return new Promise((resolve, reject) => {
        const s = net.createServer();
        s.once('error', reject);
        s.listen(0, host, () => {
            const port = (s.address() as net.AddressInfo).port;
            s.close(() => resolve(port));
        });
    });
}

/** Whether something accepts TCP connections on host:port within `timeoutMs`. */
export function portAnswers(port: number, host = '127.0.0.1', timeoutMs = 500): Promise<boolean> {
    return new Promise((resolve) => {
        const socket = net.connect({ port, host });
        const done = (ok: boolean) => {
            socket.destroy();
            resolve(ok);
        };
        socket.setTimeout(timeoutMs, () => done(false));
        socket.once('connect', () => done(true));
        socket.once('error', () => done(false));
    });
}

/** @throws ServiceError when host:port is taken (a port the caller asked for explicitly). */
export async function assertPortFree(service: string, port: number, host = '127.0.0.1'): Promise<void> {
    await new Promise<void>((resolve, reject) => {
        const s = net.createServer();
        s.once('error', (e: NodeJS.ErrnoException) =>
            reject(
                new ServiceError(
                    service,
                    e.code === 'EADDRINUSE'
                        ? `port ${port} on ${host} is already in use; choose another or leave the port out`
                        : `cannot listen on ${host}:${port}: ${e.message}`,
                    { cause: e },
                ),
            ),
        );
        s.listen(port, host, () => s.close(() => resolve()));
    });
}

const running = new Set<ChildProcess>();
const dirs = new Set<string>();
const signals: NodeJS.Signals[] = ['SIGINT', 'SIGTERM', 'SIGHUP'];

/** Kills every server still running and removes the service directories: the test process is ending. */
function cleanup(): void {
    for (const child of running) {
        try {
            child.kill('SIGKILL');
        } catch {
            // already gone
        }
    }
    running.clear();
    for (const dir of dirs) fs.rmSync(dir, { recursive: true, force: true });
    dirs.clear();
}

function onSignal(signal: NodeJS.Signals): void {
    cleanup();
    hooks(false);
    process.kill(process.pid, signal); // the default action, now that our servers are gone
}

/** Servers die with the test process: on exit, and on a signal that would end it without an exit. */
function hooks(on: boolean): void {
    const method = on ? 'on' : 'removeListener';
    process[method]('exit', cleanup);
    for (const s of signals) process[method](s, onSignal);
}

function changed(before: number): void {
    const now = running.size + dirs.size;
    if (before === 0 && now > 0) hooks(true);
    if (before > 0 && now === 0) hooks(false);
}

function track(child: ChildProcess): void {
    const before = running.size + dirs.size;
    running.add(child);
    changed(before);
    child.once('exit', () => {
        const n = running.size + dirs.size;
        if (running.delete(child)) changed(n);
    });
}

/** How to start a server process and tell when it is ready. */
export interface ProcessSpec {
    /** Service name for messages, e.g. `postgres`. */
    service: string;
    /** The executable. */
    command: string;
    args: string[];
    /** Ready once this appears in its stdout or stderr. */
    ready: RegExp;
    /** Give up after this many ms (the process is killed). Default 60000. */
    timeoutMs?: number;
    /** Run as this user and group (root starting a server that refuses root). */
    uid?: number;
    gid?: number;
    env?: NodeJS.ProcessEnv;
    cwd?: string;
}

/** The last line of `text` that says something (an error usually comes last). */
export function lastLine(text: string, prefer?: RegExp): string {
    const lines = text
        .split('\n')
        .map((l) => l.trim())
        .filter(Boolean);
    const preferred = prefer ? lines.filter((l) => prefer.test(l)) : [];
    return (preferred[preferred.length - 1] ?? lines[lines.length - 1] ?? '(no output)').slice(0, 300);
}

/**
 * Starts a server and resolves once it printed `spec.ready`, with what it printed until then. It
 * is killed if the test process ends first (see {@link stopProcess} for the normal way); its
 * output keeps being read so that it never blocks on a full pipe.
 * @throws ServiceError when it cannot be started, exits before it is ready (with its output in
 *   `output`) or is not ready in time
 */
export function startProcess(spec: ProcessSpec): Promise<{ child: ChildProcess; output: string }> {
    const timeoutMs = spec.timeoutMs ?? 60000;
    return new Promise((resolve, reject) => {
        let output = '';
        let settled = false;
        const child = spawn(spec.command, spec.args, {
            stdio: ['ignore', 'pipe', 'pipe'],
            uid: spec.uid,
            gid: spec.gid,
            env: spec.env ?? process.env,
            cwd: spec.cwd,
        });
        track(child);
        const fail = (message: string, cause?: unknown) => {
            if (settled) return;
            settled = true;
            clearTimeout(timer);
            if (child.exitCode === null && child.signalCode === null) child.kill('SIGKILL');
            reject(new ServiceError(spec.service, message, { cause, output }));
        };
        const onData = (d: Buffer) => {
            if (settled) return;
            output = (output + d.toString()).slice(-8192);
            if (spec.ready.test(output)) {
                settled = true;
                clearTimeout(timer);
                resolve({ child, output });
            }
        };
        child.stdout!.on('data', onData);
        child.stderr!.on('data', onData);
        child.once('error', (e: NodeJS.ErrnoException) =>
            fail(e.code === 'ENOENT' ? `${spec.command} not found` : `${spec.command} cannot be started: ${e.message}`, e),
        );
        child.once('exit', (code, signal) =>
            fail(
                `${path.basename(spec.command)} exited (${code ?? signal}) before it was ready: ${lastLine(output, /error|fatal|FATAL/i)}`,
            ),
        );
        const timer = setTimeout(
            () => fail(`${path.basename(spec.command)} was not ready after ${timeoutMs / 1000} s: ${lastLine(output)}`),
            timeoutMs,
        );
    });
}

/**
 * Stops a server: `signal`, then SIGKILL if it is still there after `graceMs`. Resolves when the
 * process is gone; safe to call twice.
 */
export async function stopProcess(child: ChildProcess, signal: NodeJS.Signals = 'SIGTERM', graceMs = 10000): Promise<void> {
    if (child.exitCode !== null || child.signalCode !== null) return;
    const exited = new Promise<void>((resolve) => child.once('exit', () => resolve()));
    child.kill(signal);
    const timer = setTimeout(() => child.kill('SIGKILL'), graceMs);
    await exited;
    clearTimeout(timer);
}

/** Runs a short command (a `--version` probe) and collects what it printed. */
export function runQuick(
    command: string,
    args: string[],
    options: { uid?: number; gid?: number; env?: NodeJS.ProcessEnv; timeoutMs?: number } = {},
): Promise<{ code: number | null; output: string; error?: NodeJS.ErrnoException }> {
    return new Promise((resolve) => {
        let output = '';
        const child = spawn(command, args, {
            stdio: ['ignore', 'pipe', 'pipe'],
            uid: options.uid,
            gid: options.gid,
            env: options.env ?? process.env,
        });
        const timer = setTimeout(() => child.kill('SIGKILL'), options.timeoutMs ?? 20000);
        child.stdout.on('data', (d: Buffer) => (output += d.toString()));
        child.stderr.on('data', (d: Buffer) => (output += d.toString()));
        child.once('error', (error: NodeJS.ErrnoException) => {
            clearTimeout(timer);
            resolve({ code: null, output, error });
        });
        child.once('close', (code) => {
            clearTimeout(timer);
            resolve({ code, output });
        });
    });
}

/** The start time of a process (Linux: /proc/PID/stat field 22), to tell a pid from a reused one. */
function startTimeOf(pid: number): string | undefined {
    try {
        const stat = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
        return stat.slice(stat.lastIndexOf(')') + 2).split(' ')[19];
    } catch {
        return undefined;
    }
}

/** Whether process `pid` exists (and, when known, is the one that started at `start`). */
export function isAlive(pid: number, start?: string): boolean {
    try {
        process.kill(pid, 0);
    } catch (e) {
        if ((e as NodeJS.ErrnoException).code !== 'EPERM') return false;
    }
    if (start === undefined) return true;
    const now = startTimeOf(pid);
    return now === undefined || now === start;
}

interface Owner {
    /** The test process that made the directory. */
    pid: number;
    start?: string;
    /** The server started in it. */
    server?: number;
}

/**
 * A new private directory for a service, recording which test process owns it. It is removed by
 * {@link removeServiceDir}, or when the test process ends.
 */
export function serviceDir(kind: string): string {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), `${DIR_PREFIX}${kind}-`));
    const owner: Owner = { pid: process.pid, start: startTimeOf(process.pid) };
    fs.writeFileSync(path.join(dir, 'owner.json'), JSON.stringify(owner));
    const before = running.size + dirs.size;
    dirs.add(dir);
    changed(before);
    return dir;
}

/** Removes a service directory (its server stopped). */
export function removeServiceDir(dir: string): void {
    fs.rmSync(dir, { recursive: true, force: true });
    const before = running.size + dirs.size;
    if (dirs.delete(dir)) changed(before);
}

/** Records the server started in a service directory, so that a later run can stop it if this one is killed. */
export function recordServer(dir: string, pid: number | undefined): void {
    const file = path.join(dir, 'owner.json');
    const owner = JSON.parse(fs.readFileSync(file, 'utf8')) as Owner;
    owner.server = pid;
    fs.writeFileSync(file, JSON.stringify(owner));
}

function commandLine(pid: number): string {
    try {
        return fs.readFileSync(`/proc/${pid}/cmdline`, 'utf8').replace(/\0/g, ' ');
    } catch {
        return '';
    }
}

/**
 * Removes the directories of `kind` whose test process is gone (it was killed before it could
 * clean up), stopping the server still running in one (only a process whose command line names
 * that directory). Directories of live test runs, other engineers' included, are left alone.
 * @returns one line per directory removed
 */
export async function reapStale(kind: string): Promise<string[]> {
    const root = os.tmpdir();
    const reaped: string[] = [];
    const prefix = `${DIR_PREFIX}${kind}-`;
    for (const name of fs.readdirSync(root)) {
        if (!name.startsWith(prefix)) continue;
        const dir = path.join(root, name);
        let owner: Owner | undefined;
        try {
            owner = JSON.parse(fs.readFileSync(path.join(dir, 'owner.json'), 'utf8')) as Owner;
        } catch {
            // no owner file: being created right now, or not ours to judge; old ones only. A
            // directory that is gone by now was removed by its own run or another reaper.
            let mtime: number;
            try {
                mtime = fs.statSync(dir).mtimeMs;
            } catch {
                continue;
            }
            if (Date.now() - mtime < 10 * 60 * 1000) continue;
        }
        if (owner && isAlive(owner.pid, owner.start)) continue;
        let stopped = '';
        if (owner?.server && isAlive(owner.server) && commandLine(owner.server).includes(dir)) {
            process.kill(owner.server, 'SIGKILL');
            for (let i = 0; i < 100 && isAlive(owner.server); i++) await new Promise((r) => setTimeout(r, 20));
            stopped = `, stopped its server (pid ${owner.server})`;
        }
        fs.rmSync(dir, { recursive: true, force: true });
        reaped.push(`removed the stale ${kind} directory ${dir} (its test run${owner ? ` ${owner.pid}` : ''} is gone${stopped})`);
    }
    return reaped;
}

/** The first executable file `name` in a directory of the PATH, or `undefined`. */
export function findOnPath(name: string): string | undefined {
    for (const dir of (process.env.PATH ?? '').split(path.delimiter)) {
        if (!dir) continue;
        const file = path.join(dir, name);
        try {
            fs.accessSync(file, fs.constants.X_OK);
            if (fs.statSync(file).isFile()) return file;
        } catch {
            // not here
        }
    }
    return undefined;
}

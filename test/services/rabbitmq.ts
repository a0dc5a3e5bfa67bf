/**
 * A private RabbitMQ node for tests: its own node name, ports, data directory, configuration,
 * Erlang cookie and enabled plugins (the consistent-hash exchange, optionally MQTT) in a temporary
 * directory, removed again by `stop()`. The machine's RabbitMQ (if any) is left alone: its plugins
 * are not touched.
 */
import type { ChildProcess } from 'child_process';
import * as fs from 'fs';
import * as path from 'path';
import { ServiceError } from './ServiceError';
import { findOnPath, freePort, reapStale, recordServer, removeServiceDir, serviceDir, startProcess, stopProcess } from './processes';

/** Options of {@link startRabbitMQ}; every field is optional. */
export interface RabbitMQOptions {
    /** Plugins to enable besides `rabbitmq_consistent_hash_exchange`, e.g. `['rabbitmq_mqtt']`. */
    plugins?: string[];
    /** Also start the MQTT plugin with a listener on a free port (`mqttUrl` on the handle). */
    mqtt?: boolean;
    /** The rabbitmq-server script. Default `RABBITMQ_SERVER`, else Debian's /usr/lib/rabbitmq/bin, else the PATH. */
    binary?: string;
    /** Milliseconds the node may take to start. Default 60000. */
    timeoutMs?: number;
    /** Where notes go (a stale directory removed). Default `console.log`. */
    log?: (line: string) => void;
}

/** A running private RabbitMQ node. */
export interface RabbitMQNode {
    /** `amqp://guest:guest@127.0.0.1:PORT` */
    url: string;
    port: number;
    /** `mqtt://127.0.0.1:PORT` when started with `mqtt: true`. */
    mqttUrl?: string;
    /** `openhps-test-<pid>-<n>@localhost` */
    nodename: string;
    /** Milliseconds from spawn until an AMQP connection succeeded. */
    startMs: number;
    /** The node's directory (configuration, data, logs). */
    dir: string;
    /** The process id of the broker (the Erlang VM), e.g. to read its CPU time. */
    readonly pid: number | undefined;
    /**
     * Stops the node (SIGKILL: the broker "goes away") and starts it again on the same ports with
     * the same data: durable queues and their persistent messages survive.
     */
    restart(): Promise<void>;
    /** Stops the node and removes its directory. Resolves when the process is gone; safe to call twice. */
    stop(): Promise<void>;
}

const SERVICE = 'rabbitmq';
let counter = 0;

/**
 * The rabbitmq-server script: `RABBITMQ_SERVER`, else, when `rabbitmq-server` is on the PATH,
 * `/usr/lib/rabbitmq/bin/rabbitmq-server` (Debian's; the one on the PATH is a wrapper that
 * switches to the rabbitmq user) or the one on the PATH; `undefined` when it is not on the PATH
 * (a machine without RabbitMQ, or the fresh-machine check's PATH).
 */
export function findRabbitMQ(): string | undefined {
    if (process.env.RABBITMQ_SERVER) return process.env.RABBITMQ_SERVER;
    const onPath = findOnPath('rabbitmq-server');
    if (!onPath) return undefined;
    // Debian's /usr/sbin/rabbitmq-server switches to the rabbitmq user (losing the private node's
    // environment); the script it wraps runs as the caller
    const debian = '/usr/lib/rabbitmq/bin/rabbitmq-server';
    return fs.existsSync(debian) ? debian : onPath;
}

/** Resolves once an AMQP connection to `url` succeeds; rejects after `timeoutMs`. */
async function waitForAmqp(url: string, child: ChildProcess, timeoutMs: number): Promise<void> {
    const amqp = require('amqplib') as typeof import('amqplib');
    const deadline = Date.now() + timeoutMs;
    let last: unknown;
    while (Date.now() < deadline) {
        if (child.exitCode !== null || child.signalCode !== null)
            throw new ServiceError(SERVICE, 'rabbitmq-server exited before it accepted connections');
        try {
            const c = await amqp.connect(url);
            await c.close();
            return;
        } catch (e) {
            last = e;
            await new Promise((r) => setTimeout(r, 100));
        }
    }
    throw new ServiceError(SERVICE, `no AMQP connection after ${timeoutMs / 1000} s: ${(last as Error)?.message}`);
}

/**
 * Starts a private RabbitMQ node (the `rabbitmq-server` package must be installed:
 * `apt-get install rabbitmq-server`, or set `RABBITMQ_SERVER`) with the consistent-hash exchange
 * plugin, on free ports of 127.0.0.1. About 6 s on a 2-core machine.
 * @throws ServiceError when RabbitMQ is not installed or the node does not start
 */
export async function startRabbitMQ(options: RabbitMQOptions = {}): Promise<RabbitMQNode> {
    const binary = options.binary ?? findRabbitMQ();
    if (!binary)
        throw new ServiceError(SERVICE, 'rabbitmq-server is not installed (apt-get install rabbitmq-server, or set RABBITMQ_SERVER)');
    const log = options.log ?? ((line: string) => console.log(line));
    for (const line of await reapStale(SERVICE)) log(`[test services] ${SERVICE}: ${line}`);
    const dir = serviceDir(SERVICE);
    const nodename = `openhps-test-${process.pid}-${++counter}@localhost`;
    const timeoutMs = options.timeoutMs ?? 60000;
    const plugins = ['rabbitmq_consistent_hash_exchange', ...(options.mqtt ? ['rabbitmq_mqtt'] : []), ...(options.plugins ?? [])];
    let child: ChildProcess | undefined;
    try {
        const port = await freePort();
        const distPort = await freePort();
        const mqttPort = options.mqtt ? await freePort() : undefined;
        for (const sub of ['mnesia', 'log', 'home']) fs.mkdirSync(path.join(dir, sub));
        fs.writeFileSync(path.join(dir, 'enabled_plugins'), `[${plugins.join(',')}].\n`);
        const conf = [
            '# a private node of the OpenHPS tests (test/services/rabbitmq.ts)',
            `listeners.tcp.default = 127.0.0.1:${port}`,
            'loopback_users = none',
            ...(mqttPort ? [`mqtt.listeners.tcp.default = 127.0.0.1:${mqttPort}`, 'mqtt.allow_anonymous = true'] : []),
        ];
        fs.writeFileSync(path.join(dir, 'rabbitmq.conf'), conf.join('\n') + '\n');
        // the node's own Erlang cookie, readable only by its owner (Erlang refuses it otherwise)
        fs.writeFileSync(path.join(dir, 'home', '.erlang.cookie'), `OPENHPSTEST${process.pid}X${Date.now()}`, { mode: 0o400 });
        const env: NodeJS.ProcessEnv = {
            ...process.env,
            HOME: path.join(dir, 'home'),
            RABBITMQ_NODENAME: nodename,
            RABBITMQ_NODE_IP_ADDRESS: '127.0.0.1',
            RABBITMQ_NODE_PORT: String(port),
            RABBITMQ_DIST_PORT: String(distPort),
            RABBITMQ_MNESIA_BASE: path.join(dir, 'mnesia'),
            RABBITMQ_LOG_BASE: path.join(dir, 'log'),
            RABBITMQ_LOGS: '-',
            RABBITMQ_CONFIG_FILE: path.join(dir, 'rabbitmq.conf'),
            RABBITMQ_ENABLED_PLUGINS_FILE: path.join(dir, 'enabled_plugins'),
            RABBITMQ_PID_FILE: path.join(dir, 'rabbitmq.pid'),
            ERL_CRASH_DUMP_SECONDS: '0',
            // no busy-waiting schedulers: on a small shared machine they take CPU from the
            // processes under test
            RABBITMQ_SERVER_ADDITIONAL_ERL_ARGS: '+sbwt none +sbwtdcpu none +sbwtdio none',
            // the script then execs the Erlang VM instead of waiting beside it: the child is the
            // broker, and killing it (also when the test process ends) leaves nothing behind
            RUNNING_UNDER_SYSTEMD: 'true',
        };
        delete env.NOTIFY_SOCKET;
        const url = `amqp://guest:guest@127.0.0.1:${port}`;
        const launch = async () => {
            const t0 = Date.now();
            const started = await startProcess({
                service: SERVICE,
                command: binary,
                args: [],
                ready: /Server startup complete/,
                timeoutMs,
                env,
                cwd: dir,
            });
            await waitForAmqp(url, started.child, timeoutMs);
            // the Erlang VM (its command line names this directory) is what a later run must stop
            recordServer(dir, started.child.pid);
            return { child: started.child, ms: Date.now() - t0 };
        };
        let started = await launch();
        child = started.child;
        let stopped: Promise<void> | undefined;
        const kill = (signal: NodeJS.Signals) => stopProcess(child!, signal, 15000);
        const node: RabbitMQNode = {
            url,
            port,
            mqttUrl: mqttPort ? `mqtt://127.0.0.1:${mqttPort}` : undefined,
            nodename,
            startMs: started.ms,
            dir,
            get pid() {
                return child?.pid;
            },
            restart: async () => {
                if (stopped) throw new ServiceError(SERVICE, 'restart() after stop()');
                await kill('SIGKILL');
                started = await launch();
                child = started.child;
            },
            stop: () =>
                (stopped ??= (async () => {
                    await kill('SIGTERM');
                    removeServiceDir(dir);
                })()),
        };
        return node;
    } catch (e) {
        if (child) await stopProcess(child, 'SIGKILL');
        removeServiceDir(dir);
        throw e instanceof ServiceError ? e : new ServiceError(SERVICE, `could not start: ${(e as Error).message}`, { cause: e });
    }
}

/** `OPENHPS_REQUIRE_RABBITMQ=1` (`.ci/run`): the cluster tests fail when rabbitmq-server is missing. */
export const RABBITMQ_REQUIRED = process.env.OPENHPS_REQUIRE_RABBITMQ === '1';

let reportedMissing = false;

/**
 * For a test that needs a RabbitMQ node of its own (the cluster package): without the
 * rabbitmq-server binary the test is pending, with one line that says why and how to enable it;
 * under `OPENHPS_REQUIRE_RABBITMQ=1` it fails. Call it first in the `before` hook: `needRabbitMQ(this)`.
 */
export function needRabbitMQ(ctx: Mocha.Context): void {
    if (findRabbitMQ()) return;
    const why =
        'RabbitMQ is not installed: the cluster tests need a broker of their own (apt-get install rabbitmq-server, or RABBITMQ_SERVER)';
    if (RABBITMQ_REQUIRED) throw new Error(`${why}; OPENHPS_REQUIRE_RABBITMQ=1 requires it`);
    if (!reportedMissing) {
        reportedMissing = true;
        console.log(`      [test services] ${why}; those tests are pending`);
    }
    ctx.skip();
}

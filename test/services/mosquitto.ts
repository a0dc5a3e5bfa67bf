/**
 * A private Mosquitto broker for tests: its own configuration in a temporary directory, a
 * listener on a free port of 127.0.0.1, and whatever else a test needs (password and ACL files,
 * TLS listeners on more ports), removed again by `stop()`.
 */
import type { ChildProcess } from 'child_process';
import * as fs from 'fs';
import * as path from 'path';
import { ServiceError } from './ServiceError';
import {
    assertPortFree,
    findOnPath,
    freePort,
    reapStale,
    recordServer,
    removeServiceDir,
    serviceDir,
    startProcess,
    stopProcess,
} from './processes';

/** What a {@link MosquittoOptions.config} function gets to write its lines with. */
export interface MosquittoContext {
    /** The broker's private directory. */
    dir: string;
    /** The path of one of the {@link MosquittoOptions.files} (or of any file name in `dir`). */
    file(name: string): string;
    /** The main listener's port. */
    port: number;
    /** The ports allocated for {@link MosquittoOptions.ports}, by name. */
    ports: Record<string, number>;
}

/** Options of {@link startMosquitto}; every field is optional. */
export interface MosquittoOptions {
    /** Port of the main (plain MQTT) listener on 127.0.0.1. Default: a free one. A taken port is a ServiceError. */
    port?: number;
    /** Whether clients without a username may connect (mosquitto's `allow_anonymous`). Default true. */
    allowAnonymous?: boolean;
    /**
     * Files written into the broker's directory before it starts, by name: a password file
     * (made with `mosquitto_passwd`, or written as `user:$7$...` lines), an ACL file,
     * certificates and keys. Refer to them in `config` with `ctx.file(name)`.
     */
    files?: Record<string, string | Buffer>;
    /** Names of further ports to allocate (free ports), e.g. `['tls']`; given to `config` and on the handle. */
    ports?: string[];
    /**
     * Configuration lines (mosquitto.conf syntax) added after the main listener: more listeners and
     * their TLS settings, `password_file`, `acl_file`... A function receives the directory, the
     * file paths and the ports. Default none.
     */
    config?: string[] | ((ctx: MosquittoContext) => string[]);
    /** The mosquitto executable. Default: `MOSQUITTO_PATH`, else `mosquitto` on the PATH. */
    binary?: string;
    /** Milliseconds the broker may take to start. Default 30000. */
    timeoutMs?: number;
    /** Where notes go (a stale directory removed). Default `console.log`. */
    log?: (line: string) => void;
}

/** A running private Mosquitto. */
export interface MosquittoBroker {
    /** `mqtt://127.0.0.1:PORT`, the main listener. */
    url: string;
    port: number;
    /** The extra ports asked for in {@link MosquittoOptions.ports}. */
    ports: Record<string, number>;
    /** e.g. `2.0.11` */
    version: string;
    /** The broker's process id (changes with restart()). */
    pid: number;
    /** Its directory: `mosquitto.conf` and the files. */
    dir: string;
    /** The path of a file in `dir`. */
    file(name: string): string;
    /**
     * Stops the broker and starts it again with the same configuration and ports: every session and
     * queued message is lost (no persistence), as in a broker crash.
     */
    restart(): Promise<void>;
    /** Stops the broker and removes its directory. Resolves when the process is gone; safe to call twice. */
    stop(): Promise<void>;
}

const SERVICE = 'mosquitto';

/** The mosquitto executable: `MOSQUITTO_PATH`, else on the PATH, else `undefined`. */
export function findMosquitto(): string | undefined {
    return process.env.MOSQUITTO_PATH || findOnPath('mosquitto');
}

function writeConfig(dir: string, options: MosquittoOptions, port: number, ports: Record<string, number>): string {
    const ctx: MosquittoContext = { dir, file: (name) => path.join(dir, name), port, ports };
    const extra = typeof options.config === 'function' ? options.config(ctx) : (options.config ?? []);
    const lines = [
        '# a private broker of the OpenHPS tests (test/services/mosquitto.ts)',
        'per_listener_settings false',
        'persistence false',
        // tests stream thousands of QoS 1 messages to one client
        'max_queued_messages 100000',
        'log_dest stderr',
        'log_type error',
        'log_type warning',
        'log_type notice',
        'log_type information',
        `allow_anonymous ${options.allowAnonymous === false ? 'false' : 'true'}`,
        // as root, mosquitto would switch to the mosquitto user, who cannot read this directory
        ...(process.getuid?.() === 0 ? ['user root'] : []),
        `listener ${port} 127.0.0.1`,
        ...extra,
    ];
    const conf = path.join(dir, 'mosquitto.conf');
    fs.writeFileSync(conf, lines.join('\n') + '\n');
    return conf;
}

/**
 * Starts a private Mosquitto (the binary must be installed: `apt-get install mosquitto`, or set
 * `MOSQUITTO_PATH`). Without options it is a plain anonymous broker on a free port.
 *
 * @example
 * ```ts
 * // a password file, an ACL file and a TLS listener beside the plain one
 * const broker = await startMosquitto({
 *     allowAnonymous: false,
 *     files: { passwd: 'alice:$7$101$...', acl: 'user alice\ntopic readwrite openhps/#\n', 'ca.crt': ca, 'server.crt': cert, 'server.key': key },
 *     ports: ['tls'],
 *     config: (b) => [
 *         `password_file ${b.file('passwd')}`,
 *         `acl_file ${b.file('acl')}`,
 *         `listener ${b.ports.tls} 127.0.0.1`,
 *         `cafile ${b.file('ca.crt')}`, `certfile ${b.file('server.crt')}`, `keyfile ${b.file('server.key')}`,
 *     ],
 * });
 * // mqtt://127.0.0.1:${broker.port} and mqtts://127.0.0.1:${broker.ports.tls}
 * await broker.stop();
 * ```
 * @throws ServiceError when mosquitto is not installed, a port is taken, or the broker refuses the
 *   configuration (its error line, e.g. a certificate it cannot load)
 */
export async function startMosquitto(options: MosquittoOptions = {}): Promise<MosquittoBroker> {
    const binary = options.binary ?? findMosquitto();
    if (!binary)
        throw new ServiceError(SERVICE, 'mosquitto is not installed (not on the PATH; apt-get install mosquitto, or set MOSQUITTO_PATH)');
    const log = options.log ?? ((line: string) => console.log(line));
    for (const line of await reapStale(SERVICE)) log(`[test services] ${SERVICE}: ${line}`);
    if (options.port !== undefined) await assertPortFree(SERVICE, options.port);
    const dir = serviceDir(SERVICE);
    let child: ChildProcess | undefined;
    let version = 'unknown';
    const launch = async (conf: string) => {
        const started = await startProcess({
            service: SERVICE,
            command: binary,
            args: ['-c', conf],
            ready: /mosquitto version \S+ running/,
            timeoutMs: options.timeoutMs ?? 30000,
        });
        version = /mosquitto version (\S+)/.exec(started.output)?.[1] ?? version;
        recordServer(dir, started.child.pid);
        return started.child;
    };
    try {
        for (const [name, content] of Object.entries(options.files ?? {})) {
            if (name.includes('/') || name.includes('\\') || name === 'mosquitto.conf' || name === 'owner.json') {
                throw new ServiceError(SERVICE, `invalid file name "${name}" (a plain name, not mosquitto.conf or owner.json)`);
            }
            fs.writeFileSync(path.join(dir, name), content, { mode: 0o600 });
        }
        let port = 0;
        const ports: Record<string, number> = {};
        let conf = '';
        for (let attempt = 1; ; attempt++) {
            port = options.port ?? (await freePort());
            for (const name of options.ports ?? []) ports[name] = await freePort();
            conf = writeConfig(dir, options, port, ports);
            try {
                child = await launch(conf);
                break;
            } catch (e) {
                const taken = e instanceof ServiceError && /Address already in use/i.test(e.output);
                // a free port can be taken by someone else between the check and the bind: try others
                if (taken && attempt < 3 && (options.port === undefined || (options.ports ?? []).length > 0)) continue;
                if (taken)
                    throw new ServiceError(
                        SERVICE,
                        `a port of ${[port, ...Object.values(ports)].join(', ')} on 127.0.0.1 is already in use`,
                        { cause: e },
                    );
                throw e;
            }
        }
        let stopped: Promise<void> | undefined;
        const broker: MosquittoBroker = {
            url: `mqtt://127.0.0.1:${port}`,
            port,
            ports,
            version,
            pid: child.pid!,
            dir,
            file: (name) => path.join(dir, name),
            restart: async () => {
                if (stopped) throw new ServiceError(SERVICE, 'restart() after stop()');
                await stopProcess(child!);
                child = await launch(conf);
                broker.pid = child.pid!;
            },
            stop: () =>
                (stopped ??= (async () => {
                    if (child) await stopProcess(child);
                    removeServiceDir(dir);
                })()),
        };
        return broker;
    } catch (e) {
        if (child) await stopProcess(child, 'SIGKILL');
        removeServiceDir(dir);
        throw e instanceof ServiceError ? e : new ServiceError(SERVICE, `could not start: ${(e as Error).message}`, { cause: e });
    }
}

/** `OPENHPS_REQUIRE_MOSQUITTO=1` (`.ci/run`): tests of Mosquitto's own features fail when its binary is missing. */
export const MOSQUITTO_REQUIRED = process.env.OPENHPS_REQUIRE_MOSQUITTO === '1';

let reportedMissing = false;

/**
 * For a test of Mosquitto's own features (password and ACL files, TLS listeners): the embedded
 * aedes broker cannot stand in for them, so without a Mosquitto binary the test is pending, with
 * one line that says why and how to enable it; under `OPENHPS_REQUIRE_MOSQUITTO=1` it fails.
 * Call it first in the test or `before` hook: `needMosquitto(this)`.
 */
export function needMosquitto(ctx: Mocha.Context): void {
    if (findMosquitto()) return;
    const why =
        'Mosquitto is not installed: its password, ACL and TLS tests need the broker itself (apt-get install mosquitto, or MOSQUITTO_PATH)';
    if (MOSQUITTO_REQUIRED) throw new Error(`${why}; OPENHPS_REQUIRE_MOSQUITTO=1 requires it`);
    if (!reportedMissing) {
        reportedMissing = true;
        console.log(`      [test services] ${why}; those tests are pending`);
    }
    ctx.skip();
}

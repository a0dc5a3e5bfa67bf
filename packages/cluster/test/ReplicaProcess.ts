import { ChildProcess, fork } from 'child_process';
import * as path from 'path';
import type { ReplicaConfig } from './replica';

/** What a forked replica last reported. */
export interface ReplicaReport {
    id: string;
    processed: number;
    /** basic.ack / basic.nack frames the replica sent. */
    acks: number;
    /** CPU time of the replica process so far (all its threads), ms. */
    cpuMs: number;
    duplicates: number;
    stored: number;
    dead: number;
    replays: number;
    owned: string[];
}

/**
 * A replica process (test/replica.ts through ts-node with SWC, as the examples run), for the
 * cluster spec and the cluster benchmark.
 */
export class ReplicaProcess {
    public child: ChildProcess;
    /** The replica's last report; undefined until its first. */
    public report?: ReplicaReport;
    public ready: Promise<void>;
    public consuming: Promise<void>;
    public exited: Promise<void>;

    constructor(config: ReplicaConfig) {
        const root = path.join(__dirname, '..', '..', '..');
        this.child = fork(path.join(__dirname, 'replica.ts'), [JSON.stringify(config)], {
            execArgv: ['--conditions=openhps-src', '-r', path.join(root, 'examples', 'ts-node-swc.js'), '-r', 'reflect-metadata'],
            env: { ...process.env, TS_NODE_PROJECT: path.join(root, 'tsconfig.json') },
            stdio: ['ignore', 'inherit', 'inherit', 'ipc'],
        });
        let ready!: () => void;
        let consuming!: () => void;
        this.ready = new Promise((r) => (ready = r));
        this.consuming = new Promise((r) => (consuming = r));
        this.exited = new Promise((r) => this.child.once('exit', () => r()));
        // a report asked for just as the replica was killed (EPIPE): it is gone, nothing to report
        this.child.on('error', () => undefined);
        this.child.on('message', (m: any) => {
            if (m.ready) ready();
            else if (m.consuming) consuming();
            else this.report = m;
        });
    }

    /** The replica's counters, asked for now (rejects after 5 s without an answer). */
    public async fresh(): Promise<ReplicaReport> {
        const before = this.report;
        this.child.send('report');
        const end = Date.now() + 5000;
        while (this.report === before) {
            if (Date.now() > end) throw new Error('timed out waiting for a report');
            await new Promise((r) => setTimeout(r, 50));
        }
        return this.report!;
    }

    /** SIGTERM, unless it has exited; resolves when it has. */
    public stop(): Promise<void> {
        if (this.child.exitCode === null && this.child.signalCode === null) this.child.kill('SIGTERM');
        return this.exited;
    }
}

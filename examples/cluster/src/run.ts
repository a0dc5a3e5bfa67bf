/**
 * `npm run example:cluster`: a RabbitMQ node (AMQP_URL, else a private one with the
 * consistent-hash exchange plugin), a PostgreSQL (PG_URL, else the machine's or a private one),
 * two replica processes and a producer; replica 1 is killed with SIGKILL halfway, replica 0 takes
 * its partitions over and continues its phones' filter state. Exits 0 when every frame was stored once.
 */
import { ChildProcess, fork } from 'child_process';
import * as path from 'path';
import { Client } from 'pg';
import { startRabbitMQ, testServices } from '../../../test/services';

const root = path.join(__dirname, '..', '..', '..');
const execArgv = ['--conditions=openhps-src', '-r', path.join(root, 'examples', 'ts-node-swc.js')];

function start(file: string, env: NodeJS.ProcessEnv): ChildProcess {
    return fork(path.join(__dirname, file), [], {
        execArgv,
        env: { ...process.env, TS_NODE_PROJECT: path.join(root, 'tsconfig.json'), ...env },
    });
}

async function main(): Promise<void> {
    const rabbit = process.env.AMQP_URL ? undefined : await startRabbitMQ({ log: () => undefined });
    const AMQP_URL = process.env.AMQP_URL ?? rabbit!.url;
    const PG_URL = process.env.PG_URL ?? (await testServices.postgres()).url;
    if (rabbit) console.log(`a private RabbitMQ node on ${AMQP_URL} (started in ${(rabbit.startMs / 1000).toFixed(1)} s)`);
    const db = new Client({ connectionString: PG_URL });
    await db.connect();
    await db.query('DROP SCHEMA IF EXISTS example_cluster CASCADE');
    const replicas = [0, 1].map((i) => start('replica.ts', { AMQP_URL, PG_URL, REPLICA: `${i}/2` }));
    const seen = replicas.map(() => ({ processed: 0, owned: [] as string[] }));
    replicas.forEach((r, i) => r.on('message', (m: any) => (seen[i] = m)));
    await Promise.all(replicas.map((r) => new Promise((ok) => r.once('message', ok))));
    await new Promise((r) => setTimeout(r, 3500)); // both stand by for each other's partitions
    const producer = start('producer.ts', { AMQP_URL });
    while (seen[1].processed < 400) await new Promise((r) => setTimeout(r, 50));
    console.log(
        `killing replica 1 (pid ${replicas[1].pid}, partitions ${seen[1].owned.join(', ')}) with SIGKILL after ${seen[1].processed} frames`,
    );
    replicas[1].kill('SIGKILL');
    await new Promise((r) => producer.once('exit', r));
    const count = async () => Number((await db.query('SELECT count(*) FROM example_cluster.frame_receipt')).rows[0].count);
    const deadline = Date.now() + 60000;
    while ((await count()) < 2000 && Date.now() < deadline) await new Promise((r) => setTimeout(r, 200));
    const stored = await count();
    const byReplica = (
        await db.query("SELECT doc->'data'->>'replica' AS r, count(*) FROM example_cluster.frame_receipt GROUP BY 1 ORDER BY 1")
    ).rows;
    console.log(`stored ${stored} of 2000 frames, once each: ${byReplica.map((r: any) => `${r.count} by replica ${r.r}`).join(', ')}`);
    console.log(`replica 0 now consumes ${seen[0].owned.length} partitions`);
    await db.end();
    replicas[0].kill('SIGTERM');
    await new Promise((r) => replicas[0].once('exit', r));
    await rabbit?.stop();
    await testServices.stopAll();
    process.exitCode = stored === 2000 ? 0 : 1;
}

main().catch((e) => {
    console.error(e);
    process.exit(1);
});

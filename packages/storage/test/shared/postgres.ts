import { Client } from 'pg';
import type { ClientConfig } from 'pg';
import { DataObject } from '@openhps/core';
import { PostgresDataServiceDriver, PostgresDriverOptions } from '../../src';
import { testServices } from '../../../../test/services';

/**
 * The test server's settings, filled in by {@link usePostgres} before the tests run: OPENHPS_TEST_PG,
 * else the server on 127.0.0.1:5432 (database `test`), else the run's own PostgreSQL (see
 * test/services). A child process gets the parent's choice through OPENHPS_TEST_PG.
 */
export const PG: ClientConfig = process.env.OPENHPS_TEST_PG ? { connectionString: process.env.OPENHPS_TEST_PG } : {};

/** Finds or starts the test server before the tests of the file run (call it at the file's top level). */
export function usePostgres(): void {
    before(async function () {
        this.timeout(180000);
        const { config } = await testServices.postgres();
        for (const key of Object.keys(PG)) delete (PG as Record<string, unknown>)[key];
        Object.assign(PG, config);
    });
}

/** A schema of its own for every test run, dropped afterwards. */
export const uniqueSchema = {
    create(): string {
        return `openhps_test_${process.pid}_${Math.floor(Math.random() * 1e9).toString(36)}`;
    },
    async drop(schema: string): Promise<void> {
        const c = new Client(PG);
        await c.connect();
        try {
            await c.query(`DROP SCHEMA IF EXISTS "${schema}" CASCADE`);
        } finally {
            await c.end();
        }
    },
};

/** A driver or other resource that the harness closes after each test. */
interface Closable {
    close(): Promise<void>;
}

/**
 * The hooks of a spec file's PostgreSQL tests: a schema of their own (dropped after the block), an
 * admin client to look at what the server holds, and drivers closed after every test. Call it
 * inside a `describe`; the admin client is connected before the block's first test.
 *
 * @example
 *     const pg = postgresHarness('e');
 *     it('...', async () => { const d = pg.driver(); await d.open(); await pg.admin.query('SELECT 1'); });
 */
export function postgresHarness(prefix: string): {
    readonly schema: string;
    readonly admin: Client;
    /** A new table name in the schema: the prefix and a counter. */
    table(tag?: string): string;
    /** A DataObject driver on a new table of the schema, closed after the test. */
    driver(options?: PostgresDriverOptions): PostgresDataServiceDriver<string, DataObject>;
    /** Closes `resource` after the test, and returns it. */
    track<T extends Closable>(resource: T): T;
} {
    const schema = uniqueSchema.create();
    const open: Closable[] = [];
    let admin: Client | undefined;
    let n = 0;
    before(async () => {
        admin = new Client(PG);
        await admin.connect();
    });
    afterEach(async () => {
        for (const d of open.splice(0)) await d.close();
    });
    after(async () => {
        await admin?.end();
        await uniqueSchema.drop(schema);
    });
    const harness = {
        schema,
        get admin(): Client {
            if (admin === undefined) throw new Error('postgresHarness: the admin client is connected in the before hook');
            return admin;
        },
        table: (tag = prefix) => `${tag}${++n}`,
        track<T extends Closable>(resource: T): T {
            open.push(resource);
            return resource;
        },
        driver(options: PostgresDriverOptions = {}): PostgresDataServiceDriver<string, DataObject> {
            return harness.track(
                new PostgresDataServiceDriver<string, DataObject>(DataObject, {
                    connection: PG,
                    schema,
                    table: harness.table(),
                    ...options,
                }),
            );
        },
    };
    return harness;
}

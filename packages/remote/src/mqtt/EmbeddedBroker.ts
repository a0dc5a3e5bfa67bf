import type { AddressInfo, Server } from 'net';
import { RemoteError } from '../errors';

/** Options of an {@link EmbeddedBroker}. */
export interface EmbeddedBrokerOptions {
    /** TCP port; 0 picks a free one. Default 1883. */
    port?: number;
    /** Address to listen on. Default `127.0.0.1`. */
    host?: string;
}

/** A real dynamic import (TypeScript's CommonJS output would turn `import()` into `require`; aedes is ESM). */
const dynamicImport = new Function('specifier', 'return import(specifier)') as (s: string) => Promise<any>;

/**
 * An MQTT broker inside the process (aedes), the zero-set-up default for one machine. It keeps
 * sessions and QoS 1 state in memory: a restart loses them, and the remote nodes' own
 * acknowledgements, retries and de-duplication by frame uid make up for it.
 *
 * @example
 * ```ts
 * const broker = await EmbeddedBroker.start({ port: 0 });
 * const mqtt = new MQTTClient({ url: broker.url });
 * ```
 */
export class EmbeddedBroker {
    /** The aedes instance. */
    public aedes: any;
    private _server?: Server;
    private _options: EmbeddedBrokerOptions;

    /** @param options port and host */
    constructor(options: EmbeddedBrokerOptions = {}) {
        this._options = options;
    }

    /** Create and start a broker. */
    public static async start(options: EmbeddedBrokerOptions = {}): Promise<EmbeddedBroker> {
        const broker = new EmbeddedBroker(options);
        await broker.listen();
        return broker;
    }

    /** The port the broker listens on (after listen). */
    public get port(): number {
        return (this._server?.address() as AddressInfo | null)?.port ?? this._options.port ?? 1883;
    }

    /** The broker's url (`mqtt://host:port`). */
    public get url(): string {
        return `mqtt://${this._options.host ?? '127.0.0.1'}:${this.port}`;
    }

    /** Start listening (again, after close: on the same port). */
    public async listen(): Promise<void> {
        const mod = await dynamicImport('aedes');
        const Aedes = mod.Aedes ?? mod.default;
        this.aedes = await Aedes.createBroker();
        const net = await import('net');
        const server = net.createServer({ noDelay: true }, this.aedes.handle);
        try {
            await new Promise<void>((resolve, reject) => {
                server.once('error', (e) => reject(new RemoteError(`EmbeddedBroker cannot listen: ${e.message}`, undefined, e)));
                server.listen(this._server ? this.port : (this._options.port ?? 1883), this._options.host ?? '127.0.0.1', () => resolve());
            });
        } catch (e) {
            // the broker made for this listen is closed again: its timers would keep the process alive
            const aedes = this.aedes;
            this.aedes = undefined;
            await new Promise<void>((resolve) => aedes.close(() => resolve()));
            throw e;
        }
        this._options.port = (server.address() as AddressInfo).port;
        this._server = server;
    }

    /** Stop the broker: closes every client connection and the listening socket. */
    public async close(): Promise<void> {
        const server = this._server;
        const aedes = this.aedes;
        if (!server) return;
        await new Promise<void>((resolve) => aedes.close(() => resolve()));
        await new Promise<void>((resolve) => server.close(() => resolve()));
    }
}

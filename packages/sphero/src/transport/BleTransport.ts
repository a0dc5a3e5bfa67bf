import { BaseSpheroTransport } from './BaseSpheroTransport';
import { TransportUnavailableError } from './TransportUnavailableError';

/** The part of a noble characteristic that the BLE transport uses. */
export interface NobleCharacteristicLike {
    /** Lower-case UUID without dashes. */
    uuid: string;
    /** Writes a value. */
    writeAsync(data: Buffer, withoutResponse: boolean): Promise<void>;
    /** Enables notifications. */
    subscribeAsync(): Promise<void>;
    /** Notification values. */
    on(event: 'data', listener: (data: Buffer, isNotification: boolean) => void): unknown;
}

/** The part of a noble peripheral that the BLE transport uses. */
export interface NoblePeripheralLike {
    /** Peripheral id. */
    id: string;
    /** MAC address, if known. */
    address?: string;
    /** Advertisement data. */
    advertisement: { localName?: string };
    /** Connects. */
    connectAsync(): Promise<void>;
    /** Disconnects. */
    disconnectAsync(): Promise<void>;
    /** Discovers the given services and characteristics. */
    discoverSomeServicesAndCharacteristicsAsync(
        serviceUuids: string[],
        characteristicUuids: string[],
    ): Promise<{ characteristics: NobleCharacteristicLike[] }>;
    /** Disconnection. */
    once(event: 'disconnect', listener: (reason?: unknown) => void): unknown;
}

/** The part of the noble module that the BLE transport uses. */
export interface NobleLike {
    /** Adapter state: `poweredOn`, `poweredOff`, `unsupported`, ... */
    state: string;
    /** Adapter state changes and discoveries. */
    on(event: 'stateChange', listener: (state: string) => void): unknown;
    on(event: 'discover', listener: (peripheral: NoblePeripheralLike) => void): unknown;
    /** Removes a listener. */
    removeListener(event: string, listener: (...args: any[]) => void): unknown;
    /** Starts scanning. */
    startScanningAsync(serviceUuids?: string[], allowDuplicates?: boolean): Promise<void>;
    /** Stops scanning. */
    stopScanningAsync(): Promise<void>;
}

/** Options of `BleTransport.connect`. */
export interface BleTransportOptions {
    /** Advertised name or name prefix to connect to; default `SM-` (Sphero Mini). */
    name?: string;
    /** MAC address or noble peripheral id; takes precedence over `name`. */
    address?: string;
    /** Give up scanning after this many ms; default 10000. */
    scanTimeoutMs?: number;
    /** A noble module (or compatible object); default: `@abandonware/noble`, loaded lazily. */
    noble?: NobleLike;
    /** Split writes into chunks of at most this many bytes (0 = whole packets, the default). */
    maxWriteSize?: number;
}

/** Noble-style (lower case, no dashes) UUIDs of the Sphero v2 BLE services. */
export const SPHERO_BLE_UUIDS = Object.freeze({
    /** API v2 service. */
    apiService: '00010001574f4f2053706865726f2121',
    /** API v2 characteristic: packets are written to it and arrive as its notifications. */
    apiCharacteristic: '00010002574f4f2053706865726f2121',
    /** Service holding the anti-DoS characteristic. */
    dfuService: '00020001574f4f2053706865726f2121',
    /** Anti-DoS characteristic: the handshake string is written here first. */
    antiDosCharacteristic: '00020005574f4f2053706865726f2121',
});

/** The string that unlocks the API v2 characteristic. */
export const SPHERO_BLE_HANDSHAKE = 'usetheforce...band';

/**
 * A Sphero link over Bluetooth Low Energy, using `@abandonware/noble`.
 *
 * noble is loaded lazily (it is an optional dependency and throws EAFNOSUPPORT when `require`d
 * on machines without Bluetooth); when it is missing or fails, `connect` throws a
 * `TransportUnavailableError` that says what to do. Start-up follows the toys' handshake: write
 * `usetheforce...band` to the anti-DoS characteristic, then subscribe to the API v2
 * characteristic's notifications.
 *
 * @example
 * const transport = await BleTransport.connect({ name: 'SM-' });
 */
export class BleTransport extends BaseSpheroTransport {
    private readonly maxWriteSize: number;

    /**
     * Wraps a connected peripheral whose handshake is done; prefer `BleTransport.connect`.
     * @param peripheral the connected peripheral
     * @param api the API v2 characteristic (subscribed)
     * @param maxWriteSize split writes into chunks of at most this many bytes (0 = no split)
     */
    constructor(
        readonly peripheral: NoblePeripheralLike,
        private readonly api: NobleCharacteristicLike,
        maxWriteSize = 0,
    ) {
        super();
        this.maxWriteSize = maxWriteSize;
        api.on('data', (data: Buffer) => this.emitData(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)));
        peripheral.once('disconnect', () => this.markClosed(new Error('BLE peripheral disconnected')));
    }

    /**
     * Loads `@abandonware/noble`.
     * @param load the loader (for tests); default `require`
     * @returns the noble module
     * @throws TransportUnavailableError when it is not installed or cannot start
     */
    static loadNoble(load: (id: string) => unknown = require): NobleLike {
        const id = '@abandonware/noble';
        let mod: unknown;
        try {
            mod = load(id);
        } catch (e) {
            const err = e as NodeJS.ErrnoException;
            if (err && err.code === 'MODULE_NOT_FOUND') {
                throw new TransportUnavailableError(
                    'ble',
                    'not-installed',
                    `BLE needs ${id}, which is not installed: run \`npm install ${id}\` (an optional dependency of @openhps/sphero), or use the serial or in-process transport`,
                    e,
                );
            }
            if (err && (err.code === 'EAFNOSUPPORT' || /EAFNOSUPPORT/.test(String(err.message)))) {
                throw new TransportUnavailableError(
                    'ble',
                    'no-adapter',
                    `${id} cannot open a Bluetooth socket on this machine (EAFNOSUPPORT): there is no Bluetooth adapter or the kernel has no Bluetooth support; use the serial or in-process transport`,
                    e,
                );
            }
            throw new TransportUnavailableError('ble', 'failed', `${id} failed to load: ${err?.message ?? String(e)}`, e);
        }
        const noble = ((mod as { default?: unknown } | null | undefined)?.default ?? mod) as NobleLike;
        if (!noble || typeof noble.startScanningAsync !== 'function') {
            throw new TransportUnavailableError('ble', 'failed', `${id} did not export the expected API`);
        }
        return noble;
    }

    /**
     * Scans for a Sphero, connects and performs the start-up handshake.
     * @param options which toy, scan timeout, noble instance
     * @returns the connected transport
     * @throws TransportUnavailableError when BLE is unavailable or no toy is found in time
     */
    static async connect(options: BleTransportOptions = {}): Promise<BleTransport> {
        const noble = options.noble ?? BleTransport.loadNoble();
        const timeoutMs = options.scanTimeoutMs ?? 10000;
        await BleTransport.waitPoweredOn(noble, timeoutMs);
        const peripheral = await BleTransport.scan(noble, options, timeoutMs);
        await peripheral.connectAsync();
        try {
            const { characteristics } = await peripheral.discoverSomeServicesAndCharacteristicsAsync(
                [SPHERO_BLE_UUIDS.apiService, SPHERO_BLE_UUIDS.dfuService],
                [SPHERO_BLE_UUIDS.apiCharacteristic, SPHERO_BLE_UUIDS.antiDosCharacteristic],
            );
            const find = (uuid: string): NobleCharacteristicLike => {
                const c = characteristics.find((ch) => ch.uuid.replace(/-/g, '').toLowerCase() === uuid);
                if (!c) throw new TransportUnavailableError('ble', 'failed', `characteristic ${uuid} not found: is this a Sphero v2 toy?`);
                return c;
            };
            const antiDos = find(SPHERO_BLE_UUIDS.antiDosCharacteristic);
            const api = find(SPHERO_BLE_UUIDS.apiCharacteristic);
            await antiDos.writeAsync(Buffer.from(SPHERO_BLE_HANDSHAKE, 'ascii'), false);
            const transport = new BleTransport(peripheral, api, options.maxWriteSize ?? 0);
            await api.subscribeAsync();
            return transport;
        } catch (e) {
            await peripheral.disconnectAsync().catch(() => undefined);
            throw e;
        }
    }

    private static waitPoweredOn(noble: NobleLike, timeoutMs: number): Promise<void> {
        const check = (state: string): Error | 'ok' | undefined => {
            if (state === 'poweredOn') return 'ok';
            if (state === 'unsupported' || state === 'unauthorized') {
                return new TransportUnavailableError('ble', 'no-adapter', `Bluetooth adapter state is "${state}"`);
            }
            return undefined;
        };
        const now = check(noble.state);
        if (now === 'ok') return Promise.resolve();
        if (now) return Promise.reject(now);
        return new Promise((resolve, reject) => {
            const listener = (state: string): void => {
                const r = check(state);
                if (!r) return;
                clearTimeout(timer);
                noble.removeListener('stateChange', listener);
                if (r === 'ok') resolve();
                else reject(r);
            };
            const timer = setTimeout(() => {
                noble.removeListener('stateChange', listener);
                reject(
                    new TransportUnavailableError(
                        'ble',
                        'no-adapter',
                        `Bluetooth adapter not powered on after ${timeoutMs} ms (state "${noble.state}")`,
                    ),
                );
            }, timeoutMs);
            noble.on('stateChange', listener);
        });
    }

    private static scan(noble: NobleLike, options: BleTransportOptions, timeoutMs: number): Promise<NoblePeripheralLike> {
        const address = options.address?.toLowerCase();
        const name = options.name ?? 'SM-';
        const matches = (p: NoblePeripheralLike): boolean => {
            if (address) return p.address?.toLowerCase() === address || p.id.toLowerCase() === address.replace(/:/g, '');
            return (p.advertisement.localName ?? '').startsWith(name);
        };
        return new Promise((resolve, reject) => {
            const finish = (err: Error | undefined, p?: NoblePeripheralLike): void => {
                clearTimeout(timer);
                noble.removeListener('discover', onDiscover);
                noble.stopScanningAsync().then(
                    () => (err ? reject(err) : resolve(p as NoblePeripheralLike)),
                    () => (err ? reject(err) : resolve(p as NoblePeripheralLike)),
                );
            };
            const onDiscover = (p: NoblePeripheralLike): void => {
                if (matches(p)) finish(undefined, p);
            };
            const timer = setTimeout(() => {
                finish(
                    new TransportUnavailableError(
                        'ble',
                        'not-found',
                        `no Sphero ${address ?? `named "${name}*"`} found within ${timeoutMs} ms`,
                    ),
                );
            }, timeoutMs);
            noble.on('discover', onDiscover);
            noble
                .startScanningAsync([], false)
                .catch((e: Error) => finish(new TransportUnavailableError('ble', 'failed', `BLE scan failed: ${e.message}`, e)));
        });
    }

    /** Writes the bytes to the underlying link. */
    protected async writeBytes(bytes: Uint8Array): Promise<void> {
        const size = this.maxWriteSize > 0 ? this.maxWriteSize : bytes.length;
        for (let i = 0; i < bytes.length; i += size) {
            await this.api.writeAsync(Buffer.from(bytes.subarray(i, i + size)), false);
        }
    }

    /** Closes the underlying link. */
    protected async closeLink(): Promise<void> {
        await this.peripheral.disconnectAsync();
    }
}

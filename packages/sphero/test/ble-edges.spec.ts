import { expect } from 'chai';
import { EventEmitter } from 'events';
import FakeTimers from '@sinonjs/fake-timers';
import {
    BleTransport,
    BleTransportOptions,
    NobleCharacteristicLike,
    NobleLike,
    NoblePeripheralLike,
    SPHERO_BLE_HANDSHAKE,
    SPHERO_BLE_UUIDS,
    TransportUnavailableError,
} from '../src';
import { settle } from './helpers';

// A stand-in for the noble BLE stack (the transport takes one by injection): it records what the
// transport asks of it. What a real adapter and a real toy do is out of reach here.

class Characteristic extends EventEmitter implements NobleCharacteristicLike {
    readonly writes: { data: number[]; withoutResponse: boolean }[] = [];
    constructor(readonly uuid: string) {
        super();
    }
    async writeAsync(data: Buffer, withoutResponse: boolean): Promise<void> {
        this.writes.push({ data: Array.from(data), withoutResponse });
    }
    async subscribeAsync(): Promise<void> {}
}

class Peripheral extends EventEmitter implements NoblePeripheralLike {
    discovered: [string[], string[]][] = [];
    disconnects = 0;
    constructor(
        readonly id: string,
        readonly advertisement: { localName?: string },
        readonly characteristics: Characteristic[] = [],
        readonly address?: string,
    ) {
        super();
    }
    async connectAsync(): Promise<void> {}
    async disconnectAsync(): Promise<void> {
        this.disconnects++;
        this.emit('disconnect');
    }
    async discoverSomeServicesAndCharacteristicsAsync(s: string[], c: string[]): Promise<{ characteristics: NobleCharacteristicLike[] }> {
        this.discovered.push([s, c]);
        return { characteristics: this.characteristics };
    }
}

class Noble extends EventEmitter implements NobleLike {
    scans: [string[] | undefined, boolean | undefined][] = [];
    scanError?: Error;
    stopError?: Error;
    constructor(
        public state: string,
        private readonly peripherals: Peripheral[] = [],
    ) {
        super();
    }
    async startScanningAsync(uuids?: string[], allowDuplicates?: boolean): Promise<void> {
        this.scans.push([uuids, allowDuplicates]);
        if (this.scanError) throw this.scanError;
        setImmediate(() => {
            for (const p of this.peripherals) this.emit('discover', p);
        });
    }
    async stopScanningAsync(): Promise<void> {
        if (this.stopError) throw this.stopError;
    }
}

const sphero = (id = 'c0ffee', name = 'SM-5935', address?: string) =>
    new Peripheral(id, { localName: name }, [
        new Characteristic(SPHERO_BLE_UUIDS.apiCharacteristic),
        new Characteristic(SPHERO_BLE_UUIDS.antiDosCharacteristic),
    ], address);

const failure = async (p: Promise<unknown>): Promise<TransportUnavailableError> => {
    const e = await p.then(
        () => undefined,
        (err: unknown) => err,
    );
    expect(e).to.be.instanceOf(TransportUnavailableError);
    expect((e as TransportUnavailableError).transport).to.equal('ble');
    return e as TransportUnavailableError;
};

const loadError = (load: (id: string) => unknown): TransportUnavailableError => {
    try {
        BleTransport.loadNoble(load);
    } catch (e) {
        expect(e).to.be.instanceOf(TransportUnavailableError);
        expect((e as TransportUnavailableError).transport).to.equal('ble');
        return e as TransportUnavailableError;
    }
    throw new Error('loadNoble did not throw');
};

describe('BleTransport (with a stand-in noble)', () => {
    let clock: FakeTimers.InstalledClock;
    beforeEach(() => {
        clock = FakeTimers.install({ toFake: ['setTimeout', 'clearTimeout'] });
    });
    afterEach(() => clock.uninstall());

    it('loadNoble: not installed, no adapter (by code or by message), other failures, a wrong export', () => {
        const notFound = loadError(() => {
            throw Object.assign(new Error('Cannot find module'), { code: 'MODULE_NOT_FOUND' });
        });
        expect([notFound.reason, notFound.message]).to.deep.equal([
            'not-installed',
            'BLE needs @abandonware/noble, which is not installed: run `npm install @abandonware/noble` (an optional dependency of @openhps/sphero), or use the serial or in-process transport',
        ]);
        const byMessage = loadError(() => {
            throw new Error('socket EAFNOSUPPORT');
        });
        expect(byMessage.reason).to.equal('no-adapter');
        expect(byMessage.message).to.equal(
            '@abandonware/noble cannot open a Bluetooth socket on this machine (EAFNOSUPPORT): there is no Bluetooth adapter or the kernel has no Bluetooth support; use the serial or in-process transport',
        );
        const other = loadError(() => {
            throw new Error('boom');
        });
        expect([other.reason, other.message]).to.deep.equal(['failed', '@abandonware/noble failed to load: boom']);
        const thrownString = loadError(() => {
            throw 'weird';
        });
        expect(thrownString.message).to.equal('@abandonware/noble failed to load: weird');
        const thrownNull = loadError(() => {
            throw null;
        });
        expect(thrownNull.message).to.equal('@abandonware/noble failed to load: null');
        const wrong = loadError(() => ({ startScanning: () => undefined }));
        expect([wrong.reason, wrong.message]).to.deep.equal(['failed', '@abandonware/noble did not export the expected API']);
        // a module that exports nothing is a wrong export too (not a TypeError)
        expect(loadError(() => undefined).message).to.equal('@abandonware/noble did not export the expected API');
        // the module itself or its default export
        const noble = new Noble('poweredOn');
        expect(BleTransport.loadNoble(() => noble)).to.equal(noble);
        expect(BleTransport.loadNoble(() => ({ default: noble }))).to.equal(noble);
    });

    it('an unusable adapter fails at once; a powered-off one is waited for until the scan timeout', async () => {
        for (const state of ['unsupported', 'unauthorized']) {
            const e = await failure(BleTransport.connect({ noble: new Noble(state) }));
            expect([e.reason, e.message]).to.deep.equal(['no-adapter', `Bluetooth adapter state is "${state}"`]);
        }
        const noble = new Noble('poweredOff', [sphero()]);
        const connecting = failure(BleTransport.connect({ noble, scanTimeoutMs: 500 }));
        await settle();
        noble.emit('stateChange', 'resetting'); // not an answer: keep waiting
        await clock.tickAsync(499);
        expect(noble.scans).to.deep.equal([]);
        await clock.tickAsync(1);
        const e = await connecting;
        expect([e.reason, e.message]).to.deep.equal(['no-adapter', 'Bluetooth adapter not powered on after 500 ms (state "poweredOff")']);
        expect(noble.listenerCount('stateChange')).to.equal(0);
    });

    it('waits for poweredOn (or a later refusal), then stops listening', async () => {
        const noble = new Noble('poweredOff', [sphero()]);
        const connecting = BleTransport.connect({ noble });
        await settle();
        expect(noble.scans).to.deep.equal([]);
        noble.state = 'poweredOn';
        noble.emit('stateChange', 'poweredOn');
        const transport = await connecting;
        expect(noble.listenerCount('stateChange')).to.equal(0);
        expect(noble.scans).to.deep.equal([[[], false]]);
        expect(clock.countTimers()).to.equal(0);
        await transport.close();
        const refusing = new Noble('poweredOff');
        const refused = failure(BleTransport.connect({ noble: refusing }));
        await settle();
        refusing.emit('stateChange', 'unauthorized');
        expect((await refused).message).to.equal('Bluetooth adapter state is "unauthorized"');
        expect(refusing.listenerCount('stateChange')).to.equal(0);
    });

    it('picks the first toy whose name starts with the name (SM- by default), asking for both services', async () => {
        const bb8 = sphero('bb8', 'BB-8');
        const unnamed = new Peripheral('x', {});
        const mini = sphero('m1', 'SM-0001');
        const noble = new Noble('poweredOn', [bb8, unnamed, mini]);
        const transport = await BleTransport.connect({ noble });
        expect(transport.peripheral).to.equal(mini);
        expect(noble.listenerCount('discover')).to.equal(0);
        expect(mini.discovered).to.deep.equal([
            [
                [SPHERO_BLE_UUIDS.apiService, SPHERO_BLE_UUIDS.dfuService],
                [SPHERO_BLE_UUIDS.apiCharacteristic, SPHERO_BLE_UUIDS.antiDosCharacteristic],
            ],
        ]);
        const [api, antiDos] = mini.characteristics;
        expect(antiDos.writes).to.deep.equal([{ data: Array.from(Buffer.from(SPHERO_BLE_HANDSHAKE, 'ascii')), withoutResponse: false }]);
        expect(api.writes).to.deep.equal([]);
        const named = await BleTransport.connect({ noble: new Noble('poweredOn', [mini, bb8]), name: 'BB' });
        expect(named.peripheral).to.equal(bb8);
    });

    it('by address: the MAC address in any case, or the noble id (the address without colons)', async () => {
        const byMac = sphero('aa', 'SM-1', 'c0:ff:ee:00:00:01');
        const byId = sphero('c0ffee000002', 'SM-2');
        const other = sphero('zz', 'SM-3', '11:22:33:44:55:66');
        const noble = () => new Noble('poweredOn', [other, byMac, byId]);
        expect((await BleTransport.connect({ noble: noble(), address: 'C0:FF:EE:00:00:01' })).peripheral).to.equal(byMac);
        expect((await BleTransport.connect({ noble: noble(), address: 'C0:FF:EE:00:00:02' })).peripheral).to.equal(byId);
        // a name that matches does not count when an address is given
        const missing = failure(BleTransport.connect({ noble: noble(), address: '00:00:00:00:00:00', scanTimeoutMs: 300 }));
        await settle();
        await clock.tickAsync(300);
        expect((await missing).message).to.equal('no Sphero 00:00:00:00:00:00 found within 300 ms');
    });

    it('not found within the scan timeout (10 s by default): not-found, and the scan stops', async () => {
        const noble = new Noble('poweredOn', [new Peripheral('bb8', { localName: 'BB-8' })]);
        const connecting = failure(BleTransport.connect({ noble }));
        await settle();
        await clock.tickAsync(9999);
        expect(noble.listenerCount('discover')).to.equal(1);
        await clock.tickAsync(1);
        const e = await connecting;
        expect([e.reason, e.message]).to.deep.equal(['not-found', 'no Sphero named "SM-*" found within 10000 ms']);
        expect(noble.listenerCount('discover')).to.equal(0);
    });

    it('a scan that fails is "failed"; a stop that fails does not matter', async () => {
        const noble = new Noble('poweredOn');
        noble.scanError = new Error('busy');
        const e = await failure(BleTransport.connect({ noble }));
        expect([e.reason, e.message]).to.deep.equal(['failed', 'BLE scan failed: busy']);
        const stopping = new Noble('poweredOn', [sphero()]);
        stopping.stopError = new Error('already stopped');
        expect((await BleTransport.connect({ noble: stopping })).peripheral.id).to.equal('c0ffee');
        const stoppingLate = new Noble('poweredOn');
        stoppingLate.stopError = new Error('already stopped');
        const late = failure(BleTransport.connect({ noble: stoppingLate, scanTimeoutMs: 5 }));
        await settle();
        await clock.tickAsync(5);
        expect((await late).reason).to.equal('not-found');
    });

    it('finds characteristics whatever their UUID spelling; a toy without them is disconnected and "failed"', async () => {
        const dashed = (u: string) => `${u.slice(0, 8)}-${u.slice(8, 12)}-${u.slice(12, 16)}-${u.slice(16, 20)}-${u.slice(20)}`.toUpperCase();
        const spelled = new Peripheral('p', { localName: 'SM-9' }, [
            new Characteristic(dashed(SPHERO_BLE_UUIDS.apiCharacteristic)),
            new Characteristic(dashed(SPHERO_BLE_UUIDS.antiDosCharacteristic)),
        ]);
        await BleTransport.connect({ noble: new Noble('poweredOn', [spelled]) });
        expect(spelled.characteristics[1].writes).to.have.length(1);
        const wrong = new Peripheral('q', { localName: 'SM-8' }, [new Characteristic(SPHERO_BLE_UUIDS.apiCharacteristic)]);
        const e = await failure(BleTransport.connect({ noble: new Noble('poweredOn', [wrong]) }));
        expect([e.reason, e.message]).to.deep.equal([
            'failed',
            `characteristic ${SPHERO_BLE_UUIDS.antiDosCharacteristic} not found: is this a Sphero v2 toy?`,
        ]);
        expect(wrong.disconnects).to.equal(1);
    });

    it('writes whole packets, or chunks of maxWriteSize, with response; a peripheral disconnect closes it', async () => {
        const connect = async (options: BleTransportOptions) => {
            const toy = sphero();
            const transport = await BleTransport.connect({ noble: new Noble('poweredOn', [toy]), ...options });
            await transport.write(Uint8Array.of(1, 2, 3, 4, 5, 6, 7));
            return { transport, toy, writes: toy.characteristics[0].writes };
        };
        expect((await connect({})).writes).to.deep.equal([{ data: [1, 2, 3, 4, 5, 6, 7], withoutResponse: false }]);
        const { transport, toy, writes } = await connect({ maxWriteSize: 3 });
        expect(writes.map((w) => w.data)).to.deep.equal([[1, 2, 3], [4, 5, 6], [7]]);
        expect(writes.every((w) => w.withoutResponse === false)).to.equal(true);
        const closes: (Error | undefined)[] = [];
        transport.on('close', (e?: Error) => closes.push(e));
        toy.emit('disconnect');
        expect(closes.map((e) => e?.message)).to.deep.equal(['BLE peripheral disconnected']);
        expect(transport.closed).to.equal(true);
    });
});

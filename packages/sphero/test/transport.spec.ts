import { VirtualTimeService } from '@openhps/core';
import { expect } from 'chai';
import { EventEmitter } from 'events';
import {
    BleTransport,
    InProcessTransport,
    NobleCharacteristicLike,
    NobleLike,
    NoblePeripheralLike,
    SPHERO_BLE_UUIDS,
    SerialTransport,
    SimulatedSerialBinding,
    SpheroDriver,
    SpheroMiniSimulator,
    TransportUnavailableError,
} from '../src';
import { collectingLogger, settle } from './helpers';

describe('InProcessTransport', () => {
    it('delivers bytes to the other end, in chunks if asked, and closes both ends', async () => {
        const [a, b] = InProcessTransport.pair({ chunkSize: 3 });
        const got: number[][] = [];
        b.on('data', (d) => got.push(Array.from(d)));
        await a.write(Uint8Array.of(1, 2, 3, 4, 5, 6, 7));
        await Promise.resolve();
        expect(got).to.deep.equal([[1, 2, 3], [4, 5, 6], [7]]);
        let closedB = false;
        b.on('close', () => (closedB = true));
        await a.close();
        await Promise.resolve();
        expect(a.closed && b.closed && closedB).to.equal(true);
    });

    it('works with a driver and a simulator when bytes arrive one at a time', async () => {
        const clock = new VirtualTimeService();
        const [host, toy] = InProcessTransport.pair({ chunkSize: 1, delivery: 'immediate' });
        const sim = new SpheroMiniSimulator({ clock, logger: collectingLogger() });
        sim.attach(toy);
        const driver = new SpheroDriver(host, { clock, logger: collectingLogger() });
        const done = driver.wake().then(() => driver.getBatteryVoltage());
        await clock.advance(0);
        for (let i = 0; i < 20; i++) await settle();
        expect(await done).to.be.closeTo(4.1, 1e-9);
        await driver.close();
    });
});

describe('SerialTransport', () => {
    it('connects to the simulator through @serialport/binding-mock', async () => {
        const link = new SimulatedSerialBinding();
        const clock = new VirtualTimeService();
        const sim = new SpheroMiniSimulator({ clock, logger: collectingLogger() });
        sim.attach(link.device);
        const transport = await SerialTransport.open({ path: link.path, binding: link.binding });
        expect(transport.port.isOpen).to.equal(true);
        const driver = new SpheroDriver(transport, { clock, logger: collectingLogger() });
        await driver.wake();
        expect(sim.awake).to.equal(true);
        await driver.close();
        expect(transport.closed).to.equal(true);
        expect(link.device.closed).to.equal(true);
    });

    it('fails to open a port that does not exist', async () => {
        const link = new SimulatedSerialBinding();
        const err = await SerialTransport.open({ path: '/dev/does-not-exist', binding: link.binding }).catch((e: unknown) => e);
        expect(err).to.be.instanceOf(Error);
    });
});

class FakeCharacteristic extends EventEmitter implements NobleCharacteristicLike {
    readonly writes: Buffer[] = [];
    subscribed = false;
    constructor(
        readonly uuid: string,
        private readonly log: string[],
        private readonly onWrite?: (data: Buffer) => void,
    ) {
        super();
    }
    async writeAsync(data: Buffer): Promise<void> {
        this.log.push(`write ${this.uuid}`);
        this.writes.push(Buffer.from(data));
        this.onWrite?.(data);
    }
    async subscribeAsync(): Promise<void> {
        this.log.push(`subscribe ${this.uuid}`);
        this.subscribed = true;
    }
}

class FakePeripheral extends EventEmitter implements NoblePeripheralLike {
    readonly id = 'c0ffee';
    readonly address = 'c0:ff:ee:00:00:01';
    readonly advertisement = { localName: 'SM-5935' };
    constructor(
        readonly characteristics: FakeCharacteristic[],
        private readonly log: string[],
    ) {
        super();
    }
    async connectAsync(): Promise<void> {
        this.log.push('connect');
    }
    async disconnectAsync(): Promise<void> {
        this.log.push('disconnect');
        this.emit('disconnect');
    }
    async discoverSomeServicesAndCharacteristicsAsync(): Promise<{ characteristics: NobleCharacteristicLike[] }> {
        this.log.push('discover');
        return { characteristics: this.characteristics };
    }
}

class FakeNoble extends EventEmitter implements NobleLike {
    state = 'poweredOff';
    constructor(private readonly peripherals: FakePeripheral[]) {
        super();
    }
    async startScanningAsync(): Promise<void> {
        setImmediate(() => {
            this.emit('discover', { id: 'other', advertisement: { localName: 'BB-8' } });
            for (const p of this.peripherals) this.emit('discover', p);
        });
    }
    async stopScanningAsync(): Promise<void> {}
}

describe('BleTransport', () => {
    it('throws a TransportUnavailableError when @abandonware/noble is not installed', () => {
        let err: unknown;
        try {
            BleTransport.loadNoble();
        } catch (e) {
            err = e;
        }
        expect(err).to.be.instanceOf(TransportUnavailableError);
        expect((err as TransportUnavailableError).reason).to.equal('not-installed');
        expect((err as Error).message).to.contain('npm install @abandonware/noble');
    });

    it('throws a TransportUnavailableError when noble throws EAFNOSUPPORT at require', () => {
        const load = (): never => {
            throw Object.assign(new Error('socket: Address family not supported by protocol'), { code: 'EAFNOSUPPORT' });
        };
        let err: unknown;
        try {
            BleTransport.loadNoble(load);
        } catch (e) {
            err = e;
        }
        expect(err).to.be.instanceOf(TransportUnavailableError);
        expect((err as TransportUnavailableError).reason).to.equal('no-adapter');
        expect((err as Error).message).to.contain('EAFNOSUPPORT');
    });

    it('connect() rejects with TransportUnavailableError (not a crash) when noble is missing', async () => {
        const err = await BleTransport.connect({ scanTimeoutMs: 10 }).catch((e: unknown) => e);
        expect(err).to.be.instanceOf(TransportUnavailableError);
    });

    it('performs the start-up handshake and carries API v2 packets both ways (to the simulator)', async () => {
        const log: string[] = [];
        const clock = new VirtualTimeService();
        const [toyHost, toy] = InProcessTransport.pair();
        const sim = new SpheroMiniSimulator({ clock, logger: collectingLogger() });
        sim.attach(toy);
        const api = new FakeCharacteristic(SPHERO_BLE_UUIDS.apiCharacteristic, log, (data) => void toyHost.write(Uint8Array.from(data)));
        toyHost.on('data', (bytes) => api.emit('data', Buffer.from(bytes), true));
        const antiDos = new FakeCharacteristic(SPHERO_BLE_UUIDS.antiDosCharacteristic, log);
        const peripheral = new FakePeripheral([api, antiDos], log);
        const noble = new FakeNoble([peripheral]);
        const connecting = BleTransport.connect({ noble, scanTimeoutMs: 1000 });
        noble.state = 'poweredOn';
        noble.emit('stateChange', 'poweredOn');
        const transport = await connecting;
        expect(log.slice(0, 4)).to.deep.equal([
            'connect',
            'discover',
            `write ${SPHERO_BLE_UUIDS.antiDosCharacteristic}`,
            `subscribe ${SPHERO_BLE_UUIDS.apiCharacteristic}`,
        ]);
        expect(antiDos.writes[0].toString('ascii')).to.equal('usetheforce...band');
        const driver = new SpheroDriver(transport, { clock, logger: collectingLogger() });
        await driver.wake();
        expect(sim.awake).to.equal(true);
        expect(await driver.getBatteryVoltage()).to.be.closeTo(4.1, 1e-9);
        await driver.close();
        expect(log[log.length - 1]).to.equal('disconnect');
        expect(transport.closed).to.equal(true);
    });

    it('reports a toy that is not found as TransportUnavailableError', async () => {
        const noble = new FakeNoble([]);
        noble.state = 'poweredOn';
        const err = await BleTransport.connect({ noble, scanTimeoutMs: 20 }).catch((e: unknown) => e);
        expect(err).to.be.instanceOf(TransportUnavailableError);
        expect((err as TransportUnavailableError).reason).to.equal('not-found');
    });
});

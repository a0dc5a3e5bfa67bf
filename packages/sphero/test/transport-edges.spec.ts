import { expect } from 'chai';
import { SerialPortStream } from '@serialport/stream';
import { InProcessTransport, SerialTransport, SimulatedSerialBinding, SpheroTransportClosedError } from '../src';
import { settle } from './helpers';

const microtasks = async (n = 5) => {
    for (let i = 0; i < n; i++) await Promise.resolve();
};

describe('InProcessTransport (delivery and close edges)', () => {
    it('sync delivers inside write, microtask before the next turn, immediate on the next turn', async () => {
        const got = (delivery: 'sync' | 'microtask' | 'immediate') => {
            const [a, b] = InProcessTransport.pair({ delivery });
            const seen: number[][] = [];
            b.on('data', (d) => seen.push(Array.from(d)));
            void a.write(Uint8Array.of(1, 2));
            return seen;
        };
        const sync = got('sync');
        const micro = got('microtask');
        const immediate = got('immediate');
        expect([sync.length, micro.length, immediate.length]).to.deep.equal([1, 0, 0]);
        await microtasks();
        expect([sync.length, micro.length, immediate.length]).to.deep.equal([1, 1, 0]);
        await settle();
        expect(immediate).to.deep.equal([[1, 2]]);
    });

    it('an empty write delivers nothing; bytes in flight to an end that closed are dropped', async () => {
        const [a, b] = InProcessTransport.pair({ delivery: 'immediate' });
        const seen: number[][] = [];
        b.on('data', (d) => seen.push(Array.from(d)));
        await a.write(new Uint8Array(0));
        await settle();
        expect(seen).to.deep.equal([]);
        void a.write(Uint8Array.of(7));
        await b.close();
        await settle();
        expect(seen).to.deep.equal([]);
    });

    it('fail() closes both ends once with the error (by default "in-process link broken"); writes then reject', async () => {
        const [a, b] = InProcessTransport.pair();
        const closes: string[] = [];
        a.on('close', (e?: Error) => closes.push(`a:${e?.message}`));
        b.on('close', (e?: Error) => closes.push(`b:${e?.message}`));
        a.fail();
        a.fail(new Error('again'));
        b.fail(new Error('and again'));
        expect(closes).to.deep.equal(['a:in-process link broken', 'b:in-process link broken']);
        const e = (await a.write(Uint8Array.of(1)).catch((err: Error) => err)) as Error;
        expect(e).to.be.instanceOf(SpheroTransportClosedError);
        expect(e.message).to.equal('cannot write');
    });
});

describe('SerialTransport and SimulatedSerialBinding (edges)', () => {
    it('writes resolve once written; the device end gets the bytes; the host gets the device bytes, without echo', async () => {
        const link = new SimulatedSerialBinding();
        const transport = await SerialTransport.open({ path: link.path, binding: link.binding });
        const atDevice: number[][] = [];
        const atHost: number[][] = [];
        link.device.on('data', (d) => atDevice.push(Array.from(d)));
        transport.on('data', (d) => atHost.push(Array.from(d)));
        await transport.write(Uint8Array.of(1, 2, 3));
        await link.device.write(Uint8Array.of(9, 8));
        for (let i = 0; i < 5; i++) await settle();
        expect(atDevice).to.deep.equal([[1, 2, 3]]);
        expect(atHost).to.deep.equal([[9, 8]]);
        expect(link.droppedBytes).to.equal(0);
        await transport.close();
    });

    it('gives each binding its own path unless one is given, and passes the port settings through', async () => {
        const a = new SimulatedSerialBinding();
        const b = new SimulatedSerialBinding();
        const na = Number(/^\/dev\/sphero-sim-(\d+)$/.exec(a.path)![1]);
        expect(b.path).to.equal(`/dev/sphero-sim-${na + 1}`);
        const named = new SimulatedSerialBinding({ path: '/dev/my-sphero' });
        expect(named.path).to.equal('/dev/my-sphero');
        const transport = await SerialTransport.open({ path: named.path, binding: named.binding, baudRate: 9600 });
        const port = transport.port as SerialPortStream & { port: { openOptions: { path: string; baudRate: number } } };
        expect(port.port.openOptions.path).to.equal('/dev/my-sphero');
        expect(port.port.openOptions.baudRate).to.equal(9600);
        const call = (fn: (cb: (err?: Error | null, v?: unknown) => void) => void) =>
            new Promise<unknown>((resolve, reject) => fn((err, v) => (err ? reject(err) : resolve(v))));
        await call((cb) => port.update({ baudRate: 57600 }, cb));
        await call((cb) => port.set({ dtr: true }, cb));
        expect(await call((cb) => port.get(cb))).to.deep.equal({ cts: true, dsr: false, dcd: false });
        expect(await (port.port as unknown as { getBaudRate(): Promise<{ baudRate: number }> }).getBaudRate()).to.have.property('baudRate');
        await call((cb) => port.flush(cb));
        await call((cb) => port.drain(cb));
        expect(transport.closed).to.equal(false);
        await transport.close();
    });

    it('the device end closing closes the host with "the simulated Sphero closed the serial line"', async () => {
        const link = new SimulatedSerialBinding();
        const transport = await SerialTransport.open({ path: link.path, binding: link.binding });
        const closed = new Promise<Error | undefined>((resolve) => transport.on('close', resolve));
        transport.on('data', () => undefined); // reading, as a driver does
        await settle();
        await link.device.close();
        const e = await closed;
        expect(e?.message).to.equal('the simulated Sphero closed the serial line');
        expect(transport.closed).to.equal(true);
        // bytes the device sends now are dropped and counted
        link.deliverToHost(Uint8Array.of(1, 2));
        expect(link.droppedBytes).to.equal(2);
    });

    it('a disconnect fails the host once; writes after it fail, bytes after it are dropped', async () => {
        const link = new SimulatedSerialBinding();
        const transport = await SerialTransport.open({ path: link.path, binding: link.binding });
        const closes: (Error | undefined)[] = [];
        transport.on('close', (e?: Error) => closes.push(e));
        const atHost: number[][] = [];
        transport.on('data', (d) => atHost.push(Array.from(d)));
        await settle();
        link.disconnect(new Error('cable pulled'));
        link.disconnect(new Error('twice'));
        for (let i = 0; i < 20; i++) await settle();
        expect(link.device.closed).to.equal(true);
        expect(closes.map((e) => e?.message)).to.deep.equal(['cable pulled']);
        link.deliverToHost(Uint8Array.of(5));
        for (let i = 0; i < 5; i++) await settle();
        expect(atHost).to.deep.equal([]);
        // the device end is closed: what the host managed to write is dropped
        const before = link.droppedBytes;
        link.deliverToDevice(Uint8Array.of(1, 2, 3));
        expect(link.droppedBytes - before).to.equal(3);
    });

    it('after a disconnect the port refuses writes, reads wait until it is closed, and the default error is named', async () => {
        const link = new SimulatedSerialBinding();
        const transport = await SerialTransport.open({ path: link.path, binding: link.binding });
        const closes: (Error | undefined)[] = [];
        transport.on('close', (e?: Error) => closes.push(e));
        let portData = 0;
        transport.port.on('data', () => portData++);
        await settle();
        link.disconnect();
        for (let i = 0; i < 20; i++) await settle();
        expect(closes.map((e) => e?.message)).to.deep.equal(['simulated serial line disconnected']);
        const binding = (transport.port as unknown as { port: { write(b: Buffer): Promise<void> } }).port;
        expect(((await binding.write(Buffer.from([1])).catch((e: Error) => e)) as Error).message).to.equal('device disconnected');
        link.deliverToHost(Uint8Array.of(4, 5));
        for (let i = 0; i < 5; i++) await settle();
        expect(portData).to.equal(0);
        if (transport.port.isOpen) await new Promise<void>((resolve) => transport.port.close(() => resolve()));
        expect(transport.port.isOpen).to.equal(false);
    });

    it('a disconnect while the host is not reading', async () => {
        const link = new SimulatedSerialBinding();
        const port = new SerialPortStream({ binding: link.binding, path: link.path, baudRate: 115200, autoOpen: false });
        await new Promise<void>((resolve, reject) => port.open((e) => (e ? reject(e) : resolve())));
        link.disconnect(new Error('unplugged'));
        expect(link.device.closed).to.equal(true);
        await new Promise<void>((resolve) => port.close(() => resolve()));
    });

    it('loads the native serial binding when serialport is installed', () => {
        const binding = SerialTransport.loadNativeBinding() as unknown as { open: unknown; list: unknown };
        expect(typeof binding.open).to.equal('function');
        expect(typeof binding.list).to.equal('function');
    });

    it('a disconnect before the host opened only closes the device end; the host then cannot be reached', () => {
        const link = new SimulatedSerialBinding();
        link.disconnect();
        expect(link.device.closed).to.equal(true);
        link.deliverToHost(Uint8Array.of(1));
        expect(link.droppedBytes).to.equal(1);
    });

    it('a port error closes the transport only when the port is not open (and never throws)', async () => {
        const link = new SimulatedSerialBinding();
        const transport = await SerialTransport.open({ path: link.path, binding: link.binding });
        transport.port.emit('error', new Error('glitch'));
        expect(transport.closed).to.equal(false);
        await transport.close();
        const idle = new SerialTransport(new SerialPortStream({ binding: link.binding, path: link.path, baudRate: 115200, autoOpen: false }));
        const closes: (Error | undefined)[] = [];
        idle.on('close', (e?: Error) => closes.push(e));
        idle.port.emit('error', new Error('cannot open'));
        expect(idle.closed).to.equal(true);
        expect(closes.map((e) => e?.message)).to.deep.equal(['cannot open']);
    });
});

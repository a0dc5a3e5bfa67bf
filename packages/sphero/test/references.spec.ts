import { VirtualTimeService } from '@openhps/core';
import { expect } from 'chai';
import {
    InProcessTransport,
    SpheroCommand,
    SpheroDriver,
    SpheroErrorCode,
    SpheroLocatorFlag,
    SpheroMiniLed,
    SpheroMiniSimulator,
    SpheroPacketDecoder,
    SpheroResponseError,
} from '../src';
import { collectingLogger, runFor } from './helpers';

const hex = (s: string): number[] => s.split(' ').map((b) => parseInt(b, 16));
const toHex = (bytes: ArrayLike<number>): string => Array.from(bytes, (b) => b.toString(16).toUpperCase().padStart(2, '0')).join(' ');

/** A driver and a simulator on an in-process pair, with every packet the host writes recorded. */
function rig(driverOptions: { useTargetIds?: boolean } = {}) {
    const clock = new VirtualTimeService();
    const [host, toy] = InProcessTransport.pair();
    const sim = new SpheroMiniSimulator({ clock, logger: collectingLogger() });
    sim.attach(toy);
    const written: string[] = [];
    let pending: number[] = [];
    toy.on('data', (bytes: Uint8Array) => {
        for (const b of bytes) {
            pending.push(b);
            if (b === 0xd8) {
                written.push(toHex(pending));
                pending = [];
            }
        }
    });
    const driver = new SpheroDriver(host, { clock, logger: collectingLogger(), ...driverOptions });
    return { clock, sim, driver, written, host };
}

// The expected bytes are what spherov2 (Python) 0.12.1 writes for a Mini: flags 0x0A
// (requests response, resets inactivity), no target or source id, sequence from 0.
describe('Sphero protocol details, byte for byte against the reference clients (issue 16)', () => {
    it('sends no target ids by default, as spherov2 does; useTargetIds keeps the 0x11/0x12 split', async () => {
        const plain = rig();
        await plain.driver.wake();
        expect(plain.written).to.deep.equal(['8D 0A 13 0D 00 D5 D8']);
        expect(plain.sim.awake).to.equal(true);
        const addressed = rig({ useTargetIds: true });
        await addressed.driver.wake();
        expect(addressed.written).to.deep.equal(['8D 1A 11 13 0D 00 B4 D8']);
        await plain.driver.close();
        await addressed.driver.close();
    });

    it('set-locator-flags (0x18/0x17): the driver sends it, the simulator answers it and records the flags', async () => {
        const { driver, sim, written } = rig();
        await driver.wake();
        await driver.setLocatorFlags(); // what spherov2 sends on start: set_locator_flags(False)
        expect(written[1]).to.equal('8D 0A 18 17 01 00 C5 D8');
        expect(sim.locatorFlags).to.equal(SpheroLocatorFlag.NONE);
        await driver.setLocatorFlags(SpheroLocatorFlag.AUTO_CALIBRATE);
        expect(sim.locatorFlags).to.equal(1);
        const e = await driver.send(new SpheroCommand('twoBytes', 0x18, 0x17, [1, 0])).catch((x: unknown) => x);
        expect((e as SpheroResponseError).errorCode).to.equal(SpheroErrorCode.BAD_DATA_LENGTH);
        expect(sim.stats.unknownCommands).to.equal(0);
        await driver.close();
    });

    it('the main LED lights the whole LED: mask 0x7E, body and user-body channels, as spherov2 set_main_led', async () => {
        const { driver, sim, written } = rig();
        await driver.wake();
        await driver.setMainLed(10, 20, 30);
        expect(written[1]).to.equal('8D 0A 1A 0E 01 00 7E 0A 14 1E 0A 14 1E D6 D8');
        const leds = sim.ledValues;
        expect(
            [
                SpheroMiniLed.BODY_RED,
                SpheroMiniLed.BODY_GREEN,
                SpheroMiniLed.BODY_BLUE,
                SpheroMiniLed.USER_BODY_RED,
                SpheroMiniLed.USER_BODY_GREEN,
                SpheroMiniLed.USER_BODY_BLUE,
            ].map((i) => leds[i]),
        ).to.deep.equal([10, 20, 30, 10, 20, 30]);
        await driver.close();
    });

    it('the decoder counts a packet cut off by a new start byte once, even when it was already broken', () => {
        const d = new SpheroPacketDecoder();
        // 8D 0A AB 00: an invalid escape (0x00 after 0xAB), then 11, then a new packet starts
        const out = d.push([...hex('8D 0A AB 00 11'), ...hex('8D 0A 13 0D 00 D5 D8')]);
        expect(out.map((p) => p.commandId)).to.deep.equal([0x0d]);
        expect(d.stats.malformedPackets).to.equal(1);
        expect(d.stats.garbageBytes).to.equal(5);
        // an over-long packet cut short is one problem as well
        const long = new SpheroPacketDecoder({ maxPacketLength: 8 });
        long.push([0x8d, ...new Array(12).fill(0x01), ...hex('8D 0A 13 0D 00 D5 D8')]);
        expect(long.stats.malformedPackets).to.equal(1);
        expect(long.stats.decodedPackets).to.equal(1);
    });

    describe('roll(-speed, heading): REVERSE read as "along the commanded heading, back leading" by driver and simulator', () => {
        it('roll(-100, 0) sends heading 180 with REVERSE; the simulated toy goes backwards (towards -y) facing heading 0', async () => {
            const { driver, sim, clock, written } = rig();
            await driver.wake();
            await runFor(clock, driver.roll(-100, 0, 1000));
            await clock.advance(1000);
            expect(written[1]).to.equal('8D 0A 16 07 01 64 00 B4 01 BE D8');
            const s = sim.state();
            expect(s.y).to.be.below(-0.2);
            expect(Math.abs(s.x)).to.be.below(1e-9);
            expect(s.heading).to.be.closeTo(0, 1e-9);
            await driver.close();
        });

        it('the packet to try on hardware, 8D 0A 16 07 00 64 00 00 01 73 D8: the simulated toy turns to face 180 and rolls towards heading 0', async () => {
            const { sim, clock, host, driver } = rig();
            await driver.wake();
            // written as is, past the driver (its answer, sequence 0, is then unmatched there)
            await host.write(Uint8Array.from(hex('8D 0A 16 07 00 64 00 00 01 73 D8')));
            await clock.advance(1500);
            const s = sim.state();
            expect(sim.stats.errorResponses).to.equal(0);
            expect(s.heading).to.be.closeTo(180, 1e-9);
            expect(s.y).to.be.above(0.2);
            expect(s.speed).to.be.below(0); // signed along the body's forward direction: tail first
            expect(driver.stats.unmatchedResponses).to.equal(1);
            await driver.close();
        });
    });
});

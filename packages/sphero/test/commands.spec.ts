import { expect } from 'chai';
import {
    SpheroChecksumError,
    SpheroCollision,
    SpheroCollisionMethod,
    SpheroCommand,
    SpheroCommands,
    SpheroFlag,
    SpheroPacket,
    SpheroPacketCodec,
    SpheroPacketDecoder,
    SpheroExtendedSensorMask,
    SpheroProtocolError,
    SpheroSensorLayout,
    SpheroSensorMask,
    spheroErrorName,
} from '../src';

// Device and command ids of the Sphero API v2 as the reference clients use them (spherov2 0.12:
// api_and_shell 0x10, power 0x13, drive 0x16, sensor 0x18, io 0x1A); targets 0x11 (primary)
// and 0x12 (secondary) as in the protocol's worked examples. Payloads are written out by hand.
const wire = (c: SpheroCommand): [string, number, number, number | undefined, number[]] => [
    c.name,
    c.deviceId,
    c.commandId,
    c.targetId,
    Array.from(c.payload),
];

describe('SpheroCommands: device, command, target and payload of every builder', () => {
    it('power and API commands go to the primary target (0x11)', () => {
        expect(wire(SpheroCommands.ping())).to.deep.equal(['ping', 0x10, 0x00, 0x11, []]);
        expect(wire(SpheroCommands.ping([1, 2, 3]))).to.deep.equal(['ping', 0x10, 0x00, 0x11, [1, 2, 3]]);
        expect(wire(SpheroCommands.wake())).to.deep.equal(['wake', 0x13, 0x0d, 0x11, []]);
        expect(wire(SpheroCommands.sleep())).to.deep.equal(['sleep', 0x13, 0x01, 0x11, []]);
        expect(wire(SpheroCommands.getBatteryVoltage())).to.deep.equal(['getBatteryVoltage', 0x13, 0x03, 0x11, []]);
    });

    it('drive commands: heading as a big-endian uint16, stabilisation as 0/1', () => {
        // 300 degrees = 0x012C
        expect(wire(SpheroCommands.driveWithHeading(255, 300, 0x01))).to.deep.equal([
            'driveWithHeading',
            0x16,
            0x07,
            0x12,
            [255, 0x01, 0x2c, 0x01],
        ]);
        expect(wire(SpheroCommands.driveWithHeading(0, 359))).to.deep.equal(['driveWithHeading', 0x16, 0x07, 0x12, [0, 0x01, 0x67, 0]]);
        expect(wire(SpheroCommands.resetYaw())).to.deep.equal(['resetYaw', 0x16, 0x06, 0x12, []]);
        expect(wire(SpheroCommands.setStabilization(true))).to.deep.equal(['setStabilization', 0x16, 0x0c, 0x12, [1]]);
        expect(wire(SpheroCommands.setStabilization(false))).to.deep.equal(['setStabilization', 0x16, 0x0c, 0x12, [0]]);
    });

    it('sensor commands: interval and masks big-endian, the mask taken as unsigned 32 bits', () => {
        // 1000 ms = 0x03E8; 0x80000001 has the top bit set (negative as an int32)
        expect(wire(SpheroCommands.setSensorStreamingMask(1000, 7, 0x80000001))).to.deep.equal([
            'setSensorStreamingMask',
            0x18,
            0x00,
            0x12,
            [0x03, 0xe8, 7, 0x80, 0x00, 0x00, 0x01],
        ]);
        expect(Array.from(SpheroCommands.setSensorStreamingMask(0xffff, 255, -1).payload)).to.deep.equal([
            0xff, 0xff, 255, 0xff, 0xff, 0xff, 0xff,
        ]);
        expect(wire(SpheroCommands.setExtendedSensorStreamingMask(0x04030201))).to.deep.equal([
            'setExtendedSensorStreamingMask',
            0x18,
            0x0c,
            0x12,
            [0x04, 0x03, 0x02, 0x01],
        ]);
        expect(Array.from(SpheroCommands.setExtendedSensorStreamingMask(0xfe000000).payload)).to.deep.equal([0xfe, 0, 0, 0]);
        expect(wire(SpheroCommands.resetLocator())).to.deep.equal(['resetLocator', 0x18, 0x13, 0x12, []]);
        expect(wire(SpheroCommands.setLocatorFlags(1))).to.deep.equal(['setLocatorFlags', 0x18, 0x17, 0x12, [1]]);
        expect(
            wire(
                SpheroCommands.configureCollisionDetection({ method: 3, xThreshold: 1, yThreshold: 2, xSpeed: 3, ySpeed: 4, deadTime: 5 }),
            ),
        ).to.deep.equal(['configureCollisionDetection', 0x18, 0x11, 0x12, [3, 1, 2, 3, 4, 5]]);
    });

    it('LED commands: a 16-bit mask big-endian, then one value per set bit', () => {
        // mask 0x0102: bits 1 and 8
        expect(wire(SpheroCommands.setAllLeds(0x0102, [10, 20]))).to.deep.equal(['setAllLeds', 0x1a, 0x0e, 0x12, [0x01, 0x02, 10, 20]]);
        expect(Array.from(SpheroCommands.setAllLeds(0xffff, new Array(16).fill(255)).payload.slice(0, 3))).to.deep.equal([0xff, 0xff, 255]);
        expect(Array.from(SpheroCommands.setAllLeds(0, []).payload)).to.deep.equal([0, 0]);
        // the aiming LED is bit 0
        expect(wire(SpheroCommands.setBackLed(200))).to.deep.equal(['setAllLeds', 0x1a, 0x0e, 0x12, [0x00, 0x01, 200]]);
    });

    it('checks every byte argument at both ends of its range, with the name and range in the message', () => {
        expect(() => SpheroCommands.driveWithHeading(-1, 0)).to.throw(RangeError, 'speed must be an integer 0-255, got -1');
        expect(() => SpheroCommands.driveWithHeading(256, 0)).to.throw(RangeError, 'speed must be an integer 0-255, got 256');
        expect(() => SpheroCommands.driveWithHeading(1.5, 0)).to.throw(RangeError, 'speed must be an integer 0-255, got 1.5');
        expect(() => SpheroCommands.driveWithHeading(0, 360)).to.throw(RangeError, 'heading must be an integer 0-359, got 360');
        expect(() => SpheroCommands.driveWithHeading(0, -1)).to.throw(RangeError, 'heading must be an integer 0-359');
        expect(() => SpheroCommands.driveWithHeading(0, 0, 256)).to.throw(RangeError, 'flags must be an integer 0-255, got 256');
        expect(() => SpheroCommands.setSensorStreamingMask(0, 256, 0)).to.throw(RangeError, 'count must be an integer 0-255, got 256');
        expect(() => SpheroCommands.setSensorStreamingMask(0x10000, 0, 0)).to.throw(
            RangeError,
            'intervalMs must be an integer 0-65535, got 65536',
        );
        expect(() => SpheroCommands.setSensorStreamingMask(-1, 0, 0)).to.throw(RangeError, 'intervalMs must be an integer 0-65535, got -1');
        expect(() => SpheroCommands.setSensorStreamingMask(2.5, 0, 0)).to.throw(
            RangeError,
            'intervalMs must be an integer 0-65535, got 2.5',
        );
        expect(() => SpheroCommands.setLocatorFlags(256)).to.throw(RangeError, 'flags must be an integer 0-255, got 256');
        expect(() => SpheroCommands.configureCollisionDetection({ deadTime: 256 })).to.throw(
            RangeError,
            'deadTime must be an integer 0-255',
        );
        expect(() => SpheroCommands.configureCollisionDetection({ xSpeed: -1 })).to.throw(RangeError, 'xSpeed must be an integer 0-255');
        expect(() => SpheroCommands.configureCollisionDetection({ method: 256 as SpheroCollisionMethod })).to.throw(RangeError, 'method must be an integer 0-255');
        expect(() => SpheroCommands.configureCollisionDetection({ xThreshold: 256 })).to.throw(
            RangeError,
            'xThreshold must be an integer 0-255',
        );
        expect(() => SpheroCommands.configureCollisionDetection({ yThreshold: 256 })).to.throw(
            RangeError,
            'yThreshold must be an integer 0-255',
        );
        expect(() => SpheroCommands.configureCollisionDetection({ ySpeed: 256 })).to.throw(RangeError, 'ySpeed must be an integer 0-255');
        expect(() => SpheroCommands.setAllLeds(0x10000, [])).to.throw(RangeError, 'mask must be 16 bits, got 65536');
        expect(() => SpheroCommands.setAllLeds(-1, [])).to.throw(RangeError, 'mask must be 16 bits, got -1');
        expect(() => SpheroCommands.setAllLeds(0.5, [])).to.throw(RangeError, 'mask must be 16 bits, got 0.5');
        expect(() => SpheroCommands.setAllLeds(0x0101, [1])).to.throw(RangeError, 'mask has 2 bits set but 1 values were given');
        expect(() => SpheroCommands.setAllLeds(0x0001, [256])).to.throw(RangeError, 'values[0] must be an integer 0-255, got 256');
        expect(() => SpheroCommands.setBackLed(-1)).to.throw(RangeError, 'values[0] must be an integer 0-255, got -1');
        // the ends themselves are accepted
        expect(Array.from(SpheroCommands.driveWithHeading(255, 359, 255).payload)).to.deep.equal([255, 1, 0x67, 255]);
        expect(Array.from(SpheroCommands.setLocatorFlags(0).payload)).to.deep.equal([0]);
    });

    it('parses the battery voltage (uint16 big-endian, hundredths of a volt) and rejects other lengths', () => {
        // 0x0173 = 371 -> 3.71 V
        expect(SpheroCommands.parseBatteryVoltage(Uint8Array.of(0x01, 0x73))).to.equal(3.71);
        expect(() => SpheroCommands.parseBatteryVoltage(Uint8Array.of(1))).to.throw(
            SpheroProtocolError,
            'battery voltage payload has 1 bytes, expected 2',
        );
        expect(() => SpheroCommands.parseBatteryVoltage(Uint8Array.of(1, 2, 3))).to.throw(SpheroProtocolError, 'has 3 bytes');
    });
});

describe('SpheroCommand.toPacket and SpheroPacket', () => {
    it('a command without a payload has an empty one', () => {
        expect(new SpheroCommand('x', 1, 2).payload.length).to.equal(0);
    });

    it('a request carries the default flags (requests response, resets inactivity) plus the target flag', () => {
        const p = SpheroCommands.wake().toPacket(5);
        expect(p.flags).to.equal(SpheroFlag.REQUESTS_RESPONSE | SpheroFlag.RESETS_INACTIVITY | SpheroFlag.HAS_TARGET_ID);
        expect([p.targetId, p.sourceId, p.deviceId, p.commandId, p.sequence, p.errorCode]).to.deep.equal([
            0x11,
            undefined,
            0x13,
            0x0d,
            5,
            undefined,
        ]);
        expect(p.requestsResponse).to.equal(true);
        expect(p.requestsOnlyErrorResponse).to.equal(false);
        expect(p.key).to.equal('19:13:5');
        expect(String(p)).to.equal('request 13/0d seq 5 [0 bytes]');
        const untargeted = SpheroCommands.wake()
            .withTarget(undefined)
            .toPacket(1, SpheroFlag.HAS_TARGET_ID | SpheroFlag.REQUESTS_ONLY_ERROR_RESPONSE, 0x01);
        expect(untargeted.flags).to.equal(SpheroFlag.REQUESTS_ONLY_ERROR_RESPONSE | SpheroFlag.HAS_SOURCE_ID);
        expect([untargeted.targetId, untargeted.sourceId]).to.deep.equal([undefined, 0x01]);
        expect(untargeted.requestsResponse).to.equal(false);
        expect(untargeted.requestsOnlyErrorResponse).to.equal(true);
    });

    it('an error code makes a response; sequence 0xFF without it a notification', () => {
        const r = new SpheroPacket({ deviceId: 0x13, commandId: 0x03, sequence: 0xff, errorCode: 1, payload: [1, 2] });
        expect(r.isResponse).to.equal(true);
        expect(r.isNotification).to.equal(false);
        expect(r.flags).to.equal(SpheroFlag.IS_RESPONSE);
        expect(String(r)).to.equal('response 13/03 seq 255 err 1 [2 bytes]');
        const n = new SpheroPacket({ deviceId: 0x18, commandId: 0x12, sequence: 0xff });
        expect([n.isResponse, n.isNotification, n.errorCode]).to.deep.equal([false, true, undefined]);
        expect(String(n)).to.equal('notification 18/12 seq 255 [0 bytes]');
        expect(new SpheroPacket({ deviceId: 0x18, commandId: 0x12, sequence: 0xfe }).isNotification).to.equal(false);
        // the IS_RESPONSE flag without an error code: error code 0
        expect(new SpheroPacket({ flags: SpheroFlag.IS_RESPONSE, deviceId: 1, commandId: 2, sequence: 3 }).errorCode).to.equal(0);
    });

    it('rejects fields that are not bytes, naming the field', () => {
        const base = { deviceId: 1, commandId: 2, sequence: 3 };
        expect(() => new SpheroPacket({ ...base, flags: 256 })).to.throw(RangeError, 'flags must be an integer 0-255, got 256');
        expect(() => new SpheroPacket({ ...base, targetId: -1 })).to.throw(RangeError, 'targetId must be an integer 0-255, got -1');
        expect(() => new SpheroPacket({ ...base, sourceId: 256 })).to.throw(RangeError, 'sourceId must be');
        expect(() => new SpheroPacket({ ...base, deviceId: 1.5 })).to.throw(RangeError, 'deviceId must be');
        expect(() => new SpheroPacket({ ...base, commandId: 256 })).to.throw(RangeError, 'commandId must be');
        expect(() => new SpheroPacket({ ...base, sequence: 256 })).to.throw(RangeError, 'sequence must be');
        expect(() => new SpheroPacket({ ...base, errorCode: 256 })).to.throw(RangeError, 'errorCode must be');
        expect(() => new SpheroPacket({ ...base, payload: [0, 255, 256] })).to.throw(
            RangeError,
            'payload[2] must be an integer 0-255, got 256',
        );
        expect(new SpheroPacket({ ...base, flags: 255, targetId: 0, sourceId: 255, payload: [0, 255] }).flags).to.equal(255);
    });
});

describe('SpheroCollision payload layout', () => {
    it('decodes a hand-built 18-byte payload', () => {
        // acc x 0x1000 (1 g), y 0xF800 (-0.5 g), z 0x0400 (0.25 g); axis 0x02 (y only);
        // power 0x0064 (100), 0xFFFF (-1), 0x7FFF (32767); speed 0xC8 (200); time 0x01020304
        const bytes = Uint8Array.of(
            0x10,
            0x00,
            0xf8,
            0x00,
            0x04,
            0x00,
            0x02,
            0x00,
            0x64,
            0xff,
            0xff,
            0x7f,
            0xff,
            0xc8,
            0x01,
            0x02,
            0x03,
            0x04,
        );
        const c = SpheroCollision.decode(bytes);
        expect(c.acceleration).to.deep.equal({ x: 1, y: -0.5, z: 0.25 });
        expect([c.xAxis, c.yAxis]).to.deep.equal([false, true]);
        expect(c.power).to.deep.equal({ x: 100, y: -1, z: 32767 });
        expect(c.speed).to.equal(200);
        expect(c.time).to.equal(0x01020304);
        expect(Array.from(c.encode())).to.deep.equal(Array.from(bytes));
        // a payload that is a view into a larger buffer
        const framed = new Uint8Array(20);
        framed.set(bytes, 2);
        expect(SpheroCollision.decode(framed.subarray(2)).time).to.equal(0x01020304);
        expect(() => SpheroCollision.decode(new Uint8Array(19))).to.throw(
            SpheroProtocolError,
            'collision payload has 19 bytes, expected 18',
        );
    });

    it('clamps what does not fit when encoding: int16 fields, speed 0-255, time not negative', () => {
        const c = new SpheroCollision({ x: 100, y: -100, z: 0 }, true, false, { x: 40000, y: -40000, z: 2.6 }, 300, -5);
        const v = new DataView(c.encode().buffer);
        expect([v.getInt16(0), v.getInt16(2), v.getInt16(4)]).to.deep.equal([32767, -32768, 0]);
        expect(v.getUint8(6)).to.equal(1);
        expect([v.getInt16(7), v.getInt16(9), v.getInt16(11)]).to.deep.equal([32767, -32768, 3]);
        expect(v.getUint8(13)).to.equal(255);
        expect(v.getUint32(14)).to.equal(0);
        const slow = new SpheroCollision({ x: 0, y: 0, z: 0 }, true, true, { x: 0, y: 0, z: 0 }, -3, 4294967295);
        const w = new DataView(slow.encode().buffer);
        expect([w.getUint8(6), w.getUint8(13), w.getUint32(14)]).to.deep.equal([3, 0, 4294967295]);
    });
});

describe('SpheroPacketCodec: what it refuses, and why', () => {
    it('parses a body at the shortest length its flags allow, and names the length when it is shorter', () => {
        // flags 0, device 13, command 0D, sequence 02: sum 0x22, checksum 0xDD
        const p = SpheroPacketCodec.parseBody([0x00, 0x13, 0x0d, 0x02, 0xdd]);
        expect([p.flags, p.targetId, p.sourceId, p.deviceId, p.commandId, p.sequence, p.payload.length]).to.deep.equal([
            0,
            undefined,
            undefined,
            0x13,
            0x0d,
            2,
            0,
        ]);
        expect(() => SpheroPacketCodec.parseBody([0x00, 0x13, 0x0d, 0x02])).to.throw(SpheroProtocolError, 'packet too short (4 bytes)');
        // flags 0x31 (target, source, response) need 8 bytes
        expect(() => SpheroPacketCodec.parseBody([0x31, 1, 2, 3, 4, 5, 6])).to.throw(
            SpheroProtocolError,
            'packet too short for its flags (7 < 8 bytes)',
        );
        expect(() => SpheroPacketCodec.parseBody([0x10, 0x11, 0x13, 0x0d, 0x02])).to.throw(
            SpheroProtocolError,
            'packet too short for its flags (5 < 6 bytes)',
        );
        expect(() => SpheroPacketCodec.parseBody([0x20, 0x11, 0x13, 0x0d, 0x02])).to.throw(SpheroProtocolError, '(5 < 6 bytes)');
        expect(() => SpheroPacketCodec.parseBody([0x01, 0x13, 0x0d, 0x02, 0x00])).to.throw(SpheroProtocolError, '(5 < 6 bytes)');
        // flags 0x10 with target 0x11: sum 0x43, checksum 0xBC
        expect(SpheroPacketCodec.parseBody([0x10, 0x11, 0x13, 0x0d, 0x02, 0xbc]).targetId).to.equal(0x11);
    });

    it('reads source, error code and payload of a response in that order', () => {
        // flags 0x21 (source, response), source 01, device 13, command 03, sequence 05, error 00,
        // payload 01 73: sum 0xB1, checksum 0x4E
        const r = SpheroPacketCodec.parseBody([0x21, 0x01, 0x13, 0x03, 0x05, 0x00, 0x01, 0x73, 0x4e]);
        expect([r.targetId, r.sourceId, r.deviceId, r.commandId, r.sequence, r.errorCode]).to.deep.equal([
            undefined,
            0x01,
            0x13,
            0x03,
            0x05,
            0,
        ]);
        expect(Array.from(r.payload)).to.deep.equal([0x01, 0x73]);
        const error = (() => {
            try {
                SpheroPacketCodec.parseBody([0x21, 0x01, 0x13, 0x03, 0x05, 0x00, 0x01, 0x73, 0x4f]);
            } catch (e) {
                return e as SpheroChecksumError;
            }
        })();
        expect(error).to.be.instanceOf(SpheroChecksumError).and.instanceOf(SpheroProtocolError);
        expect([error!.received, error!.expected, error!.name]).to.deep.equal([0x4f, 0x4e, 'SpheroChecksumError']);
        expect(error!.message).to.equal('bad checksum 0x4f (expected 0x4e)');
    });

    it('refuses bytes that are not one framed packet', () => {
        const framing = 'packet must start with 0x8D and end with 0xD8';
        expect(() => SpheroPacketCodec.decode([0x8d])).to.throw(SpheroProtocolError, framing);
        expect(() => SpheroPacketCodec.decode([0x8c, 0x00, 0x13, 0x0d, 0x02, 0xdd, 0xd8])).to.throw(SpheroProtocolError, framing);
        expect(() => SpheroPacketCodec.decode([0x8d, 0x00, 0x13, 0x0d, 0x02, 0xdd, 0xd9])).to.throw(SpheroProtocolError, framing);
        expect(SpheroPacketCodec.decode([0x8d, 0x00, 0x13, 0x0d, 0x02, 0xdd, 0xd8]).commandId).to.equal(0x0d);
        expect(() => SpheroPacketCodec.decode([0x8d, 0x00, 0x8d, 0x0d, 0x02, 0xdd, 0xd8])).to.throw(
            SpheroProtocolError,
            'unescaped 0x8d inside packet',
        );
        expect(() => SpheroPacketCodec.decode([0x8d, 0x00, 0xd8, 0x0d, 0x02, 0xdd, 0xd8])).to.throw(
            SpheroProtocolError,
            'unescaped 0xd8 inside packet',
        );
        // start and end alone: framed, but no body
        expect(() => SpheroPacketCodec.decode([0x8d, 0xd8])).to.throw(SpheroProtocolError, 'packet too short (0 bytes)');
        // an escape byte as the last byte before the end
        expect(() => SpheroPacketCodec.decode([0x8d, 0x00, 0x13, 0x0d, 0x02, 0xab, 0xd8])).to.throw(
            SpheroProtocolError,
            'bad escape sequence',
        );
    });

    it('unescapes exactly AB 05 -> 8D, AB 50 -> D8, AB 23 -> AB', () => {
        expect([0x05, 0x50, 0x23].map((b) => SpheroPacketCodec.unescape(b))).to.deep.equal([0x8d, 0xd8, 0xab]);
        // the escape mask bits already set, or a byte that needs no escape
        expect([0x8d, 0xd8, 0xab, 0x00, 0x07, undefined].map((b) => SpheroPacketCodec.unescape(b))).to.deep.equal(
            new Array(6).fill(undefined),
        );
        expect([0x8d, 0xd8, 0xab, 0x8c, 0x00].map((b) => SpheroPacketCodec.needsEscape(b))).to.deep.equal([true, true, true, false, false]);
    });

    it('names error codes, and unknown ones by their hex value', () => {
        expect([0, 1, 5, 7, 10].map(spheroErrorName)).to.deep.equal([
            'SUCCESS',
            'BAD_DEVICE_ID',
            'BAD_DATA_LENGTH',
            'BAD_PARAMETER_VALUE',
            'TARGET_UNAVAILABLE',
        ]);
        expect([0x0b, 0xfe].map(spheroErrorName)).to.deep.equal(['UNKNOWN_0x0b', 'UNKNOWN_0xfe']);
    });
});

describe('SpheroPacketDecoder: the problems it reports', () => {
    const wake = [0x8d, 0x1a, 0x11, 0x13, 0x0d, 0x02, 0xb2, 0xd8];
    const record = (options: { maxPacketLength?: number } = {}) => {
        const problems: string[] = [];
        const d = new SpheroPacketDecoder({ ...options, onInvalid: (kind, detail) => problems.push(`${kind}: ${detail}`) });
        return { d, problems };
    };

    it('names each problem once, with its detail', () => {
        const { d, problems } = record();
        expect(d.push([0x01, 0x02, 0x03, ...wake]).length).to.equal(1);
        d.push([0x8d, 0x0a, 0x13, 0xab, 0xd8]); // an escape byte right before the end
        d.push([0x8d, 0xab, 0x11, 0xd8]); // 0x11 is no escaped byte
        d.push([0x8d, 0x01, 0xd8]); // one byte of body
        d.push([...wake.slice(0, 6), 0xb3, 0xd8]); // wrong checksum
        d.push([0x8d, 0x1a, 0x11, ...wake]); // cut short
        d.push([0x07, 0x08]); // garbage at the end of a chunk
        expect(problems).to.deep.equal([
            'garbage: 3 byte(s) outside a packet',
            'malformed: escape byte before end of packet',
            'malformed: invalid escaped byte 0x11',
            'malformed: packet too short (1 bytes)',
            'checksum: bad checksum 0xb3 (expected 0xb2)',
            'malformed: packet cut short by a new start byte',
            'garbage: 2 byte(s) outside a packet',
        ]);
        expect(d.stats).to.deep.equal({ garbageBytes: 3 + 3 + 2, badChecksums: 1, malformedPackets: 4, decodedPackets: 2 });
        expect(d.pending).to.equal(false);
    });

    it('maxPacketLength is the longest packet accepted, start and end bytes included', () => {
        // wake is 8 bytes from 8D to D8
        const eight = record({ maxPacketLength: 8 });
        expect(eight.d.push(wake).length).to.equal(1);
        expect(eight.problems).to.deep.equal([]);
        const seven = record({ maxPacketLength: 7 });
        expect(seven.d.push(wake)).to.deep.equal([]);
        expect(seven.problems).to.deep.equal(['malformed: packet longer than 7 bytes']);
        const six = record({ maxPacketLength: 6 });
        expect(six.d.push([...wake, ...wake])).to.deep.equal([]);
        expect(six.problems).to.deep.equal(['malformed: packet longer than 6 bytes', 'malformed: packet longer than 6 bytes']);
        expect(six.d.stats.malformedPackets).to.equal(2);
        // the default, 1024: 1024 bytes reach the checksum (1021 bytes of 01 sum to FD: checksum 02, not 01), 1025 do not
        const dflt = record();
        dflt.d.push([0x8d, ...new Array(1022).fill(0x01), 0xd8]);
        dflt.d.push([0x8d, ...new Array(1023).fill(0x01), 0xd8]);
        expect(dflt.problems).to.deep.equal(['checksum: bad checksum 0x1 (expected 0x2)', 'malformed: packet longer than 1024 bytes']);
    });

    it('a packet already broken is one problem, whatever bytes follow before its end', () => {
        // too long, then an invalid escape; an invalid escape, then another
        const { d, problems } = record({ maxPacketLength: 4 });
        d.push([0x8d, 1, 2, 3, 4, 0xab, 0x11, 0xd8]);
        const other = record();
        other.d.push([0x8d, 0xab, 0x11, 0xab, 0x12, 0xd8]);
        expect(problems).to.deep.equal(['malformed: packet longer than 4 bytes']);
        expect(other.problems).to.deep.equal(['malformed: invalid escaped byte 0x11']);
        expect(d.stats.malformedPackets + other.d.stats.malformedPackets).to.equal(2);
    });

    it('reset() forgets a partial packet; the counters stay', () => {
        const { d, problems } = record();
        d.push([0x01, ...wake.slice(0, 5)]);
        expect(d.pending).to.equal(true);
        d.reset();
        expect(d.pending).to.equal(false);
        // the rest of the cut packet is now garbage, the next packet decodes
        expect(d.push([...wake.slice(5), ...wake]).map((p) => p.commandId)).to.deep.equal([0x0d]);
        expect(problems).to.deep.equal(['garbage: 1 byte(s) outside a packet', 'garbage: 3 byte(s) outside a packet']);
        expect(d.stats.garbageBytes).to.equal(4);
    });
});

describe('SpheroSensorLayout: lengths, unknown bits and missing values', () => {
    it('four bytes per streamed component, main and extended masks', () => {
        // accelerometer x y z, speed, gyroscope x y z: 7 components
        const masks = { mask: SpheroSensorMask.ACCELEROMETER | SpheroSensorMask.SPEED, extendedMask: SpheroExtendedSensorMask.GYROSCOPE };
        expect(SpheroSensorLayout.payloadLength(masks)).to.equal(28);
        expect(SpheroSensorLayout.payloadLength({ mask: 0, extendedMask: 0 })).to.equal(0);
        expect(() => SpheroSensorLayout.decode(new Uint8Array(5), { mask: SpheroSensorMask.SPEED, extendedMask: 0 })).to.throw(
            SpheroProtocolError,
            'sensor payload has 5 bytes, masks 0x4/0x0 need 4',
        );
    });

    it('unknownBits keeps the bits no field of its own mask has', () => {
        // 0x1C00 and 0x0001 are no main field; 0x00400000 no extended one (0x02000000 is gyroscope x)
        expect(
            SpheroSensorLayout.unknownBits({ mask: 0x1c00 | 0x1 | SpheroSensorMask.CORE_TIME, extendedMask: 0x00400000 | 0x02000000 }),
        ).to.deep.equal({
            mask: 0x1c01,
            extendedMask: 0x00400000,
        });
        // a gyroscope bit in the main mask is quaternion x there: known
        expect(SpheroSensorLayout.unknownBits({ mask: 0x02000000, extendedMask: 0 })).to.deep.equal({ mask: 0, extendedMask: 0 });
        // every bit set: the main mask knows 0x03C7E27E, the extended one 0x03800000
        expect(SpheroSensorLayout.unknownBits({ mask: 0xffffffff, extendedMask: 0xffffffff })).to.deep.equal({
            mask: 0xfc381d81,
            extendedMask: 0xfc7fffff,
        });
    });

    it('encodes a group that is missing, null or not an object as zeros', () => {
        const masks = { mask: SpheroSensorMask.ACCELEROMETER | SpheroSensorMask.SPEED, extendedMask: 0 };
        const zeros = new Array(16).fill(0);
        expect(Array.from(SpheroSensorLayout.encode({}, masks))).to.deep.equal(zeros);
        expect(Array.from(SpheroSensorLayout.encode({ accelerometer: null as any }, masks))).to.deep.equal(zeros);
        // x given, y not a number, z missing; speed 1.5 = 0x3FC00000
        const bytes = SpheroSensorLayout.encode({ accelerometer: { x: 1, y: 'a' as any } as any, speed: 1.5 }, masks);
        expect(Array.from(bytes)).to.deep.equal([0x3f, 0x80, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x3f, 0xc0, 0, 0]);
    });
});

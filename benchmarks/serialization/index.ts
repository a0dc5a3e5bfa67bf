/**
 * Serialisation: serialise and deserialise a frame like the paper's benchmark frames (a source
 * object with a position, velocity and orientation), on this project's core and on the published
 * upstream @openhps/core@1.0.16 (alias "openhps-upstream"), side by side in one run.
 *
 *   npm run bench -- serialization [seconds-per-case]
 */
import * as ours from '@openhps/core';
import { machine, table, writeResult } from '../lib/report';

const upstream = require('openhps-upstream');

const SECONDS = Number(process.argv[2] ?? 1);

function makeFrame(lib: any): any {
    const object = new lib.DataObject('sphero');
    const position = new lib.Absolute3DPosition(12.5, -3.25, 0.5, lib.LengthUnit.CENTIMETER);
    position.velocity.linear = new lib.LinearVelocity(0.27, 0.36, 0.01);
    position.velocity.angular = new lib.AngularVelocity(-3.99, 0.23, -0.51);
    position.orientation = lib.Orientation.fromEuler({ yaw: 30, pitch: 5, roll: 2, unit: lib.AngleUnit.DEGREE });
    object.setPosition(position);
    return new lib.DataFrame(object);
}

function measure(fn: () => unknown): number {
    for (let i = 0; i < 2000; i++) fn(); // warm up
    let n = 0;
    const end = process.hrtime.bigint() + BigInt(Math.round(SECONDS * 1e9));
    const start = process.hrtime.bigint();
    let now = start;
    while (now < end) {
        for (let i = 0; i < 200; i++) fn();
        n += 200;
        now = process.hrtime.bigint();
    }
    return n / (Number(now - start) / 1e9);
}

function bench(lib: any) {
    const frame = makeFrame(lib);
    const json = lib.DataSerializer.serialize(frame);
    const bytes = Buffer.byteLength(JSON.stringify(json));
    const check = lib.DataSerializer.deserialize(json);
    const p = check.source.position.toVector3();
    if (Math.abs(p.x - 12.5) > 1e-12) throw new Error('round trip failed');
    const ser = measure(() => lib.DataSerializer.serialize(frame));
    const de = measure(() => lib.DataSerializer.deserialize(json));
    return { ser, de, bytes };
}

console.log(`serialization: a frame with a source object, position, velocity and orientation; ${SECONDS}s per case`);
console.log(`machine: ${machine()}`);
const a = bench(ours);
const b = bench(upstream);
console.log(
    table([
        ['implementation', 'serialize ops/s', 'deserialize ops/s', 'JSON bytes'],
        ['this project', a.ser, a.de, a.bytes],
        ['upstream 1.0.16', b.ser, b.de, b.bytes],
    ]),
);
console.log(`ratio (this project / upstream): serialize ${(a.ser / b.ser).toFixed(2)}x, deserialize ${(a.de / b.de).toFixed(2)}x`);
writeResult('serialization', { ours: a, upstream: b, ratio: { serialize: a.ser / b.ser, deserialize: a.de / b.de } });

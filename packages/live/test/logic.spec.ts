import { expect } from 'chai';
import {
    Absolute2DPosition,
    Absolute3DPosition,
    Accuracy1D,
    Accuracy2D,
    CallbackNode,
    CallbackSinkNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    LengthUnit,
    ModelBuilder,
    Orientation,
    PlaceholderNode,
    ProcessingNode,
    TrajectoryService,
    VirtualTimeService,
} from '@openhps/core';
import type { ReplayAnswer } from '../src';
import { FusionModel } from './helpers';
import { GraphLayout, ModelMonitor, NodeStatistics, SAMPLE_SIZE, TrackStore, boundedJSON, cut, positionSample, roundSamples, thin, toSamples } from '../src';

/**
 * Fast specs of live's logic (no server, no browser): the modules are called directly with
 * numbers worked out by hand.
 */

/** Flat samples from rows of [t, x, y, z, ax, ay, yaw]. */
const flat = (...rows: number[][]): number[] => rows.flat();
/** A sample row whose every field is derived from its time, so a wrong field or offset shows. */
const row = (t: number): number[] => [t, t + 0.1, t + 0.2, t + 0.3, t + 0.4, t + 0.5, t + 0.6];

describe('NodeStatistics.sample', () => {
    it('has no rate from a single point, then the rate between two points', () => {
        const s = new NodeStatistics();
        s.in = 3;
        s.out = 1;
        s.sample(1000, 10_000, 1000);
        expect([s.inRate, s.outRate]).to.deep.equal([0, 0]);
        s.in = 8;
        s.out = 3;
        s.sample(1500, 10_000, 1000);
        // (8 - 3) frames in 500 ms; (3 - 1) frames in 500 ms
        expect([s.inRate, s.outRate]).to.deep.equal([10, 4]);
    });

    it('measures from the oldest point within the window, not only the previous one', () => {
        const s = new NodeStatistics();
        const points: [number, number, number][] = [
            [1000, 3, 0],
            [1500, 8, 2],
            [2000, 10, 7],
        ];
        for (const [t, i, o] of points) {
            s.in = i;
            s.out = o;
            s.sample(t, 10_000, 1000);
        }
        // from t = 1000: (10 - 3) in, (7 - 0) out over 1 s
        expect([s.inRate, s.outRate]).to.deep.equal([7, 7]);
    });

    it('keeps a point exactly `window` old and drops older ones', () => {
        const s = new NodeStatistics();
        const rates: number[] = [];
        for (const [t, i] of [
            [1000, 0],
            [1250, 1],
            [1500, 4],
            [1750, 9],
        ]) {
            s.in = i;
            s.out = 2 * i;
            s.sample(t, 500, 1000);
            rates.push(s.inRate, s.outRate);
        }
        // 1250: from 1000, 1 in 250 ms; 1500: from 1000 (exactly 500 old), 4 in 500 ms;
        // 1750: from 1250 (1000 is 750 old), 8 in 500 ms
        expect(rates).to.deep.equal([0, 0, 4, 8, 8, 16, 16, 32]);
    });

    it('measures from the previous point when the one before is out of the window', () => {
        const s = new NodeStatistics();
        for (const [t, i] of [
            [1000, 0],
            [2000, 3],
            [3000, 10],
        ]) {
            s.in = i;
            s.sample(t, 500, 1000);
        }
        // from 2000 (1000 is 2000 old): 7 in 1 s
        expect(s.inRate).to.equal(7);
    });

    it('keeps the last rates when no model time passed', () => {
        const s = new NodeStatistics();
        s.sample(1000, 500, 1000);
        s.in = 5;
        s.out = 5;
        s.sample(1000, 500, 1000);
        expect([s.inRate, s.outRate]).to.deep.equal([0, 0]);
        s.in = 6;
        s.sample(1100, 500, 1000);
        expect([s.inRate, s.outRate]).to.deep.equal([60, 50]);
        s.in = 9;
        s.sample(1100, 500, 1000);
        expect([s.inRate, s.outRate]).to.deep.equal([90, 50]);
    });

    it('wraps its ring of 64 points', () => {
        const s = new NodeStatistics();
        const rates: number[] = [];
        for (let k = 0; k < 150; k++) {
            s.in = k * k;
            s.out = k;
            s.sample(1000 + 100 * k, 1000, 1000);
            rates.push(s.inRate);
        }
        // at k >= 10 the window starts at k - 10: (k² - (k - 10)²) / 1 s = 20k - 100
        expect(rates.slice(60, 70)).to.deep.equal([1100, 1120, 1140, 1160, 1180, 1200, 1220, 1240, 1260, 1280]);
        expect(rates[149]).to.equal(20 * 149 - 100);
        expect(s.outRate).to.equal(10);
        // a window longer than the ring: the oldest of the 64 kept points
        const w = new NodeStatistics();
        for (let k = 0; k < 100; k++) {
            w.in = 2 * k;
            w.sample(1000 + 100 * k, 1e9, 1000);
        }
        // from k = 36 to k = 99: 126 frames over 6.3 s
        expect(w.inRate).to.be.closeTo(20, 1e-9);
        expect(w.inRate).to.equal((126 * 1000) / 6300);
    });
});

describe('boundedJSON', () => {
    it('keeps strings of 1024 characters and cuts longer ones to 64 with a note', () => {
        const kept = 'a'.repeat(1024);
        expect(boundedJSON({ s: kept }, 1e6)).to.equal(`{"s":"${kept}"}`);
        const long = 'b'.repeat(32) + 'c'.repeat(993);
        expect(boundedJSON({ s: long }, 1e6)).to.equal(`{"s":"${'b'.repeat(32)}${'c'.repeat(32)}... (961 characters left out)"}`);
    });

    it('keeps arrays of 256 items and cuts longer ones to 16 with a note', () => {
        const kept = Array.from({ length: 256 }, (_, i) => i);
        expect(boundedJSON([kept], 1e6)).to.equal(`[[${kept.join(',')}]]`);
        const long = Array.from({ length: 257 }, (_, i) => i);
        expect(boundedJSON({ a: long }, 1e6)).to.equal(`{"a":[0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,"... (241 items left out)"]}`);
        expect(JSON.parse(boundedJSON({ a: new Array(1000).fill('x'.repeat(2000)) }, 1e6)).a).to.have.length(17);
    });

    it('is exactly maxChars long at most', () => {
        expect(boundedJSON({ a: 12345 }, 11)).to.equal('{"a":12345}');
        expect(() => boundedJSON({ a: 123456 }, 11)).to.throw(RangeError, 'its JSON has 12 characters, more than the 11 a page is sent');
    });

    it('is "null" for what JSON has no text for', () => {
        expect(boundedJSON(undefined, 4)).to.equal('null');
        expect(boundedJSON(() => 1, 4)).to.equal('null');
        expect(boundedJSON(null, 4)).to.equal('null');
    });
});

class FooWorkerNode extends ProcessingNode<any, any> {
    public process(frame: any): any {
        return frame;
    }
}
class RemoteThing extends ProcessingNode<any, any> {
    public process(frame: any): any {
        return frame;
    }
}

describe('GraphLayout', () => {
    it('lays out a chain left to right with boxes sized by their names', () => {
        const source = new CallbackSourceNode(() => undefined, { name: 'camera' });
        const long = new CallbackNode(undefined, undefined, { name: 'n'.repeat(50) });
        const mid = new CallbackNode(undefined, undefined, { name: 'x'.repeat(30) });
        const sink = new CallbackSinkNode(() => undefined);
        const g = GraphLayout.layout([source, long, mid, sink], [
            [0, 1],
            [1, 2],
            [2, 3],
        ]);
        // widths: at least 150; 7 px a character (40 at most) + 24
        expect(g.nodes.map((n) => n.width)).to.deep.equal([150, 40 * 7 + 24, 30 * 7 + 24, 150]);
        expect(g.nodes.map((n) => n.height)).to.deep.equal([62, 62, 62, 62]);
        expect(g.nodes.map((n) => n.label)).to.deep.equal(['camera', 'n'.repeat(50), 'x'.repeat(30), 'CallbackSinkNode']);
        expect(g.nodes.map((n) => n.kind)).to.deep.equal(['source', 'processing', 'processing', 'sink']);
        // left to right from margin 6, ranks 34 apart, centres on one line
        const x0 = 6 + 75;
        const x1 = 6 + 150 + 34 + 152;
        const x2 = 6 + 150 + 34 + 304 + 34 + 117;
        const x3 = 6 + 150 + 34 + 304 + 34 + 234 + 34 + 75;
        expect(g.nodes.map((n) => [n.x, n.y])).to.deep.equal([
            [x0, 37],
            [x1, 37],
            [x2, 37],
            [x3, 37],
        ]);
        expect(g.width).to.equal(6 + 150 + 34 + 304 + 34 + 234 + 34 + 150 + 6);
        expect(g.height).to.equal(6 + 62 + 6);
        // each edge from the right side of one box to the left side of the next
        expect(g.edges.map((e) => [e.from, e.to, e.points[0], e.points[e.points.length - 1]])).to.deep.equal([
            [0, 1, [x0 + 75, 37], [x1 - 152, 37]],
            [1, 2, [x1 + 152, 37], [x2 - 117, 37]],
            [2, 3, [x2 + 117, 37], [x3 - 75, 37]],
        ]);
    });

    it('names the kind of every node', () => {
        const kinds = [
            new CallbackSourceNode(() => undefined),
            new CallbackSinkNode(() => undefined),
            new PlaceholderNode('later'),
            new FooWorkerNode(),
            new RemoteThing(),
            new CallbackNode(),
        ].map((n) => GraphLayout.kind(n));
        expect(kinds).to.deep.equal(['source', 'sink', 'name', 'worker', 'remote', 'processing']);
    });
});

describe('samples', () => {
    it('positionSample writes t, x, y, z in metres, the accuracy in metres and the yaw, at an offset', () => {
        const p = new Absolute3DPosition(1500, -250, 20, LengthUnit.MILLIMETER);
        p.timestamp = 1234;
        p.accuracy = new Accuracy2D(20, 50, LengthUnit.CENTIMETER);
        // yaw of (x, y, z, w) = (0.7, 0.1, 0.1, 0.7): atan2(2 (wz + xy), 1 - 2 (y² + z²)) = atan2(0.28, 0.96)
        p.orientation = new Orientation(0.7, 0.1, 0.1, 0.7);
        const out = positionSample(p, 99, new Array(14).fill(-1), 7);
        expect(out.slice(0, 7)).to.deep.equal([-1, -1, -1, -1, -1, -1, -1]);
        expect(out.slice(7, 13)).to.deep.equal([1234, 1.5, -0.25, 0.02, 0.2, 0.5]);
        expect(out[13]).to.be.closeTo(Math.atan2(7, 24), 1e-12);
        expect(out).to.have.length(14);
    });

    it('positionSample converts an accuracy in its own unit, takes the position unit for a number and NaN without an orientation', () => {
        const p = new Absolute2DPosition(3, 4, LengthUnit.CENTIMETER);
        p.accuracy = new Accuracy1D(30, LengthUnit.MILLIMETER);
        const q = new Absolute2DPosition(3, 4, LengthUnit.CENTIMETER);
        q.accuracy = 200;
        q.timestamp = 5;
        const out = new Float64Array(14);
        positionSample(q, 77, out, 0);
        expect(Array.from(out.slice(0, 7))).to.deep.equal([5, 0.03, 0.04, 0, 2, 2, NaN]);
        p.timestamp = 8;
        positionSample(p, 77, out, 7);
        expect(Array.from(out.slice(7))).to.deep.equal([8, 0.03, 0.04, 0, 0.03, 0.03, NaN]);
    });

    it('positionSample takes `now` for a position without a timestamp, and leaves it without one', () => {
        const p = new Absolute2DPosition(1, 2);
        expect(p.hasTimestamp).to.equal(false);
        expect(positionSample(p, 77, [] as number[], 0)[0]).to.equal(77);
        expect(p.hasTimestamp).to.equal(false);
    });

    it('positionSample converts an accuracy in a unit it has not seen before', () => {
        // an anonymous unit is a new object each time: the cache of metres per unit misses
        const span = new LengthUnit(undefined, { baseName: 'length', definitions: [{ magnitude: 20, unit: LengthUnit.CENTIMETER }] });
        const p = new Absolute2DPosition(1, 2);
        p.timestamp = 1;
        p.accuracy = new Accuracy1D(3, span);
        const out = positionSample(p, 0, [] as number[], 0);
        expect(out.slice(0, 4)).to.deep.equal([1, 1, 2, 0]);
        expect(out[4]).to.be.closeTo(0.6, 1e-12);
        expect(out[5]).to.be.closeTo(0.6, 1e-12);
    });

    it('toSamples flattens positions', () => {
        const a = new Absolute2DPosition(1, 2);
        a.timestamp = 10;
        a.accuracy = 3;
        const b = new Absolute2DPosition(4, 5);
        b.timestamp = 20;
        b.accuracy = 6;
        expect(toSamples([a, b])).to.deep.equal([10, 1, 2, 0, 3, 3, NaN, 20, 4, 5, 0, 6, 6, NaN]);
        expect(toSamples([])).to.deep.equal([]);
    });

    it('cut keeps the samples with start <= t <= end', () => {
        const s = flat(row(1), row(2), row(3), row(4), row(5));
        expect(cut(s, 2, 4)).to.deep.equal(flat(row(2), row(3), row(4)));
        expect(cut(s, 0, 1)).to.deep.equal(row(1));
        expect(cut(s, 5, 9)).to.deep.equal(row(5));
        expect(cut(s, 6, 9)).to.deep.equal([]);
    });

    it('thin keeps evenly spread samples and always the last', () => {
        const s = flat(row(0), row(1), row(2), row(3), row(4));
        expect(thin(s, 5)).to.equal(s);
        expect(thin(s, 9)).to.equal(s);
        expect(thin(s, 3)).to.deep.equal(flat(row(0), row(2), row(4)));
        expect(thin(s, 2)).to.deep.equal(flat(row(0), row(4)));
        expect(thin(s, 1)).to.deep.equal(row(4));
        expect(thin(s, 4)).to.deep.equal(flat(row(0), row(1), row(3), row(4)));
    });

    it('roundSamples rounds x..ay to 1e-5 and the yaw to 1e-4, and keeps times', () => {
        const s = flat([1.0000049, 1.234564, 2.000004, -3.000006, 0.123456789, 9.999999, 0.12344], [7.7777777, 0.000005, 1e-6, 5.5, 6.6, 7.7, -1.23456]);
        expect(roundSamples(s)).to.equal(s);
        expect(s).to.deep.equal([1.0000049, 1.23456, 2, -3.00001, 0.12346, 10, 0.1234, 7.7777777, 0.00001, 0, 5.5, 6.6, 7.7, -1.2346]);
        // the yaw is rounded once, to 1e-4 (not first to 1e-5): 0.12344999 is 0.1234
        expect(roundSamples([0, 0, 0, 0, 0, 0, 0.12344999])[6]).to.equal(0.1234);
    });
});

describe('TrackStore (logic)', () => {
    const store = (capacity: number, times: number[]): TrackStore => {
        const s = new TrackStore(capacity, 4);
        const id = s.id('u', 'src', 'o', undefined, true);
        for (const t of times) s.append(id, row(t));
        return s;
    };

    it('range thins evenly and keeps the newest', () => {
        const s = store(8, [10, 20, 30, 40, 50, 60]);
        expect(s.range(0, 20, 60, 3)).to.deep.equal(flat(row(20), row(40), row(60)));
        expect(s.range(0, 20, 60, 1)).to.deep.equal(row(60));
        expect(s.range(0, 0, 100, 6)).to.deep.equal(flat(row(10), row(20), row(30), row(40), row(50), row(60)));
        expect(s.range(0, 0, 100, 2)).to.deep.equal(flat(row(10), row(60)));
        expect(s.range(0, 35, 45, 1)).to.deep.equal(row(40));
        expect(s.range(0, 61, 100, 3)).to.deep.equal([]);
    });

    it('range reads a ring that wrapped', () => {
        const s = store(4, [10, 20, 30, 40, 50, 60]);
        expect(s.range(0, 0, 100, 4)).to.deep.equal(flat(row(30), row(40), row(50), row(60)));
        expect(s.range(0, 0, 100, 3)).to.deep.equal(flat(row(30), row(50), row(60)));
    });

    it('span covers the kept samples of the tracks that have any', () => {
        const s = store(4, [10, 20, 30]);
        s.id('u', 'src', 'empty', undefined, false);
        expect(s.span()).to.deep.equal([10, 30]);
        const w = store(4, [10, 20, 30, 40, 50, 60]);
        w.id('v', 'src', 'empty', undefined, false);
        expect(w.span()).to.deep.equal([30, 60]);
        expect(new TrackStore(4, 4).span()).to.deep.equal([Infinity, -Infinity]);
    });
});

describe('ModelMonitor (logic)', () => {
    const ball = (uid: string, x: number, t: number): DataObject => {
        const p = new Absolute2DPosition(x, 0);
        p.timestamp = t;
        return new DataObject(uid).setPosition(p);
    };

    it('rates over the rateWindow option, over one second by default, and none after the end', async () => {
        const time = new VirtualTimeService();
        const f = await FusionModel.build(time);
        const short = new ModelMonitor(f.model, { rateWindow: 250 });
        const plain = new ModelMonitor(f.model);
        const camera = f.model.findNodeByName('camera')!;
        const i = short.nodes.indexOf(camera);
        // k + 1 frames at step k: (k + 1)(k + 2) / 2 frames in by t = 100 (k + 1)
        for (let k = 0; k < 15; k++) {
            for (let n = 0; n <= k; n++) await camera.push(FusionModel.frame(k, time.now()));
            await time.advance(100);
            short.sample();
            plain.sample();
        }
        expect(short.statistics[i].in).to.equal(120);
        // t = 1500: from t = 1300 (91 in) for the short window, from t = 500 (15 in) for one second
        expect(short.statistics[i].inRate).to.equal(((120 - 91) * 1000) / 200);
        expect(plain.statistics[i].inRate).to.equal(((120 - 15) * 1000) / 1000);
        await time.advance(500);
        await f.model.destroy();
        expect(plain.running).to.equal(false);
        plain.sample();
        expect(plain.statistics[i].inRate).to.equal(105);
        short.detach();
    });

    it('throughCount, lastFrame past the last node, and a frame too large for maxFrameBytes', async () => {
        const time = new VirtualTimeService();
        const f = await FusionModel.build(time);
        const monitor = new ModelMonitor(f.model, { maxFrameBytes: 50 });
        const fusion = monitor.nodes.findIndex((n) => n.name === 'fusion');
        expect(monitor.throughCount(fusion)).to.equal(0);
        await f.step(1, 0);
        expect(monitor.throughCount(fusion)).to.equal(2);
        expect(monitor.lastFrame(monitor.nodes.length)).to.equal(undefined);
        const m = monitor.lastFrame(fusion)!;
        expect(m.json).to.equal(undefined);
        expect(m.error).to.match(/^the frame could not be serialised: its JSON has \d+ characters, more than the 50 a page is sent$/);
        expect([m.node, m.count, m.t]).to.deep.equal([monitor.nodes[fusion].uid, 2, 0]);
        monitor.detach();
        await f.model.destroy();
    });

    it('without a TrajectoryService replays the kept history, also after the end', async () => {
        const time = new VirtualTimeService();
        const f = await FusionModel.build(time, undefined, false);
        const monitor = new ModelMonitor(f.model);
        for (let k = 0; k < 3; k++) {
            await f.step(k, time.now());
            await time.advance(100);
        }
        const sink = monitor.tracks.tracks.find((t) => t.output)!.id;
        const live = await monitor.replay(-Infinity, Infinity, 100);
        expect(live.fromTrajectoryService).to.equal(false);
        expect(live.tracks[sink].samples.filter((_, k) => k % SAMPLE_SIZE === 0)).to.deep.equal([0, 0, 100, 100, 200, 200]);
        await f.model.destroy();
        const after = await monitor.replay(-Infinity, Infinity, 100);
        expect(after.fromTrajectoryService).to.equal(false);
        expect(after.tracks).to.deep.equal(live.tracks);
    });

    it('a TrajectoryService with no positions, or one that fails at the end, leaves the replay to the kept history', async () => {
        class Empty extends TrajectoryService {
            public async findTrajectory(_uid: string, start?: number): Promise<any[]> {
                if (start === undefined) throw new Error('the driver is gone');
                return [];
            }
        }
        const time = new VirtualTimeService();
        const model = await ModelBuilder.create()
            .addService(time, new Empty())
            .from('in')
            .to(new CallbackSinkNode(() => undefined, { name: 'sink' }))
            .build();
        const monitor = new ModelMonitor(model);
        for (let k = 0; k < 3; k++) {
            await model.findNodeByName('in')!.push(new DataFrame(ball('b', k, 10 * k)));
        }
        const sink = monitor.tracks.tracks.find((t) => t.output)!.id;
        const times = (a: ReplayAnswer) => a.tracks[sink].samples.filter((_, k) => k % SAMPLE_SIZE === 0);
        const live = await monitor.replay(-Infinity, Infinity, 100);
        expect(live.fromTrajectoryService).to.equal(true);
        expect(times(live)).to.deep.equal([0, 10, 20]);
        await model.destroy();
        const after = await monitor.replay(-Infinity, Infinity, 100);
        expect(after.fromTrajectoryService).to.equal(true);
        expect(times(after)).to.deep.equal([0, 10, 20]);
    });

    it('after the end replays a sink from the TrajectoryService beyond the kept history', async () => {
        const time = new VirtualTimeService();
        const f = await FusionModel.build(time);
        const monitor = new ModelMonitor(f.model, { historySize: 2 });
        for (let k = 0; k < 6; k++) {
            await f.step(k, 100 * k);
            await time.advance(100);
        }
        await f.model.destroy();
        const sink = monitor.tracks.tracks.find((t) => t.output)!.id;
        const after = await monitor.replay(-Infinity, Infinity, 100);
        expect(after.tracks[sink].samples.filter((_, k) => k % SAMPLE_SIZE === 0)).to.deep.equal([0, 100, 200, 300, 400, 500]);
    });

    it('sources by uid; fusion inputs that are not the model inlets', async () => {
        const time = new VirtualTimeService();
        const fusion = new CallbackNode((fr) => fr, undefined, { name: 'fusion' });
        const model = await ModelBuilder.create()
            .addService(time)
            .from('a')
            .via(new CallbackNode((fr) => fr, undefined, { name: 'pa' }))
            .to(fusion)
            .from('b')
            .via(new CallbackNode((fr) => fr, undefined, { name: 'pb' }))
            .to(fusion)
            .from(fusion)
            .to(new CallbackSinkNode(() => undefined, { name: 'sink' }))
            .build();
        const byUid = new ModelMonitor(model, { sources: [fusion.uid] });
        const auto = new ModelMonitor(model);
        await model.findNodeByName('a')!.push(new DataFrame(ball('b1', 1, 5)));
        await model.findNodeByName('b')!.push(new DataFrame(ball('b2', 2, 6)));
        expect(byUid.tracks.tracks.map((t) => `${t.source}/${t.object}`)).to.deep.equal(['fusion/b1', 'fusion/b2']);
        expect(auto.tracks.tracks.map((t) => `${t.source}/${t.object}`)).to.have.members(['pa/b1', 'pb/b2', 'sink/b1', 'sink/b2']);
        byUid.detach();
        auto.detach();
        await model.destroy();
    });

    it('maxTracks: one "track" event per new track, further objects refused and counted', async () => {
        const time = new VirtualTimeService();
        const f = await FusionModel.build(time);
        const monitor = new ModelMonitor(f.model, { maxTracks: 1, sources: ['camera'] });
        const events: unknown[] = [];
        monitor.on('track', (t) => events.push(t));
        const camera = f.model.findNodeByName('camera')!;
        for (let k = 0; k < 2; k++) {
            const frame = new DataFrame(ball('first', k, k));
            frame.addObject(ball('second', k, k));
            await camera.push(frame);
        }
        expect(monitor.tracks.tracks.map((t) => t.object)).to.deep.equal(['first']);
        expect(events).to.deep.equal([monitor.tracks.tracks[0]]);
        expect(monitor.tracks.refused).to.equal(2);
        expect(monitor.tracks.total(0)).to.equal(2);
        monitor.detach();
        await f.model.destroy();
    });

    it('counts a frame out once however many nodes it goes to; an array of frames as each', async () => {
        const time = new VirtualTimeService();
        const model = await ModelBuilder.create()
            .addService(time)
            .from('in')
            .to(new CallbackSinkNode(() => undefined, { name: 's1' }), new CallbackSinkNode(() => undefined, { name: 's2' }))
            .build();
        const monitor = new ModelMonitor(model);
        const inlet = model.findNodeByName('in')!;
        await inlet.push(new DataFrame(ball('x', 1, 1)));
        await inlet.push([new DataFrame(ball('x', 2, 2)), new DataFrame(ball('x', 3, 3))]);
        const i = monitor.nodes.indexOf(inlet);
        expect([monitor.statistics[i].in, monitor.statistics[i].out]).to.deep.equal([3, 3]);
        expect(monitor.edgeCounts.filter((_, e) => monitor.edges[e][0] === i)).to.deep.equal([3, 3]);
        const track = monitor.tracks.tracks.find((t) => t.source === 'in')!.id;
        expect(monitor.tracks.since(track, 0, 10).samples.filter((_, k) => k % SAMPLE_SIZE === 0)).to.deep.equal([1, 2, 3]);
        monitor.detach();
        await model.destroy();
    });

    it('after the end replays a sink tracked alone (sources: the sink) from the TrajectoryService', async () => {
        const time = new VirtualTimeService();
        const f = await FusionModel.build(time);
        const monitor = new ModelMonitor(f.model, { historySize: 2, sources: ['sink'] });
        for (let k = 0; k < 4; k++) {
            await f.step(k, 100 * k);
            await time.advance(100);
        }
        expect(monitor.tracks.tracks.map((t) => `${t.source}/${t.object}/${t.output}`)).to.deep.equal(['sink/ball/true']);
        await f.model.destroy();
        const after = await monitor.replay(-Infinity, Infinity, 100);
        expect(after.tracks[0].samples.filter((_, k) => k % SAMPLE_SIZE === 0)).to.deep.equal([0, 100, 200, 300]);
    });

    it('a node that is not connected is not tracked as a source', async () => {
        const time = new VirtualTimeService();
        const alone = new CallbackNode((fr) => fr, undefined, { name: 'alone' });
        const model = await ModelBuilder.create().addService(time).from('in').to().addNode(alone).build();
        const monitor = new ModelMonitor(model);
        await alone.push(new DataFrame(ball('y', 1, 1)));
        await model.findNodeByName('in')!.push(new DataFrame(ball('x', 2, 2)));
        expect(monitor.statistics[monitor.nodes.indexOf(alone)].in).to.equal(1);
        expect(monitor.tracks.tracks.map((t) => `${t.source}/${t.object}`)).to.deep.equal(['in/x', '__outlet__/x']);
        monitor.detach();
        await model.destroy();
    });
});

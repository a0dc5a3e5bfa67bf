import { expect } from 'chai';
import {
    CallbackSinkNode,
    DataFrame,
    DataObject,
    EMAFilterNode,
    HPFilterNode,
    InvalidValueError,
    LPFilterNode,
    Model,
    ModelBuilder,
    Node,
    NodeData,
    NodeDataService,
    PositionKalmanFilterNode,
    PropertyModifier,
    PropertySelector,
    RelativeDistance,
    RelativePosition,
    RelativePositionFilter,
    ServiceNotFoundError,
    SMAFilterNode,
    VelocityCalculationNode,
} from '../../src';

/**
 * Feed the values one frame each (object 'obj', key 'x') through a filter made by `make`; the
 * values its modifier wrote (undefined where it wrote none) and the node data stored at the end.
 */
async function feed(
    make: (selector: PropertySelector, modifier: PropertyModifier) => Node<any, any>,
    values: unknown[],
): Promise<{ written: (number | undefined)[]; stored: unknown }> {
    const written: (number | undefined)[] = [];
    let i = 0;
    const node = make(
        () => (values[i] === 'none' ? [] : [{ key: 'x', value: values[i] as number }]),
        (key, value) => {
            expect(key).to.equal('x');
            written[i] = value;
        },
    );
    const model = await ModelBuilder.create().from().via(node).to().build();
    for (; i < values.length; i++) {
        written[i] = undefined;
        await model.push(new DataFrame(new DataObject('obj')));
        await model.whenIdle();
    }
    const stored = await model.findDataService<NodeDataService>(NodeData)!.findData(node.uid, 'obj');
    await model.destroy();
    return { written, stored };
}

describe('property filters in detail', () => {
    it('option errors name the bad value', () => {
        const sel: PropertySelector = () => [];
        const mod: PropertyModifier = () => undefined;
        for (const alpha of [0, -0.5, 1.5, NaN])
            expect(() => new EMAFilterNode(sel, mod, { alpha }), String(alpha)).to.throw(
                InvalidValueError,
                `EMA alpha must be in (0, 1] (got ${alpha})`,
            );
        for (const taps of [0, -1, 2.5])
            expect(() => new SMAFilterNode(sel, mod, { taps }), String(taps)).to.throw(
                InvalidValueError,
                `SMA taps must be a positive integer (got ${taps})`,
            );
        for (const [cutOff, sampleRate] of [
            [0, 10],
            [1, 0],
            [1, -10],
            [NaN, 10],
        ]) {
            const message = `cutOff and sampleRate must be positive (got ${cutOff}, ${sampleRate})`;
            expect(() => new LPFilterNode(sel, mod, { cutOff, sampleRate }), message).to.throw(InvalidValueError, message);
            expect(() => new HPFilterNode(sel, mod, { cutOff, sampleRate }), message).to.throw(InvalidValueError, message);
        }
    });

    it('the boundaries: EMA alpha 1 and SMA taps 1 pass the values through', async () => {
        const xs = [3, -1, 4, 1.5];
        expect((await feed((s, m) => new EMAFilterNode(s, m, { alpha: 1 }), xs)).written).to.eql(xs);
        expect((await feed((s, m) => new SMAFilterNode(s, m, { taps: 1 }), xs)).written).to.eql(xs);
    });

    it('first-order low- and high-pass step responses: 1 - (1 - a)^n and b^n', async () => {
        // cutOff 1/(2π) Hz gives RC = 1 s; at 1 Hz, dt = 1 s, so a = dt / (RC + dt) = 1/2 and b = RC / (RC + dt) = 1/2
        const options = { cutOff: 1 / (2 * Math.PI), sampleRate: 1 };
        const step = [0, 1, 1, 1, 1];
        const lp = (await feed((s, m) => new LPFilterNode(s, m, options), step)).written;
        const hp = (await feed((s, m) => new HPFilterNode(s, m, options), step)).written;
        [0, 0.5, 0.75, 0.875, 0.9375].forEach((y, n) => expect(lp[n], `low-pass ${n}`).to.be.closeTo(y, 1e-12));
        [0, 0.5, 0.25, 0.125, 0.0625].forEach((y, n) => expect(hp[n], `high-pass ${n}`).to.be.closeTo(y, 1e-12));
        // 10 Hz at 100 Hz: RC = 1/(20π) s, a = 0.01 / (RC + 0.01) = π / (5 + π)
        const fast = (await feed((s, m) => new LPFilterNode(s, m, { cutOff: 10, sampleRate: 100 }), [0, 1])).written;
        expect(fast[1]).to.be.closeTo(Math.PI / (5 + Math.PI), 1e-12);
    });

    it('values that are not finite numbers are skipped: not written, not in the state; nothing selected, nothing stored', async () => {
        const sma = await feed((s, m) => new SMAFilterNode(s, m, { taps: 3 }), [2, NaN, Infinity, '7', 4]);
        expect(sma.written).to.eql([2, undefined, undefined, undefined, 3]); // (2 + 4) / 2
        expect(sma.stored).to.eql({ x: [2, 4] });
        const none = await feed((s, m) => new SMAFilterNode(s, m), ['none', NaN]);
        expect(none.written).to.eql([undefined, undefined]);
        expect(none.stored).to.equal(undefined);
    });
});

describe('RelativePositionFilter in detail', () => {
    /** Distances from object 'tag' to the references, each [reference, value, timestamp]; the values that come out per frame. */
    async function distances(filter: RelativePositionFilter, frames: [string, number, number][][]) {
        const out: [string, number][][] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(filter)
            .to(
                new CallbackSinkNode(
                    (f) => void out.push(f.source!.getRelativePositions().map((r: RelativePosition) => [r.referenceObjectUID, r.referenceValue])),
                ),
            )
            .build();
        for (const list of frames) {
            const o = new DataObject('tag');
            for (const [ref, value, t] of list) {
                const r = new RelativeDistance(ref, value);
                r.timestamp = t;
                o.addRelativePosition(r);
            }
            await model.push(new DataFrame(o));
            await model.whenIdle();
        }
        const stored = await model.findDataService<NodeDataService>(NodeData)!.findData(filter.uid, 'tag');
        await model.destroy();
        return { out, stored };
    }

    it('option errors', () => {
        expect(() => new RelativePositionFilter(undefined as any)).to.throw(
            InvalidValueError,
            'RelativePositionFilter needs a RelativePosition class as its first argument',
        );
        expect(() => new RelativePositionFilter(RelativeDistance, { minValue: 0, maxValue: -1 })).to.throw(
            InvalidValueError,
            'minValue 0 is above maxValue -1',
        );
        for (const maxTimeDifference of [-1, NaN])
            expect(() => new RelativePositionFilter(RelativeDistance, { maxTimeDifference })).to.throw(
                InvalidValueError,
                `maxTimeDifference must be >= 0, got ${maxTimeDifference}`,
            );
        expect(() => new RelativePositionFilter(RelativeDistance, { minValue: 5, maxValue: 5, maxTimeDifference: 0 })).to.not.throw();
    });

    it('keeps every value by default and the values at the bounds; drops those beyond', async () => {
        const all = await distances(new RelativePositionFilter(RelativeDistance), [
            [
                ['a', -1e9, 0],
                ['b', 1e9, 0],
            ],
        ]);
        expect(all.out).to.eql([
            [
                ['a', -1e9],
                ['b', 1e9],
            ],
        ]);
        const bounded = await distances(new RelativePositionFilter(RelativeDistance, { minValue: 1, maxValue: 5 }), [
            [
                ['lo', 1, 0],
                ['hi', 5, 0],
                ['under', 0.999, 0],
                ['over', 5.001, 0],
            ],
        ]);
        expect(bounded.out).to.eql([
            [
                ['lo', 1],
                ['hi', 5],
            ],
        ]);
    });

    it('a value that is not a finite number is left alone and does not enter the state; no relative positions, no state', async () => {
        const { out } = await distances(new RelativePositionFilter(RelativeDistance, { minValue: 0, maxValue: 100 }), [
            [['a', NaN, 0]],
            [['a', 10, 100]],
        ]);
        expect(out[0][0][0]).to.equal('a');
        expect(Number.isNaN(out[0][0][1])).to.equal(true);
        expect(out[1]).to.eql([['a', 10]]); // a fresh filter starts at the measurement
        const nothing = await distances(new RelativePositionFilter(RelativeDistance), [[]]);
        expect(nothing.out).to.eql([[]]);
        expect(nothing.stored).to.equal(undefined);
    });

    it('a gap of exactly maxTimeDifference continues the filter, a longer one restarts it', async () => {
        // R = Q = 1: x0 = 10 with P0 = 1; the next step predicts P = 2, K = 2/3: x = 10 + (2/3) 10
        const { out, stored } = await distances(new RelativePositionFilter(RelativeDistance, { maxTimeDifference: 1000 }), [
            [['a', 10, 5000]],
            [['a', 20, 6000]],
            [['a', 40, 7001]],
        ]);
        expect(out[1][0][1]).to.be.closeTo(10 + 20 / 3, 1e-12);
        expect(out[2]).to.eql([['a', 40]]);
        expect(stored).to.eql({ a: { x: 40, cov: 1, t: 7001 } });
    });
});

describe('nodes that keep state per object need a NodeDataService', () => {
    it('say so when they are built into a model without one', async () => {
        const nodes: [Node<any, any>, string][] = [
            [
                new SMAFilterNode(
                    () => [],
                    () => undefined,
                ),
                'SMAFilterNode needs a NodeDataService',
            ],
            [new RelativePositionFilter(RelativeDistance), 'RelativePositionFilter needs a NodeDataService'],
            [new PositionKalmanFilterNode(), 'PositionKalmanFilterNode needs a NodeDataService'],
            [new VelocityCalculationNode(), 'VelocityCalculationNode needs a NodeDataService'],
        ];
        for (const [node, message] of nodes) {
            // ModelBuilder always adds one: a bare model stands in for one built without
            node.model = new Model();
            await expect(node.emitAsync('build'), message).to.be.rejectedWith(ServiceNotFoundError, message);
        }
    });
});

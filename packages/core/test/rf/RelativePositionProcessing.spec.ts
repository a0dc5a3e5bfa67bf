import { expect } from 'chai';
import {
    Absolute2DPosition,
    AngleUnit,
    CellIdentificationNode,
    DataFrame,
    DataObject,
    LengthUnit,
    ModelBuilder,
    RelativeAngle,
    RelativeDistance,
    RelativePosition,
    RelativePositionProcessing,
    RelativeRSSI,
    Unit,
    CallbackSinkNode,
} from '../../src';
import { harness } from './helpers';

/** A node that exposes the protected helpers of the base class. */
class ProbeNode extends RelativePositionProcessing {
    public async processObject(object: DataObject): Promise<DataObject> {
        return object;
    }

    public references(frame: DataFrame, uids: string[], requirePosition?: boolean): Promise<Map<string, DataObject>> {
        return this.findReferences(frame, uids, requirePosition);
    }

    public warn(cause: string, message: string): void {
        this.warnOnce(cause, message);
    }

    public static accuracy(relative: RelativePosition, unit: Unit): number {
        return RelativePositionProcessing.accuracyOf(relative, unit);
    }
}

function beacon(uid: string, x: number, y: number): DataObject {
    return new DataObject(uid).setPosition(new Absolute2DPosition(x, y));
}

describe('RelativePositionProcessing (the base of the RF nodes)', () => {
    describe('the default object filter', () => {
        it('a source without relative positions: the frame objects that have some are processed, not the source', async () => {
            const { push, warnings } = await harness(new CellIdentificationNode());
            const scanner = new DataObject('scanner');
            const phone = new DataObject('phone');
            phone.addRelativePosition(new RelativeRSSI('a', -60));
            const frame = new DataFrame(scanner);
            frame.addObject(phone).addObject(beacon('a', 2, 3));
            const out = (await push(frame))!;
            expect(out.source!.getPosition()).to.equal(undefined);
            const p = out.getObjectByUID('phone')!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([2, 3]);
            // the beacon (no relative positions) was not processed: no warning about it
            expect(warnings).to.deep.equal([]);
        });

        it('a source with relative positions: only the source is processed', async () => {
            const { push } = await harness(new CellIdentificationNode());
            const source = new DataObject('phone');
            source.addRelativePosition(new RelativeRSSI('a', -60));
            const other = new DataObject('tag');
            other.addRelativePosition(new RelativeRSSI('b', -60));
            const frame = new DataFrame(source);
            frame
                .addObject(other)
                .addObject(beacon('a', 2, 3))
                .addObject(beacon('b', 7, 1));
            const out = (await push(frame))!;
            const p = out.source!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([2, 3]);
            expect(out.getObjectByUID('tag')!.getPosition()).to.equal(undefined);
        });

        it('a frame without a source: the objects with relative positions are processed', async () => {
            const { push } = await harness(new CellIdentificationNode());
            const phone = new DataObject('phone');
            phone.addRelativePosition(new RelativeRSSI('a', -60));
            const frame = new DataFrame();
            frame.addObject(phone).addObject(beacon('a', 2, 3));
            const out = (await push(frame))!;
            const p = out.getObjectByUID('phone')!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([2, 3]);
        });

        it('no object with relative positions: the source is processed (and warned about)', async () => {
            const { push, warnings } = await harness(new CellIdentificationNode());
            const frame = new DataFrame(new DataObject('phone'));
            frame.addObject(beacon('a', 2, 3));
            await push(frame);
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.contain('object "phone" has no distance');
        });
    });

    it('maxAge leaves out relative positions older than maxAge before the frame (an age of exactly maxAge is kept)', async () => {
        const { push } = await harness(new CellIdentificationNode({ maxAge: 50, mode: 'distance' }));
        const phone = new DataObject('phone');
        const frame = new DataFrame(phone);
        frame
            .addObject(beacon('a', 1, 0))
            .addObject(beacon('b', 2, 0))
            .addObject(beacon('c', 3, 0));
        const now = frame.createdTimestamp;
        const stale = new RelativeDistance('a', 1); // the nearest, but 51 old
        stale.timestamp = now - 51;
        const edge = new RelativeDistance('b', 2); // exactly 50 old: kept
        edge.timestamp = now - 50;
        const fresh = new RelativeDistance('c', 3);
        fresh.timestamp = now;
        phone.addRelativePosition(stale).addRelativePosition(edge).addRelativePosition(fresh);
        const p = (await push(frame))!.source!.getPosition() as Absolute2DPosition;
        expect([p.x, p.y]).to.deep.equal([2, 0]);
        expect(p.timestamp).to.equal(now - 50);
    });

    describe('findReferences', () => {
        it('outside a model and outside process(): from the frame, with or without a position required', async () => {
            const node = new ProbeNode();
            const frame = new DataFrame(new DataObject('phone'));
            frame.addObject(beacon('a', 1, 2)).addObject(new DataObject('bare'));
            const required = await node.references(frame, ['a', 'bare', 'ghost', 'a']);
            expect(Array.from(required.keys())).to.deep.equal(['a']);
            const any = await node.references(frame, ['a', 'bare', 'ghost'], false);
            expect(Array.from(any.keys())).to.deep.equal(['a', 'bare']);
            expect(any.get('bare')).to.equal(frame.getObjectByUID('bare'));
        });

        it('an object in the frame without a position is taken from the DataObjectService when it has one there', async () => {
            const node = new ProbeNode();
            const model = await ModelBuilder.create().from().via(node).to().build();
            await model.findDataService(DataObject)!.insert('a', beacon('a', 4, 5));
            const frame = new DataFrame(new DataObject('phone'));
            frame.addObject(new DataObject('a'));
            const refs = await node.references(frame, ['a']);
            const p = refs.get('a')!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([4, 5]);
            await model.destroy();
        });
    });

    describe('warnOnce', () => {
        it("through the model's logger: the first time at 'warn', later at 'debug', each cause once", async () => {
            const logged: [string, string][] = [];
            const node = new ProbeNode();
            node.name = 'probe';
            const model = await ModelBuilder.create()
                .withLogger((level, message) => void logged.push([level, message]))
                .from()
                .via(node)
                .to(new CallbackSinkNode(() => undefined))
                .build();
            logged.length = 0;
            node.warn('x', 'first');
            node.warn('x', 'again');
            node.warn('y', 'other');
            expect(logged).to.deep.equal([
                ['warn', 'ProbeNode "probe": first'],
                ['debug', 'ProbeNode "probe": again'],
                ['warn', 'ProbeNode "probe": other'],
            ]);
            await model.destroy();
        });

        it('without a model: console.warn, the first time only', () => {
            const node = new ProbeNode();
            node.name = 'alone';
            const seen: string[] = [];
            const original = console.warn;
            console.warn = (message: string) => void seen.push(message);
            try {
                node.warn('x', 'first');
                node.warn('x', 'again');
            } finally {
                console.warn = original;
            }
            expect(seen).to.deep.equal(['[openhps] ProbeNode "alone": first']);
        });
    });

    it('accuracyOf converts the accuracy to the unit asked for, and gives the raw value when it cannot', () => {
        const d = new RelativeDistance('a', 300, LengthUnit.CENTIMETER);
        d.accuracy = 25; // cm
        expect(ProbeNode.accuracy(d, LengthUnit.METER)).to.equal(0.25);
        expect(ProbeNode.accuracy(d, LengthUnit.CENTIMETER)).to.equal(25);
        // a length cannot become an angle: the raw value
        expect(ProbeNode.accuracy(d, AngleUnit.RADIAN)).to.equal(25);
        const a = new RelativeAngle('a', 90, AngleUnit.DEGREE);
        a.accuracy = 180; // degrees
        expect(ProbeNode.accuracy(a, AngleUnit.RADIAN)).to.equal(Math.PI);
    });
});

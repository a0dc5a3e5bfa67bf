import { expect } from 'chai';
import {
    Absolute2DPosition,
    AngleUnit,
    CellIdentificationNode,
    DataFrame,
    DataObject,
    LinearVelocity,
    Orientation,
    RelativeDistance,
    RelativeRSSI,
} from '../../src';
import { harness } from './helpers';

function frame(rels: (RelativeRSSI | RelativeDistance)[]): DataFrame {
    const phone = new DataObject('phone');
    rels.forEach((r) => phone.addRelativePosition(r));
    const f = new DataFrame(phone);
    [
        ['a', 0, 0],
        ['b', 5, 0],
        ['c', 0, 5],
    ].forEach(([uid, x, y]) => f.addObject(new DataObject(uid as string).setPosition(new Absolute2DPosition(x as number, y as number))));
    return f;
}

describe('CellIdentificationNode', () => {
    it('takes the position of the strongest RSSI reference', async () => {
        const { push } = await harness(new CellIdentificationNode({ cellRadius: 3 }));
        const out = await push(
            frame([new RelativeRSSI('a', -80), new RelativeRSSI('b', -62), new RelativeRSSI('c', -70), new RelativeRSSI('ghost', -40)]),
        );
        const p = out!.source!.getPosition() as Absolute2DPosition;
        expect([p.x, p.y]).to.deep.equal([5, 0]); // 'ghost' is unknown, so b
        expect(p.accuracy.valueOf()).to.equal(3);
    });

    it('takes the position of the nearest reference, with the distance as accuracy', async () => {
        const { push } = await harness(new CellIdentificationNode());
        const out = await push(frame([new RelativeDistance('a', 4), new RelativeDistance('b', 2.5), new RelativeDistance('c', NaN)]));
        const p = out!.source!.getPosition() as Absolute2DPosition;
        expect([p.x, p.y]).to.deep.equal([5, 0]);
        expect(p.accuracy.valueOf()).to.equal(2.5);
        // mode 'distance' ignores RSSI
        const d = await harness(new CellIdentificationNode({ mode: 'distance' }));
        const q = (await d.push(
            frame([new RelativeRSSI('c', -30), new RelativeDistance('a', 1)]),
        ))!.source!.getPosition() as Absolute2DPosition;
        expect([q.x, q.y]).to.deep.equal([0, 0]);
    });

    it('without a usable reference the frame passes unchanged with one warning', async () => {
        const { push, warnings } = await harness(new CellIdentificationNode());
        expect((await push(frame([new RelativeRSSI('ghost', -50)])))!.source!.getPosition()).to.equal(undefined);
        expect((await push(frame([])))!.source!.getPosition()).to.equal(undefined);
        expect(warnings).to.have.length(2); // one per cause: no RSSI reference, no distance reference
    });

    describe('modes, skipped values and the accuracy, exactly', () => {
        it("mode 'rssi' uses only RSSI: an object with distances only passes unchanged with the RSSI warning", async () => {
            const { push, warnings } = await harness(new CellIdentificationNode({ mode: 'rssi' }));
            const out = await push(frame([new RelativeDistance('a', 1)]));
            expect(out!.source!.getPosition()).to.equal(undefined);
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.contain('"phone" has no RSSI to a reference with a known position');
        });

        it('the distance warning names distances', async () => {
            const { push, warnings } = await harness(new CellIdentificationNode({ mode: 'distance' }));
            await push(frame([new RelativeDistance('ghost', 1)]));
            expect(warnings).to.have.length(1);
            expect(warnings[0]).to.contain('"phone" has no distance to a reference with a known position');
            // one cause per kind of value
            const node = new (class extends CellIdentificationNode {
                public causes = () => Array.from(this.warned).sort();
            })();
            const both = await harness(node);
            await both.push(frame([new RelativeDistance('ghost', 1)]));
            await both.push(frame([new RelativeRSSI('ghost', -60)]));
            expect(node.causes()).to.deep.equal(['no-reference-distance', 'no-reference-rssi']);
        });

        it('a NaN RSSI is skipped even when it comes first', async () => {
            const { push } = await harness(new CellIdentificationNode());
            const p = (await push(
                frame([new RelativeRSSI('a', NaN), new RelativeRSSI('b', -70)]),
            ))!.source!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([5, 0]);
        });

        it('NaN and negative distances are skipped, a distance of 0 is used', async () => {
            const { push } = await harness(new CellIdentificationNode());
            let p = (await push(
                frame([new RelativeDistance('a', NaN), new RelativeDistance('b', 3)]),
            ))!.source!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([5, 0]);
            p = (await push(
                frame([new RelativeDistance('a', -1), new RelativeDistance('b', 3)]),
            ))!.source!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([5, 0]);
            p = (await push(
                frame([new RelativeDistance('c', 0), new RelativeDistance('b', 3)]),
            ))!.source!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([0, 5]);
            // radius max(0 m, the reference's default accuracy of 1 m)
            expect(p.accuracy.valueOf()).to.equal(1);
        });

        it("RSSI without a cellRadius: the reference position's accuracy is the radius", async () => {
            const { push } = await harness(new CellIdentificationNode());
            const f = frame([new RelativeRSSI('b', -60)]);
            f.getObjectByUID('b')!.getPosition()!.accuracy = 1.5;
            const p = (await push(f))!.source!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([5, 0]);
            expect(p.accuracy.valueOf()).to.equal(1.5);
        });

        it('a previous position without an orientation: none is set, the velocity is kept', async () => {
            const { push } = await harness(new CellIdentificationNode());
            const f = frame([new RelativeRSSI('a', -60)]);
            const previous = new Absolute2DPosition(9, 9);
            previous.velocity.linear = new LinearVelocity(1, 2, 0);
            f.source!.setPosition(previous);
            const p = (await push(f))!.source!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([0, 0]);
            expect(p.orientation).to.equal(undefined);
            expect(p.velocity.linear.toArray()).to.deep.equal([1, 2, 0]);
            // with an orientation it is kept
            const g = frame([new RelativeRSSI('a', -60)]);
            const q = new Absolute2DPosition(9, 9);
            q.orientation = Orientation.fromEuler({ yaw: 30, pitch: 0, roll: 0, unit: AngleUnit.DEGREE });
            g.source!.setPosition(q);
            const r = (await push(g))!.source!.getPosition()!;
            expect(r.orientation!.toYawPitchRoll().yaw).to.be.closeTo(Math.PI / 6, 1e-12);
        });
    });
});

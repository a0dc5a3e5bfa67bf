import { expect } from 'chai';
import { Absolute2DPosition, DataFrame, DataObject, NodeError, ReferenceSpace, ReferenceSpaceConversionNode } from '../../src';
import { positioned, virtualModel } from './helpers';

const x = (f: DataFrame) => (f.source!.position as Absolute2DPosition).x;

describe('ReferenceSpaceConversionNode', () => {
    // a space translated by (10, 0): the existing convertFromSpace test maps its x = 12 to a global x = 2
    const space = () => new ReferenceSpace(undefined, 'shifted').translation(10, 0, 0);

    it('converts from the space, or with direction "to" into it (the inverse)', async () => {
        const from = await virtualModel((s) => s.via(new ReferenceSpaceConversionNode(space())));
        await from.model.push(positioned('o', 12, 3));
        await from.model.whenIdle();
        expect(x(from.out[0])).to.be.closeTo(2, 1e-12);
        await from.model.destroy();
        const to = await virtualModel((s) => s.via(new ReferenceSpaceConversionNode(space(), { direction: 'to' })));
        await to.model.push(positioned('o', 2, 3));
        await to.model.whenIdle();
        expect(x(to.out[0])).to.be.closeTo(12, 1e-12);
        expect((to.out[0].source!.position as Absolute2DPosition).y).to.be.closeTo(3, 1e-12);
        await to.model.destroy();
    });

    it("a space given by uid is the frame's object of that uid, else the one stored in the model", async () => {
        const inFrame = await virtualModel((s) => s.via(new ReferenceSpaceConversionNode('shifted')));
        const f = positioned('o', 12, 3);
        f.addObject(space());
        await inFrame.model.push(f);
        await inFrame.model.whenIdle();
        expect(x(inFrame.out[0])).to.be.closeTo(2, 1e-12);
        await inFrame.model.destroy();

        const stored = await virtualModel((s) => s.via(new ReferenceSpaceConversionNode('shifted')));
        await stored.model.findDataService(ReferenceSpace)!.insert('shifted', space());
        await stored.model.push(positioned('o', 12, 3));
        await stored.model.whenIdle();
        expect(x(stored.out[0])).to.be.closeTo(2, 1e-12);
        await stored.model.destroy();
    });

    it('an unknown space uid rejects the push with the missing uid; objects without a position need no space', async () => {
        const { model, out } = await virtualModel((s) => s.via(new ReferenceSpaceConversionNode('nowhere')));
        await expect(model.push(positioned('o', 1, 1))).to.be.rejectedWith(NodeError, /No reference space "nowhere"/);
        await model.push(new DataFrame(new DataObject('unplaced')));
        await model.whenIdle();
        expect(out.map((f) => f.source!.uid)).to.deep.equal(['unplaced']);
        expect(out[0].source!.position).to.equal(undefined);
        await model.destroy();
    });

    it('an object without a position is passed on with a space object too', async () => {
        const { model, out } = await virtualModel((s) => s.via(new ReferenceSpaceConversionNode(space())));
        await model.push(new DataFrame(new DataObject('unplaced')));
        await model.whenIdle();
        expect(out).to.have.length(1);
        expect(out[0].source!.position).to.equal(undefined);
        await model.destroy();
    });
});

import { expect } from 'chai';
import {
    DataObjectService,
    MemoryDataService,
    DataObject,
    Absolute2DPosition,
    Absolute3DPosition,
    LengthUnit,
    InvalidValueError,
} from '../../src';

async function service(): Promise<DataObjectService> {
    const s = new DataObjectService(new MemoryDataService(DataObject));
    await s.emitAsync('build');
    const at = (uid: string, created: number, p?: any) => {
        const o = new DataObject(uid);
        o.createdTimestamp = created;
        if (p) o.setPosition(p);
        return s.insertObject(o);
    };
    await at('a', 1000, new Absolute2DPosition(5, 6));
    await at('b', 2000, new Absolute3DPosition(5, 6, 2));
    await at('c', 3000, new Absolute2DPosition(500, 630, LengthUnit.CENTIMETER)); // (5, 6.3) m
    await at('d', 4000);
    return s;
}

describe('DataObjectService: findBefore, findAfter, findByPosition', () => {
    it('findBefore and findAfter compare createdTimestamp strictly, oldest first', async () => {
        const s = await service();
        expect((await s.findBefore(2500)).map((o) => o.uid)).to.eql(['a', 'b']);
        expect((await s.findAfter(2000)).map((o) => o.uid)).to.eql(['c', 'd']);
        expect(await s.findBefore(1000)).to.eql([]);
        expect(() => s.findBefore(NaN)).to.throw(InvalidValueError);
    });

    it("findByPosition: the same point by default, else within a distance in the position's unit, nearest first", async () => {
        const s = await service();
        expect((await s.findByPosition(new Absolute2DPosition(5, 6))).map((o) => o.uid)).to.eql(['a']);
        expect((await s.findByPosition(new Absolute3DPosition(5, 6, 2))).map((o) => o.uid)).to.eql(['b']);
        // c is 0.3 m away (stored in centimetres), b is 2 m away
        expect((await s.findByPosition(new Absolute2DPosition(5, 6), 0.5)).map((o) => o.uid)).to.eql(['a', 'c']);
        expect((await s.findByPosition(new Absolute2DPosition(500, 600, LengthUnit.CENTIMETER), 250)).map((o) => o.uid)).to.eql([
            'a',
            'c',
            'b',
        ]);
    });

    it('findByPosition rejects bad input with a typed error', async () => {
        const s = await service();
        await s.findByPosition(undefined as any).then(
            () => expect.fail('resolved'),
            (e) => expect(e).to.be.instanceOf(InvalidValueError),
        );
        await s.findByPosition(new Absolute2DPosition(0, 0), -1).then(
            () => expect.fail('resolved'),
            (e) => expect(e.message).to.match(/distance/),
        );
    });
});

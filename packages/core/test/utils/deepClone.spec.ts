import { expect } from 'chai';
import { Absolute2DPosition, DataObject, LengthUnit } from '../../src';
import { deepClone } from '../../src/utils/deepClone';

describe('deepClone', () => {
    it('copies class instances onto their prototype, without running a constructor', () => {
        let constructed = 0;
        class Tag {
            public items: number[] = [1, 2];
            constructor() {
                constructed++;
            }
            public get count() {
                return this.items.length;
            }
        }
        const tag = new Tag();
        const copy = deepClone(tag);
        expect(constructed).to.equal(1);
        expect(copy).to.be.instanceOf(Tag).and.not.equal(tag);
        expect(copy.items).to.deep.equal([1, 2]);
        expect(copy.items).to.not.equal(tag.items);
        copy.items.push(3);
        expect([tag.count, copy.count]).to.deep.equal([2, 3]);
    });

    it('copies a data object and its position, sharing the units', () => {
        const o = new DataObject('a', 'name').setPosition(new Absolute2DPosition(1, 2, LengthUnit.CENTIMETER));
        const copy = deepClone(o);
        expect(copy).to.be.instanceOf(DataObject);
        expect(copy.getPosition()).to.not.equal(o.getPosition());
        expect(copy.getPosition()!.unit).to.equal(LengthUnit.CENTIMETER);
        (copy.getPosition() as Absolute2DPosition).x = 5;
        expect((o.getPosition() as Absolute2DPosition).x).to.equal(1);
    });

    it('copies arrays, Maps, Sets, typed arrays and Dates; shares functions; keeps primitives', () => {
        const fn = () => 1;
        const date = new Date(1000);
        const src = {
            list: [{ a: 1 }, [2, 3]],
            map: new Map<string, object>([['k', { b: 2 }]]),
            set: new Set([{ c: 3 }]),
            bytes: new Uint8Array([1, 2, 3]),
            date,
            fn,
            nothing: null,
            undef: undefined,
            text: 't',
        };
        const copy = deepClone(src);
        expect(copy).to.deep.equal(src);
        expect(copy.list).to.not.equal(src.list);
        expect(copy.list[0]).to.not.equal(src.list[0]);
        expect(copy.list[1]).to.not.equal(src.list[1]);
        expect(copy.map).to.be.instanceOf(Map).and.not.equal(src.map);
        expect(copy.map.get('k')).to.deep.equal({ b: 2 });
        expect(copy.map.get('k')).to.not.equal(src.map.get('k'));
        expect(copy.set).to.be.instanceOf(Set).and.not.equal(src.set);
        expect([...copy.set][0]).to.deep.equal({ c: 3 });
        expect([...copy.set][0]).to.not.equal([...src.set][0]);
        expect(copy.bytes).to.be.instanceOf(Uint8Array).and.not.equal(src.bytes);
        copy.bytes[0] = 9;
        expect(src.bytes[0]).to.equal(1);
        expect(copy.date).to.be.instanceOf(Date).and.not.equal(date);
        expect(copy.date.getTime()).to.equal(1000);
        expect(copy.fn).to.equal(fn);
        expect(deepClone(5)).to.equal(5);
        expect(deepClone(null)).to.equal(null);
        expect(deepClone('s')).to.equal('s');
    });

    it('copies shared and circular references once, keeping the sharing', () => {
        const shared = { v: 1 };
        const node: any = { a: shared, b: shared, list: [shared], map: new Map([['s', shared]]), set: new Set([shared]) };
        node.self = node;
        const copy = deepClone(node);
        expect(copy.self).to.equal(copy);
        expect(copy.a).to.not.equal(shared);
        expect(copy.b).to.equal(copy.a);
        expect(copy.list[0]).to.equal(copy.a);
        expect(copy.map.get('s')).to.equal(copy.a);
        expect([...copy.set][0]).to.equal(copy.a);
        const ring: any[] = [];
        ring.push(ring);
        const r = deepClone(ring);
        expect(r[0]).to.equal(r).and.not.equal(ring);
        const m = new Map<string, any>();
        m.set('m', m);
        expect(deepClone(m).get('m')).to.not.equal(m);
    });

    it('copies only own properties', () => {
        const proto = { inherited: { x: 1 } };
        const child = Object.create(proto);
        child.own = 2;
        const copy = deepClone(child);
        expect(Object.keys(copy)).to.deep.equal(['own']);
        expect(copy.inherited).to.equal(proto.inherited); // reached through the shared prototype
    });
    it('copies arrays of primitives natively, keeping their sharing', () => {
        const history = [1, 2.5, NaN, -0, 'a', null, undefined, true];
        const state = { x: history, y: history, nested: [[1, 2], [3]] };
        const copy = deepClone(state);
        expect(copy.x).to.deep.equal(history);
        expect(copy.x).to.not.equal(history);
        expect(copy.y).to.equal(copy.x); // one array referenced twice stays one array
        expect(copy.nested).to.deep.equal([[1, 2], [3]]);
        expect(copy.nested[0]).to.not.equal(state.nested[0]);
        copy.x[0] = 9;
        expect(history[0]).to.equal(1);
    });
});

import { expect } from 'chai';
import { deepClone } from '../../src/utils/deepClone';

describe('deepClone: sparse arrays', () => {
    it('keeps the holes of an array of primitives, as slice does', () => {
        const sparse = [1, , 3];
        const copy = deepClone(sparse);
        expect(copy).to.not.equal(sparse);
        expect(copy.length).to.equal(3);
        expect(1 in copy).to.equal(false);
        expect(Object.keys(copy)).to.deep.equal(['0', '2']);
        expect([copy[0], copy[2]]).to.deep.equal([1, 3]);
        const nulls = [null, , null];
        expect(Object.keys(deepClone(nulls))).to.deep.equal(['0', '2']);
    });
});

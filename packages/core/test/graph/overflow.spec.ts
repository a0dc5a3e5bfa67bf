import { expect } from 'chai';
import { overflow, overflowPolicy } from '../../src/graph/overflow';
import { InvalidValueError } from '../../src';

describe('overflow: the one back-pressure policy of nodes and workers', () => {
    it('overflowPolicy names a policy, gives queue for block and the fallback for undefined, and rejects anything else by name', () => {
        expect(overflowPolicy('queue', 'reject', 'x')).to.equal('queue');
        expect(overflowPolicy('drop-oldest', 'reject', 'x')).to.equal('drop-oldest');
        expect(overflowPolicy('drop-newest', 'reject', 'x')).to.equal('drop-newest');
        expect(overflowPolicy('reject', 'queue', 'x')).to.equal('reject');
        expect(overflowPolicy('block', 'reject', 'x')).to.equal('queue');
        expect(overflowPolicy(undefined, 'drop-newest', 'x')).to.equal('drop-newest');
        // inherited names of a plain object, other types and unknown names are not policies
        for (const bad of ['toString', 'constructor', '__proto__', 'Queue', '', 3, {}, null, ['queue']]) {
            expect(() => overflowPolicy(bad, 'queue', 'Node overflow'), String(bad)).to.throw(
                InvalidValueError,
                /^Node overflow must be one of queue, drop-oldest, drop-newest, reject \(got /,
            );
        }
    });

    it('overflow applies each policy to an item that finds its queue full', () => {
        const q = () => ['a', 'b'];
        let queue = q();
        expect(overflow(queue, 'c', 'queue')).to.deep.equal({ queued: true });
        expect(queue).to.deep.equal(['a', 'b', 'c']);
        queue = q();
        expect(overflow(queue, 'c', 'drop-oldest')).to.deep.equal({ queued: true, dropped: 'a' });
        expect(queue).to.deep.equal(['b', 'c']);
        queue = q();
        expect(overflow(queue, 'c', 'drop-newest')).to.deep.equal({ queued: false, dropped: 'c' });
        expect(queue).to.deep.equal(['a', 'b']);
        queue = q();
        expect(overflow(queue, 'c', 'reject')).to.deep.equal({ queued: false, rejected: true });
        expect(queue).to.deep.equal(['a', 'b']);
        // a queue of size 0 that is full: drop-oldest has nothing older to drop, so the item goes
        const empty: string[] = [];
        expect(overflow(empty, 'c', 'drop-oldest')).to.deep.equal({ queued: false, dropped: 'c' });
        expect(empty).to.deep.equal([]);
    });
});

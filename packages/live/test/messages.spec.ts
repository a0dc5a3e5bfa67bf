import { expect } from 'chai';
import { MAX_REPLAY_POINTS, PageMessageError, PageMessages } from '../src';

const uid128 = 'n'.repeat(128);
const uid129 = 'n'.repeat(129);
const nodes = new Set(['fusion', uid128, uid129]);
const ack = () => undefined;
const parse = (event: unknown, ...args: unknown[]) => PageMessages.parse(event, args, nodes);
const refused = (message: string, event: unknown, ...args: unknown[]) =>
    expect(() => parse(event, ...args), message).to.throw(PageMessageError, message);

describe('PageMessages (what a page may send, checked without a server)', () => {
    it('only "select" and "replay"; an unknown event is described safely', () => {
        refused('unknown message "hello" (a page may send "select" or "replay")', 'hello', {});
        refused('unknown message 42 (', 42);
        refused('unknown message true (', true);
        refused('unknown message null (', null);
        refused('unknown message an array (', ['select']);
        refused('unknown message an object (', { event: 'select' });
        refused('unknown message a undefined (', undefined);
        refused('unknown message a function (', ack);
        // a string is quoted, up to 40 characters
        refused(`unknown message ${JSON.stringify('x'.repeat(40))} (`, 'x'.repeat(40));
        refused(`unknown message ${JSON.stringify(`${'x'.repeat(40)}...`)} (`, 'x'.repeat(41));
    });

    it('one object, then an optional acknowledgement', () => {
        expect(parse('select', { node: 'fusion' })).to.deep.equal({ event: 'select', body: { node: 'fusion' }, ack: undefined });
        expect(parse('select', { node: null }, ack).ack).to.equal(ack);
        refused('"select" takes one object, not 2 arguments', 'select', { node: null }, { node: null }, ack);
        refused('"select" takes one object, not 0 arguments', 'select', ack);
        refused('"select" takes an object, not null', 'select', null);
        refused('"select" takes an object, not an array', 'select', [{ node: null }]);
        refused('"select" takes an object, not "fusion"', 'select', 'fusion');
        refused('"select" takes an object, not 7', 'select', 7);
        refused('"select" takes an object, not a undefined', 'select', undefined);
        // only plain objects: not one without a prototype, not an instance of a class
        refused('"select" takes an object, not an object', 'select', Object.assign(Object.create(null), { node: null }));
        refused('"select" takes an object, not an object', 'select', new (class Body { node = null })());
        refused('"select" has no field "extra" (fields: node)', 'select', { node: null, extra: 1 });
    });

    it('select: a uid of the model of at most 128 characters, or null', () => {
        expect(parse('select', { node: uid128 }).body).to.deep.equal({ node: uid128 });
        refused(`"select".node ${JSON.stringify(`${'n'.repeat(40)}...`)} is not a node of the model`, 'select', { node: uid129 });
        refused('"select".node "other" is not a node of the model', 'select', { node: 'other' });
        refused('"select".node must be a node uid or null, not 3', 'select', { node: 3 });
        refused('"select".node must be a node uid or null, not false', 'select', { node: false });
        refused('"select".node must be a node uid or null, not a undefined', 'select', {});
    });

    it('replay: from <= to, finite numbers, points a whole number from 1 to MAX_REPLAY_POINTS; defaults for what is left out', () => {
        expect(parse('replay', {}, ack).body).to.deep.equal({ from: -Infinity, to: Infinity, points: 2000 });
        expect(parse('replay', { from: 5, to: 5, points: 1 }, ack).body).to.deep.equal({ from: 5, to: 5, points: 1 });
        expect((parse('replay', { points: MAX_REPLAY_POINTS }, ack).body as { points: number }).points).to.equal(20000);
        refused('"replay".from (6) is after "replay".to (5)', 'replay', { from: 6, to: 5 }, ack);
        refused('"replay".points must be a whole number from 1 to 20000, not 0', 'replay', { points: 0 }, ack);
        refused('"replay".points must be a whole number from 1 to 20000, not 20001', 'replay', { points: 20001 }, ack);
        refused('"replay".points must be a whole number from 1 to 20000, not 1.5', 'replay', { points: 1.5 }, ack);
        refused('"replay".from must be a finite number, not "5"', 'replay', { from: '5' }, ack);
        refused('"replay".to must be a finite number, not NaN', 'replay', { to: NaN }, ack);
        refused('"replay".points must be a finite number, not Infinity', 'replay', { points: Infinity }, ack);
        refused('"replay".to must be a finite number, not null', 'replay', { to: null }, ack);
        refused('"replay" needs an acknowledgement callback for its answer', 'replay', {});
        refused('"replay" has no field "node" (fields: from, to, points)', 'replay', { node: 'fusion' }, ack);
    });
});

import { expect } from 'chai';
import { DataObject, DeserializationError } from '@openhps/core';
import {
    decodeValue,
    encodeValue,
    fromWireError,
    identifierProblem,
    MQTTClient,
    RemoteBusyError,
    RemoteError,
    RemoteEndpointOptions,
    RemoteForbiddenError,
    RemoteOptionError,
    SocketClient,
    toWireError,
    validateMessage,
} from '../src';
import { readEnvelope } from '../src/routing';
import { DedupWindow } from '../src/Deduplication';

// The wire rules of docs/remote.md, message by message, without a broker.
const service = { v: 1, kind: 'service', uid: 'objects', from: 'a', id: 'r1', method: 'count', args: [] };

describe('remote wire: validateMessage names the first thing wrong', () => {
    it('envelope: object, version, kind, uid, from, to, id', () => {
        expect(validateMessage(service)).to.equal(undefined);
        expect(validateMessage(null)).to.equal('not a JSON object');
        expect(validateMessage([service])).to.equal('not a JSON object');
        expect(validateMessage('x')).to.equal('not a JSON object');
        expect(validateMessage({ ...service, v: 2 })).to.equal('unsupported protocol version 2');
        expect(validateMessage({ ...service, v: '1' })).to.equal('unsupported protocol version "1"');
        expect(validateMessage({ ...service, kind: 'ping' })).to.equal('unknown kind "ping"');
        expect(validateMessage({ ...service, kind: 7 })).to.equal('unknown kind 7');
        expect(validateMessage({ ...service, uid: '' })).to.equal('uid is empty');
        expect(validateMessage({ ...service, from: 'a/b' })).to.equal('sender (from) contains "/"');
        expect(validateMessage({ ...service, to: '#' })).to.equal('addressee (to) contains "#"');
        expect(validateMessage({ ...service, to: 'b' })).to.equal(undefined);
        // request ids: at most 128 characters
        expect(validateMessage({ ...service, id: 'i'.repeat(128) })).to.equal(undefined);
        expect(validateMessage({ ...service, id: 'i'.repeat(129) })).to.equal('request id is longer than 128 characters (129)');
    });

    it('each kind with what it needs', () => {
        const base = { v: 1, uid: 'n', from: 'a' };
        const push = { ...base, kind: 'push', id: 'p', frameUID: 'f', frame: {} };
        expect(validateMessage(push)).to.equal(undefined);
        expect(validateMessage({ ...push, id: undefined })).to.equal('push without a request id');
        expect(validateMessage({ ...push, frameUID: 3 })).to.equal('push without a frame uid');
        expect(validateMessage({ ...push, frame: null })).to.equal('push without a frame');
        expect(validateMessage({ ...push, frame: 'f' })).to.equal('push without a frame');
        const pull = { ...base, kind: 'pull', id: 'p' };
        expect(validateMessage(pull)).to.equal(undefined);
        expect(validateMessage({ ...pull, count: 2 })).to.equal(undefined);
        expect(validateMessage({ ...pull, id: undefined })).to.equal('pull without a request id');
        expect(validateMessage({ ...pull, count: '2' })).to.equal('invalid pull count');
        expect(validateMessage({ ...service, id: undefined })).to.equal('service call without a request id');
        expect(validateMessage({ ...service, method: undefined })).to.equal('service call without a method');
        expect(validateMessage({ ...service, args: {} })).to.equal('service call without arguments');
        const event = { ...base, kind: 'event', event: 'insert' };
        expect(validateMessage(event)).to.equal(undefined);
        expect(validateMessage({ ...event, event: 1 })).to.equal('event without a name');
        const response = { ...base, kind: 'response', id: 'r', ok: true };
        expect(validateMessage(response)).to.equal(undefined);
        expect(validateMessage({ ...response, id: undefined })).to.equal('response without a request id');
        expect(validateMessage({ ...response, ok: 'yes' })).to.equal('response without a status');
        expect(validateMessage({ ...response, ok: false })).to.equal('failed response without an error');
        expect(validateMessage({ ...response, ok: false, error: null })).to.equal('failed response without an error');
        expect(validateMessage({ ...response, ok: false, error: { name: 'E', message: 'm' } })).to.equal(undefined);
    });

    it('identifierProblem: type, length and the characters it refuses', () => {
        expect(identifierProblem(null)).to.equal('is not a string (null)');
        expect(identifierProblem(5)).to.equal('is not a string (number)');
        expect(identifierProblem('x'.repeat(256))).to.equal(undefined);
        expect(identifierProblem('x'.repeat(257))).to.equal('is longer than 256 characters (257)');
        expect(identifierProblem('abc', 2)).to.equal('is longer than 2 characters (3)');
        expect(identifierProblem('a\u001fb')).to.equal('contains control character U+001F');
        expect(identifierProblem('a\u007fb')).to.equal('contains control character U+007F');
        expect(identifierProblem('a\u009fb')).to.equal('contains control character U+009F');
        expect(identifierProblem('a\u2028b')).to.equal('contains control character U+2028');
        expect(identifierProblem('a\u2029b')).to.equal('contains control character U+2029');
        // printable characters around the refused ranges
        expect(identifierProblem(' ~\u00a0\u2027\u202a-é')).to.equal(undefined);
    });
});

describe('remote wire: readEnvelope', () => {
    const read = (data: string | Uint8Array, topic?: any, origin?: any, max = 1000) => {
        const drops: string[] = [];
        const msg = readEnvelope(data, topic, origin, 'me', max, (reason, detail) => drops.push(`${reason}: ${detail}`));
        return { msg, drops };
    };
    const text = JSON.stringify(service);

    it('reads a message from a string or from bytes, even bytes inside a larger buffer', () => {
        expect(read(text).msg).to.deep.equal(service);
        const buffer = Buffer.from(`xx${text}yy`, 'utf8');
        const bytes = new Uint8Array(buffer.buffer, buffer.byteOffset + 2, buffer.length - 4);
        expect(read(bytes)).to.deep.equal({ msg: service, drops: [] });
    });

    it('drops what is too large (counted in bytes, not characters), not JSON, or invalid', () => {
        // 'é' is two bytes in UTF-8
        const size = Buffer.byteLength(text);
        expect(read(text, undefined, undefined, size).drops).to.deep.equal([]);
        expect(read(text, undefined, undefined, size - 1)).to.deep.equal({
            msg: undefined,
            drops: [`oversize: ${size} bytes > ${size - 1}`],
        });
        const wide = JSON.stringify({ ...service, method: 'é' });
        expect(read(wide, undefined, undefined, wide.length).drops).to.deep.equal([`oversize: ${wide.length + 1} bytes > ${wide.length}`]);
        expect(read(Buffer.from(text), { uid: 'objects', kind: 'service' }, undefined, 10).drops).to.deep.equal([
            `oversize: ${size} bytes > 10 on objects/service`,
        ]);
        const bad = read('{"v":');
        expect(bad.msg).to.equal(undefined);
        expect(bad.drops).to.have.length(1);
        expect(bad.drops[0]).to.match(/^malformed: invalid JSON \(.+\)$/);
        expect(read('[1]').drops).to.deep.equal(['invalid: not a JSON object']);
    });

    it('ignores its own echo; drops a message that does not match its topic or link', () => {
        expect(read(JSON.stringify({ ...service, from: 'me' }))).to.deep.equal({ msg: undefined, drops: [] });
        expect(read(text, { uid: 'objects', kind: 'service' }).msg).to.deep.equal(service);
        expect(read(text, { uid: 'other', kind: 'service' }).drops).to.deep.equal([
            'invalid: a service message for objects on the topic of other/service',
        ]);
        expect(read(text, { uid: 'objects', kind: 'push' }).drops).to.deep.equal([
            'invalid: a service message for objects on the topic of objects/push',
        ]);
        const to = JSON.stringify({ ...service, to: 'me' });
        expect(read(to, { uid: 'objects', kind: 'service', to: 'me' }).drops).to.deep.equal([]);
        expect(read(text, { uid: 'objects', kind: 'service', to: 'me' }).drops).to.deep.equal([
            'invalid: a service message to undefined on the topic of me',
        ]);
        expect(read(text, undefined, { sender: 'a' }).msg).to.deep.equal(service);
        expect(read(text, undefined, { sender: 'b' }).drops).to.deep.equal([
            'invalid: a service message that claims to be from a on the link of b',
        ]);
    });
});

describe('remote wire: values and errors', () => {
    it('encodes plain values as they are, errors by name and message, objects through the serializer', () => {
        expect([undefined, null, 3, 'x', true].map(encodeValue)).to.deep.equal([undefined, null, 3, 'x', true]);
        expect(encodeValue([1, [2]])).to.deep.equal([1, [2]]);
        // an array is encoded element by element
        expect(encodeValue([new TypeError('no')])).to.deep.equal([{ __error: { name: 'TypeError', message: 'no' } }]);
        expect([undefined, null, 3, 'x'].map((v) => decodeValue(v))).to.deep.equal([undefined, null, 3, 'x']);
        expect(decodeValue({ a: null, b: [null, 2] })).to.deep.equal({ a: null, b: [null, 2] });
        expect(encodeValue(new TypeError('no'))).to.deep.equal({ __error: { name: 'TypeError', message: 'no' } });
        const encoded = encodeValue(new DataObject('o1')) as any;
        expect(encoded.__type).to.equal('DataObject');
        expect(encoded.uid).to.equal('o1');
        expect(encodeValue({ a: [1, { b: 2 }] })).to.deep.equal({ a: [1, { b: 2 }] });
        const back = decodeValue(encodeValue([new DataObject('o2')])) as DataObject[];
        expect(back[0]).to.be.instanceOf(DataObject);
        expect(back[0].uid).to.equal('o2');
    });

    it('decodes errors to RemoteError and its typed kinds', () => {
        const busy = decodeValue({ __error: { name: 'RemoteBusyError', message: 'full' } });
        expect(busy).to.be.instanceOf(RemoteBusyError);
        expect((busy as RemoteError).message).to.equal('full');
        expect(fromWireError({ name: 'RemoteForbiddenError', message: 'no' })).to.be.instanceOf(RemoteForbiddenError);
        const other = fromWireError({ name: 'TypeError', message: 'bad' });
        expect(other.constructor).to.equal(RemoteError);
        expect([other.message, other.remoteName]).to.deep.equal(['bad', 'TypeError']);
        // an error that came from the other side goes on under its remote name
        expect(toWireError(new RemoteError('m', 'KeyError'))).to.deep.equal({ name: 'KeyError', message: 'm' });
        expect(toWireError(new RemoteError('m'))).to.deep.equal({ name: 'RemoteError', message: 'm' });
        // __error that is not an object is a plain value
        expect(decodeValue({ __error: 'x' })).to.deep.equal({ __error: 'x' });
    });

    it('refuses forbidden keys and nesting deeper than 64 levels in plain values, with the path', () => {
        const forbidden = (v: unknown) => {
            try {
                decodeValue(v);
            } catch (e) {
                return e as DeserializationError;
            }
        };
        const proto = forbidden(JSON.parse('{"a":[{"ok":1},{"constructor":1}]}'));
        expect(proto).to.be.instanceOf(DeserializationError);
        expect(proto!.message).to.equal('Forbidden key "constructor" at $.a[1].constructor');
        expect(proto!.path).to.equal('$.a[1].constructor');
        expect(forbidden([1, JSON.parse('{"prototype":1}')])!.message).to.equal('Forbidden key "prototype" at $[1].prototype');
        let deep: unknown = 1;
        for (let i = 0; i < 65; i++) deep = { d: deep };
        expect(decodeValue(deep)).to.equal(deep);
        const deeper = { d: deep };
        expect(forbidden(deeper)!.message).to.equal(`A plain value nests deeper than 64 levels at $${'.d'.repeat(65)}`);
        let deepArray: unknown = 1;
        for (let i = 0; i < 66; i++) deepArray = [deepArray];
        expect(forbidden({ a: deepArray })!.message).to.contain('nests deeper than 64 levels');
    });
});

describe('remote: DedupWindow', () => {
    const req = { v: 1, kind: 'service', uid: 's', from: 'a', id: 'r', method: 'findAll' } as any;

    it('remembers the last dedupWindow frames and answers, forgetting the oldest', () => {
        const w = new DedupWindow({ dedupWindow: 2, dedupBytes: 1000 });
        const done = Promise.resolve();
        w.rememberFrame('f1', done);
        w.rememberFrame('f2', done);
        expect(w.frame('f1')).to.equal(done);
        w.rememberFrame('f3', done);
        expect([w.frame('f1'), w.frame('f2'), w.frame('f3')]).to.deep.equal([undefined, done, done]);
        const answer = Promise.resolve({ ok: true });
        w.rememberAnswer('a/1', answer);
        w.countResult('a/1', answer, req, 10);
        w.rememberAnswer('a/2', answer);
        w.countResult('a/2', answer, req, 20);
        expect([w.seen('a/1'), w.answer('a/1'), w.resultBytes]).to.deep.equal([true, answer, 30]);
        w.rememberAnswer('a/3', answer);
        expect([w.seen('a/1'), w.seen('a/2'), w.seen('a/3')]).to.deep.equal([false, true, true]);
        // the forgotten answer's bytes are no longer counted
        expect(w.resultBytes).to.equal(20);
    });

    it('a request that leaves the window without a result, or a frame that leaves it, changes no result bytes', () => {
        const w = new DedupWindow({ dedupWindow: 1, dedupBytes: 1000 });
        const answer = Promise.resolve({ ok: true });
        w.rememberAnswer('a/1', answer); // never counted (no result)
        w.rememberAnswer('a/2', answer);
        expect(w.resultBytes).to.equal(0);
        w.countResult('a/2', answer, req, 10);
        // a frame key spelled like the request key: frames and answers are kept apart
        w.rememberFrame('a/2', Promise.resolve());
        w.rememberFrame('a/3', Promise.resolve());
        expect([w.resultBytes, w.seen('a/2')]).to.deep.equal([10, true]);
    });

    it('counts a result only for the answer it remembers', () => {
        const w = new DedupWindow({ dedupWindow: 10, dedupBytes: 1000 });
        const answer = Promise.resolve({ ok: true });
        w.rememberAnswer('a/1', answer);
        w.countResult('a/1', Promise.resolve({ ok: true }), req, 50);
        w.countResult('a/2', answer, req, 50);
        expect(w.resultBytes).to.equal(0);
    });

    it('past dedupBytes the oldest results are replaced by an error that says the request ran once', async () => {
        const w = new DedupWindow({ dedupWindow: 10, dedupBytes: 100 });
        const answers = [1, 2, 3].map(() => Promise.resolve({ ok: true, result: 'r' }));
        answers.forEach((a, i) => w.rememberAnswer(`a/r${i + 1}`, a));
        w.countResult('a/r1', answers[0], req, 60);
        w.countResult('a/r2', answers[1], req, 40);
        expect(w.resultBytes).to.equal(100);
        w.countResult('a/r3', answers[2], { ...req, method: undefined }, 30);
        // 130 > 100: r1 goes (70 left)
        expect(w.resultBytes).to.equal(70);
        expect(w.seen('a/r1')).to.equal(true);
        expect(await w.answer('a/r1')).to.deep.equal({
            ok: false,
            error: {
                name: 'RemoteError',
                message: 'request r1 (findAll) ran once here; its result (60 bytes) is no longer kept for duplicates',
            },
        });
        expect(w.answer('a/r2')).to.equal(answers[1]);
        // one result larger than the limit alone: it goes too, named by the kind when there is no method
        w.rememberAnswer('b/big', answers[0]);
        w.countResult('b/big', answers[0], { ...req, method: undefined }, 500);
        expect(w.resultBytes).to.equal(0);
        expect((await w.answer('b/big'))!.error!.message).to.equal(
            'request big (service) ran once here; its result (500 bytes) is no longer kept for duplicates',
        );
    });
});

describe('remote: endpoint options out of range', () => {
    const url = 'http://127.0.0.1:1';

    it('refuses each numeric option outside its range with a RemoteOptionError naming it and the value', () => {
        const bad: Array<[keyof RemoteEndpointOptions, unknown, string]> = [
            ['dedupBytes', -1, 'dedupBytes must be a finite number >= 0 (got -1)'],
            ['dedupBytes', Infinity, 'dedupBytes must be a finite number >= 0 (got Infinity)'],
            ['dedupWindow', -1, 'dedupWindow must be a whole number >= 0 (got -1)'],
            ['dedupWindow', 2.5, 'dedupWindow must be a whole number >= 0 (got 2.5)'],
            ['maxMessageSize', 0, 'maxMessageSize must be a whole number >= 1 (got 0)'],
            ['ackTimeout', 0, 'ackTimeout must be a finite number > 0 (got 0)'],
            ['ackTimeout', NaN, 'ackTimeout must be a finite number > 0 (got NaN)'],
            ['requestTimeout', '5000', 'requestTimeout must be a finite number > 0 (got "5000")'],
            ['maxPending', 0, 'maxPending must be a whole number >= 1 (got 0)'],
            ['maxInFlight', 0.5, 'maxInFlight must be a whole number >= 1 (got 0.5)'],
        ];
        for (const [name, value, message] of bad) {
            let error: unknown;
            try {
                new SocketClient({ url, [name]: value } as any);
            } catch (e) {
                error = e;
            }
            expect(error, name).to.be.instanceOf(RemoteOptionError);
            expect((error as Error).message, name).to.equal(message);
        }
    });

    it("refuses a transport's own timing options out of range, naming them", () => {
        expect(() => new SocketClient({ url, reconnectionDelay: -500 })).to.throw(
            RemoteOptionError,
            'reconnectionDelay must be a finite number >= 0 (got -500)',
        );
        expect(() => new SocketClient({ url, connectTimeout: 0 })).to.throw(
            RemoteOptionError,
            'connectTimeout must be a finite number > 0 (got 0)',
        );
        expect(() => new MQTTClient({ reconnectPeriod: NaN })).to.throw(
            RemoteOptionError,
            'reconnectPeriod must be a finite number >= 0 (got NaN)',
        );
        expect(() => new MQTTClient({ connectTimeout: -1 })).to.throw(
            RemoteOptionError,
            'connectTimeout must be a finite number > 0 (got -1)',
        );
        expect(new MQTTClient({ reconnectPeriod: 0 }).options.reconnectPeriod).to.equal(0);
    });

    it('accepts every option at its least value, and the defaults', () => {
        const least = {
            dedupBytes: 0,
            dedupWindow: 0,
            maxMessageSize: 1,
            ackTimeout: 0.5,
            requestTimeout: 1,
            maxPending: 1,
            maxInFlight: 1,
        };
        const client = new SocketClient({ url, ...least });
        expect(client.endpointOptions).to.include(least);
        expect(new SocketClient({ url }).endpointOptions).to.include({
            dedupBytes: 8 * 1024 * 1024,
            dedupWindow: 100000,
            maxPending: 10000,
        });
    });
});

import { expect } from 'chai';
import { WorkerError } from '../../src';
import { JobQueue } from '../../src/worker/JobQueue';
import { remoteError, startError } from '../../src/worker/workerErrors';
import { WorkerInvocations } from '../../src/worker/WorkerInvocations';
import { encode } from '../../src/worker/protocol';

// The main-thread parts of a WorkerNode that need no worker thread to be tested: the queue of
// frames waiting for a worker, the errors that name a worker, and the calls of invokeMethod
// (against a pool of fake workers that record what is posted to them).

/** Take every item out of a queue with shift(). */
function shiftAll<T>(queue: JobQueue<T>): T[] {
    const out: T[] = [];
    while (queue.length > 0) out.push(queue.shift() as T);
    return out;
}

describe('JobQueue: first in, first out, with unshift to the front', () => {
    it('an empty queue has length 0, shifts undefined and drains to []', () => {
        const queue = new JobQueue<number>();
        expect(queue.length).to.equal(0);
        expect(queue.shift()).to.equal(undefined);
        expect(queue.length).to.equal(0);
        expect(queue.drain()).to.deep.equal([]);
    });

    it('push, shift and unshift keep the order, before and after items were shifted', () => {
        const queue = new JobQueue<number>();
        queue.unshift(2); // on an empty queue
        queue.push(3);
        queue.unshift(1); // head 0: at the array's front
        expect(queue.length).to.equal(3);
        expect(queue.shift()).to.equal(1);
        expect(queue.shift()).to.equal(2);
        expect(queue.length).to.equal(1);
        queue.unshift(20); // head 2: into the slot shifted last
        queue.unshift(10);
        queue.push(4);
        expect(queue.length).to.equal(4);
        expect(shiftAll(queue)).to.deep.equal([10, 20, 3, 4]);
        expect(queue.shift()).to.equal(undefined);
        queue.push(5);
        expect(queue.length).to.equal(1);
        expect(queue.shift()).to.equal(5);
    });

    it('drain returns the items not shifted yet, in order, and empties the queue', () => {
        const queue = new JobQueue<string>();
        for (const s of ['a', 'b', 'c', 'd']) queue.push(s);
        expect(queue.shift()).to.equal('a');
        expect(queue.drain()).to.deep.equal(['b', 'c', 'd']);
        expect(queue.length).to.equal(0);
        expect(queue.shift()).to.equal(undefined);
        queue.push('e');
        expect(queue.drain()).to.deep.equal(['e']);
        // items put in front of a queue that had none shifted yet
        queue.push('g');
        queue.unshift('f');
        expect(queue.drain()).to.deep.equal(['f', 'g']);
    });

    it('keeps its order across the compaction of a long queue (more than 1024 shifted, over half of the array)', () => {
        const queue = new JobQueue<number>();
        for (let i = 0; i < 3000; i++) queue.push(i);
        // 1501 shifts: head 1501 > 1024 and 2 * 1501 > 3000, so the array is compacted there
        for (let i = 0; i < 1501; i++) expect(queue.shift()).to.equal(i);
        expect(queue.length).to.equal(1499);
        queue.unshift(-1); // after the compaction head is 0 again: at the array's front
        expect(queue.length).to.equal(1500);
        expect(queue.shift()).to.equal(-1);
        expect(queue.shift()).to.equal(1501);
        queue.push(3000);
        const rest = queue.drain();
        expect(rest.length).to.equal(1499); // 1502 .. 3000
        expect(rest[0]).to.equal(1502);
        expect(rest[rest.length - 1]).to.equal(3000);
        expect(rest.every((v, i) => v === 1502 + i)).to.equal(true);
    });
});

describe('WorkerError and the errors that name a worker (workerErrors.ts)', () => {
    const context = { owner: { name: 'pool', uid: 'node-1' }, handle: { index: 2, threadId: 7 } };

    it('a new WorkerError names the node and frame, and has no frames of a crashed worker', () => {
        const error = new WorkerError('failed', 'node-1', 'frame-1', 'why');
        expect([error.name, error.message, error.nodeUID, error.frameUID, error.cause]).to.deep.equal([
            'WorkerError',
            'failed',
            'node-1',
            'frame-1',
            'why',
        ]);
        expect(error.frameUIDs).to.deep.equal([]);
    });

    it('startError keeps a WorkerError, and wraps anything else with the slot, the cause and its stack indented', () => {
        const kept = new WorkerError('already', 'x');
        expect(startError(context, kept)).to.equal(kept);
        const cause = new TypeError('no such file');
        cause.stack = 'TypeError: no such file\n  at load (a.js:1:2)';
        const error = startError(context, cause);
        expect(error).to.be.instanceOf(WorkerError);
        expect(error.message).to.equal('Worker 2 of "pool" failed to start: no such file');
        expect([error.nodeUID, error.frameUID, error.cause]).to.deep.equal(['node-1', undefined, cause]);
        expect([error.workerIndex, error.threadId, error.remoteName, error.remoteStack]).to.deep.equal([2, 7, 'TypeError', cause.stack]);
        expect(error.stack).to.equal(
            'WorkerError: Worker 2 of "pool" failed to start: no such file\n    TypeError: no such file\n    at load (a.js:1:2)',
        );
        const fromString = startError(context, 'timed out');
        expect(fromString.message).to.equal('Worker 2 of "pool" failed to start: timed out');
        expect(fromString.cause).to.be.instanceOf(Error);
        expect(fromString.remoteName).to.equal('Error');
        const bare = new Error('bare');
        bare.stack = undefined;
        expect(startError(context, bare).stack).to.equal('WorkerError: Worker 2 of "pool" failed to start: bare\n    ');
    });

    it("remoteError names the slot and the thread, the worker's frame (or the given one), node and stack", () => {
        const serialized = {
            name: 'RangeError',
            message: 'out of range',
            stack: 'RangeError: out of range\n        at f (w.js:3:4)',
            frameUID: 'frame-w',
            nodeUID: 'node-w',
        };
        const error = remoteError(context, serialized, 'frame-main', 'crashed: ');
        expect(error).to.be.instanceOf(WorkerError);
        expect(error.message).to.equal('Worker 2 of "pool" crashed: out of range');
        expect([error.nodeUID, error.frameUID, error.remoteNodeUID]).to.deep.equal(['node-1', 'frame-w', 'node-w']);
        expect([error.workerIndex, error.threadId, error.remoteName, error.remoteStack]).to.deep.equal([
            2,
            7,
            'RangeError',
            serialized.stack,
        ]);
        expect(error.stack).to.equal(
            'WorkerError: Worker 2 of "pool" crashed: out of range\n    in worker 2 (thread 7):\n    RangeError: out of range\n    at f (w.js:3:4)',
        );
        const plain = remoteError(context, { name: 'Error', message: 'boom' }, 'frame-main');
        expect(plain.message).to.equal('Worker 2 of "pool" boom');
        expect(plain.frameUID).to.equal('frame-main');
        expect(plain.remoteNodeUID).to.equal(undefined);
        expect(plain.stack).to.equal('WorkerError: Worker 2 of "pool" boom\n    in worker 2 (thread 7):\n    Error: boom');
    });
});

describe('WorkerInvocations: the calls of invokeMethod', () => {
    /** A fake worker slot that records what is posted to it. */
    function handle(index: number, state: string, load: number): any {
        return {
            index,
            state,
            load,
            threadId: 10 + index,
            posted: [] as any[],
            post(m: unknown) {
                this.posted.push(m);
            },
        };
    }
    const owner = { name: 'pool', uid: 'node-1' };

    it('goes to the least busy ready worker, with encoded arguments, and resolves with the decoded result', async () => {
        const handles = [
            handle(0, 'ready', 3),
            handle(1, 'starting', 0),
            handle(2, 'ready', 1),
            handle(3, 'ready', 1),
            handle(4, 'dead', 0),
        ];
        const calls = new WorkerInvocations({ handles } as any, owner);
        const first = calls.invoke('scale', [2, undefined]);
        // handle 2 and 3 both have load 1: the first of them wins (a strictly lower load replaces it)
        expect(handles[2].posted).to.deep.equal([{ t: 'invoke', id: 1, method: 'scale', args: [encode(2), encode(undefined)] }]);
        expect(handles.filter((h) => h.posted.length > 0).length).to.equal(1);
        const second = calls.invoke('scale', []);
        expect(handles[2].posted[1]).to.deep.equal({ t: 'invoke', id: 2, method: 'scale', args: [] });
        calls.onReturn(handles[2], { t: 'ret', id: 2, ok: true, value: encode([4, 'x']) });
        calls.onReturn(handles[2], { t: 'ret', id: 1, ok: true });
        expect(await second).to.deep.equal([4, 'x']);
        expect(await first).to.equal(undefined);
        // an answer to a call that is no longer waiting is ignored
        calls.onReturn(handles[2], { t: 'ret', id: 1, ok: false, error: { name: 'Error', message: 'late' } });
    });

    it('rejects at once when no worker is ready', async () => {
        const calls = new WorkerInvocations({ handles: [handle(0, 'starting', 0), handle(1, 'restarting', 0)] } as any, owner);
        const error = await calls.invoke('scale', []).then(
            () => undefined,
            (e) => e,
        );
        expect(error).to.be.instanceOf(WorkerError);
        expect([error.message, error.nodeUID]).to.deep.equal(['No worker of "pool" is running', 'node-1']);
    });

    it("a failed call rejects with the worker's error; a crash rejects that worker's calls; a stop rejects every call", async () => {
        const handles = [handle(0, 'ready', 0), handle(1, 'ready', 5)];
        const calls = new WorkerInvocations({ handles } as any, owner);
        const settle = (p: Promise<unknown>): Promise<unknown> =>
            p.then(
                (v) => ({ value: v }),
                (e) => e,
            );
        const failed = settle(calls.invoke('a', []));
        calls.onReturn(handles[0], {
            t: 'ret',
            id: 1,
            ok: false,
            error: { name: 'TypeError', message: 'bad argument', stack: 'TypeError: bad argument' },
        });
        const e1 = (await failed) as WorkerError;
        expect(e1).to.be.instanceOf(WorkerError);
        expect([e1.message, e1.remoteName, e1.workerIndex, e1.threadId]).to.deep.equal([
            'Worker 0 of "pool" bad argument',
            'TypeError',
            0,
            10,
        ]);
        const noError = settle(calls.invoke('a', []));
        calls.onReturn(handles[0], { t: 'ret', id: 2, ok: false });
        const e2 = (await noError) as WorkerError;
        expect([e2.message, e2.remoteName]).to.deep.equal(['Worker 0 of "pool" the method failed', 'Error']);

        const onFirst = settle(calls.invoke('a', [])); // id 3, worker 0
        handles[0].load = 9;
        const onSecond = settle(calls.invoke('a', [])); // id 4, worker 1
        expect(handles[1].posted.map((m: any) => m.id)).to.deep.equal([4]);
        calls.fail(handles[0], 'crashed');
        const e3 = (await onFirst) as WorkerError;
        expect(e3).to.be.instanceOf(WorkerError);
        expect([e3.message, e3.nodeUID]).to.deep.equal(['Worker 0 of "pool" crashed before a method returned', 'node-1']);
        let secondSettled = false;
        void onSecond.then(() => (secondSettled = true));
        await Promise.resolve();
        await Promise.resolve();
        expect(secondSettled).to.equal(false); // worker 1's call still waits
        calls.fail(undefined, 'stopped');
        expect(((await onSecond) as WorkerError).message).to.equal('Worker 1 of "pool" stopped before a method returned');
        // nothing waits any more: a late answer is ignored
        calls.onReturn(handles[1], { t: 'ret', id: 4, ok: true, value: encode(1) });
    });
});

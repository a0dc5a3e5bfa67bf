import { expect } from 'chai';
import FakeTimers from '@sinonjs/fake-timers';
import { BackpressureError, DataFrame, DataSerializer, WorkerError } from '../../src';
import type { OverflowPolicy } from '../../src/graph/options';
import { WorkerDispatcher, frameUID } from '../../src/worker/WorkerDispatcher';
import { WorkerHandle } from '../../src/worker/WorkerHandle';
import type { WorkerHandleHost, WorkerJob } from '../../src/worker/WorkerHandle';
import type { FromWorker, ToWorker, WorkerInit } from '../../src/worker/protocol';
import { FakeThread } from './fakeThread';
import type { WorkerState } from '../../src/worker/WorkerNodeOptions';

// The main-thread side of a worker pool that needs no worker thread: which worker gets a push or
// pull (WorkerDispatcher, against worker slots whose post() records what it is given), and a
// worker slot itself (WorkerHandle, against a fake thread and a fake pool). The timers of a slot
// (the start watchdog, the stop grace) run on fake timers; everything else settles synchronously
// or on the microtask queue.

/** A job that records how it was settled. */
interface TestJob extends WorkerJob {
    outcome?: unknown;
}

function job(id: number, kind: 'push' | 'pull' = 'push', frames?: DataFrame | DataFrame[]): TestJob {
    const j: TestJob = {
        id,
        kind,
        frames,
        options: kind === 'pull' ? { count: 1 } : undefined,
        attempts: 0,
        resolve: () => {
            j.outcome = 'resolved';
        },
        reject: (e: unknown) => {
            j.outcome = e;
        },
    };
    return j;
}

/** A push of one new frame. */
function push(id: number): TestJob {
    return job(id, 'push', new DataFrame());
}

/** The ids of the jobs a slot's queue holds, front first (the queue is left as it was). */
function queued(h: WorkerHandle): number[] {
    const jobs = h.queue.drain();
    for (const j of jobs) h.queue.push(j);
    return jobs.map((j) => j.id);
}

describe('WorkerDispatcher: which worker gets a push or pull', () => {
    /** A real slot in a given state whose post() records the messages instead of sending them. */
    type Slot = WorkerHandle & { posted: ToWorker[] };
    function slot(index: number, state: WorkerState = 'ready'): Slot {
        const h = new WorkerHandle({} as WorkerHandleHost, index) as Slot;
        h.state = state;
        h.posted = [];
        h.post = (m: ToWorker) => {
            h.posted.push(m);
        };
        return h;
    }
    /** The ids a slot was sent. */
    const sent = (h: Slot): number[] => h.posted.map((m) => (m as { id: number }).id);

    function setup(
        handles: Slot[],
        settings: { concurrency?: number; queueSize?: number; overflow?: OverflowPolicy } = {},
    ): { dispatcher: WorkerDispatcher; drops: unknown[][] } {
        const drops: unknown[][] = [];
        const owner = {
            name: 'pool',
            uid: 'node-1',
            emit: (event: string, ...args: unknown[]) => {
                drops.push([event, ...args]);
                return true;
            },
        };
        const dispatcher = new WorkerDispatcher(
            owner,
            { poolSize: handles.length, concurrency: 1, queueSize: 1, overflow: 'reject', ...settings },
            () => handles,
        );
        return { dispatcher, drops };
    }

    it('frameUID: the uid of a push of one frame; undefined for several frames and for a pull', () => {
        const frame = new DataFrame();
        expect(frameUID(job(1, 'push', frame))).to.equal(frame.uid);
        expect(frameUID(job(2, 'push', [frame]))).to.equal(undefined);
        expect(frameUID(job(3, 'pull'))).to.equal(undefined);
    });

    it('goes to the least loaded ready worker; among equals, round robin from the one after the last chosen', () => {
        const handles = [slot(0), slot(1), slot(2)];
        const { dispatcher } = setup(handles, { concurrency: 5, queueSize: 5 });
        // every worker idle: 0, 1, 2, then 0 again (the jobs are acknowledged in between)
        for (let id = 1; id <= 4; id++) {
            dispatcher.dispatch(push(id));
            for (const h of handles) h.inFlight.clear();
        }
        expect(handles.map(sent)).to.deep.equal([[1, 4], [2], [3]]);
        // the last chosen was 0: 1 and 2 hold one job each, 0 holds two: 1 comes first of the equals
        handles[0].inFlight.set(90, push(90));
        handles[0].inFlight.set(91, push(91));
        handles[1].inFlight.set(92, push(92));
        handles[2].inFlight.set(93, push(93));
        dispatcher.dispatch(push(5));
        expect(sent(handles[1])).to.deep.equal([2, 5]);
        // 0: 2, 1: 3 (2 held, 1 queued), 2: 1: the turn is 2's, the least loaded
        handles[1].queue.push(push(94));
        dispatcher.dispatch(push(6));
        expect(sent(handles[2])).to.deep.equal([3, 6]);
        // 0: 2, 1: 3 (2 held, 1 queued), 2: 2: the turn is 0's, the least loaded
        dispatcher.dispatch(push(7));
        expect(handles.map(sent)).to.deep.equal([
            [1, 4, 7],
            [2, 5],
            [3, 6],
        ]);
        // 0: 3, 1: 3, 2: 2; the turn is 1's, but 2 is less loaded
        dispatcher.dispatch(push(8));
        expect(sent(handles[2])).to.deep.equal([3, 6, 8]);
    });

    it('prefers a ready worker to a less loaded one that is not ready; else the least loaded alive one queues it', () => {
        const handles = [slot(0), slot(1, 'starting'), slot(2, 'restarting')];
        const { dispatcher } = setup(handles, { concurrency: 3, queueSize: 3 });
        handles[0].inFlight.set(90, push(90));
        handles[0].inFlight.set(91, push(91));
        dispatcher.dispatch(push(1));
        expect(handles.map(sent)).to.deep.equal([[1], [], []]);
        handles[0].state = 'dead';
        // no worker ready: 1 and 2 are alive (a starting and a restarting one) and hold nothing
        const second = push(2);
        dispatcher.dispatch(second);
        expect(queued(handles[1])).to.deep.equal([2]); // queued, not sent: the worker is not ready
        expect(second.outcome).to.equal(undefined);
        dispatcher.dispatch(push(3)); // 1 has one queued now: 2 is less loaded
        expect(queued(handles[2])).to.deep.equal([3]);
        expect(handles.map(sent)).to.deep.equal([[1], [], []]);
    });

    it('with no worker alive (dead or stopped, or none at all) rejects with a WorkerError naming the node and the frame', () => {
        const { dispatcher } = setup([slot(0, 'dead'), slot(1, 'stopped')]);
        const one = push(1);
        dispatcher.dispatch(one);
        const error = one.outcome as WorkerError;
        expect(error).to.be.instanceOf(WorkerError);
        expect([error.message, error.nodeUID, error.frameUID]).to.deep.equal([
            'No worker of "pool" is running',
            'node-1',
            (one.frames as DataFrame).uid,
        ]);
        const several = job(2, 'push', [new DataFrame(), new DataFrame()]);
        dispatcher.dispatch(several, true);
        expect((several.outcome as WorkerError).message).to.equal('No worker of "pool" is running');
        expect((several.outcome as WorkerError).frameUID).to.equal(undefined);
        const pull = job(3, 'pull');
        setup([]).dispatcher.dispatch(pull);
        expect(pull.outcome).to.be.instanceOf(WorkerError);
        expect((pull.outcome as WorkerError).message).to.equal('No worker of "pool" is running');
    });

    it('a worker holds exactly `concurrency` jobs and queues exactly `queueSize`; one more overflows (reject: a BackpressureError)', () => {
        const h = slot(0);
        const { dispatcher, drops } = setup([h], { concurrency: 2, queueSize: 2, overflow: 'reject' });
        const jobs = [1, 2, 3, 4, 5].map(push);
        for (const j of jobs) dispatcher.dispatch(j);
        expect(sent(h)).to.deep.equal([1, 2]);
        expect([...h.inFlight.keys()]).to.deep.equal([1, 2]);
        expect(queued(h)).to.deep.equal([3, 4]);
        expect(jobs.slice(0, 4).map((j) => j.outcome)).to.deep.equal([undefined, undefined, undefined, undefined]);
        const error = jobs[4].outcome as BackpressureError;
        expect(error).to.be.instanceOf(BackpressureError);
        expect(error.message).to.equal('WorkerNode "pool" is full (1 workers, 2 held and 2 queued each)');
        expect(drops).to.deep.equal([]);
        expect(dispatcher.drain()).to.deep.equal([]);
    });

    it('a worker that is not ready queues a job even when it holds none', () => {
        const h = slot(0, 'starting');
        const { dispatcher } = setup([h], { concurrency: 2, queueSize: 2 });
        dispatcher.dispatch(push(1));
        expect(sent(h)).to.deep.equal([]);
        expect(queued(h)).to.deep.equal([1]);
    });

    it('a retried job is sent if its worker has room, else goes first in its queue, past the limit and before the waiting line', () => {
        const h = slot(0);
        const { dispatcher } = setup([h], { concurrency: 1, queueSize: 1, overflow: 'queue' });
        const [first, second, third] = [1, 2, 3].map(push);
        dispatcher.dispatch(first);
        dispatcher.dispatch(second);
        dispatcher.dispatch(third); // every queue full: waits in the line
        const retried = push(4);
        dispatcher.dispatch(retried, true);
        expect(queued(h)).to.deep.equal([4, 2]);
        h.inFlight.clear();
        dispatcher.dispatch(push(5), true);
        expect(sent(h)).to.deep.equal([1, 5]);
        expect(dispatcher.drain().map((j) => j.id)).to.deep.equal([3]);
        expect([first, second, third, retried].map((j) => j.outcome)).to.deep.equal([undefined, undefined, undefined, undefined]);
    });

    it('overflow `queue`: the job waits in the line, and so does every later one until pump gives them room; drain takes the line', () => {
        const h = slot(0);
        const { dispatcher, drops } = setup([h], { concurrency: 1, queueSize: 1, overflow: 'queue' });
        const jobs = [1, 2, 3, 4].map(push);
        for (const j of jobs) dispatcher.dispatch(j);
        expect(sent(h)).to.deep.equal([1]);
        expect(queued(h)).to.deep.equal([2]);
        // the worker has room again, but a new job does not pass the ones that wait
        h.inFlight.clear();
        h.queue.drain();
        const fifth = push(5);
        dispatcher.dispatch(fifth);
        expect(sent(h)).to.deep.equal([1]);
        expect(h.queue.length).to.equal(0);
        expect(jobs.concat(fifth).map((j) => j.outcome)).to.deep.equal([undefined, undefined, undefined, undefined, undefined]);
        expect(drops).to.deep.equal([]);
        expect(dispatcher.drain().map((j) => j.id)).to.deep.equal([3, 4, 5]);
        expect(dispatcher.drain()).to.deep.equal([]);
    });

    it('overflow `drop-oldest`: the oldest queued job is dropped (`drop` with its frames, resolved) for the new one', () => {
        const h = slot(0);
        const { dispatcher, drops } = setup([h], { concurrency: 1, queueSize: 1, overflow: 'drop-oldest' });
        const [first, second, third] = [1, 2, 3].map(push);
        for (const j of [first, second, third]) dispatcher.dispatch(j);
        expect(queued(h)).to.deep.equal([3]);
        expect(drops).to.deep.equal([['drop', second.frames]]);
        expect([first.outcome, second.outcome, third.outcome]).to.deep.equal([undefined, 'resolved', undefined]);
        // a dropped pull has no frames to announce
        const pull = job(4, 'pull');
        h.queue.drain();
        h.queue.push(pull);
        dispatcher.dispatch(push(5));
        expect(pull.outcome).to.equal('resolved');
        expect(drops.length).to.equal(1);
        expect(queued(h)).to.deep.equal([5]);
        expect(dispatcher.drain()).to.deep.equal([]);
    });

    it('overflow `drop-oldest` with no queue (queueSize 0): the new job itself is dropped', () => {
        const h = slot(0);
        const { dispatcher, drops } = setup([h], { concurrency: 1, queueSize: 0, overflow: 'drop-oldest' });
        const [first, second] = [1, 2].map(push);
        dispatcher.dispatch(first);
        dispatcher.dispatch(second);
        expect(drops).to.deep.equal([['drop', second.frames]]);
        expect([first.outcome, second.outcome]).to.deep.equal([undefined, 'resolved']);
        expect(h.queue.length).to.equal(0);
    });

    it('overflow `drop-newest`: the new job is dropped (`drop` with its frames, resolved); a pull is dropped without `drop`', () => {
        const h = slot(0);
        const { dispatcher, drops } = setup([h], { concurrency: 1, queueSize: 1, overflow: 'drop-newest' });
        const frames = [new DataFrame(), new DataFrame()];
        const jobs = [push(1), push(2), job(3, 'push', frames), job(4, 'pull')];
        for (const j of jobs) dispatcher.dispatch(j);
        expect(queued(h)).to.deep.equal([2]);
        expect(drops).to.deep.equal([['drop', frames]]);
        expect(drops[0][1]).to.equal(frames);
        expect(jobs.map((j) => j.outcome)).to.deep.equal([undefined, undefined, 'resolved', 'resolved']);
        expect(dispatcher.drain()).to.deep.equal([]);
    });

    it('while stopping, every job is resolved at once, retried or not', () => {
        const h = slot(0);
        const { dispatcher } = setup([h], { concurrency: 4, queueSize: 4 });
        dispatcher.stopping = true;
        const [first, second] = [push(1), job(2, 'pull')];
        dispatcher.dispatch(first);
        dispatcher.dispatch(second, true);
        expect([first.outcome, second.outcome]).to.deep.equal(['resolved', 'resolved']);
        expect(h.load).to.equal(0);
        expect(sent(h)).to.deep.equal([]);
    });

    it('a pull is sent with its options and no frames; a push with its frames serialised once, kept for a retry', () => {
        const handles = [slot(0), slot(1)];
        const { dispatcher } = setup(handles, { concurrency: 2, queueSize: 2 });
        const pull = job(1, 'pull');
        dispatcher.dispatch(pull);
        expect(handles[0].posted).to.deep.equal([{ t: 'pull', id: 1, options: { count: 1 } }]);
        expect(handles[0].inFlight.get(1)).to.equal(pull);
        expect(pull.payload).to.equal(undefined);
        const one = push(2);
        one.options = { uid: 'x' };
        dispatcher.dispatch(one);
        const payload = DataSerializer.serialize(one.frames);
        expect(handles[1].posted).to.deep.equal([{ t: 'push', id: 2, frames: payload, options: { uid: 'x' } }]);
        expect(handles[1].inFlight.get(2)).to.equal(one);
        const first = one.payload;
        expect(first).to.equal((handles[1].posted[0] as { frames: unknown }).frames);
        // the worker crashed: the pool retries the job on the other worker with the same payload
        handles[1].inFlight.clear();
        handles[1].state = 'restarting';
        dispatcher.dispatch(one, true);
        expect(handles[0].posted.length).to.equal(2);
        expect((handles[0].posted[1] as { frames: unknown }).frames).to.equal(first);
        expect(one.payload).to.equal(first);
    });

    it('frames that cannot be serialised reject their job, which is neither held nor sent', () => {
        const h = slot(0);
        const { dispatcher } = setup([h], { concurrency: 2, queueSize: 2 });
        const cycle: any = {};
        cycle.self = cycle;
        const bad = job(1, 'push', cycle);
        dispatcher.dispatch(bad);
        expect(bad.outcome).to.be.instanceOf(Error);
        expect((bad.outcome as Error).message).to.equal('Cycle detected while serialising plain data');
        expect(h.inFlight.size).to.equal(0);
        expect(h.posted).to.deep.equal([]);
        dispatcher.dispatch(push(2));
        expect(sent(h)).to.deep.equal([2]);
    });

    it('pump, own queue first: sends what waits for the worker up to `concurrency`; nothing while it is not ready', () => {
        const h = slot(0, 'starting');
        const { dispatcher } = setup([h], { concurrency: 2, queueSize: 5 });
        for (const id of [1, 2, 3]) dispatcher.dispatch(push(id));
        dispatcher.pump(h);
        expect(sent(h)).to.deep.equal([]);
        expect(queued(h)).to.deep.equal([1, 2, 3]);
        h.state = 'ready';
        dispatcher.pump(h);
        expect(sent(h)).to.deep.equal([1, 2]);
        expect(queued(h)).to.deep.equal([3]);
        h.inFlight.delete(1);
        dispatcher.pump(h);
        expect(sent(h)).to.deep.equal([1, 2, 3]);
        expect(h.load).to.equal(2);
        dispatcher.pump(h); // full, and nothing waits anywhere
        expect(sent(h)).to.deep.equal([1, 2, 3]);
    });

    it('pump, then the waiting line: sent while the worker has room, then queued up to `queueSize`', () => {
        const h = slot(0);
        const { dispatcher } = setup([h], { concurrency: 1, queueSize: 1, overflow: 'queue' });
        for (const id of [1, 2, 3, 4, 5]) dispatcher.dispatch(push(id));
        h.inFlight.clear(); // 1 acknowledged
        dispatcher.pump(h);
        expect(sent(h)).to.deep.equal([1, 2]);
        expect(queued(h)).to.deep.equal([3]);
        expect(dispatcher.drain().map((j) => j.id)).to.deep.equal([4, 5]);

        const g = slot(0);
        const other = setup([g], { concurrency: 1, queueSize: 0, overflow: 'queue' }).dispatcher;
        for (const id of [1, 2, 3]) other.dispatch(push(id));
        expect(queued(g)).to.deep.equal([]);
        g.inFlight.clear();
        other.pump(g); // straight from the line to the worker; no queue to fill
        expect(sent(g)).to.deep.equal([1, 2]);
        expect(g.queue.length).to.equal(0);
        expect(other.drain().map((j) => j.id)).to.deep.equal([3]);
    });

    it('pump, last: a worker with room takes the oldest job of the longest other queue (the first of equals)', () => {
        const handles = [slot(0), slot(1), slot(2), slot(3)];
        const { dispatcher } = setup(handles, { concurrency: 1, queueSize: 5 });
        handles[1].queue.push(push(11));
        handles[2].queue.push(push(21));
        handles[2].queue.push(push(22));
        handles[3].queue.push(push(31));
        dispatcher.pump(handles[0]);
        expect(sent(handles[0])).to.deep.equal([21]);
        expect(handles.map(queued)).to.deep.equal([[], [11], [22], [31]]);
        dispatcher.pump(handles[0]); // full: takes nothing more
        expect(sent(handles[0])).to.deep.equal([21]);
        handles[0].inFlight.clear();
        dispatcher.pump(handles[0]); // three queues of one: the first
        expect(sent(handles[0])).to.deep.equal([21, 11]);
        expect(handles.map(queued)).to.deep.equal([[], [], [22], [31]]);

        const more = [slot(0), slot(1), slot(2)];
        const d = setup(more, { concurrency: 4, queueSize: 5 }).dispatcher;
        more[1].queue.push(push(11));
        more[2].queue.push(push(21));
        more[2].queue.push(push(22));
        d.pump(more[0]); // room for four, three to take: 21 (longest), then 11 (first of equals), then 22
        expect(sent(more[0])).to.deep.equal([21, 11, 22]);
        expect(more.map((h) => h.load)).to.deep.equal([3, 0, 0]);
        d.pump(more[0]); // nothing left anywhere
        expect(sent(more[0])).to.deep.equal([21, 11, 22]);
    });
});

/** A pool that records what its slot tells it. */
class FakeHost implements WorkerHandleHost {
    public time = 100;
    public log: unknown[][] = [];
    public seen = new Set<WorkerHandle>();

    public now(): number {
        return this.time;
    }
    public onMessages(h: WorkerHandle, messages: FromWorker[]): void {
        this.seen.add(h);
        this.log.push(['messages', messages]);
    }
    public onExit(h: WorkerHandle, code: number): void {
        this.seen.add(h);
        this.log.push(['exit', code]);
    }
    public onBusy(h: WorkerHandle, busy: boolean): void {
        this.seen.add(h);
        this.log.push(['busy', busy]);
    }
}

/** Settle whatever waits on the microtask queue. */
async function microtasks(): Promise<void> {
    for (let i = 0; i < 5; i++) await Promise.resolve();
}

/** What a promise settled with so far: undefined while it waits. */
function watch(p: Promise<unknown>): { settled?: { ok: boolean; value: unknown } } {
    const w: { settled?: { ok: boolean; value: unknown } } = {};
    p.then(
        (value) => (w.settled = { ok: true, value }),
        (value) => (w.settled = { ok: false, value }),
    );
    return w;
}

describe('WorkerHandle: one worker slot of a pool', () => {
    const init = { name: 'pool', index: 0 } as unknown as WorkerInit;
    let clock: FakeTimers.InstalledClock;
    /** The timers made while the test ran (fake ones, that can tell whether they were unref'd). */
    let made: Array<{ hasRef(): boolean }>;
    let host: FakeHost;
    let fakeSetTimeout: typeof setTimeout;
    /** Timers as a browser has them: numbers, without unref. */
    let numericTimers: boolean;

    beforeEach(() => {
        clock = FakeTimers.install({ toFake: ['setTimeout', 'clearTimeout'], now: 0 });
        made = [];
        numericTimers = false;
        fakeSetTimeout = globalThis.setTimeout;
        globalThis.setTimeout = ((...args: Parameters<typeof setTimeout>) => {
            const timer = fakeSetTimeout(...args);
            made.push(timer as unknown as { hasRef(): boolean });
            return numericTimers ? Number(timer) : timer;
        }) as typeof setTimeout;
        host = new FakeHost();
    });

    afterEach(() => {
        // the clock puts back the host's setTimeout only in place of its own fake
        globalThis.setTimeout = fakeSetTimeout;
        clock.uninstall();
    });

    /** A slot whose thread has started and is ready. */
    async function ready(thread = new FakeThread({ threadId: 7 })): Promise<{ h: WorkerHandle; thread: FakeThread }> {
        const h = new WorkerHandle(host, 0);
        const started = h.start(() => thread, init, 500);
        h.resolveReady();
        await started;
        return { h, thread };
    }

    it('load is what it holds and what waits for it; alive unless dead or stopped', () => {
        const h = new WorkerHandle(host, 3);
        expect([h.index, h.state, h.threadId, h.generation, h.load, h.busy, h.starting]).to.deep.equal([
            3,
            'starting',
            -1,
            0,
            0,
            false,
            false,
        ]);
        h.inFlight.set(1, push(1));
        h.inFlight.set(2, push(2));
        for (const id of [3, 4, 5]) h.queue.push(push(id));
        expect(h.load).to.equal(5);
        // what it knows before its worker reports: a graph with an inlet and no sources; nothing held for it
        expect([h.info, h.subscriptions, h.timers.size, h.accepted.size]).to.deep.equal([{ hasInlet: true, hasSources: false }, [], 0, 0]);
        const alive = (['starting', 'ready', 'restarting', 'dead', 'stopped'] as WorkerState[]).map((state) => {
            h.state = state;
            return h.alive;
        });
        expect(alive).to.deep.equal([true, true, true, false, false]);
    });

    it('start creates the thread with the init data, takes its id, and resolves when the worker is ready', async () => {
        const h = new WorkerHandle(host, 0);
        const thread = new FakeThread({ threadId: 7 });
        let given: WorkerInit | undefined;
        const started = watch(
            h.start(
                (i) => {
                    given = i;
                    return thread;
                },
                init,
                500,
            ),
        );
        expect(given).to.equal(init);
        expect([h.thread, h.threadId, h.generation, h.starting, h.state]).to.deep.equal([thread, 7, 1, true, 'starting']);
        expect(clock.countTimers()).to.equal(1); // the watchdog, which does not keep the process up
        expect(made.length).to.equal(1);
        expect(made[0].hasRef()).to.equal(false);
        h.resolveReady();
        await microtasks();
        expect(started.settled).to.deep.equal({ ok: true, value: undefined });
        expect([h.state, h.starting]).to.deep.equal(['ready', false]);
        expect(clock.countTimers()).to.equal(0);
        h.rejectReady(new Error('late')); // nothing waits any more
        h.resolveReady();
        clock.tick(10000);
        expect(thread.terminated).to.equal(0);
        expect(host.log).to.deep.equal([]);
    });

    it('the watchdog: not ready within the timeout rejects the start and terminates the thread (a rejected terminate is swallowed)', async () => {
        const h = new WorkerHandle(host, 0);
        const thread = new FakeThread({ threadId: 7 });
        thread.terminateError = new Error('already gone');
        const started = watch(h.start(() => thread, init, 500));
        clock.tick(499);
        await microtasks();
        expect(started.settled).to.equal(undefined);
        expect(thread.terminated).to.equal(0);
        clock.tick(1);
        await microtasks();
        expect(started.settled?.ok).to.equal(false);
        expect((started.settled?.value as Error).message).to.equal('did not become ready within 500 ms');
        expect(thread.terminated).to.equal(1);
        expect([h.starting, h.state]).to.deep.equal([false, 'starting']);
        h.resolveReady(); // too late
        expect(h.state).to.equal('starting');
    });

    it('the watchdog of a thread that exited before it was ready still rejects, with nothing to terminate', async () => {
        const h = new WorkerHandle(host, 0);
        const thread = new FakeThread({ threadId: 7 });
        const started = watch(h.start(() => thread, init, 200));
        thread.emit('exit', 1);
        expect(h.thread).to.equal(undefined);
        expect(host.log).to.deep.equal([['exit', 1]]);
        clock.tick(200);
        await microtasks();
        expect((started.settled?.value as Error).message).to.equal('did not become ready within 200 ms');
        expect(thread.terminated).to.equal(0);
    });

    it('rejectReady rejects the start with its error and clears the watchdog', async () => {
        const h = new WorkerHandle(host, 0);
        const thread = new FakeThread({ threadId: 7 });
        const started = watch(h.start(() => thread, init, 500));
        const error = new Error('no graph');
        h.rejectReady(error);
        await microtasks();
        expect(started.settled).to.deep.equal({ ok: false, value: error });
        expect([h.starting, h.state]).to.deep.equal([false, 'starting']);
        expect(clock.countTimers()).to.equal(0);
        h.resolveReady();
        expect(h.state).to.equal('starting');
    });

    it('a create that throws rejects the start with its error, with no thread and no watchdog left', async () => {
        const h = new WorkerHandle(host, 0);
        const error = new Error('no such script');
        const started = watch(
            h.start(
                () => {
                    throw error;
                },
                init,
                500,
            ),
        );
        await microtasks();
        expect(started.settled).to.deep.equal({ ok: false, value: error });
        expect([h.thread, h.threadId, h.generation, h.starting]).to.deep.equal([undefined, -1, 1, false]);
        expect(clock.countTimers()).to.equal(0);
    });

    it("the thread's batches go to the pool; error and messageerror are kept as lastError; exit leaves the slot without a thread", async () => {
        const { h, thread } = await ready();
        const batch = [{ t: 'idle', s: 1 }];
        thread.emit('message', batch);
        expect(host.log).to.deep.equal([['messages', batch]]);
        expect(host.log[0][1]).to.equal(batch);
        const error = new Error('uncaught');
        thread.emit('error', error);
        expect(h.lastError).to.equal(error);
        const messageError = new Error('could not deserialise');
        thread.emit('messageerror', messageError);
        expect(h.lastError).to.equal(messageError);
        thread.emit('exit', 3);
        expect(h.thread).to.equal(undefined);
        expect(host.log).to.deep.equal([
            ['messages', batch],
            ['exit', 3],
        ]);
        expect([...host.seen]).to.deep.equal([h]);
    });

    it('a new start: a new generation, no lastError, batches and idle reports counted afresh; the old thread is not heard', async () => {
        const { h, thread: old } = await ready();
        h.post({ t: 'fire', id: 1 }); // batch 1, at once
        h.post({ t: 'fire', id: 2 }); // batch 2, on the microtask
        await microtasks();
        h.idle(2);
        expect(h.busy).to.equal(false);
        old.emit('error', new Error('dying'));
        old.emit('exit', 1);
        host.log = [];
        const thread = new FakeThread({ threadId: 8 });
        const started = h.start(() => thread, init, 500);
        expect([h.generation, h.threadId, h.lastError]).to.deep.equal([2, 8, undefined]);
        h.resolveReady();
        await started;
        // the old thread's late events are dropped
        old.emit('message', [{ t: 'idle', s: 9 }]);
        old.emit('error', new Error('late'));
        old.emit('messageerror', new Error('late'));
        old.emit('exit', 0);
        expect([h.thread, h.lastError]).to.deep.equal([thread, undefined]);
        expect(host.log).to.deep.equal([]);
        h.post({ t: 'fire', id: 3 });
        h.post({ t: 'fire', id: 4 });
        await microtasks();
        expect(thread.batches.map((b) => [b.s, b.m])).to.deep.equal([
            [1, [{ t: 'fire', id: 3 }]],
            [2, [{ t: 'fire', id: 4 }]],
        ]);
        h.idle(1); // the new worker is idle after its batch 1 only (batch 2 of the old one counts no more)
        expect(h.busy).to.equal(true);
        h.idle(2);
        expect(h.busy).to.equal(false);
        const batch = [{ t: 'idle', s: 2 }];
        thread.emit('message', batch);
        expect(host.log).to.deep.equal([
            ['busy', true],
            ['busy', false],
            ['messages', batch],
        ]);
    });

    it('a message left for the old thread is not sent to the new one', async () => {
        const { h, thread: old } = await ready();
        h.post({ t: 'fire', id: 1 }); // at once
        h.post({ t: 'fire', id: 2 }); // waits for the microtask
        old.emit('exit', 1);
        const thread = new FakeThread({ threadId: 8 });
        const started = h.start(() => thread, init, 500).catch((e: Error) => e.message);
        await microtasks();
        expect(old.batches.map((b) => b.m)).to.deep.equal([[{ t: 'fire', id: 1 }]]);
        expect(thread.batches).to.deep.equal([]);
        h.rejectReady(new Error('done'));
        expect(await started).to.equal('done');
    });

    it('post: nothing without a thread; to an idle worker at once; to a busy one batched per microtask, with the time of the flush', async () => {
        const lonely = new WorkerHandle(host, 1);
        lonely.post({ t: 'fire', id: 0 });
        await microtasks();
        expect([lonely.busy, host.log]).to.deep.equal([false, []]);

        const { h, thread } = await ready();
        h.post({ t: 'fire', id: 1 });
        expect(thread.batches).to.deep.equal([{ s: 1, time: 100, m: [{ t: 'fire', id: 1 }] }]);
        expect([h.busy, host.log]).to.deep.equal([true, [['busy', true]]]);
        h.post({ t: 'fire', id: 2 });
        host.time = 150;
        h.post({ t: 'fire', id: 3 });
        expect(thread.batches.length).to.equal(1);
        await microtasks();
        expect(thread.batches[1]).to.deep.equal({
            s: 2,
            time: 150,
            m: [
                { t: 'fire', id: 2 },
                { t: 'fire', id: 3 },
            ],
        });
        host.time = 160;
        h.post({ t: 'fire', id: 4 }); // still busy: the next microtask
        expect(thread.batches.length).to.equal(2);
        await microtasks();
        expect(thread.batches[2]).to.deep.equal({ s: 3, time: 160, m: [{ t: 'fire', id: 4 }] });
        expect(host.log).to.deep.equal([['busy', true]]);
        expect([...host.seen]).to.deep.equal([h]);
    });

    it('one flush per batch: what later microtasks post before it runs goes with it', async () => {
        const { h, thread } = await ready();
        const fire = (id: number): ToWorker => ({ t: 'fire', id });
        h.post(fire(1)); // at once
        h.post(fire(2)); // the flush of batch 2 is due
        queueMicrotask(() => h.post(fire(4))); // after batch 2: due for batch 3
        h.post(fire(3)); // with batch 2, no flush of its own
        queueMicrotask(() => h.post(fire(5))); // before batch 3 is flushed: with it
        await microtasks();
        expect(thread.batches.map((b) => b.m.map((m) => (m as { id: number }).id))).to.deep.equal([[1], [2, 3], [4, 5]]);
        expect(thread.batches.map((b) => b.s)).to.deep.equal([1, 2, 3]);
    });

    it('a batch that waits for its microtask is not sent once the thread is gone', async () => {
        const { h, thread } = await ready();
        h.post({ t: 'fire', id: 1 });
        h.post({ t: 'fire', id: 2 });
        thread.emit('exit', 0);
        await microtasks();
        expect(thread.batches.length).to.equal(1);
    });

    it('idle(s): busy ends once the worker was idle after the last batch sent, and nothing waits to be sent', async () => {
        const { h, thread } = await ready();
        h.idle(0); // not busy: nothing to report
        expect(host.log).to.deep.equal([]);
        h.post({ t: 'fire', id: 1 }); // batch 1
        h.post({ t: 'fire', id: 2 }); // waits
        h.accepted.add('frame-1');
        h.idle(1); // idle after batch 1, but a message waits
        expect([h.busy, [...h.accepted]]).to.deep.equal([true, ['frame-1']]);
        await microtasks(); // batch 2
        h.idle(1); // a late report
        expect(h.busy).to.equal(true);
        h.idle(2);
        expect([h.busy, h.accepted.size]).to.deep.equal([false, 0]);
        expect(host.log).to.deep.equal([
            ['busy', true],
            ['busy', false],
        ]);
        h.idle(2); // already idle
        expect(host.log.length).to.equal(2);
        h.post({ t: 'fire', id: 3 }); // batch 3, at once
        expect(thread.batches.map((b) => b.s)).to.deep.equal([1, 2, 3]);
        h.idle(2);
        expect(h.busy).to.equal(true);
        h.idle(3);
        expect(h.busy).to.equal(false);
        expect(host.log).to.deep.equal([
            ['busy', true],
            ['busy', false],
            ['busy', true],
            ['busy', false],
        ]);
    });

    it('clearBusy forgets what waits to be sent and that the worker was busy; a post then waits for the flush already due', async () => {
        const { h, thread } = await ready();
        h.clearBusy(); // not busy
        expect(host.log).to.deep.equal([]);
        h.post({ t: 'fire', id: 1 });
        h.post({ t: 'fire', id: 2 });
        h.clearBusy();
        expect([h.busy, host.log]).to.deep.equal([
            false,
            [
                ['busy', true],
                ['busy', false],
            ],
        ]);
        h.post({ t: 'fire', id: 3 }); // idle again, but a flush is due on this microtask: it goes with it
        expect(h.busy).to.equal(true);
        expect(thread.batches.length).to.equal(1);
        await microtasks();
        expect(thread.batches.map((b) => [b.s, b.m])).to.deep.equal([
            [1, [{ t: 'fire', id: 1 }]],
            [2, [{ t: 'fire', id: 3 }]],
        ]);
        expect(host.log.length).to.equal(3);
    });

    it('where timers are numbers without unref (a browser), start and stop work the same', async () => {
        numericTimers = true;
        const h = new WorkerHandle(host, 0);
        const thread = new FakeThread({ threadId: 7 });
        const started = watch(h.start(() => thread, init, 500));
        clock.tick(500);
        await microtasks();
        expect((started.settled?.value as Error).message).to.equal('did not become ready within 500 ms');
        const { h: other, thread: second } = await ready(new FakeThread({ threadId: 8 }));
        const stopped = watch(other.stop(2000));
        clock.tick(2000);
        await microtasks();
        expect(stopped.settled).to.deep.equal({ ok: true, value: undefined });
        expect([thread.terminated, second.terminated, clock.countTimers()]).to.deep.equal([1, 1, 0]);
    });

    it('stop without a thread only marks the slot stopped', async () => {
        const h = new WorkerHandle(host, 0);
        const stopped = watch(h.stop(2000));
        await microtasks();
        expect(stopped.settled).to.deep.equal({ ok: true, value: undefined });
        expect([h.state, clock.countTimers()]).to.deep.equal(['stopped', 0]);
    });

    it('stop asks the worker to destroy its model, and once it has, terminates the thread and hears it no more', async () => {
        const { h, thread } = await ready();
        const stopped = watch(h.stop(2000));
        expect(h.state).to.equal('stopped');
        expect(thread.batches).to.deep.equal([{ s: 1, time: 100, m: [{ t: 'destroy' }] }]);
        expect(clock.countTimers()).to.equal(1);
        expect(made.length).to.equal(2); // the watchdog of the start, the grace timer
        expect(made[1].hasRef()).to.equal(false);
        await microtasks();
        expect([stopped.settled, thread.terminated]).to.deep.equal([undefined, 0]);
        h.onDestroyed();
        await microtasks();
        expect(stopped.settled).to.deep.equal({ ok: true, value: undefined });
        expect([h.thread, h.generation, h.busy, thread.terminated, clock.countTimers()]).to.deep.equal([undefined, 2, false, 1, 0]);
        expect(host.log).to.deep.equal([
            ['busy', true],
            ['busy', false],
        ]);
        thread.emit('message', [{ t: 'idle', s: 1 }]);
        thread.emit('exit', 0);
        h.onDestroyed();
        expect(host.log.length).to.equal(2);
    });

    it('stop terminates after the grace when the worker does not answer; a rejected terminate is swallowed', async () => {
        const { h, thread } = await ready();
        thread.terminateError = new Error('already gone');
        const stopped = watch(h.stop(2000));
        clock.tick(1999);
        await microtasks();
        expect([stopped.settled, thread.terminated]).to.deep.equal([undefined, 0]);
        clock.tick(1);
        await microtasks();
        expect(stopped.settled).to.deep.equal({ ok: true, value: undefined });
        expect([h.thread, thread.terminated]).to.deep.equal([undefined, 1]);
    });

    it('stop ends when the thread exits before it answers (the pool hears the exit)', async () => {
        const { h, thread } = await ready();
        const stopped = watch(h.stop(2000));
        thread.emit('exit', 0);
        await microtasks();
        expect(stopped.settled).to.deep.equal({ ok: true, value: undefined });
        expect(host.log).to.deep.equal([
            ['busy', true],
            ['exit', 0],
            ['busy', false],
        ]);
        expect([thread.terminated, clock.countTimers()]).to.deep.equal([1, 0]);
    });
});

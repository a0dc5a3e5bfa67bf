import { expect } from 'chai';
import {
    CallbackNode,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    DestroyedError,
    GraphBuilder,
    ModelBuilder,
    Node,
    NodeError,
    PushOptions,
    SinkNode,
    TimeService,
    VirtualTimeService,
    whenCompleted,
} from '../../src';

class FailingSink extends SinkNode<DataFrame> {
    public onPush(): void {
        throw new Error('disk full');
    }
}

const turns = async (n = 3) => {
    for (let i = 0; i < n; i++) await new Promise((r) => setImmediate(r));
};

describe('Node: which node reports an error, in diamonds, without a model and after destroy', () => {
    it('a diamond: the error of the join goes up the branch that pushed the frame, not the other one', async () => {
        const left = new CallbackNode(undefined, undefined, { name: 'left' });
        const right = new CallbackNode(undefined, undefined, { name: 'right' });
        const sink = new FailingSink({ name: 'join' });
        const model = await ModelBuilder.create()
            .withLogger(() => undefined)
            .from()
            .via(left)
            .to(sink)
            .from()
            .via(right)
            .to(sink)
            .build();
        expect(sink.inputNodes).to.eql([left, right]);
        const seen: string[] = [];
        for (const n of [left, right, sink]) n.on('error', () => seen.push(n.name));
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        // pushed by the second inlet: `right` hears of it, `left` (the first inlet) does not
        await right.push(new DataFrame(new DataObject('r')));
        await model.whenIdle();
        expect(seen).to.eql(['right']);
        expect(errors).to.have.length(1);
        await left.push(new DataFrame(new DataObject('l')));
        await model.whenIdle();
        expect(seen).to.eql(['right', 'left']);
        expect(errors).to.have.length(2);
        await model.destroy();
    });

    it('a node told of a downstream error by onDownstreamError may handle it itself (nothing goes upstream)', async () => {
        const heard: unknown[] = [];
        class Quiet extends Node<DataFrame> {
            protected onDownstreamError(error: unknown): void {
                heard.push(error);
            }
        }
        const quiet = new Quiet();
        const model = await ModelBuilder.create().from().via(quiet).to(new FailingSink()).build();
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        await model.push(new DataFrame(new DataObject('a')));
        await model.whenIdle();
        expect(heard).to.have.length(1);
        expect((heard[0] as Error).message).to.contain('disk full');
        expect(errors).to.eql([]);
        await model.destroy();
    });

    it('a node without a model emits the error of its failed push itself, once', async () => {
        const node = new CallbackNode(
            () => {
                throw new Error('no model here');
            },
            undefined,
            { name: 'alone' },
        );
        const errors: unknown[] = [];
        node.on('error', (e) => errors.push(e));
        const frame = new DataFrame();
        const e = await node.push(frame).then(
            () => undefined,
            (err) => err,
        );
        await turns();
        expect(e).to.be.instanceOf(NodeError);
        expect(e.message).to.equal(`Node "alone" failed on frame ${frame.uid}: no model here`);
        expect(errors).to.eql([e]);
    });

    it('once the model is destroyed a rejected push is not reported (nobody is left to tell)', async () => {
        const node = new CallbackNode();
        const model = await ModelBuilder.create().from().via(node).to().build();
        const errors: unknown[] = [];
        const logged: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        node.on('error', (e) => errors.push(e));
        model.logger = (level: string, message: string) => void logged.push([level, message]);
        await model.destroy();
        await expect(node.push(new DataFrame())).to.be.rejectedWith(DestroyedError);
        await turns();
        expect(errors).to.eql([]);
        expect(logged).to.eql([]);
    });

    it('a pull that fails with a plain error rejects with a NodeError naming the node and no frame', async () => {
        const node = new CallbackNode(undefined, () => Promise.reject(new TypeError('cable cut')), { name: 'puller' });
        const errors: unknown[] = [];
        node.on('error', (e) => errors.push(e));
        const e = await node.pull().then(
            () => undefined,
            (err) => err,
        );
        expect(e).to.be.instanceOf(NodeError);
        expect(e.message).to.equal('Node "puller" failed: cable cut');
        expect(e.cause).to.be.instanceOf(TypeError);
        expect(e.frameUID).to.equal(undefined);
        await turns();
        expect(errors).to.eql([e]);
    });

    it('a thrown string becomes the message of the NodeError; its stack has no "Caused by"', async () => {
        const node = new CallbackNode(
            () => {
                throw 'plain text';
            },
            undefined,
            { name: 's' },
        );
        node.on('error', () => undefined);
        const frame = new DataFrame();
        const e = await node.push(frame).then(
            () => undefined,
            (err) => err,
        );
        expect(e.message).to.equal(`Node "s" failed on frame ${frame.uid}: plain text`);
        expect(e.cause).to.equal('plain text');
        expect(e.stack).to.not.include('Caused by');
    });
});

describe('Node: options and events that change while pushes run', () => {
    it('a concurrency lowered while two pushes run holds the queued push until one slot is free', async () => {
        const gates: Array<() => void> = [];
        const started: string[] = [];
        const node = new CallbackNode<DataFrame>(
            (f) =>
                new Promise<void>((r) => {
                    started.push(f.source!.uid);
                    gates.push(r);
                }),
            undefined,
            { concurrency: 2, overflow: 'queue' },
        );
        const model = await ModelBuilder.create().from().via(node).to(new CallbackSinkNode()).build();
        const push = (uid: string) => node.push(new DataFrame(new DataObject(uid)));
        const pushes = [push('a'), push('b'), push('c'), push('d')];
        await turns();
        expect([node.activePushes, node.queuedPushes]).to.eql([2, 2]);
        node.setOptions({ concurrency: 1 });
        gates.shift()!(); // a ends: 1 still runs, which is the new limit
        await turns();
        expect([node.activePushes, node.queuedPushes]).to.eql([1, 2]);
        expect(started).to.eql(['a', 'b']);
        gates.shift()!(); // b ends: c starts
        await turns();
        expect([node.activePushes, node.queuedPushes]).to.eql([1, 1]);
        expect(started).to.eql(['a', 'b', 'c']);
        gates.shift()!();
        await turns();
        gates.shift()!();
        await Promise.all(pushes);
        expect(started).to.eql(['a', 'b', 'c', 'd']);
        await model.destroy();
    });

    it('a handled listener added while a push runs hears only of the pushes that start after it', async () => {
        let release!: () => void;
        const node = new CallbackNode<DataFrame>(() => new Promise<void>((r) => (release = r)));
        const model = await ModelBuilder.create().from().via(node).to().build();
        const first = new DataFrame();
        const running = node.push(first);
        await turns();
        const handled: DataFrame[] = [];
        node.on('handled', (f: DataFrame) => handled.push(f));
        release();
        await running;
        expect(handled).to.eql([]);
        const second = new DataFrame();
        const next = node.push(second);
        await turns();
        release();
        await next;
        expect(handled).to.eql([second]);
        await model.destroy();
    });

    it('destroy() twice: one destroy event; pushes still queued resolve', async () => {
        let release!: () => void;
        const node = new CallbackNode<DataFrame>(() => new Promise<void>((r) => (release = r)), undefined, { concurrency: 1 });
        let destroyed = 0;
        node.on('destroy', () => destroyed++);
        const running = node.push(new DataFrame());
        const queued = node.push(new DataFrame());
        expect(node.queuedPushes).to.equal(1);
        await node.destroy();
        await node.destroy();
        expect(destroyed).to.equal(1);
        expect(node.queuedPushes).to.equal(0);
        await queued; // resolved by destroy()
        release();
        await running;
        expect(node.isDestroyed).to.equal(true);
    });
});

describe('Node: emitUpstream, exactly', () => {
    /** src -> a -> b -> sink, every node recording the events it sees. */
    async function chain(middle: Node<DataFrame> = new CallbackNode(undefined, undefined, { name: 'a' })) {
        const src = new CallbackNode(undefined, undefined, { name: 'src' });
        const b = new CallbackNode(undefined, undefined, { name: 'b' });
        const sink = new FailingSink({ name: 'sink' });
        const model = await ModelBuilder.create()
            .withLogger(() => undefined)
            .from()
            .via(src)
            .via(middle)
            .via(b)
            .to(sink)
            .build();
        const seen: string[] = [];
        for (const n of [src, middle, b, sink]) n.on('error', () => seen.push(n.name));
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        return { model, src, b, sink, seen, errors };
    }

    it('an error goes up every node before the one that pushed, three levels up too', async () => {
        const { model, src, seen, errors } = await chain();
        await src.push(new DataFrame());
        await model.whenIdle();
        expect(seen).to.eql(['b', 'a', 'src']);
        expect(errors).to.have.length(1);
        await model.destroy();
    });

    it('a node whose onUpstreamError returns true stops the error: neither the nodes before it nor the model hear of it', async () => {
        class Guard extends Node<DataFrame> {
            public stopped: unknown[] = [];
            protected onUpstreamError(error: unknown): boolean {
                this.stopped.push(error);
                return true;
            }
        }
        const guard = new Guard({ name: 'a' });
        const { model, src, b, seen, errors } = await chain(guard);
        await src.push(new DataFrame());
        await model.whenIdle();
        expect(seen).to.eql(['b', 'a']); // it is emitted on the guard, then stops
        expect(guard.stopped).to.have.length(1);
        expect(errors).to.eql([]);
        // the guard's own report is not stopped by it, and a completed event passes it
        const own = new Error('guard failed');
        guard.emitUpstream('error', own);
        expect(seen).to.eql(['b', 'a', 'a', 'src']);
        expect(errors).to.eql([own]);
        const completed: unknown[] = [];
        src.on('completed', (e) => completed.push(e));
        model.on('completed', (e) => completed.push(e));
        const event = { frameUID: 'f', objectUIDs: [] };
        guard.emitUpstream('completed', event);
        expect(completed).to.eql([event, event]);
        b.emitUpstream('completed', event); // from below the guard: onUpstreamError is for errors only
        expect(completed).to.eql([event, event, event, event]);
        expect(guard.stopped).to.have.length(1);
        await model.destroy();
    });

    it('a node above a diamond hears each event once; the same non-error payload twice is delivered twice', async () => {
        const src = new CallbackNode(undefined, undefined, { name: 'src' });
        const left = new CallbackNode(undefined, undefined, { name: 'left' });
        const right = new CallbackNode(undefined, undefined, { name: 'right' });
        const join = new CallbackSinkNode(() => undefined, { name: 'join' });
        const model = await ModelBuilder.create().from().via(src).via(left).to(join).from(src).via(right).to(join).build();
        expect(join.inputNodes).to.eql([left, right]);
        expect(src.outputNodes).to.eql([left, right]);
        const completed: string[] = [];
        src.on('completed', (e) => completed.push(e.frameUID));
        const frame = new DataFrame();
        await join.push(frame);
        expect(completed).to.eql([frame.uid]);
        const payload = { n: 1 };
        const got: unknown[] = [];
        src.on('custom', (p) => got.push(p));
        model.on('custom', (p) => got.push(p));
        join.emitUpstream('custom', payload);
        join.emitUpstream('custom', payload);
        expect(got).to.eql([payload, payload, payload, payload]);
        await model.destroy();
    });

    it('an error object is emitted once, also as the cause of another, also when its cause chain is a cycle; null every time', () => {
        const node = new Node();
        const got: unknown[] = [];
        node.on('error', (e) => got.push(e));
        const inner = new Error('inner');
        node.emitUpstream('error', inner);
        node.emitUpstream('error', inner);
        const outer = new Error('outer', { cause: inner });
        node.emitUpstream('error', outer);
        const looped = new Error('looped') as Error & { cause?: unknown };
        looped.cause = looped;
        node.emitUpstream('error', looped);
        node.emitUpstream('error', looped);
        node.emitUpstream('error', null);
        node.emitUpstream('error', null);
        const callable = Object.assign(() => undefined, { message: 'callable' }); // an error may be any object, a function too
        node.emitUpstream('error', callable);
        node.emitUpstream('error', callable);
        // compared by message: a failure message of chai would not print the looped error
        expect(got.map((e) => (e === null ? null : (e as Error).message))).to.eql(['inner', 'looped', null, null, 'callable']);
        expect(got[0]).to.equal(inner);
    });

    it('the cause chain is followed 16 errors deep', () => {
        const node = new Node();
        const got: unknown[] = [];
        node.on('error', (e) => got.push(e));
        // e[0] -> e[1] -> ... -> e[16]: 17 errors
        const e: Error[] = [new Error('e16')];
        for (let i = 15; i >= 0; i--) e.unshift(new Error(`e${i}`, { cause: e[0] }));
        node.emitUpstream('error', e[16]);
        node.emitUpstream('error', e[0]); // e16 is its 17th: not looked at
        const f: Error[] = [new Error('f15')];
        for (let i = 14; i >= 0; i--) f.unshift(new Error(`f${i}`, { cause: f[0] }));
        node.emitUpstream('error', f[15]);
        node.emitUpstream('error', f[0]); // f15 is its 16th: a repeat
        expect(got.map((x) => (x as Error).message)).to.eql(['e16', 'e0', 'f15']);
    });

    it('a node without a model emits on itself only, and does not throw', () => {
        const node = new Node();
        const got: unknown[] = [];
        node.on('custom', (p) => got.push(p));
        expect(() => node.emitUpstream('custom', 7)).to.not.throw();
        expect(got).to.eql([7]);
    });

    it('a push whose lastNode is not an inlet: the error is emitted from the failing node itself', async () => {
        const node = new CallbackNode(
            () => {
                throw new Error('bad');
            },
            undefined,
            { name: 'n' },
        );
        const model = await ModelBuilder.create()
            .withLogger(() => undefined)
            .from()
            .via(node)
            .to()
            .build();
        const seen: unknown[] = [];
        node.on('error', (e) => seen.push(e));
        const e = await node.push(new DataFrame(), { lastNode: 'stranger' }).then(
            () => undefined,
            (err) => err,
        );
        await turns();
        expect(seen).to.eql([e]);
        await model.destroy();
    });

    it('through a placeholder: the sink sees the placeholder as its pusher, and the error is reported once', async () => {
        const heard: unknown[] = [];
        class Quiet extends Node<DataFrame> {
            protected onDownstreamError(error: unknown): void {
                heard.push(error);
            }
        }
        const options: PushOptions[] = [];
        const sink = new CallbackSinkNode(
            (_f, o) => {
                options.push(o!);
                throw new Error('disk full');
            },
            { name: 'sink' },
        );
        const quiet = new Quiet({ name: 'quiet' });
        const model = await ModelBuilder.create()
            .withLogger(() => undefined)
            .from()
            .via(quiet)
            .via('mid')
            .to(sink)
            .build();
        const mid = model.findNodeByName('mid')!;
        expect(mid.constructor.name).to.equal('PlaceholderNode');
        const seen: string[] = [];
        for (const n of [quiet, mid, sink]) n.on('error', () => seen.push(n.name));
        const errors: unknown[] = [];
        model.on('error', (e) => errors.push(e));
        await model.push(new DataFrame());
        await model.whenIdle();
        expect(options.map((o) => [o.sourceNode, o.lastNode])).to.eql([[mid.uid, mid.uid]]);
        expect(seen).to.eql(['mid', 'quiet']);
        expect(errors).to.have.length(1);
        expect(heard).to.eql([]); // quiet pushed into the placeholder, whose rejection is the same error
        await model.destroy();
    });
});

describe('Node: defaults and the time of a pull', () => {
    it('a node does not answer pulls and does not handle upstream errors by default (false, not just falsy)', () => {
        class Probe extends Node {
            public probe(): boolean {
                return this.onUpstreamError(new Error('x'));
            }
        }
        expect(new Probe().answersPull).to.equal(false);
        expect(new Probe().probe()).to.equal(false);
    });

    it('a pull enters the time of the model only while its handler runs', async () => {
        const time = new VirtualTimeService({ start: 5000 });
        let during: number | undefined;
        const node = new CallbackNode(undefined, () => void (during = TimeService.currentTime()));
        const model = await ModelBuilder.create().addService(time).from().via(node).to().build();
        const before = TimeService.currentTime();
        const pulled = node.pull();
        expect(TimeService.currentTime()).to.equal(before);
        await pulled;
        expect(during).to.equal(5000);
        await model.destroy();
    });

    it('a build that fails validation takes the links it made away again', async () => {
        const a = new CallbackNode(undefined, undefined, { name: 'a' });
        await expect(ModelBuilder.create().from().via(a).to('nowhere').build()).to.be.rejectedWith(/"nowhere" is used as a node name/);
        expect(a.outlets).to.eql([]);
        expect(a.inlets).to.eql([]);
    });

    it('onceCompleted and whenCompleted name what was destroyed', async () => {
        const model = await ModelBuilder.create().addShape(GraphBuilder.create().from('input').to()).build();
        const input = model.findNodeByName('input')!;
        const wait = input.onceCompleted('f1');
        const plain = whenCompleted(input, ['f2']);
        await model.destroy();
        await expect(wait).to.be.rejectedWith(DestroyedError, 'The node "input" was destroyed before frame f1 completed');
        await expect(plain).to.be.rejectedWith(DestroyedError, 'The node was destroyed before frame f2 completed');
    });
});

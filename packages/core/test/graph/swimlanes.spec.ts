import { expect } from 'chai';
import {
    ModelBuilder,
    GraphBuilder,
    DataFrame,
    DataObject,
    ProcessingNode,
    SinkNode,
    CallbackSinkNode,
    CallbackNode,
    SourceNode,
    NodeError,
    InvalidFrameError,
    Model,
    CompletedEvent,
    ListSourceNode,
    Absolute2DPosition,
    PushOptions,
    OverflowPolicy,
    InvalidValueError,
} from '../../src';

class RecordingNode extends ProcessingNode<DataFrame> {
    public seen: string[] = [];
    public process(frame: DataFrame): DataFrame {
        this.seen.push(frame.uid);
        return frame;
    }
}

class FailingSink extends SinkNode<DataFrame> {
    public onPush(): void {
        throw new Error('disk full');
    }
}

describe('process network: swim lanes', () => {
    it('a push resolves when the receiving node handled it, before the rest of the graph', async () => {
        const order: string[] = [];
        let release!: () => void;
        const gate = new Promise<void>((r) => (release = r));
        const model = await ModelBuilder.create()
            .from()
            .via(
                new CallbackNode(() => {
                    order.push('first');
                }),
            )
            .via(
                new CallbackNode(async () => {
                    await gate;
                    order.push('second');
                }),
            )
            .to(
                new CallbackSinkNode(() => {
                    order.push('sink');
                }),
            )
            .build();
        await model.push(new DataFrame(new DataObject('a')));
        order.push('push resolved');
        expect(order).to.deep.equal(['first', 'push resolved']);
        release();
        await model.whenIdle();
        expect(order).to.deep.equal(['first', 'push resolved', 'second', 'sink']);
        await model.destroy();
    });

    it('a pull travels upstream to the source, which answers with a push', async () => {
        const frames = [new DataFrame(new DataObject('x')), new DataFrame(new DataObject('y'))];
        const received: string[] = [];
        const sink = new CallbackSinkNode((f) => {
            received.push((f as DataFrame).source!.uid);
        });
        const model = await ModelBuilder.create()
            .from(new ListSourceNode(frames))
            .via(new RecordingNode(), new RecordingNode())
            .to(sink)
            .build();
        await sink.pull();
        await model.whenIdle();
        // one pull reaches the source once even though two branches forward it
        expect(received).to.deep.equal(['x', 'x']);
        await model.pull();
        await model.whenIdle();
        expect(received).to.deep.equal(['x', 'x', 'y', 'y']);
        await model.pull(); // the list is empty: onPull resolves undefined, nothing is pushed
        await model.whenIdle();
        expect(received).to.have.length(4);
        await model.destroy();
    });

    it('completed reaches every node upstream and the model once, with frame and object uids', async () => {
        const source = new ListSourceNode([new DataFrame(new DataObject('phone')).addObject(new DataObject('beacon'))]);
        const middle = new RecordingNode();
        const model = await ModelBuilder.create().from(source).via(middle).to().build();
        const events: Record<string, CompletedEvent[]> = { source: [], middle: [], model: [] };
        source.on('completed', (e) => events.source.push(e));
        middle.on('completed', (e) => events.middle.push(e));
        model.on('completed', (e) => events.model.push(e));
        await model.pull();
        await model.whenIdle();
        const frameUID = middle.seen[0];
        for (const list of Object.values(events)) {
            expect(list).to.have.length(1);
            expect(list[0].frameUID).to.equal(frameUID);
            expect(list[0].objectUIDs.sort()).to.deep.equal(['beacon', 'phone']);
        }
        // and the sink stored the objects
        const stored = await model.findDataService(DataObject)!.findByUID('beacon');
        expect(stored).to.be.instanceOf(DataObject);
        await model.destroy();
    });

    it('an error thrown in a sink rejects that push and reaches the source and the model', async () => {
        const source = new ListSourceNode([new DataFrame(new DataObject('a'))]);
        const middle = new RecordingNode();
        const model = await ModelBuilder.create().from(source).via(middle).to(new FailingSink()).build();
        const errors: { source: unknown[]; model: unknown[] } = { source: [], model: [] };
        source.on('error', (e) => errors.source.push(e));
        model.on('error', (e) => errors.model.push(e));
        await model.pull();
        await model.whenIdle();
        expect(errors.source).to.have.length(1);
        expect(errors.model).to.have.length(1);
        const err = errors.model[0] as NodeError;
        expect(err).to.be.instanceOf(NodeError);
        expect(err.message).to.contain('disk full');
        expect(err.frameUID).to.equal(middle.seen[0]);
        await model.destroy();
    });

    it('a failing node rejects a direct push with a NodeError, and the model keeps running', async () => {
        let n = 0;
        const stored: string[] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(
                new CallbackNode((f) => {
                    if (n++ === 0) throw new Error('bad frame');
                    return f;
                }),
            )
            .to(
                new CallbackSinkNode((f) => {
                    stored.push((f as DataFrame).source!.uid);
                }),
            )
            .build();
        const first = model.push(new DataFrame(new DataObject('one')));
        await expect(first).to.be.rejectedWith(NodeError, /bad frame/);
        await model.push(new DataFrame(new DataObject('two')));
        await model.whenIdle();
        expect(stored).to.deep.equal(['two']);
        await model.destroy();
    });

    it('push of undefined, or of something that is not a frame, is an InvalidFrameError', async () => {
        const model = await ModelBuilder.create().from().to().build();
        await expect(model.push(undefined as any)).to.be.rejectedWith(InvalidFrameError, /undefined/);
        await expect(model.push({ uid: 'x' } as any)).to.be.rejectedWith(InvalidFrameError, /Object/);
        await model.destroy();
    });

    it('a source passes a frame that has neither a source nor objects (a tick) on as it is', async () => {
        class Empty extends SourceNode {
            public async onPull() {
                return new DataFrame();
            }
        }
        const source = new Empty();
        const model = await ModelBuilder.create().from(source).to().build();
        const seen: number[] = [];
        model.findAllNodes(SinkNode)[0].on('push', (f: DataFrame) => seen.push(f.objectCount));
        await source.push(new DataFrame());
        await model.pull();
        await model.whenIdle();
        expect(seen).to.deep.equal([0, 0]);
        await model.destroy();
    });

    it('sources merge frame objects with stored ones: a frame carries the last known position', async () => {
        const model = await ModelBuilder.create().from(new ListSourceNode([])).to().build();
        const source = model.findAllNodes(ListSourceNode)[0];
        const known = new DataObject('phone');
        known.setPosition(new Absolute2DPosition(3, 4));
        await model.findDataService(DataObject)!.insert(known.uid, known);
        const seen: DataFrame[] = [];
        model.findAllNodes(SinkNode)[0].on('push', (f: DataFrame) => seen.push(f));
        const fresh = new DataObject('phone');
        source.add(new DataFrame(fresh));
        await model.pull();
        await model.whenIdle();
        const pos = seen[0].source!.getPosition() as Absolute2DPosition;
        expect([pos.x, pos.y]).to.deep.equal([3, 4]);
        expect(seen[0].source).to.not.equal(fresh); // a fresh copy travels, the original is untouched
        expect(fresh.position).to.equal(undefined);
        await model.destroy();
    });

    describe('overflow policies of a slow node (concurrency 1, queueSize 2, five frames pushed at once)', () => {
        /** f1 is handled at once, f2 and f3 wait, f4 and f5 find the queue full. */
        async function overflow(policy: OverflowPolicy | undefined) {
            const handled: string[] = [];
            let release!: () => void;
            const gate = new Promise<void>((r) => (release = r));
            const slow = new CallbackNode(
                async (f) => {
                    await gate;
                    handled.push(f.source!.uid);
                    return f;
                },
                undefined,
                {
                    concurrency: 1,
                    queueSize: 2,
                    ...(policy ? { overflow: policy } : {}),
                },
            );
            const dropped: DataFrame[] = [];
            slow.on('drop', (f: DataFrame) => dropped.push(f));
            const model = await ModelBuilder.create().from().via(slow).to().build();
            const frames = ['f1', 'f2', 'f3', 'f4', 'f5'].map((uid) => new DataFrame(new DataObject(uid)));
            const outcomes: string[] = [];
            const pushes = frames.map((f) =>
                slow.push(f).then(
                    () => outcomes.push(`${f.source!.uid} ok`),
                    (e) => outcomes.push(`${f.source!.uid} ${e.constructor.name}: ${e.message}`),
                ),
            );
            const waiting = slow.queuedPushes;
            release();
            await Promise.all(pushes);
            await model.whenIdle();
            await model.destroy();
            return { handled, dropped, frames, outcomes: outcomes.sort(), waiting };
        }

        it('drop-oldest (the default) keeps the freshest frames; the dropped pushes resolve', async () => {
            const r = await overflow('drop-oldest');
            expect(r.waiting).to.equal(2);
            expect(r.handled).to.deep.equal(['f1', 'f4', 'f5']);
            expect(r.dropped).to.deep.equal([r.frames[1], r.frames[2]]);
            expect(r.outcomes).to.deep.equal(['f1 ok', 'f2 ok', 'f3 ok', 'f4 ok', 'f5 ok']);
            const dflt = await overflow(undefined);
            expect(dflt.handled).to.deep.equal(['f1', 'f4', 'f5']);
            expect(dflt.dropped).to.deep.equal([dflt.frames[1], dflt.frames[2]]);
        });

        it('drop-newest keeps the waiting frames and drops the incoming ones; their pushes resolve', async () => {
            const r = await overflow('drop-newest');
            expect(r.handled).to.deep.equal(['f1', 'f2', 'f3']);
            expect(r.dropped).to.deep.equal([r.frames[3], r.frames[4]]);
            expect(r.outcomes).to.deep.equal(['f1 ok', 'f2 ok', 'f3 ok', 'f4 ok', 'f5 ok']);
        });

        it('reject rejects the pushes that find the queue full with a BackpressureError naming the node', async () => {
            const r = await overflow('reject');
            expect(r.handled).to.deep.equal(['f1', 'f2', 'f3']);
            expect(r.dropped).to.deep.equal([]);
            expect(r.outcomes.slice(0, 3)).to.deep.equal(['f1 ok', 'f2 ok', 'f3 ok']);
            expect(r.outcomes[3]).to.match(/^f4 BackpressureError: Node ".+" is full \(2 queued\)$/);
            expect(r.outcomes[4]).to.match(/^f5 BackpressureError: /);
        });

        it('queue never drops: every frame is handled, in order', async () => {
            const r = await overflow('queue');
            expect(r.waiting).to.equal(4);
            expect(r.handled).to.deep.equal(['f1', 'f2', 'f3', 'f4', 'f5']);
            expect(r.dropped).to.deep.equal([]);
            expect(r.outcomes).to.deep.equal(['f1 ok', 'f2 ok', 'f3 ok', 'f4 ok', 'f5 ok']);
        });

        it("block (WorkerNode's old name) is queue; an unknown policy is an InvalidValueError naming the four", async () => {
            const r = await overflow('block' as OverflowPolicy);
            expect(r.waiting).to.equal(4);
            expect(r.handled).to.deep.equal(['f1', 'f2', 'f3', 'f4', 'f5']);
            expect(() => new CallbackNode(undefined, undefined, { overflow: 'drop' as OverflowPolicy })).to.throw(
                InvalidValueError,
                'Node overflow must be one of queue, drop-oldest, drop-newest, reject (got "drop")',
            );
            expect(() => new CallbackNode().setOptions({ overflow: 'newest' as OverflowPolicy })).to.throw(InvalidValueError);
        });
    });

    it('push options name the node that pushed (options.sourceNode)', async () => {
        const a = new CallbackNode(undefined, undefined, { name: 'a' });
        const seen: PushOptions[] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(a)
            .to(
                new CallbackSinkNode((_f, o) => {
                    seen.push(o!);
                }),
            )
            .build();
        await model.push(new DataFrame(new DataObject()));
        await model.whenIdle();
        expect(seen[0].sourceNode).to.equal(a.uid);
        await model.destroy();
    });

    it('a model is a node: nested, its outlet pushes on to what follows it', async () => {
        const inner = await ModelBuilder.create().from().via(new RecordingNode()).to().build();
        const got: string[] = [];
        const outer = await ModelBuilder.create()
            .from()
            .via(inner as Model)
            .to(
                new CallbackSinkNode((f) => {
                    got.push((f as DataFrame).source!.uid);
                }),
            )
            .build();
        await outer.push(new DataFrame(new DataObject('nested')));
        await outer.whenIdle();
        await inner.whenIdle();
        expect(got).to.deep.equal(['nested']);
        await outer.destroy();
        await inner.destroy();
    });

    it('GraphBuilder shapes added to a model join on names', async () => {
        const got: string[] = [];
        const model = await ModelBuilder.create()
            .addShape(GraphBuilder.create().from().via(new RecordingNode()).to('middle'))
            .addShape(
                GraphBuilder.create()
                    .from('middle')
                    .to(
                        new CallbackSinkNode((f) => {
                            got.push((f as DataFrame).source!.uid);
                        }),
                    ),
            )
            .build();
        await model.push(new DataFrame(new DataObject('joined')));
        await model.whenIdle();
        expect(got).to.deep.equal(['joined']);
        expect(model.findNodeByName('middle')).to.not.equal(undefined);
        expect(model.findNodeByName('nope')).to.equal(undefined);
        await model.destroy();
    });
});

import { expect } from 'chai';
import {
    DataFrame,
    DataObject,
    TimeUnit,
    ModelBuilder,
    GraphBuilder,
    CallbackSinkNode,
    CallbackNode,
    GraphValidationError,
    ReferenceSpace,
    Absolute2DPosition,
    LengthUnit,
    VirtualTimeService,
    MemoryBufferNode,
    CallbackSourceNode,
    BalanceNode,
    ThrottleNode,
    DebounceNode,
    InvalidValueError,
} from '../../src';
import { virtualModel, positioned } from './helpers';

const uids = (frames: DataFrame[]) => frames.map((f) => f.source!.uid);

describe('flow shapes', () => {
    it('debounce: a burst on the virtual clock yields one frame (leading edge), then the next after the interval', async () => {
        const { model, time, out } = await virtualModel((s) => s.debounce(10, TimeUnit.MILLISECOND));
        for (let i = 0; i < 5; i++) {
            await model.push(new DataFrame(new DataObject(`b${i}`)));
            await time.advance(2); // 2 ms apart: all inside 10 ms of the first
        }
        await model.whenIdle();
        expect(uids(out)).to.deep.equal(['b0']);
        await time.advance(10);
        await model.push(new DataFrame(new DataObject('later')));
        await model.whenIdle();
        expect(uids(out)).to.deep.equal(['b0', 'later']);
        await model.destroy();
    });

    it('debounce: a frame exactly one interval after the last one that passed passes; one just before is dropped', async () => {
        const { model, time, out } = await virtualModel((s) => s.debounce(10, TimeUnit.MILLISECOND));
        const dropped: string[] = [];
        model.findAllNodes(DebounceNode)[0].on('drop', (f: DataFrame) => dropped.push(f.source!.uid));
        const at = async (t: number, uid: string) => {
            await time.setTime(t);
            await model.push(new DataFrame(new DataObject(uid)));
            await model.whenIdle();
        };
        await at(0, 'p0');
        await at(9, 'd9'); // 9 ms after p0
        await at(10, 'p10'); // exactly 10 ms after p0
        await at(19, 'd19');
        await at(20, 'p20'); // the interval counts from p10, not from the dropped d19
        await at(29, 'd29');
        expect(uids(out)).to.deep.equal(['p0', 'p10', 'p20']);
        expect(dropped).to.deep.equal(['d9', 'd19', 'd29']);
        await model.destroy();
    });

    it('debounce trailing: only the last frame of a burst, after a quiet interval', async () => {
        const { model, time, out } = await virtualModel((s) => s.debounce(10, TimeUnit.MILLISECOND, { mode: 'trailing' }));
        for (let i = 0; i < 4; i++) {
            await model.push(new DataFrame(new DataObject(`t${i}`)));
            await time.advance(3);
        }
        expect(out).to.have.length(0);
        await time.advance(10);
        expect(uids(out)).to.deep.equal(['t3']);
        await model.destroy();
    });

    it('throttle: frames leave at least the interval apart, in order', async () => {
        const { model, time, out } = await virtualModel((s) => s.throttle(5, TimeUnit.MILLISECOND));
        const stamps: number[] = [];
        model.findAllNodes(CallbackSinkNode)[0].on('push', () => stamps.push(time.now()));
        for (let i = 0; i < 4; i++) await model.push(new DataFrame(new DataObject(`r${i}`)));
        await time.advance(20);
        expect(uids(out)).to.deep.equal(['r0', 'r1', 'r2', 'r3']);
        expect(stamps).to.deep.equal([0, 5, 10, 15]);
        await model.destroy();
    });

    it('throttle overflow: beyond maxQueued the oldest waiting frame is dropped, announced with a drop event', async () => {
        const { model, time, out } = await virtualModel((s) => s.throttle(5, TimeUnit.MILLISECOND, { maxQueued: 2 }));
        const throttle = model.findAllNodes(ThrottleNode)[0];
        const dropped: DataFrame[] = [];
        throttle.on('drop', (f: DataFrame) => dropped.push(f));
        const frames = ['q0', 'q1', 'q2', 'q3', 'q4'].map((uid) => new DataFrame(new DataObject(uid)));
        for (const f of frames) await model.push(f);
        await model.whenIdle();
        // q0 left at once; q1 and q2 waited, then q3 and q4 pushed them out (oldest first)
        expect(uids(out)).to.deep.equal(['q0']);
        expect(dropped).to.deep.equal([frames[1], frames[2]]);
        await time.advance(5);
        expect(uids(out)).to.deep.equal(['q0', 'q3']);
        await time.advance(5);
        expect(uids(out)).to.deep.equal(['q0', 'q3', 'q4']);
        expect(dropped).to.have.length(2);
        expect(time.pendingTimers).to.equal(0); // nothing waits, nothing is scheduled
        await model.destroy();
    });

    it('throttle keeps 100 frames waiting by default', async () => {
        const { model, time, out } = await virtualModel((s) => s.throttle(1, TimeUnit.MILLISECOND));
        const dropped: string[] = [];
        model.findAllNodes(ThrottleNode)[0].on('drop', (f: DataFrame) => dropped.push(f.source!.uid));
        for (let i = 0; i <= 102; i++) await model.push(new DataFrame(new DataObject(`n${i}`)));
        await model.whenIdle();
        expect(dropped).to.deep.equal(['n1', 'n2']); // n0 left at once; n1..n102 are 102 waiting, two too many
        await time.advance(100);
        expect(out).to.have.length(101);
        expect(out[1].source!.uid).to.equal('n3');
        await model.destroy();
    });

    it('debounce and throttle cancel their pending timers when the model is destroyed', async () => {
        for (const draw of [
            (s: any) => s.debounce(10, TimeUnit.MILLISECOND, { mode: 'trailing' }),
            (s: any) => s.throttle(10, TimeUnit.MILLISECOND),
        ]) {
            const { model, time, out } = await virtualModel(draw);
            for (const uid of ['x0', 'x1', 'x2']) await model.push(new DataFrame(new DataObject(uid)));
            await model.whenIdle();
            expect(time.pendingTimers).to.equal(1); // one timer, however many frames wait
            const before = out.length;
            await model.destroy();
            expect(time.pendingTimers).to.equal(0);
            await time.advance(50);
            expect(out).to.have.length(before);
        }
    });

    it('debounce and throttle reject intervals they cannot keep, with an InvalidValueError naming the value', () => {
        expect(() => new DebounceNode(-1)).to.throw(InvalidValueError, 'Debounce interval must be >= 0 (got -1)');
        expect(() => new DebounceNode(NaN)).to.throw(InvalidValueError, /got NaN/);
        expect(() => new ThrottleNode(0)).to.throw(InvalidValueError, 'Throttle interval must be > 0 (got 0)');
        expect(() => new ThrottleNode(-5)).to.throw(InvalidValueError, /got -5/);
        expect(() => new ThrottleNode(NaN)).to.throw(InvalidValueError, /got NaN/);
    });

    it('debounce(0) passes every frame; the default interval is 100 ms', async () => {
        const zero = await virtualModel((s) => s.via(new DebounceNode(0)));
        for (const uid of ['z0', 'z1', 'z2']) await zero.model.push(new DataFrame(new DataObject(uid)));
        await zero.model.whenIdle();
        expect(uids(zero.out)).to.deep.equal(['z0', 'z1', 'z2']);
        await zero.model.destroy();
        const dflt = await virtualModel((s) => s.via(new DebounceNode()));
        for (const [t, uid] of [
            [0, 'a'],
            [99, 'b'],
            [100, 'c'],
        ] as const) {
            await dflt.time.setTime(t);
            await dflt.model.push(new DataFrame(new DataObject(uid)));
            await dflt.model.whenIdle();
        }
        expect(uids(dflt.out)).to.deep.equal(['a', 'c']);
        await dflt.model.destroy();
    });

    it('convertUnit: positions and their accuracies change unit, not place', async () => {
        const { model, out } = await virtualModel((s) => s.convertUnit(LengthUnit.CENTIMETER));
        const cm = positioned('m', 1.5, -2, 0.25);
        const already = new DataObject('cm').setPosition(new Absolute2DPosition(7, 8, LengthUnit.CENTIMETER));
        cm.addObject(already);
        cm.addObject(new DataObject('none'));
        await model.push(cm);
        await model.whenIdle();
        const p = out[0].getObjectByUID('m')!.getPosition() as Absolute2DPosition;
        expect([p.x, p.y, p.unit]).to.deep.equal([150, -200, LengthUnit.CENTIMETER]);
        expect(p.accuracy.valueOf()).to.equal(25);
        expect(p.accuracy.unit).to.equal(LengthUnit.CENTIMETER);
        const q = out[0].getObjectByUID('cm')!.getPosition() as Absolute2DPosition;
        expect([q.x, q.y, q.unit]).to.deep.equal([7, 8, LengthUnit.CENTIMETER]);
        expect(out[0].getObjectByUID('none')!.getPosition()).to.equal(undefined);
        await model.destroy();
    });

    it('delay: a frame arrives exactly after the delay', async () => {
        const { model, time, out } = await virtualModel((s) => s.delay(7, TimeUnit.MILLISECOND));
        await model.push(new DataFrame(new DataObject('d')));
        await time.advance(6);
        expect(out).to.have.length(0);
        await time.advance(1);
        expect(uids(out)).to.deep.equal(['d']);
        await model.destroy();
    });

    it('sample: the latest frame once per interval, nothing when none arrived', async () => {
        const { model, time, out } = await virtualModel((s) => s.sample(10, TimeUnit.MILLISECOND));
        await model.push(new DataFrame(new DataObject('s1')));
        await model.push(new DataFrame(new DataObject('s2')));
        await time.advance(10);
        await time.advance(10);
        await model.push(new DataFrame(new DataObject('s3')));
        await time.advance(10);
        expect(uids(out)).to.deep.equal(['s2', 's3']);
        await model.destroy();
    });

    it('timedPull: pulls a pull-based source at the interval', async () => {
        const time = new VirtualTimeService();
        let n = 0;
        const out: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .addService(time)
            .from(new CallbackSourceNode(() => new DataFrame(new DataObject(`p${n++}`))))
            .timedPull(5, TimeUnit.MILLISECOND)
            .to(
                new CallbackSinkNode((f) => {
                    out.push(f as DataFrame);
                }),
            )
            .build();
        await time.advance(20);
        expect(uids(out)).to.deep.equal(['p0', 'p1', 'p2', 'p3']);
        await model.destroy();
        await time.advance(20);
        expect(out).to.have.length(4); // destroyed: no more pulls
    });

    it('chunk and flatten: arrays of n frames (or fewer at the timeout), then single frames again', async () => {
        const arrays: number[] = [];
        const { model, time, out } = await virtualModel((s) =>
            s
                .chunk(3, 10, TimeUnit.MILLISECOND)
                .via(new CallbackNode((f) => f, undefined))
                .flatten(),
        );
        model.findAllNodes(CallbackNode)[0].on('push', (f: any) => arrays.push(Array.isArray(f) ? f.length : 1));
        for (let i = 0; i < 7; i++) await model.push(new DataFrame(new DataObject(`c${i}`)));
        await model.whenIdle();
        expect(arrays).to.deep.equal([3, 3]);
        await time.advance(10);
        expect(arrays).to.deep.equal([3, 3, 1]);
        expect(uids(out)).to.deep.equal(['c0', 'c1', 'c2', 'c3', 'c4', 'c5', 'c6']);
        await model.destroy();
    });

    it('buffer: holds pushed frames and hands out the oldest per pull', async () => {
        const buffer = new MemoryBufferNode();
        const out: DataFrame[] = [];
        const sink = new CallbackSinkNode((f) => {
            out.push(f as DataFrame);
        });
        const model = await ModelBuilder.create().from().via(buffer).to(sink).build();
        await model.push(new DataFrame(new DataObject('a')));
        await model.push(new DataFrame(new DataObject('b')));
        expect(out).to.have.length(0);
        expect(buffer.size).to.equal(2);
        await sink.pull();
        await model.whenIdle();
        expect(uids(out)).to.deep.equal(['a']);
        await sink.pull();
        await model.whenIdle();
        expect(uids(out)).to.deep.equal(['a', 'b']);
        await model.destroy();
    });

    it('balance sends each frame to one branch; broadcast gives each branch its own copy', async () => {
        const a: string[] = [],
            b: string[] = [];
        const na = new CallbackNode((f) => {
            a.push(f.source!.uid);
            f.source!.displayName = 'a';
        });
        const nb = new CallbackNode((f) => {
            b.push(f.source!.uid);
        });
        const model = await ModelBuilder.create().from().balance(na, nb).to().build();
        for (const uid of ['1', '2', '3', '4']) await model.push(new DataFrame(new DataObject(uid)));
        await model.whenIdle();
        expect(a).to.deep.equal(['1', '3']);
        expect(b).to.deep.equal(['2', '4']);
        expect(model.findAllNodes(BalanceNode)).to.have.length(1);
        await model.destroy();

        const names: (string | undefined)[] = [];
        const x = new CallbackNode((f) => {
            f.source!.displayName = 'changed by x';
        });
        const y = new CallbackNode((f) => {
            names.push(f.source!.displayName);
        });
        const m2 = await ModelBuilder.create().from().broadcast(x, y).to().build();
        await m2.push(new DataFrame(new DataObject('shared')));
        await m2.whenIdle();
        expect(names).to.deep.equal([undefined]);
        await m2.destroy();
    });

    it('timeSync: frames of sources with different latency leave in timestamp order', async () => {
        const { model, time, out } = await virtualModel((s) => s.timeSync({ window: 10 }));
        await time.advance(20);
        const late = positioned('late', 0, 0, 1, 12); // created at t=12, arrives at t=20
        const early = positioned('early', 0, 0, 1, 15);
        const first = positioned('first', 0, 0, 1, 5);
        await model.push(early);
        await model.push(late);
        await model.push(first); // at t=20 it is already past its window: released at once
        await time.advance(10);
        expect(uids(out)).to.deep.equal(['first', 'late', 'early']);
        await model.destroy();
    });

    it('clone({ repack }) gives a new uid and the current timestamp with copied objects', async () => {
        const { model, time, out } = await virtualModel((s) => s.clone({ repack: true }));
        await time.advance(42);
        const frame = new DataFrame(new DataObject('orig'));
        frame.createdTimestamp = 1;
        await model.push(frame);
        await model.whenIdle();
        expect(out[0].uid).to.not.equal(frame.uid);
        expect(out[0].createdTimestamp).to.equal(42);
        expect(out[0].source!.uid).to.equal('orig');
        await model.destroy();
    });

    it('filter and filterObjects drop frames and objects', async () => {
        const { model, out } = await virtualModel((s) => s.filter((f) => f.source!.uid !== 'drop').filterObjects((o) => o.uid !== 'noise'));
        await model.push(new DataFrame(new DataObject('drop')));
        await model.push(new DataFrame(new DataObject('keep')).addObject(new DataObject('noise')));
        await model.whenIdle();
        expect(uids(out)).to.deep.equal(['keep']);
        expect(out[0].getObjects().map((o) => o.uid)).to.deep.equal(['keep']);
        await model.destroy();
    });

    it('convertFromSpace stores space positions globally; convertUnit changes the unit', async () => {
        const space = new ReferenceSpace().translation(10, 0, 0);
        const { model, out } = await virtualModel((s) => s.convertFromSpace(space).convertUnit(LengthUnit.CENTIMETER));
        await model.push(positioned('o', 12, 3));
        await model.whenIdle();
        const p = out[0].source!.position as Absolute2DPosition;
        expect(p.unit).to.equal(LengthUnit.CENTIMETER);
        expect(p.x).to.be.closeTo(200, 1e-9);
        expect(p.y).to.be.closeTo(300, 1e-9);
        await model.destroy();
    });

    it('throttle and timeSync can break a feedback loop', async () => {
        for (const draw of [(g: any) => g.throttle(5, TimeUnit.MILLISECOND), (g: any) => g.timeSync({ window: 5 })]) {
            const model = await ModelBuilder.create()
                .addService(new VirtualTimeService())
                .addShape(GraphBuilder.create().from().via('loop2').to())
                .addShape(draw(GraphBuilder.create().from('loop2')).to('loop2'))
                .build();
            expect(model.findNodeByName('loop2')).to.not.equal(undefined);
            await model.destroy();
        }
    });

    it('a feedback loop through a debounce builds and runs; one without a breaking node is rejected', async () => {
        const time = new VirtualTimeService();
        let passes = 0;
        const model = await ModelBuilder.create()
            .addService(time)
            .addShape(GraphBuilder.create().from().to('loop'))
            .addShape(
                GraphBuilder.create()
                    .from('loop')
                    .via(
                        new CallbackNode(() => {
                            passes++;
                        }),
                    )
                    .to('back'),
            )
            .addShape(GraphBuilder.create().from('back').debounce(10, TimeUnit.MILLISECOND).to('loop'))
            .build();
        await model.push(new DataFrame(new DataObject('x')));
        await model.whenIdle();
        expect(passes).to.equal(2); // through once, back through the debounce once, then dropped
        await model.destroy();

        const build = ModelBuilder.create()
            .addShape(GraphBuilder.create().from().to('a'))
            .addShape(GraphBuilder.create().from('a').via(new CallbackNode()).to('b'))
            .addShape(GraphBuilder.create().from('b').to('a'))
            .build();
        await expect(build).to.be.rejectedWith(GraphValidationError, /Endless loop/);
    });

    it('a name that leads nowhere is a build error that names it', async () => {
        await expect(ModelBuilder.create().from().to('nowhere').build()).to.be.rejectedWith(GraphValidationError, /"nowhere"/);
        // a name with nothing upstream is an inlet that can be pushed into
        const model = await ModelBuilder.create().from('entry').via(new CallbackNode()).to().build();
        await model.findNodeByName('entry')!.push(new DataFrame(new DataObject('in')));
        await model.whenIdle();
        expect(await model.findDataService(DataObject)!.findByUID('in')).to.be.instanceOf(DataObject);
        await model.destroy();
    });
});

describe('ThrottleNode without an interval (upstream 1.x form)', () => {
    it('lets one frame at a time through: the next leaves when the sink handled the previous', async () => {
        const { ThrottleNode, ModelBuilder, CallbackSinkNode, DataFrame, DataObject } = await import('../../src');
        const log: string[] = [];
        const gates: Array<() => void> = [];
        const model = await ModelBuilder.create()
            .from()
            .via(new ThrottleNode())
            .to(
                new CallbackSinkNode(
                    (f) =>
                        new Promise<void>((resolve) => {
                            log.push(`start ${(f as any).source.uid}`);
                            gates.push(() => {
                                log.push(`end ${(f as any).source.uid}`);
                                resolve();
                            });
                        }),
                ),
            )
            .build();
        const pushes = ['a', 'b', 'c'].map((uid) => model.push(new DataFrame(new DataObject(uid))));
        const settle = () => new Promise((r) => setImmediate(r));
        await settle();
        expect(log).to.eql(['start a']); // b and c wait
        for (let i = 0; i < 3; i++) {
            gates.shift()!();
            await settle();
            await settle();
        }
        await Promise.all(pushes);
        expect(log).to.eql(['start a', 'end a', 'start b', 'end b', 'start c', 'end c']);
        await model.destroy();
    });

    it("maxQueued bounds the frames waiting behind the one in progress, under the node's overflow policy", async () => {
        const { ThrottleNode, ModelBuilder, CallbackSinkNode, DataFrame, DataObject, BackpressureError } = await import('../../src');
        const gates: Array<() => void> = [];
        const seen: string[] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(new ThrottleNode(undefined, undefined, { maxQueued: 1, overflow: 'reject' }))
            .to(
                new CallbackSinkNode(
                    (f) =>
                        new Promise<void>((resolve) => {
                            seen.push((f as any).source.uid);
                            gates.push(resolve);
                        }),
                ),
            )
            .build();
        const a = model.push(new DataFrame(new DataObject('a')));
        const b = model.push(new DataFrame(new DataObject('b'))); // waits: the one queued frame
        const c = model.push(new DataFrame(new DataObject('c'))); // refused: the queue of one is full
        let outcome: any = 'pending';
        c.then(
            () => (outcome = 'resolved'),
            (e) => (outcome = e),
        );
        for (let i = 0; i < 3; i++) await new Promise((r) => setImmediate(r));
        // the model's push rejects with the inlet's NodeError, caused by the node's refusal
        expect(outcome.cause ?? outcome, String(outcome)).to.be.instanceOf(BackpressureError);
        while (gates.length > 0 || seen.length < 2) {
            await new Promise((r) => setImmediate(r));
            gates.shift()?.();
        }
        await Promise.all([a, b]);
        expect(seen).to.eql(['a', 'b']);
        await model.destroy();
    });
});

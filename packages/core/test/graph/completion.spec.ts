import { expect } from 'chai';
import {
    ModelBuilder,
    GraphBuilder,
    DataFrame,
    DataObject,
    CallbackNode,
    CallbackSinkNode,
    FrameFilterNode,
    PushPromise,
    DestroyedError,
    VirtualTimeService,
    TimeUnit,
    whenCompleted,
    EventEmitter,
} from '../../src';

describe('completion: PushPromise.completed() and onceCompleted()', () => {
    it('model.push(frame).completed() resolves after the sink handled the frame, not before', async () => {
        const order: string[] = [];
        const model = await ModelBuilder.create()
            .from()
            .via(new CallbackNode(() => void order.push('via')))
            .to(new CallbackSinkNode(() => void order.push('sink')))
            .build();
        const frame = new DataFrame(new DataObject('o'));
        const push = model.push(frame);
        expect(push).to.be.instanceOf(PushPromise);
        let listened = 0;
        await push.completed(() => listened++);
        order.push('completed');
        expect(order).to.eql(['via', 'sink', 'completed']);
        expect(listened).to.equal(1);
        expect(model.listenerCount('completed')).to.equal(0); // the listener is gone
        await model.destroy();
    });

    it('completed() waits for a delayed frame (virtual time) and for every frame of an array', async () => {
        const time = new VirtualTimeService();
        const model = await ModelBuilder.create().addService(time).from().delay(100, TimeUnit.MILLISECOND).to().build();
        const frames = [new DataFrame(new DataObject('a')), new DataFrame(new DataObject('b'))];
        let done = false;
        const completed = model.push(frames).completed(() => (done = true));
        await model.push(new DataFrame(new DataObject('other')));
        await time.advance(99);
        expect(done).to.equal(false);
        await time.advance(1);
        await completed;
        expect(done).to.equal(true);
        await model.destroy();
    });

    it('completed() rejects when the push fails, and when the model is destroyed first', async () => {
        const failing = await ModelBuilder.create()
            .from()
            .via(
                new CallbackNode(() => {
                    throw new Error('broken sensor');
                }),
            )
            .to()
            .build();
        failing.on('error', () => undefined);
        await failing
            .push(new DataFrame())
            .completed()
            .then(
                () => expect.fail('resolved'),
                (e) => expect(String(e.message ?? e)).to.contain('broken sensor'),
            );
        await failing.destroy();

        const dropping = await ModelBuilder.create()
            .from()
            .via(new FrameFilterNode(() => false))
            .to()
            .build();
        const completed = dropping.push(new DataFrame()).completed();
        await dropping.whenIdle();
        await dropping.destroy();
        await completed.then(
            () => expect.fail('resolved'),
            (e) => expect(e).to.be.instanceOf(DestroyedError),
        );
    });

    it('node.onceCompleted(uid) on a named inlet of a shape, and then() gives a plain promise', async () => {
        const model = await ModelBuilder.create().addShape(GraphBuilder.create().from('input').store()).build();
        const input = model.findNodeByName('input')!;
        const frame = new DataFrame(new DataObject('x'));
        const other = new DataFrame(new DataObject('y'));
        let completed = false;
        const wait = input.onceCompleted(frame.uid).then(() => (completed = true));
        await input.push(other);
        await model.whenIdle();
        expect(completed).to.equal(false);
        await input.push(frame);
        await wait;
        expect(completed).to.equal(true);
        expect(await model.findDataService(DataObject)!.findByUID('x')).to.be.instanceOf(DataObject);
        expect(model.push(new DataFrame()).then(() => 1)).to.not.be.instanceOf(PushPromise);
        await model.destroy();
    });
});

describe('LoggingSinkNode', () => {
    it('without a function it logs each serialised frame to the model logger at debug level', async () => {
        const { LoggingSinkNode, InvalidValueError } = await import('../../src');
        const logged: Array<[string, string, any]> = [];
        expect(() => new LoggingSinkNode({ name: 'log' } as any)).to.throw(InvalidValueError, /logger function/);
        const sink = new LoggingSinkNode(undefined, { name: 'log' });
        const m = await ModelBuilder.create()
            .withLogger((level, message, data) => void logged.push([level, message, data]))
            .from()
            .to(sink)
            .build();
        const frame = new DataFrame(new DataObject('o'));
        await m.push(frame).completed();
        expect(logged).to.have.length(1);
        expect(logged[0][0]).to.equal('debug');
        expect(logged[0][1]).to.equal(`Frame ${frame.uid} reached log`);
        expect(logged[0][2].__type).to.equal('DataFrame');
        await m.destroy();
    });

    describe('whenCompleted(emitter, uids) and PushPromise, exactly', () => {
        const settled = async (p: Promise<unknown>): Promise<string> => {
            let state = 'pending';
            p.then(
                () => (state = 'resolved'),
                (e: Error) => (state = `rejected: ${e.message}`),
            );
            for (let i = 0; i < 3; i++) await new Promise((r) => setImmediate(r));
            return state;
        };

        it('resolves once every uid completed, ignores other uids and events without one, and removes its listeners', async () => {
            const emitter = new EventEmitter();
            const done = whenCompleted(emitter, ['a', 'b']);
            emitter.emit('completed', undefined);
            emitter.emit('completed', { frameUID: 'other' });
            emitter.emit('completed', { frameUID: 'a' });
            expect(await settled(done)).to.equal('pending');
            emitter.emit('completed', { frameUID: 'b' });
            expect(await settled(done)).to.equal('resolved');
            expect(emitter.listenerCount('completed')).to.equal(0);
            expect(emitter.listenerCount('destroy')).to.equal(0);
            expect(await settled(whenCompleted(new EventEmitter(), []))).to.equal('resolved');
        });

        it('rejects with a DestroyedError naming what was destroyed and the frames still waiting', async () => {
            const emitter = new EventEmitter();
            const done = whenCompleted(emitter, ['a', 'b', 'c'], 'model');
            emitter.emit('completed', { frameUID: 'b' });
            emitter.emit('destroy');
            expect(await settled(done)).to.equal('rejected: The model was destroyed before frame a, c completed');
            await done.catch((e) => expect(e).to.be.instanceOf(DestroyedError));
            expect(emitter.listenerCount('completed')).to.equal(0);
            expect(emitter.listenerCount('destroy')).to.equal(0);
        });

        it('completed() starts waiting once and returns the same promise; then() gives a plain Promise', async () => {
            let waits = 0;
            let finish!: () => void;
            const p = PushPromise._of(Promise.resolve(), () => {
                waits++;
                return new Promise<void>((r) => (finish = r));
            });
            const first = p.completed();
            expect(p.completed()).to.equal(first);
            expect(waits).to.equal(1);
            const chained = p.then(() => 1);
            expect(chained).to.not.be.instanceOf(PushPromise);
            expect(chained).to.be.instanceOf(Promise);
            expect(await settled(first)).to.equal('pending');
            finish();
            expect(await settled(first)).to.equal('resolved');
        });
    });
});

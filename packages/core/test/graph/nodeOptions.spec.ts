import { expect } from 'chai';
import {
    ModelBuilder,
    CallbackNode,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    InvalidValueError,
    InvalidFrameError,
    BackpressureError,
    DestroyedError,
    NodeError,
} from '../../src';

/** A model from() -> node -> to() that logs nothing (the errors are the subject). */
const quietModel = (node: CallbackNode<DataFrame>) =>
    ModelBuilder.create()
        .withLogger(() => undefined)
        .from()
        .via(node)
        .to()
        .build();

const turns = async (n = 3) => {
    for (let i = 0; i < n; i++) await new Promise((r) => setImmediate(r));
};

describe('Node: setOptions, frame validation and error wrapping, exactly', () => {
    it('setOptions renames before the build, keeps the uid, and refuses a new uid or a rename once built', async () => {
        const node = new CallbackNode<DataFrame>(() => undefined, undefined, { uid: 'n1' });
        expect(node.hasName).to.equal(false);
        expect(node.setOptions({ uid: 'n1', name: 'first' })).to.equal(node);
        expect(node.name).to.equal('first');
        expect(node.hasName).to.equal(true);
        expect(node.getOptions()).to.include({ uid: 'n1', name: 'first' });
        expect(() => node.setOptions({ uid: 'n2' })).to.throw(InvalidValueError, 'Node "first": the uid cannot change (got "n2")');
        const model = await quietModel(node);
        expect(() => node.setOptions({ name: 'second' })).to.throw(
            InvalidValueError,
            'Node "first" belongs to a built model: its name cannot change',
        );
        expect(() => node.setOptions({ name: 'first' })).to.not.throw();
        await model.destroy();
    });

    it('setOptions concurrency, queueSize and overflow apply to the next pushes', async () => {
        const gates: Array<() => void> = [];
        const node = new CallbackNode<DataFrame>(() => new Promise<void>((r) => gates.push(r)));
        const model = await ModelBuilder.create()
            .withLogger(() => undefined)
            .from()
            .via(node)
            .to(new CallbackSinkNode())
            .build();
        node.setOptions({ concurrency: 2, queueSize: 1, overflow: 'reject' });
        const push = (uid: string) => node.push(new DataFrame(new DataObject(uid)));
        const a = push('a');
        const b = push('b');
        await turns();
        expect(node.activePushes).to.equal(2); // both run at once
        expect(node.isAvailable()).to.equal(false);
        const c = push('c'); // the one queued
        const d = push('d'); // the queue of one is full: refused
        await expect(d).to.be.rejectedWith(BackpressureError);
        while (gates.length > 0 || node.activePushes > 0) {
            gates.shift()?.();
            await turns(1);
        }
        await Promise.all([a, b, c]);
        expect(node.activePushes).to.equal(0);
        expect(node.isAvailable()).to.equal(true);
        expect(() => node.setOptions({ overflow: 'sometimes' as any })).to.throw(InvalidValueError, /^Node overflow must be one of/);
        await model.destroy();
        expect(node.isAvailable()).to.equal(false);
        await expect(push('e')).to.be.rejectedWith(DestroyedError, /was destroyed/);
    });

    it('a push of something that is not a frame is an InvalidFrameError that says what it got', async () => {
        const node = new CallbackNode<DataFrame>(() => undefined, undefined, { name: 'check' });
        await quietModel(node);
        await expect(node.push(undefined as any)).to.be.rejectedWith(
            InvalidFrameError,
            'Node "check" received undefined instead of a DataFrame',
        );
        await expect(node.push(null as any)).to.be.rejectedWith(InvalidFrameError, 'Node "check" received null instead of a DataFrame');
        await expect(node.push([new DataFrame(), 3] as any)).to.be.rejectedWith(
            InvalidFrameError,
            /^Node "check" received an array holding a number instead of DataFrames$/,
        );
        await expect(node.push({ uid: 'x' } as any)).to.be.rejectedWith(
            InvalidFrameError,
            /^Node "check" received .* instead of a DataFrame$/,
        );
        await expect(node.push([new DataFrame(), new DataFrame()])).to.be.fulfilled;
    });

    it('the InvalidFrameError names the class of an object, "object" for one without a prototype, and null in an array', async () => {
        const node = new CallbackNode<DataFrame>(() => undefined, undefined, { name: 'check' });
        const model = await quietModel(node);
        const said = (v: unknown) =>
            node.push(v as any).then(
                () => 'resolved',
                (e: Error) => e.message,
            );
        expect(await said({ uid: 'x' })).to.equal('Node "check" received a Object instead of a DataFrame');
        expect(await said(new Map())).to.equal('Node "check" received a Map instead of a DataFrame');
        expect(await said(Object.create(null))).to.equal('Node "check" received a object instead of a DataFrame');
        expect(await said('frame')).to.equal('Node "check" received a string instead of a DataFrame');
        expect(await said([null])).to.equal('Node "check" received an array holding null instead of DataFrames');
        expect(await said([new DataFrame(), undefined])).to.equal('Node "check" received an array holding undefined instead of DataFrames');
        await model.destroy();
    });

    it('an error while handling a frame is a NodeError naming the node and the frame, with the cause and its stack', async () => {
        const node = new CallbackNode<DataFrame>(
            () => {
                throw new RangeError('boom');
            },
            undefined,
            { name: 'thrower' },
        );
        const model = await quietModel(node);
        model.on('error', () => undefined);
        const frame = new DataFrame();
        const e = await node.push(frame).then(
            () => undefined,
            (err) => err,
        );
        expect(e).to.be.instanceOf(NodeError);
        expect(e.message).to.equal(`Node "thrower" failed on frame ${frame.uid}: boom`);
        expect(e.cause).to.be.instanceOf(RangeError);
        expect(e.stack).to.include('\nCaused by: RangeError: boom');
        const batch = await node.push([new DataFrame(), new DataFrame()]).then(
            () => undefined,
            (err) => err,
        );
        expect(batch.message).to.equal('Node "thrower" failed on frame (array): boom');
        await model.destroy();
    });
});

describe('Node: options that setOptions is not given stay as they were', () => {
    it('name, concurrency and queueSize survive a setOptions without them; breaksCycles defaults to false', async () => {
        let open: () => void = () => undefined;
        const gate = new Promise<void>((resolve) => (open = resolve));
        const node = new CallbackNode(() => gate, undefined, {
            name: 'slow',
            concurrency: 1,
            queueSize: 1,
            overflow: 'reject',
        });
        expect(node.breaksCycles).to.equal(false);
        node.setOptions({ breaksCycles: true });
        expect(node.breaksCycles).to.equal(true);
        node.setOptions({ uid: node.uid });
        expect([node.name, node.hasName, node.isAvailable()]).to.eql(['slow', true, true]);
        const model = await ModelBuilder.create()
            .withLogger(() => undefined)
            .from()
            .via(node)
            .to(new CallbackSinkNode(() => undefined))
            .build();
        const first = node.push(new DataFrame(new DataObject('a')));
        const second = node.push(new DataFrame(new DataObject('b'))); // queued: queueSize 1
        expect([node.activePushes, node.queuedPushes, node.isAvailable()]).to.eql([1, 1, false]);
        await expect(node.push(new DataFrame(new DataObject('c')))).to.be.rejectedWith(BackpressureError);
        open();
        await first;
        await second;
        expect([node.activePushes, node.queuedPushes]).to.eql([0, 0]);
        await model.destroy();
    });

    it('the name setter names the node; input and output nodes follow the edges', async () => {
        const middle = new CallbackNode();
        middle.name = 'middle';
        expect([middle.name, middle.hasName]).to.eql(['middle', true]);
        const sink = new CallbackSinkNode(() => undefined);
        const model = await ModelBuilder.create()
            .withLogger(() => undefined)
            .from()
            .via(middle)
            .to(sink)
            .build();
        expect(middle.inputNodes.map((n) => n.constructor.name)).to.have.length(1);
        expect(middle.outputNodes).to.eql([sink]);
        expect(sink.inputNodes).to.eql([middle]);
        await model.destroy();
    });
});

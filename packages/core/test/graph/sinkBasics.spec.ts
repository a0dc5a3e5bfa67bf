import { expect } from 'chai';
import {
    CallbackSinkNode,
    DataFrame,
    DataFrameService,
    DataObject,
    InvalidValueError,
    LoggingSinkNode,
    ModelBuilder,
    SinkNode,
} from '../../src';

/** A model from the default source to `sink`, with a DataFrameService and a logger that keeps what it gets. */
async function withSink(sink: SinkNode) {
    const logged: Array<[string, string, unknown]> = [];
    const model = await ModelBuilder.create()
        .withLogger((level, message, data) => logged.push([level, message, data]))
        .addService(new DataFrameService())
        .from()
        .to(sink)
        .build();
    const completed: unknown[] = [];
    model.on('completed', (e) => completed.push(e));
    return { model, logged, completed };
}

describe('sink nodes: storing, completing and logging', () => {
    it('a sink stores the objects and the frame, then reports the frame completed with its object uids', async () => {
        const { model, completed } = await withSink(new CallbackSinkNode(() => undefined));
        const frame = new DataFrame(new DataObject('phone')).addObject(new DataObject('tag'));
        await model.push(frame);
        await model.whenIdle();
        expect((await model.findDataService(DataObject)!.findByUID('tag'))!.uid).to.equal('tag');
        expect((await model.findService(DataFrameService)!.findByUID(frame.uid))!.uid).to.equal(frame.uid);
        expect(completed).to.eql([{ frameUID: frame.uid, objectUIDs: ['phone', 'tag'] }]);
        await model.destroy();
    });

    it('persistence: false stores nothing; completedEvent: false reports nothing', async () => {
        const { model, completed } = await withSink(new CallbackSinkNode(() => undefined, { persistence: false, completedEvent: false }));
        const frame = new DataFrame(new DataObject('phone'));
        await model.push(frame);
        await model.whenIdle();
        expect(await model.findDataService(DataObject)!.findByUID('phone')).to.equal(undefined);
        expect(await model.findService(DataFrameService)!.findByUID(frame.uid)).to.equal(undefined);
        expect(completed).to.eql([]);
        await model.destroy();
    });

    it('LoggingSinkNode logs the serialised frame at debug level through the model, or gives it to its own logger', async () => {
        const { model, logged } = await withSink(new LoggingSinkNode(undefined, { name: 'log' }));
        const frame = new DataFrame(new DataObject('phone'));
        await model.push(frame);
        await model.whenIdle();
        const entry = logged.find(([, message]) => message.startsWith('Frame'))!;
        expect(entry[0]).to.equal('debug');
        expect(entry[1]).to.equal(`Frame ${frame.uid} reached log`);
        expect((entry[2] as any).__type).to.equal('DataFrame');
        await model.destroy();

        const own: unknown[] = [];
        const second = await withSink(new LoggingSinkNode((data) => own.push(data)));
        await second.model.push(new DataFrame(new DataObject('tag')));
        await second.model.whenIdle();
        expect(own).to.have.length(1);
        expect(second.logged.some(([, message]) => message.startsWith('Frame'))).to.equal(false);
        await second.model.destroy();
        expect(() => new LoggingSinkNode('console' as any)).to.throw(
            InvalidValueError,
            'LoggingSinkNode takes a logger function (or none), got string',
        );
    });
});

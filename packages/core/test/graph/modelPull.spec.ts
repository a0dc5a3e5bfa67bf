import { expect } from 'chai';
import { ModelBuilder, DataFrame, DataObject, CallbackSinkNode, ListSourceNode, WorkerNode, Model } from '../../src';

function recorder(): { sink: CallbackSinkNode; uids: string[] } {
    const uids: string[] = [];
    const sink = new CallbackSinkNode((f) => {
        for (const frame of Array.isArray(f) ? f : [f]) uids.push(frame.source!.uid);
    });
    return { sink, uids };
}

describe('model.pull() reaches every node that can answer a pull', () => {
    it('a MemoryBufferNode after from(): three pushes, each model.pull() hands out the oldest', async () => {
        const { sink, uids } = recorder();
        const model = await ModelBuilder.create().from().buffer().to(sink).build();
        for (const uid of ['a', 'b', 'c']) await model.push(new DataFrame(new DataObject(uid)));
        await model.whenIdle();
        expect(uids).to.deep.equal([]);
        await model.pull();
        await model.whenIdle();
        expect(uids).to.deep.equal(['a']);
        await model.pull();
        await model.pull();
        await model.whenIdle();
        expect(uids).to.deep.equal(['a', 'b', 'c']);
        await model.pull(); // empty buffer: the pull goes upstream, where nothing answers
        await model.whenIdle();
        expect(uids).to.have.length(3);
        await model.destroy();
    });

    it('a source before a buffer answers once per model pull, and the buffer hands its frame on', async () => {
        const { sink, uids } = recorder();
        const frames = ['x', 'y'].map((uid) => new DataFrame(new DataObject(uid)));
        const model = await ModelBuilder.create().from(new ListSourceNode(frames)).buffer().to(sink).build();
        await model.pull();
        await model.whenIdle();
        expect(uids).to.deep.equal(['x']);
        await model.pull();
        await model.whenIdle();
        expect(uids).to.deep.equal(['x', 'y']);
        await model.destroy();
    });

    it('the sources inside a WorkerNode built from a graph file (the paper\'s from("video"))', async function () {
        this.timeout(60000);
        const { sink, uids } = recorder();
        const model = await ModelBuilder.create()
            .addNode(new WorkerNode('../worker/fixtures/video.ts', { poolSize: 1, name: 'video' }))
            .from('video')
            .to(sink)
            .build();
        for (let i = 0; i < 3; i++) {
            await model.pull();
            await model.whenIdle();
        }
        expect(uids).to.have.length(3);
        expect(uids.every((uid) => /^camera-\d+$/.test(uid))).to.equal(true);
        await model.destroy();
    });

    it('a nested model whose graph has a source: the outer model pull reaches it', async () => {
        const inner = await ModelBuilder.create()
            .from(new ListSourceNode([new DataFrame(new DataObject('inner-1'))]))
            .to()
            .build();
        const { sink, uids } = recorder();
        const outer = await ModelBuilder.create()
            .from(inner as Model)
            .to(sink)
            .build();
        await outer.pull();
        await outer.whenIdle();
        await inner.whenIdle();
        expect(uids).to.deep.equal(['inner-1']);
        await outer.destroy();
        await inner.destroy();
    });
});

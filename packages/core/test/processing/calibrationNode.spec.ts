import { expect } from 'chai';
import {
    CalibrationNode,
    CalibrationService,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    InvalidValueError,
    Model,
    ModelBuilder,
} from '../../src';

/** A model from() -> node -> sink with `service`; the uids of the frames' sources that reach the sink. */
async function withNode(service: CalibrationService, ...nodes: CalibrationNode[]): Promise<{ model: Model; out: string[][] }> {
    const out: string[][] = nodes.map(() => []);
    let b: any = ModelBuilder.create().addService(service);
    nodes.forEach((n, i) => {
        b = b
            .from(`in${i}`)
            .via(n)
            .to(new CallbackSinkNode((f) => void out[i].push((f as DataFrame).source!.uid)));
    });
    return { model: await b.build(), out };
}

const push = async (model: Model, i: number, uid: string) => {
    await model.findNodeByName(`in${i}`)!.push(new DataFrame(new DataObject(uid)));
    await model.whenIdle();
};

describe('CalibrationNode in detail', () => {
    it('an offline node needs a key; an online one does not, with or without', () => {
        expect(() => new CalibrationNode({ mode: 'offline' })).to.throw(
            InvalidValueError,
            'An offline CalibrationNode needs the key to store its calibration under',
        );
        expect(() => new CalibrationNode({ mode: 'offline', key: 'k' })).to.not.throw();
        expect(() => new CalibrationNode({ mode: 'online' })).to.not.throw();
        expect(() => new CalibrationNode({})).to.not.throw();
    });

    it('online: loads the stored calibration at build and follows later stores under its own key only', async () => {
        const service = new CalibrationService();
        await service.store('k', 2);
        const applied: [string, number][] = [];
        const online = new CalibrationNode<unknown, number>({ key: 'k', apply: (f, c) => void applied.push([f.source!.uid, c]) });
        const offline = new CalibrationNode<unknown, number>({ key: 'k', mode: 'offline' });
        const { model, out } = await withNode(service, online, offline);
        expect(online.current).to.equal(2);
        expect(offline.current).to.equal(undefined); // an offline node fits its own, it does not load
        await service.store('other', 5);
        expect(online.current).to.equal(2);
        await push(model, 0, 'a');
        await service.store('k', 3);
        expect(online.current).to.equal(3);
        expect(offline.current).to.equal(undefined);
        await push(model, 0, 'b');
        expect(applied).to.eql([
            ['a', 2],
            ['b', 3],
        ]);
        expect(out[0]).to.eql(['a', 'b']); // apply returned nothing: the frame itself goes on
        await model.destroy();
    });

    it('online: without a calibration apply is not called; without apply the frame passes; a keyless node does not listen', async () => {
        const service = new CalibrationService();
        let calls = 0;
        const waiting = new CalibrationNode<unknown, number>({ key: 'none yet', apply: () => void calls++ });
        const keyless = new CalibrationNode<unknown, number>({ apply: () => void calls++ });
        const { model, out } = await withNode(service, waiting, keyless);
        expect(service.listenerCount('insert')).to.equal(1); // the node with a key
        await push(model, 0, 'a');
        await push(model, 1, 'b');
        expect(calls).to.equal(0);
        expect(out).to.eql([['a'], ['b']]);
        await model.destroy();

        const stored = new CalibrationService();
        await stored.store('k', 7);
        const noApply = new CalibrationNode<unknown, number>({ key: 'k' });
        const second = await withNode(stored, noApply);
        expect(noApply.current).to.equal(7);
        await push(second.model, 0, 'c');
        expect(second.out[0]).to.eql(['c']);
        await second.model.destroy();
    });

    it('a running calibration holds frames back; a node that is not built yet processes without a service', async () => {
        const service = new CalibrationService();
        const node = new CalibrationNode({});
        const { model, out } = await withNode(service, node);
        const seen: string[] = [];
        service.start((o) => seen.push(o.uid));
        await push(model, 0, 'held');
        service.stop();
        await push(model, 0, 'passes');
        expect(seen).to.eql(['held']);
        expect(out[0]).to.eql(['passes']);
        await model.destroy();
        const frame = new DataFrame(new DataObject('x'));
        expect(await new CalibrationNode({}).process(frame)).to.equal(frame);
    });

    it('offline: only defined samples count, every n-th refits on a copy of the samples, and fitNow needs a fit and samples', async () => {
        const service = new CalibrationService();
        const given: number[][] = [];
        const offline = new CalibrationNode<number, number>({
            key: 'sum',
            mode: 'offline',
            every: 2,
            collect: (f) => (f.source!.uid === 'skip' ? undefined : Number(f.source!.uid)),
            fit: (samples) => {
                given.push(samples);
                return samples.reduce((a, b) => a + b, 0);
            },
        });
        const noCollect = new CalibrationNode<number, number>({ key: 'nothing', mode: 'offline', fit: () => 1 });
        const noFit = new CalibrationNode<number, number>({ key: 'unfitted', mode: 'offline', collect: () => 1 });
        const { model, out } = await withNode(service, offline, noCollect, noFit);
        expect(await offline.fitNow()).to.equal(undefined); // no samples yet: fit is not called
        expect(given).to.eql([]);
        for (const uid of ['1', 'skip', '2', '3', 'skip', '4']) await push(model, 0, uid);
        expect(offline.sampleCount).to.equal(4);
        expect(given).to.eql([
            [1, 2],
            [1, 2, 3, 4],
        ]);
        expect(offline.current).to.equal(10);
        expect(await service.load('sum')).to.equal(10);
        expect((await service.findByUID('sum'))!.samples).to.equal(4);
        expect(out[0]).to.eql(['1', 'skip', '2', '3', 'skip', '4']); // offline frames pass on

        await push(model, 1, 'a');
        expect(noCollect.sampleCount).to.equal(0);
        expect(await noCollect.fitNow()).to.equal(undefined);
        expect(out[1]).to.eql(['a']);

        await push(model, 2, 'b');
        expect(noFit.sampleCount).to.equal(1);
        expect(await noFit.fitNow()).to.equal(undefined);
        expect(await service.findByUID('unfitted')).to.equal(undefined);
        expect(await service.findByUID('nothing')).to.equal(undefined);
        await model.destroy();
    });
});

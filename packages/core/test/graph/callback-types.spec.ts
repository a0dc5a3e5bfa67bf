import { expect } from 'chai';
import { ModelBuilder, DataFrame, DataObject, CallbackSinkNode, ServiceNotFoundError, Absolute2DPosition } from '../../src';

describe('the common case typed (issue 24): callbacks on single frames, a throwing data-service getter', () => {
    it('CallbackSinkNode hands a pushed batch to a single-frame callback frame by frame, in order', async () => {
        const seen: string[] = [];
        const sink = new CallbackSinkNode((frame: DataFrame) => {
            seen.push(Array.isArray(frame) ? 'array' : frame.source.uid);
        });
        const model = await ModelBuilder.create().from().to(sink).build();
        await model.push([new DataFrame(new DataObject('a')), new DataFrame(new DataObject('b'))]);
        await model.push(new DataFrame(new DataObject('c')));
        expect(seen).to.deep.equal(['a', 'b', 'c']);
        await model.destroy();
    });

    it('CallbackSinkNode with { batch: true } gets every push as an array (one frame as a one-element array)', async () => {
        const sizes: number[] = [];
        const model = await ModelBuilder.create()
            .from()
            .to(new CallbackSinkNode((frames: DataFrame[]) => void sizes.push(frames.length), { batch: true }))
            .build();
        await model.push([new DataFrame(new DataObject('a')), new DataFrame(new DataObject('b'))]);
        await model.push(new DataFrame(new DataObject('c')));
        expect(sizes).to.deep.equal([2, 1]);
        await model.destroy();
    });

    it('getDataService returns the typed service, and throws a ServiceNotFoundError naming a type nothing stores', async () => {
        class Unstored {}
        const model = await ModelBuilder.create().from().to().build();
        await model.push(new DataFrame(new DataObject('phone').setPosition(new Absolute2DPosition(1, 2))));
        const phone = await model.getDataService(DataObject).findByUID('phone');
        expect(phone!.getPosition()!.toVector3().toArray()).to.deep.equal([1, 2, 0]);
        expect(() => model.getDataService(Unstored)).to.throw(ServiceNotFoundError, 'No data service stores Unstored');
        expect(() => model.getDataService('NoSuchType')).to.throw(ServiceNotFoundError, 'NoSuchType');
        expect(model.findDataService(Unstored)).to.equal(undefined);
        await model.destroy();
    });

    it('DataFrame.hasSource() tells a frame with a source from one without', () => {
        const frame = new DataFrame(new DataObject('phone'));
        expect([frame.hasSource(), new DataFrame().hasSource()]).to.deep.equal([true, false]);
        frame.removeObject('phone');
        expect(frame.hasSource()).to.equal(false);
        expect(frame.source).to.equal(undefined);
    });
});

import { expect } from 'chai';
import {
    CallbackSinkNode, CallbackSourceNode, DataFrame, DataObject, InvalidValueError, KeyValueDataService, MemoryDataService, ModelBuilder,
} from '../../src';

describe('KeyValueDataService', () => {
    it('stores values by key, copied in and out, and counts them', async () => {
        const kv = new KeyValueDataService('settings');
        expect(kv.uid).to.equal('settings');
        const stored = { floor: 3, offset: [1.5, -2.25] };
        expect(await kv.setValue('calibration', stored)).to.equal(stored);
        stored.floor = 7; // a change after setValue does not reach the stored value
        const read = await kv.getValue('calibration');
        expect(read).to.deep.equal({ floor: 3, offset: [1.5, -2.25] });
        read.offset[0] = 99; // nor does a change of a read value
        expect((await kv.getValue('calibration')).offset[0]).to.equal(1.5);
        await kv.setValue('calibration', 42);
        await kv.setValue('displayName', 'Maxim');
        expect(await kv.getValue('calibration')).to.equal(42);
        expect(await kv.count()).to.equal(2);
        expect(await kv.getValue('missing')).to.equal(undefined);
        await kv.delete('displayName');
        expect(await kv.getValue('displayName')).to.equal(undefined);
        expect(await kv.count()).to.equal(1);
    });

    it('rejects a key that is not a non-empty string with an InvalidValueError', async () => {
        const kv = new KeyValueDataService('settings');
        for (const key of ['', undefined, 3]) {
            let error: unknown;
            await kv.setValue(key as any, 1).catch((e) => (error = e));
            expect(error).to.be.instanceOf(InvalidValueError);
            error = undefined;
            await kv.getValue(key as any).catch((e) => (error = e));
            expect(error).to.be.instanceOf(InvalidValueError);
        }
        expect(await kv.count()).to.equal(0);
    });

    it('stores through the driver it is given', async () => {
        const driver = new MemoryDataService<string, number>(Number as any);
        const kv = new KeyValueDataService<number>('counts', driver);
        await kv.setValue('a', 5);
        expect(await driver.findByUID('a')).to.equal(5);
        expect(kv.dataType).to.equal(Number);
    });

    it('is found by its uid in a model and read by a source node (the upstream pattern)', async () => {
        const names: string[] = [];
        const model = await ModelBuilder.create()
            .addService(new KeyValueDataService('abc123'))
            .from(
                new CallbackSourceNode(async function (this: CallbackSourceNode<DataFrame>) {
                    const object = new DataObject('mvdewync');
                    object.displayName = await this.model!.findDataService<KeyValueDataService>('abc123')!.getValue('displayName');
                    return new DataFrame(object);
                }),
            )
            .to(new CallbackSinkNode((frame: DataFrame) => void names.push(frame.source!.displayName!)))
            .build();
        const kv = model.findDataService<KeyValueDataService>('abc123')!;
        expect(kv).to.be.instanceOf(KeyValueDataService);
        expect(model.findDataService('no-such-uid')).to.equal(undefined);
        await kv.setValue('displayName', 'abc');
        await model.pull();
        await kv.setValue('displayName', 'maxim');
        await model.pull();
        expect(names).to.deep.equal(['abc', 'maxim']);
        await model.emitAsync('destroy');
    });
});

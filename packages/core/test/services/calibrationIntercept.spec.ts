import { expect } from 'chai';
import {
    ModelBuilder,
    CalibrationService,
    CalibrationNode,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    InvalidValueError,
    ServiceNotFoundError,
} from '../../src';

class MyCalibration extends CalibrationService {}

async function model(service: CalibrationService, options: any = {}) {
    const out: string[] = [];
    const m = await ModelBuilder.create()
        .addService(service)
        .from()
        .via(new CalibrationNode({ service: MyCalibration, ...options }))
        .to(new CallbackSinkNode((f) => void out.push((f as DataFrame).source!.uid)))
        .build();
    return { m, out };
}

describe('CalibrationService: start, suspend, resume, stop', () => {
    it('holds frames back while calibrating and gives their objects to the callback', async () => {
        const service = new MyCalibration();
        const { m, out } = await model(service);
        const seen: string[] = [];
        await m.push(new DataFrame(new DataObject('before')));
        service.start((object) => seen.push(object.uid));
        expect(service.calibrating).to.equal(true);
        await m.push(new DataFrame(new DataObject('a')));
        service.suspend();
        await m.push(new DataFrame(new DataObject('b'))); // held back, not given to the callback
        service.resume();
        await m.push(new DataFrame(new DataObject('c')));
        service.stop();
        expect(service.calibrating).to.equal(false);
        await m.push(new DataFrame(new DataObject('after')));
        await m.whenIdle();
        expect(seen).to.eql(['a', 'c']);
        expect(out).to.eql(['before', 'after']);
        await m.destroy();
    });

    it('bad use is a typed error', async () => {
        expect(() => new CalibrationService().start(undefined as any)).to.throw(InvalidValueError, /callback/);
        expect(() => new CalibrationNode({ mode: 'offline' } as any)).to.throw(InvalidValueError, /key/);
        const err = await ModelBuilder.create()
            .from()
            .via(new CalibrationNode({ service: MyCalibration }))
            .to()
            .build()
            .then(
                () => undefined,
                (e) => e,
            );
        expect(String(err?.message)).to.contain('MyCalibration');
        expect(err.cause ?? err).to.satisfy((e: any) => e instanceof ServiceNotFoundError || /MyCalibration/.test(e.message));
    });
});

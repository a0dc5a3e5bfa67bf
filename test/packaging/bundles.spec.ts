/**
 * The two browser bundles loaded the way a page loads them (script after script into one global
 * scope, here a `vm` context): together they are the package's whole API, the add-on's classes
 * are built on the core bundle's classes, and positioning, serialisation and units work across
 * the two files.
 */
import { expect } from 'chai';
import * as fs from 'fs';
import * as path from 'path';
import * as vm from 'vm';
import { webcrypto } from 'crypto';
import { ensureWebBundle, RF_MIN_BUNDLE, TRILATERATION_SCRIPT } from './bundle';

describe('@openhps/core browser bundles (core + RF add-on)', function () {
    this.timeout(300_000);
    let O: any;
    let context: vm.Context;

    before(function () {
        const core = ensureWebBundle();
        context = vm.createContext({
            console,
            crypto: webcrypto,
            setTimeout,
            clearTimeout,
            setInterval,
            clearInterval,
            queueMicrotask,
            performance,
        });
        vm.runInContext(fs.readFileSync(core, 'utf8'), context, { filename: 'openhps-core.min.js' });
        O = context.OpenHPS;
    });

    it('the core bundle alone has no RF algorithms; with the add-ons the global has every export of the package', function () {
        expect(typeof O.ModelBuilder).to.equal('function');
        expect(O.MultilaterationNode).to.equal(undefined);
        expect(O.StateEstimationNode).to.equal(undefined);
        expect(O.CalibrationService).to.equal(undefined);
        vm.runInContext(fs.readFileSync(RF_MIN_BUNDLE, 'utf8'), context, { filename: 'openhps-core-rf.min.js' });
        expect(context.OpenHPS).to.equal(O); // the add-on extends the same global
        for (const addOn of ['fusion', 'upstream', 'worker']) {
            const file = path.join(path.dirname(RF_MIN_BUNDLE), `openhps-core-${addOn}.min.js`);
            vm.runInContext(fs.readFileSync(file, 'utf8'), context, { filename: path.basename(file) });
        }
        expect(context.OpenHPS).to.equal(O);
        expect(O.KalmanFilterNode.prototype).to.be.instanceOf(O.ProcessingNode);
        expect(O.Accelerometer.prototype).to.be.instanceOf(O.SensorObject);
        expect(O.CalibrationService.prototype).to.be.instanceOf(O.DataService);
        const index = Object.keys(require('../../packages/core/dist/cjs/index.js')).filter((n) => n !== '__esModule');
        expect(index.filter((n) => !(n in O))).to.deep.equal([]);
        expect(O.MultilaterationNode.prototype).to.be.instanceOf(O.ObjectProcessingNode);
        expect(O.TrilaterationNode.prototype).to.be.instanceOf(O.MultilaterationNode);
        expect(O.FingerprintService.prototype).to.be.instanceOf(O.DataService);
    });

    it('trilaterates in a model built from both bundles', async function () {
        const result = await vm.runInContext(TRILATERATION_SCRIPT, context);
        expect(result.kind).to.equal('Absolute2DPosition');
        expect(result.extendsCore).to.equal(true);
        expect(result.x).to.be.closeTo(4.2, 1e-6);
        expect(result.y).to.be.closeTo(3.1, 1e-6);
    });

    it("serialises the add-on's classes with the core bundle's DataSerializer", function () {
        const out = vm.runInContext(
            `(() => {
                const O = OpenHPS;
                const f = new O.Fingerprint(new O.Absolute2DPosition(1, 2));
                f.addSample({ ap1: -60 }).addSample({ ap1: -62 });
                const json = O.DataSerializer.stringify(f);
                const back = O.DataSerializer.parse(json);
                return { json, same: back instanceof O.Fingerprint, position: back.position instanceof O.Absolute2DPosition, x: back.position.x, feature: back.features.get('ap1'), samples: back.samples };
            })()`,
            context,
        );
        expect(JSON.parse(out.json).__type).to.equal('Fingerprint');
        expect(out).to.deep.include({ same: true, position: true, x: 1, feature: -61, samples: 2 });
    });

    it('waits for idle and runs virtual time without setImmediate (which browsers do not have)', async function () {
        expect(vm.runInContext('typeof setImmediate', context)).to.equal('undefined');
        const out = await vm.runInContext(
            `(async () => {
                const O = OpenHPS;
                const time = new O.VirtualTimeService();
                const seen = [];
                const model = await O.ModelBuilder.create()
                    .addService(time)
                    .from()
                    .delay(50)
                    .to(new O.CallbackSinkNode((frame) => seen.push(time.now())))
                    .build();
                model.push(new O.DataFrame(new O.DataObject('a')));
                await model.whenIdle();
                const before = seen.length;
                await time.advance(100);
                await model.destroy();
                return { before, seen };
            })()`,
            context,
        );
        expect(out).to.deep.equal({ before: 0, seen: [50] });
    });
});

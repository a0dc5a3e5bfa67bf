/**
 * The two browser bundles loaded the way a page loads them (script after script into one global
 * scope, here a `vm` context): together they are the package's whole API, the add-on's classes
 * are built on the core bundle's classes, and positioning, serialisation and units work across
 * the two files.
 */
import { expect } from 'chai';
import * as fs from 'fs';
import * as vm from 'vm';
import { webcrypto } from 'crypto';
import { ensureWebBundle, RF_MIN_BUNDLE } from './bundle';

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

    it('the core bundle alone has no RF algorithms; with the add-on the global has every export of the package', function () {
        expect(typeof O.ModelBuilder).to.equal('function');
        expect(O.MultilaterationNode).to.equal(undefined);
        vm.runInContext(fs.readFileSync(RF_MIN_BUNDLE, 'utf8'), context, { filename: 'openhps-core-rf.min.js' });
        expect(context.OpenHPS).to.equal(O); // the add-on extends the same global
        const index = Object.keys(require('../../packages/core/dist/cjs/index.js')).filter((n) => n !== '__esModule');
        expect(index.filter((n) => !(n in O))).to.deep.equal([]);
        expect(O.MultilaterationNode.prototype).to.be.instanceOf(O.ObjectProcessingNode);
        expect(O.TrilaterationNode.prototype).to.be.instanceOf(O.MultilaterationNode);
        expect(O.FingerprintService.prototype).to.be.instanceOf(O.DataService);
    });

    it('trilaterates in a model built from both bundles', async function () {
        const result = await vm.runInContext(
            `(async () => {
                const O = OpenHPS;
                const beacons = [['a', 0, 0], ['b', 10, 0], ['c', 3, 8]].map(([uid, x, y]) => new O.DataObject(uid).setPosition(new O.Absolute2DPosition(x, y)));
                const out = [];
                const model = await O.ModelBuilder.create()
                    .from()
                    .via(new O.TrilaterationNode())
                    .to(new O.CallbackSinkNode((frame) => out.push(frame)))
                    .build();
                const phone = new O.DataObject('phone');
                for (const b of beacons) {
                    const p = b.getPosition();
                    phone.addRelativePosition(new O.RelativeDistance(b.uid, Math.hypot(p.x - 4.2, p.y - 3.1), O.LengthUnit.METER));
                }
                const frame = new O.DataFrame(phone);
                beacons.forEach((b) => frame.addObject(b));
                await model.push(frame);
                await model.destroy();
                const p = out[0].source.getPosition();
                return { x: p.x, y: p.y, kind: p.constructor.name };
            })()`,
            context,
        );
        expect(result.kind).to.equal('Absolute2DPosition');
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
});

import { expect } from 'chai';
import * as fs from 'fs';
import * as path from 'path';
import { paperListings, notVerbatim, compileErrors } from '../helpers/listings';
import FakeTimers from '@sinonjs/fake-timers';
import {
    ModelBuilder, Model, DataFrame, DataObject, CallbackSinkNode, GeographicalPosition, DataObjectService,
    MemoryDataService, SerializableObject, LengthUnit, Absolute3DPosition, TimeUnit, AngularVelocityUnit,
} from '@openhps/core';
import * as modelListing from './model.listing';
import { PullBasedSource, PushBasedSource } from './sourcenode.listing';
import * as dataObjectListing from './dataobject.listing';
import { ServiceLookupNode } from './service.listing';
import * as refSpaceListing from './referencespace.listing';
import * as unitsListing from './units.listing';

class RFDataObject extends DataObject {}
SerializableObject({ name: 'RFDataObject' })(RFDataObject);

describe('the paper\'s listings (core network and data model)', function () {
    this.timeout(60000);
    const files = fs.readdirSync(__dirname).filter((f) => f.endsWith('.listing.ts'));

    const listings = paperListings();
    if (listings) {
        it('are copied verbatim from the paper', () => {
            const wrong = files.flatMap((f) => notVerbatim(path.join(__dirname, f), listings, (l) => l.replace(/ done\(model\);/, '')));
            expect(wrong).to.deep.equal([]);
        });
    }

    it('compile with a real tsc under a non-strict config', () => {
        expect(compileErrors(path.join(__dirname, 'tsconfig.json'), 'test/listings/')).to.deep.equal([]);
    });

    it('model creation builds a model with the default services', async () => {
        const model = await new Promise<Model>((resolve) => modelListing.run(resolve));
        expect(model).to.be.instanceOf(Model);
        expect(model.findDataService(DataObject)).to.be.instanceOf(DataObjectService);
        await model.push(new DataFrame(new DataObject('through')));
        await model.whenIdle();
        expect(await model.findDataService(DataObject)!.findByUID('through')).to.be.instanceOf(DataObject);
        await model.destroy();
    });

    it('the pull-based source answers a pull with a frame of its source', async () => {
        const got: DataFrame[] = [];
        const model = await ModelBuilder.create()
            .from(new PullBasedSource(new DataObject('pulled')))
            .to(new CallbackSinkNode((f) => { got.push(f as DataFrame); }))
            .build();
        await model.pull();
        await model.pull();
        await model.whenIdle();
        expect(got.map((f) => f.source!.uid)).to.deep.equal(['pulled', 'pulled']);
        expect(got[0].uid).to.not.equal(got[1].uid);
        await model.destroy();
    });

    it('the push-based source pushes a frame every 1000 ms and ignores pulls', async () => {
        const clock = FakeTimers.install({ toFake: ['setInterval', 'clearInterval'] });
        try {
            const got: DataFrame[] = [];
            const model = await ModelBuilder.create()
                .from(new PushBasedSource(new DataObject('pushed')))
                .to(new CallbackSinkNode((f) => { got.push(f as DataFrame); }))
                .build();
            await model.pull();
            await model.whenIdle();
            expect(got).to.have.length(0);
            for (let i = 0; i < 3; i++) {
                clock.tick(1000);
                await model.whenIdle();
            }
            expect(got.map((f) => f.source!.uid)).to.deep.equal(['pushed', 'pushed', 'pushed']);
            await model.destroy();
        } finally {
            clock.uninstall();
        }
    });

    it('a data object listener sees the stored object\'s position', async () => {
        const object = dataObjectListing.create();
        expect(object.displayName).to.equal('Maxim Van de Wynckel');
        const model = await ModelBuilder.create().from().to().build();
        const logged: unknown[] = [];
        const log = console.log;
        console.log = (...args: unknown[]) => logged.push(...args);
        try {
            dataObjectListing.listen(model, object);
            await model.push(new DataFrame(object));
            await model.whenIdle();
        } finally {
            console.log = log;
        }
        expect(logged).to.have.length(1);
        const p = logged[0] as GeographicalPosition;
        expect(p).to.be.instanceOf(GeographicalPosition);
        expect([p.latitude, p.longitude]).to.deep.equal([50.82075, 4.39234]);
        await model.destroy();
    });

    it('data services are found by class, by instance and by name', async () => {
        const rfService = new DataObjectService(new MemoryDataService(RFDataObject));
        const node = new ServiceLookupNode();
        const model = await ModelBuilder.create().addService(rfService).from().via(node).to().build();
        const found: unknown[] = [];
        const original = model.findDataService.bind(model);
        (model as any).findDataService = (t: any) => {
            const s = original(t);
            found.push(s);
            return s;
        };
        await model.push(new DataFrame(new DataObject('plain')));
        // the node's three look-ups come first (the sink looks up the service to store the object)
        expect(found.length).to.be.at.least(3);
        expect(found[0]).to.equal(original(DataObject));
        expect(found[0]).to.be.instanceOf(DataObjectService);
        expect(found[1]).to.equal(found[0]);
        expect(found[2]).to.equal(rfService);
        expect(original('NoSuchObject')).to.equal(undefined);
        await model.destroy();
    });

    it('a position set in the reference space is stored in the space\'s unit and read back as (5, 5, 5)', async () => {
        const model = await ModelBuilder.create().from().to().build();
        const refSpace = refSpaceListing.create(model);
        const myObject = new DataObject('spaced');
        refSpaceListing.setPosition(myObject, refSpace);
        // the space's translation is in its unit (cm): (5, 5, 5) m is (500, 500, 500) cm in the
        // space, stored as (490, 490, 500) cm; the paper's (-5, -5, 5) is a point given in cm
        const stored = myObject.getPosition()!;
        expect(stored.unit).to.equal(LengthUnit.CENTIMETER);
        expect(stored.toVector3().toArray()).to.deep.equal([490, 490, 500]);
        const inCm = new DataObject('spaced-cm').setPosition(new Absolute3DPosition(5, 5, 5, LengthUnit.CENTIMETER), refSpace);
        expect(inCm.getPosition()!.toVector3().toArray()).to.deep.equal([-5, -5, 5]);
        const back = myObject.getPosition(refSpace)!;
        expect(back.unit).to.equal(LengthUnit.CENTIMETER);
        const v = back.toVector3(LengthUnit.METER);
        expect(v.x).to.be.closeTo(5, 1e-12);
        expect(v.y).to.be.closeTo(5, 1e-12);
        expect(v.z).to.be.closeTo(5, 1e-12);
        expect(back).to.be.instanceOf(Absolute3DPosition);
        await model.destroy();
    });

    it('the unit listings define second, millisecond, minute and the derived angular velocities', () => {
        const { second, millisecond, minute } = unitsListing.baseUnits();
        expect(minute.convert(1, second)).to.equal(60);
        expect(second.convert(1, millisecond)).to.be.closeTo(1000, 1e-9);
        expect(TimeUnit.MINUTE.convert(2, TimeUnit.SECOND)).to.equal(120);
        const { radSecond, degreeSecond, degreeMinute } = unitsListing.derivedUnits();
        expect(radSecond.convert(1, degreeSecond)).to.be.closeTo(57.2958, 1e-4);
        expect(radSecond.convert(1, degreeMinute)).to.be.closeTo(3437.75, 1e-2);
        expect(degreeMinute.convert(60, radSecond)).to.be.closeTo(Math.PI / 180, 1e-12);
        expect(AngularVelocityUnit.RADIAN_PER_SECOND.convert(1, degreeSecond)).to.be.closeTo(57.2958, 1e-4);
    });
});

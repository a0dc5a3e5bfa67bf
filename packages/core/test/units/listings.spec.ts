import { expect } from 'chai';
import { AngleUnit, AngularVelocityUnit, DerivedUnit, TimeUnit, Unit, UnitPrefix } from '../../src/units';

// The paper's two unit listings (section "Measurement Units", Listings lst:code-baseunit and
// lst:code-derivedunit), copied verbatim. The import the paper leaves out is the one above
// (from '../../src/units' until the core index re-exports the units as '@openhps/core').
// Both listings create units the library already defines ('second', 'minute', 'radian per
// second', ...): that is harmless and gives the registered units back.


function listingBaseUnit() {
    // Time unit called 'second'
    const second = new TimeUnit('second', {
    	// Unit for 'time'
    	baseName: 'time',
    	// Also called 's', 'sec' or plural
    	aliases: ['s', 'sec', 'seconds'],
    	// Supports decimal prefixes (milli, micro, ...)
    	prefixes: 'decimal',
    });

    // Millisecond is a second with the prefix specifier milli
    const millisecond = second.specifier(UnitPrefix.MILLI);

    const minute = new TimeUnit('minute', {
    	baseName: 'time',
    	aliases: ['m', 'min', 'minutes'],
    	// Minute can be defined as 60 * 1 second
    	definitions: [{ magnitude: 60, unit: 's' }],
    });
    return { second, millisecond, minute };
}

function listingDerivedUnit() {
    const radSecond = new DerivedUnit('radian per second', {
    		baseName: 'angularvelocity',
    		aliases: ['rad/s', 'radians per second'],
    	})
    	.addUnit(AngleUnit.RADIAN, 1)
    	.addUnit(TimeUnit.SECOND, -1);

    const degreeSecond = radSecond.swap(
    	[AngleUnit.DEGREE],
    	{
    		baseName: 'angularvelocity',
    		name: 'degree per second',
    		aliases: ['deg/s', 'degrees per second'],
    	});

    const degreeMinute = radSecond.swap(
    	[AngleUnit.DEGREE, TimeUnit.MINUTE],
    	{
    		baseName: 'angularvelocity',
    		name: 'degree per minute',
    		aliases: ['deg/min', 'degrees per minute'],
    	});
    return { radSecond, degreeSecond, degreeMinute };
}


describe('units: the paper listings', () => {
    describe('Listing "Unit creation"', () => {
        it('runs and re-creating the library units is harmless', () => {
            const { second, millisecond, minute } = listingBaseUnit();
            expect(second).to.equal(TimeUnit.SECOND);
            expect(millisecond).to.equal(TimeUnit.MILLISECOND);
            expect(minute).to.equal(TimeUnit.MINUTE);
            // and a second run is as harmless as the first
            expect(listingBaseUnit().minute).to.equal(TimeUnit.MINUTE);
        });

        it('makes the millisecond from the second with the milli prefix', () => {
            const { second, millisecond } = listingBaseUnit();
            expect(millisecond.name).to.equal('millisecond');
            expect(millisecond.baseName).to.equal('time');
            expect(millisecond.aliases).to.include('ms');
            expect(Unit.findByName('ms')).to.equal(millisecond);
            expect(Unit.findByName('millisecond')).to.equal(millisecond);
            expect(second.convert(1, millisecond)).to.equal(1000);
            expect(millisecond.convert(250, second)).to.equal(0.25);
        });

        it('defines the minute as 60 seconds', () => {
            const { second, minute } = listingBaseUnit();
            expect(minute.convert(1, second)).to.equal(60);
            expect(minute.convert(1.5, 's')).to.equal(90);
            expect(second.convert(90, minute)).to.equal(1.5);
            expect(minute.convert(1, 'ms')).to.equal(60000);
        });

        it("resolves the minute's alias 'm' within the time base name", () => {
            const { minute } = listingBaseUnit();
            expect(Unit.findByName('m', 'time')).to.equal(minute);
            expect(Unit.findByName('m', 'length')!.name).to.equal('meter');
            expect(Unit.findByName('min')).to.equal(minute);
        });
    });

    describe('Listing "Derived unit creation"', () => {
        it('runs and gives the registered angular velocity units', () => {
            const { radSecond, degreeSecond, degreeMinute } = listingDerivedUnit();
            expect(radSecond).to.equal(AngularVelocityUnit.RADIAN_PER_SECOND);
            expect(degreeSecond).to.equal(AngularVelocityUnit.DEGREE_PER_SECOND);
            expect(degreeMinute).to.equal(AngularVelocityUnit.DEGREE_PER_MINUTE);
            expect(radSecond).to.be.instanceOf(DerivedUnit);
            expect(degreeMinute.name).to.equal('degree per minute');
            expect(degreeMinute.baseName).to.equal('angularvelocity');
            expect(degreeMinute.units.map((c) => [c.unit.name, c.power])).to.deep.equal([
                ['degree', 1],
                ['minute', -1],
            ]);
        });

        it('converts 1 rad/s to 57.2958 deg/s and 3437.75 deg/min', () => {
            const { radSecond, degreeSecond, degreeMinute } = listingDerivedUnit();
            expect(radSecond.convert(1, degreeSecond)).to.be.closeTo(57.2958, 1e-2);
            expect(radSecond.convert(1, degreeMinute)).to.be.closeTo(3437.75, 1e-2);
            expect(radSecond.convert(1, degreeSecond)).to.be.closeTo(180 / Math.PI, 1e-12);
            expect(radSecond.convert(1, degreeMinute)).to.be.closeTo(10800 / Math.PI, 1e-9);
        });

        it('converts 60 deg/min to 1 deg/s and pi/180 rad/s', () => {
            const { radSecond, degreeSecond, degreeMinute } = listingDerivedUnit();
            expect(degreeMinute.convert(60, degreeSecond)).to.be.closeTo(1, 1e-12);
            expect(degreeMinute.convert(60, radSecond)).to.be.closeTo(Math.PI / 180, 1e-15);
            expect(degreeSecond.convert(1, 'rad/s')).to.be.closeTo(Math.PI / 180, 1e-15);
            expect(Unit.findByName('deg/min')).to.equal(degreeMinute);
        });
    });
});

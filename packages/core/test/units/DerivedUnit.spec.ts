import { expect } from 'chai';
import {
    AccelerationUnit,
    AngleUnit,
    AngularVelocityUnit,
    DerivedUnit,
    LengthUnit,
    LinearVelocityUnit,
    TimeUnit,
    Unit,
    UnitError,
} from '../../src/units';

let runs = 0;

describe('units: DerivedUnit', () => {
    it('converts angular velocities through the component conversions and powers', () => {
        const { RADIAN_PER_SECOND, DEGREE_PER_SECOND, RADIAN_PER_MINUTE, DEGREE_PER_MINUTE } = AngularVelocityUnit;
        expect(RADIAN_PER_SECOND.convert(1, DEGREE_PER_SECOND)).to.be.closeTo(57.2958, 1e-2);
        expect(RADIAN_PER_SECOND.convert(1, DEGREE_PER_MINUTE)).to.be.closeTo(3437.75, 1e-2);
        expect(DEGREE_PER_MINUTE.convert(60, RADIAN_PER_SECOND)).to.be.closeTo(Math.PI / 180, 1e-15);
        expect(DEGREE_PER_MINUTE.convert(60, DEGREE_PER_SECOND)).to.be.closeTo(1, 1e-12);
        expect(RADIAN_PER_MINUTE.convert(60, RADIAN_PER_SECOND)).to.equal(1);
        expect(DEGREE_PER_SECOND.convert(90, 'rad/s')).to.be.closeTo(Math.PI / 2, 1e-15);
    });

    it('converts linear velocities', () => {
        const { METER_PER_SECOND, CENTIMETER_PER_SECOND, KILOMETER_PER_HOUR, MILE_PER_HOUR, FOOT_PER_SECOND } = LinearVelocityUnit;
        expect(METER_PER_SECOND.convert(1, KILOMETER_PER_HOUR)).to.equal(3.6);
        expect(KILOMETER_PER_HOUR.convert(36, METER_PER_SECOND)).to.equal(10);
        expect(CENTIMETER_PER_SECOND.convert(58.8, METER_PER_SECOND)).to.be.closeTo(0.588, 1e-15);
        expect(MILE_PER_HOUR.convert(1, METER_PER_SECOND)).to.be.closeTo(0.44704, 1e-12);
        expect(MILE_PER_HOUR.convert(60, KILOMETER_PER_HOUR)).to.be.closeTo(96.56064, 1e-9);
        expect(FOOT_PER_SECOND.convert(1, 'm/s')).to.be.closeTo(0.3048, 1e-15);
        expect(Unit.findByName('km/h')).to.equal(KILOMETER_PER_HOUR);
    });

    it('converts accelerations, including g = 9.80665 m/s²', () => {
        const { METER_PER_SECOND_SQUARE, GRAVITATIONAL_FORCE } = AccelerationUnit;
        expect(GRAVITATIONAL_FORCE.convert(1, METER_PER_SECOND_SQUARE)).to.equal(9.80665);
        expect(METER_PER_SECOND_SQUARE.convert(9.80665, GRAVITATIONAL_FORCE)).to.equal(1);
        const cmss = METER_PER_SECOND_SQUARE.swap([LengthUnit.CENTIMETER], {
            name: 'centimeter per second squared',
            aliases: ['cm/s^2', 'Gal'],
        });
        expect(cmss.baseName).to.equal('acceleration');
        expect(GRAVITATIONAL_FORCE.convert(1, cmss)).to.be.closeTo(980.665, 1e-9);
        const mmms = METER_PER_SECOND_SQUARE.swap([LengthUnit.MILLIMETER, TimeUnit.MILLISECOND], {
            name: 'test millimeter per millisecond squared',
        });
        // 1 mm/ms² = 1e-3 m / 1e-6 s² = 1000 m/s²
        expect(mmms.convert(1, METER_PER_SECOND_SQUARE)).to.be.closeTo(1000, 1e-9);
    });

    it('converts plain units defined in a derived unit', () => {
        const knot = new Unit('test knot', {
            baseName: 'linearvelocity',
            aliases: ['test kn'],
            definitions: [{ magnitude: 1852 / 3600, unit: 'm/s' }],
        });
        expect(knot.convert(1, LinearVelocityUnit.KILOMETER_PER_HOUR)).to.be.closeTo(1.852, 1e-12);
        expect(LinearVelocityUnit.KILOMETER_PER_HOUR.convert(1.852, 'test kn')).to.be.closeTo(1, 1e-12);
    });

    it('derives from derived units', () => {
        const jerk = new DerivedUnit('test meter per second cubed', { baseName: 'test jerk' })
            .addUnit(AccelerationUnit.METER_PER_SECOND_SQUARE, 1)
            .addUnit(TimeUnit.SECOND, -1);
        const other = new DerivedUnit('test gravity per minute', { baseName: 'test jerk' })
            .addUnit(AccelerationUnit.GRAVITATIONAL_FORCE, 1)
            .addUnit(TimeUnit.MINUTE, -1);
        expect(other.convert(60, jerk)).to.be.closeTo(9.80665, 1e-12);
    });

    it('swap keeps the class and powers and registers the new unit', () => {
        const dps = AngularVelocityUnit.RADIAN_PER_SECOND.swap([AngleUnit.DEGREE], {
            name: 'degree per second',
            aliases: ['deg/s'],
        });
        expect(dps).to.equal(AngularVelocityUnit.DEGREE_PER_SECOND);
        expect(dps).to.be.instanceOf(AngularVelocityUnit);
        const dph = AngularVelocityUnit.RADIAN_PER_SECOND.swap([AngleUnit.DEGREE, TimeUnit.HOUR], {
            name: 'test degree per hour',
            aliases: ['test deg/h'],
        });
        expect(dph).to.be.instanceOf(AngularVelocityUnit);
        expect(dph.baseName).to.equal('angularvelocity');
        expect(Unit.findByName('test deg/h')).to.equal(dph);
        expect(dph.convert(3600, AngularVelocityUnit.DEGREE_PER_SECOND)).to.be.closeTo(1, 1e-12);
        expect(AngularVelocityUnit.RADIAN_PER_SECOND.units.map((c) => c.unit.name)).to.deep.equal(['radian', 'second']);
    });

    it('swap throws for a unit with no component of its base name', () => {
        expect(() => AngularVelocityUnit.RADIAN_PER_SECOND.swap([LengthUnit.METER], { name: 'test meter per second?' })).to.throw(
            UnitError,
            /meter.*length/,
        );
        expect(Unit.findByName('test meter per second?')).to.equal(undefined);
    });

    it('swap throws for a name registered with another definition', () => {
        expect(() => AngularVelocityUnit.RADIAN_PER_SECOND.swap([AngleUnit.GRADIAN], { name: 'degree per second' })).to.throw(
            UnitError,
            /degree per second/,
        );
    });

    it('throws on a component base name added twice or a zero power', () => {
        // a name of its own per run (the unit registry is process-wide, and Stryker runs the specs again in one process)
        const name = `test twice ${++runs}`;
        const unit = new DerivedUnit(name, { baseName: name }).addUnit(LengthUnit.METER, 1);
        expect(() => unit.addUnit(LengthUnit.CENTIMETER, 1)).to.throw(UnitError, /length/);
        expect(() => unit.addUnit(TimeUnit.SECOND, 0)).to.throw(UnitError);
    });

    it('is sealed by its first use', () => {
        const unit = new DerivedUnit('test sealed', { baseName: 'test sealed' }).addUnit(LengthUnit.METER, 1).addUnit(TimeUnit.SECOND, -1);
        expect(unit.convert(1, unit)).to.equal(1);
        unit.convert(
            1,
            new DerivedUnit('test sealed 2', { baseName: 'test sealed' }).addUnit(LengthUnit.METER, 1).addUnit(TimeUnit.SECOND, -1),
        );
        expect(() => unit.addUnit(AngleUnit.RADIAN, 1)).to.throw(UnitError, /test sealed/);
    });

    it('re-creating a registered derived unit returns it; other components throw', () => {
        const again = new AngularVelocityUnit('radian per second', { baseName: 'angularvelocity' })
            .addUnit(AngleUnit.RADIAN, 1)
            .addUnit(TimeUnit.SECOND, -1);
        expect(again).to.equal(AngularVelocityUnit.RADIAN_PER_SECOND);
        expect(() => new DerivedUnit('radian per second', { baseName: 'angularvelocity' }).addUnit(AngleUnit.DEGREE, 1)).to.throw(
            UnitError,
            /radian per second/,
        );
        expect(() =>
            new DerivedUnit('radian per second', { baseName: 'angularvelocity' }).addUnit(AngleUnit.RADIAN, 1).addUnit(TimeUnit.SECOND, -2),
        ).to.throw(UnitError, /radian per second/);
        expect(() => new DerivedUnit('second', { baseName: 'time' })).to.throw(UnitError, /not derived/);
        expect(() => new DerivedUnit('radian per second', { baseName: 'angle' })).to.throw(UnitError, /angularvelocity/);
        // still intact
        expect(AngularVelocityUnit.RADIAN_PER_SECOND.convert(1, 'deg/s')).to.be.closeTo(180 / Math.PI, 1e-12);
    });

    it('throws across base names and between unrelated dimensions', () => {
        expect(() => LinearVelocityUnit.METER_PER_SECOND.convert(1, AngularVelocityUnit.RADIAN_PER_SECOND)).to.throw(
            UnitError,
            /meter per second.*radian per second/,
        );
        const odd = new DerivedUnit('test meter second', { baseName: 'linearvelocity' })
            .addUnit(LengthUnit.METER, 1)
            .addUnit(TimeUnit.SECOND, 1);
        expect(() => odd.convert(1, LinearVelocityUnit.METER_PER_SECOND)).to.throw(UnitError, /test meter second/);
    });
});

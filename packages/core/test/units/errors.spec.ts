import { expect } from 'chai';
import {
    AngleUnit,
    AngularVelocityUnit,
    DerivedUnit,
    LengthUnit,
    LinearVelocityUnit,
    TemperatureUnit,
    TimeUnit,
    Unit,
    UnitError,
    UnitPrefix,
} from '../../src/units';
import type { UnitDefinition } from '../../src/units';
import { fresh } from './fresh';

/** Expect `fn` to throw a UnitError with exactly `message`. */
function throwsUnitError(fn: () => unknown, message: string): void {
    expect(fn).to.throw(UnitError).with.property('message', message);
}

describe('units: errors', () => {
    describe('conversions', () => {
        it('names both units and base names across base names', () => {
            throwsUnitError(
                () => LengthUnit.METER.convert(1, TimeUnit.SECOND),
                "Cannot convert 'meter' (length) to 'second' (time): different base names",
            );
        });

        it('names the dimensions of unrelated units of one base name', () => {
            const name = fresh('meter second');
            const odd = new DerivedUnit(name, { baseName: 'linearvelocity' }).addUnit(LengthUnit.METER, 1).addUnit(TimeUnit.SECOND, 1);
            throwsUnitError(
                () => LinearVelocityUnit.METER_PER_SECOND.convert(1, odd),
                `Cannot convert 'meter per second' to '${name}': no definition relates them (meter·second^-1 and meter·second)`,
            );
            const stone = fresh('stone length');
            const unit = new Unit(stone, { baseName: 'length' });
            throwsUnitError(
                () => unit.convert(1, LengthUnit.METER),
                `Cannot convert '${stone}' to 'meter': no definition relates them (${stone} and meter)`,
            );
        });

        it('names unknown units', () => {
            throwsUnitError(() => LengthUnit.METER.convert(1, 'furlong'), "Cannot convert 'meter' to unknown unit 'furlong'");
            throwsUnitError(() => Unit.convert(1, 'furlong', 'm'), "Cannot convert from unknown unit 'furlong'");
        });
    });

    describe('unit definitions', () => {
        it('rejects unknown prefix families', () => {
            const name = fresh('hex unit');
            throwsUnitError(() => new Unit(name, { prefixes: 'hex' as 'decimal' }), `Unit '${name}' has unknown prefixes 'hex'`);
            expect(Unit.findByName(name)).to.equal(undefined);
        });

        it('rejects definitions that are not objects, and invalid magnitudes and offsets', () => {
            const name = fresh('invalid');
            const define = (definition: unknown) => () =>
                new TimeUnit(name, { baseName: 'time', definitions: [definition as UnitDefinition] });
            throwsUnitError(define(null), `Unit '${name}' has a definition that is not an object`);
            throwsUnitError(define('second'), `Unit '${name}' has a definition that is not an object`);
            throwsUnitError(define({ unit: 's', magnitude: 0 }), `Unit '${name}' has an invalid definition (magnitude 0, offset 0)`);
            throwsUnitError(define({ unit: 's', magnitude: NaN }), `Unit '${name}' has an invalid definition (magnitude NaN, offset 0)`);
            throwsUnitError(
                define({ unit: 's', magnitude: Infinity }),
                `Unit '${name}' has an invalid definition (magnitude Infinity, offset 0)`,
            );
            throwsUnitError(
                define({ unit: 's', offset: -Infinity }),
                `Unit '${name}' has an invalid definition (magnitude 1, offset -Infinity)`,
            );
            throwsUnitError(define({ unit: null }), `Unknown unit 'null' in the definition of unit '${name}'`);
            throwsUnitError(define({ unit: undefined }), `Unknown unit 'undefined' in the definition of unit '${name}'`);
            throwsUnitError(define({ unit: 'furlong' }), `Unknown unit 'furlong' in the definition of unit '${name}'`);
            throwsUnitError(define({ unit: 's', prefix: 'q' }), `Unknown prefix 'q' in the definition of unit '${name}'`);
            expect(Unit.findByName(name)).to.equal(undefined);
        });

        it('names the two definitions that disagree', () => {
            const name = fresh('bad week');
            const unit = new TimeUnit(name, {
                baseName: 'time',
                definitions: [
                    { magnitude: 7, unit: 'day' },
                    { magnitude: 100, unit: 'hour' },
                ],
            });
            const message = `Inconsistent definitions of unit '${name}': its definition in 'day' and its definition in 'hour' disagree`;
            throwsUnitError(() => unit.convert(1, 'h'), message);
            // a failed resolution can be tried again, with the same error
            throwsUnitError(() => unit.convert(1, 'h'), message);
        });

        it('names components and a definition that disagree', () => {
            const name = fresh('inconsistent velocity');
            const unit = new DerivedUnit(name, { baseName: 'linearvelocity', definitions: [{ magnitude: 2, unit: 'm/s' }] })
                .addUnit(LengthUnit.METER, 1)
                .addUnit(TimeUnit.SECOND, -1);
            throwsUnitError(
                () => unit.convert(1, 'm/s'),
                `Inconsistent definitions of unit '${name}': its components and its definition in 'meter per second' disagree`,
            );
        });

        it('detects a unit defined in terms of itself', () => {
            const first = fresh('cycle a');
            const a = new DerivedUnit(first, { baseName: 'test cycle a' });
            const b = new DerivedUnit(fresh('cycle b'), { baseName: 'test cycle b' }).addUnit(a, 1);
            a.addUnit(b, 1);
            throwsUnitError(() => a.convert(1, b), `Unit '${first}' is defined in terms of itself`);
        });
    });

    describe('conflicting re-definitions', () => {
        it('describes the registered and the new definition', () => {
            throwsUnitError(
                () => new TimeUnit('minute', { baseName: 'time', definitions: [{ magnitude: 61, unit: 's' }] }),
                "Conflicting definition of unit 'minute': it is registered as 60 × second, not 61 × second",
            );
            throwsUnitError(
                () => new TemperatureUnit('celsius', { baseName: 'temperature', definitions: [{ unit: 'kelvin' }] }),
                "Conflicting definition of unit 'celsius': it is registered as 1 × kelvin with offset 273.15, not 1 × kelvin",
            );
            throwsUnitError(
                () => new LengthUnit('second', { baseName: 'length' }),
                "Conflicting definition of unit 'second': it is registered with base name 'time', not 'length'",
            );
        });

        it('describes a base unit, and tells it from other units of factor 1', () => {
            throwsUnitError(
                () => new TimeUnit('second', { baseName: 'time', definitions: [{ magnitude: 2, unit: 'second' }] }),
                "Conflicting definition of unit 'second': it is registered as a base unit of 'time', not 2 × second",
            );
            throwsUnitError(
                () => new TimeUnit('second', { baseName: 'time', definitions: [{ offset: 5, unit: 'second' }] }),
                "Conflicting definition of unit 'second': it is registered as a base unit of 'time', not 1 × second with offset 5",
            );
            throwsUnitError(
                () => new TimeUnit('second', { baseName: 'time', definitions: [{ unit: 'minute', prefix: UnitPrefix.CENTI }] }),
                "Conflicting definition of unit 'second': it is registered as a base unit of 'time', not 0.6 × second",
            );
            // the base unit x defined as x·y: factor 1, no offset, power 1 of its own name, but two dimensions
            const x = fresh('base x');
            new Unit(x, { baseName: 'test base x' });
            const y = new Unit(fresh('base y'), { baseName: 'test base y' });
            const xy = new DerivedUnit(fresh('x y'), { baseName: 'test base xy' }).addUnit(Unit.findByName(x)!, 1).addUnit(y, 1);
            throwsUnitError(
                () => new Unit(x, { baseName: 'test base x', definitions: [{ unit: xy }] }),
                `Conflicting definition of unit '${x}': it is registered as a base unit of 'test base x', not 1 × ${x}·${y.name}`,
            );
        });

        it('refuses a derived unit re-created over a unit that is not derived', () => {
            throwsUnitError(
                () => new DerivedUnit('second', { baseName: 'time' }),
                "Conflicting definition of unit 'second': it is registered as a unit that is not derived",
            );
        });

        it('describes a derived unit in use that gets another component', () => {
            throwsUnitError(
                () => AngularVelocityUnit.RADIAN_PER_SECOND.swap([AngleUnit.GRADIAN], { name: 'degree per second' }),
                "Conflicting definition of unit 'degree per second': it is 0.017453292519943295 × radian·second^-1 and in use, " +
                    "cannot add 'gradian'^1",
            );
        });
    });

    describe('derived unit components', () => {
        it('names the unit and the component', () => {
            const name = fresh('components');
            const unit = new DerivedUnit(name, { baseName: 'test components' }).addUnit(LengthUnit.METER, 1);
            throwsUnitError(
                () => unit.addUnit(LengthUnit.INCH, 2),
                `Unit '${name}' already has a component of base name 'length' ('meter')`,
            );
            // the same component again, before the first use: still a second component of that base name
            throwsUnitError(
                () => unit.addUnit(LengthUnit.METER, 1),
                `Unit '${name}' already has a component of base name 'length' ('meter')`,
            );
            throwsUnitError(() => unit.addUnit(TimeUnit.SECOND, 0), `Cannot add 'second' to '${name}' with power 0`);
            throwsUnitError(() => unit.addUnit(TimeUnit.SECOND, NaN), `Cannot add 'second' to '${name}' with power NaN`);
            throwsUnitError(() => unit.addUnit(TimeUnit.SECOND, Infinity), `Cannot add 'second' to '${name}' with power Infinity`);
            throwsUnitError(() => unit.addUnit(undefined as unknown as Unit, 1), `Cannot add an undefined unit to '${name}'`);
            throwsUnitError(() => unit.addUnit(null as unknown as Unit, 1), `Cannot add an undefined unit to '${name}'`);
            throwsUnitError(() => unit.addUnit(unit, 1), `Unit '${name}' cannot be a component of itself`);
            expect(unit.units.map((c) => [c.unit.name, c.power])).to.deep.equal([['meter', 1]]);
        });

        it('refuses components on a unit that is not derived', () => {
            const name = fresh('plain');
            const plain = new Unit(name, { baseName: 'test plain' });
            throwsUnitError(() => DerivedUnit.prototype.addUnit.call(plain, LengthUnit.METER, 1), `Unit '${name}' is not a derived unit`);
        });

        it('needs a name for a swapped unit', () => {
            const message = "Swapping units of 'radian per second' needs a name for the new unit";
            const { RADIAN_PER_SECOND } = AngularVelocityUnit;
            throwsUnitError(() => RADIAN_PER_SECOND.swap([AngleUnit.DEGREE], { name: '' }), message);
            throwsUnitError(() => RADIAN_PER_SECOND.swap([AngleUnit.DEGREE], { name: 5 as unknown as string }), message);
            throwsUnitError(() => RADIAN_PER_SECOND.swap([AngleUnit.DEGREE], undefined as unknown as { name: string }), message);
            throwsUnitError(
                () => RADIAN_PER_SECOND.swap([LengthUnit.METER], { name: fresh('meter per second?') }),
                "Cannot swap 'meter' into 'radian per second': it has no component of base name 'length'",
            );
        });
    });

    describe('prefixes', () => {
        it('names the unit, the prefix and the unit’s prefix family', () => {
            throwsUnitError(
                () => TimeUnit.MINUTE.specifier(UnitPrefix.MILLI),
                "Unit 'minute' does not accept the prefix 'milli' (its prefixes: 'none')",
            );
            throwsUnitError(
                () => LengthUnit.METER.specifier(UnitPrefix.KIBI),
                "Unit 'meter' does not accept the prefix 'kibi' (its prefixes: 'decimal')",
            );
        });

        it('refuses to register a unit without a name', () => {
            throwsUnitError(() => Unit.registerUnit(new Unit()), 'Cannot register a unit without a name');
        });
    });
});

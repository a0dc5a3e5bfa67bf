import { expect } from 'chai';
import { AccelerationUnit, DerivedUnit, LengthUnit, TemperatureUnit, TimeUnit, Unit, UnitError, UnitPrefix } from '../../src/units';
import { fresh, freshSymbol } from './fresh';

describe('units: registration, copies and comparison', () => {
    describe('new units', () => {
        it('keeps aliases once, without the empty alias and the unit name', () => {
            const name = fresh('aliased');
            const [a, b] = [freshSymbol(), freshSymbol()];
            const unit = new Unit(name, { baseName: fresh('aliases'), aliases: ['', name, a, b, a] });
            expect(unit.aliases).to.deep.equal([a, b]);
            expect(Unit.findByName(a)).to.equal(unit);
            expect(Unit.findByName(b)).to.equal(unit);
            expect(Unit.findByName(name)).to.equal(unit);
        });

        it('defaults the base name to the name and the prefixes to none', () => {
            const name = fresh('defaults');
            const unit = new Unit(name);
            expect([unit.baseName, unit.prefixes, unit.aliases, unit.definitions]).to.deep.equal([name, 'none', [], []]);
        });

        it('stores definitions frozen, with the defaults filled in and no prefix key without a prefix', () => {
            const unit = new TimeUnit(fresh('fortnight'), { baseName: 'time', definitions: [{ magnitude: 14, unit: 'day' }] });
            expect(unit.definitions).to.have.length(1);
            expect(unit.definitions[0]).to.deep.equal({ unit: TimeUnit.DAY, magnitude: 14, offset: 0 });
            expect(Object.isFrozen(unit.definitions[0])).to.equal(true);
            const prefixed = new LengthUnit(fresh('three centimeters'), {
                baseName: 'length',
                definitions: [{ magnitude: 3, unit: 'meter', prefix: 'c' }],
            });
            expect(prefixed.definitions[0]).to.deep.equal({ unit: LengthUnit.METER, magnitude: 3, offset: 0, prefix: UnitPrefix.CENTI });
            expect(prefixed.convert(1, LengthUnit.MILLIMETER)).to.equal(30);
        });
    });

    describe('re-creation', () => {
        it('merges new aliases into the registered unit, not its name or aliases it has', () => {
            const name = fresh('year');
            const [a, b] = [freshSymbol(), freshSymbol()];
            const year = new TimeUnit(name, { baseName: 'time', aliases: [a], definitions: [{ magnitude: 365, unit: 'd' }] });
            const again = new TimeUnit(a, { baseName: 'time', aliases: [name, a, b], definitions: [{ magnitude: 365, unit: 'd' }] });
            expect(again).to.equal(year);
            expect(year.aliases).to.deep.equal([a, b]);
            expect(Unit.findByName(b)).to.equal(year);
        });

        it('accepts factors and offsets that agree to 1e-9 and refuses larger differences', () => {
            // relative to the larger factor: 3600 × (1 + 1e-10) s is the hour, 3600 × (1 + 1e-8) s is not
            expect(new TimeUnit('hour', { baseName: 'time', definitions: [{ magnitude: 3600 * (1 + 1e-10), unit: 's' }] })).to.equal(
                TimeUnit.HOUR,
            );
            expect(() => new TimeUnit('hour', { baseName: 'time', definitions: [{ magnitude: 3600 * (1 + 1e-8), unit: 's' }] })).to.throw(
                UnitError,
                /Conflicting definition of unit 'hour'/,
            );
            // offsets relative to the larger offset, and absolutely 1e-9 near zero
            const { CELSIUS, RANKINE } = TemperatureUnit;
            const celsius = (offset: number) =>
                new TemperatureUnit('celsius', { baseName: 'temperature', definitions: [{ offset, unit: 'kelvin' }] });
            expect(celsius(273.15 * (1 + 1e-10))).to.equal(CELSIUS);
            expect(() => celsius(273.15 * (1 + 1e-8))).to.throw(UnitError, /celsius/);
            const rankine = (offset: number) =>
                new TemperatureUnit('rankine', { baseName: 'temperature', definitions: [{ magnitude: 5 / 9, offset, unit: 'kelvin' }] });
            expect(rankine(1e-10)).to.equal(RANKINE);
            expect(() => rankine(1e-8)).to.throw(UnitError, /rankine/);
        });

        it('refuses a re-definition in another dimension with the same factor', () => {
            expect(() => new TimeUnit('minute', { baseName: 'time', definitions: [{ magnitude: 60, unit: LengthUnit.METER }] })).to.throw(
                UnitError,
                "Conflicting definition of unit 'minute': it is registered as 60 × second, not 60 × meter",
            );
        });

        it('compares a derived unit re-created with definitions', () => {
            const g = () =>
                new AccelerationUnit('gravitational force', {
                    baseName: 'acceleration',
                    definitions: [{ magnitude: 9.81, unit: 'm/s^2' }],
                });
            expect(g).to.throw(UnitError, /9\.80665 × meter·second\^-2, not 9\.81 × meter·second\^-2/);
            const same = new AccelerationUnit('gravitational force', {
                baseName: 'acceleration',
                definitions: [{ magnitude: 9.80665, unit: 'm/s^2' }],
            });
            expect(same).to.equal(AccelerationUnit.GRAVITATIONAL_FORCE);
        });

        it('seals a registered derived unit that is created again, before its first use', () => {
            const name = fresh('speed');
            const base = fresh('speed base');
            const unit = new DerivedUnit(name, { baseName: base }).addUnit(LengthUnit.METER, 1);
            // created again with another component: the registered unit does not change
            expect(() => new DerivedUnit(name, { baseName: base }).addUnit(TimeUnit.SECOND, -1)).to.throw(
                UnitError,
                `Conflicting definition of unit '${name}': it is 1 × meter and in use, cannot add 'second'^-1`,
            );
            expect(unit.units.map((c) => c.unit.name)).to.deep.equal(['meter']);
            // repeating its component is harmless
            expect(new DerivedUnit(name, { baseName: base }).addUnit(LengthUnit.METER, 1)).to.equal(unit);
            expect(() => new DerivedUnit(name, { baseName: base }).addUnit(LengthUnit.METER, 2)).to.throw(UnitError, /in use/);
            expect(() => new DerivedUnit(name, { baseName: base }).addUnit(LengthUnit.CENTIMETER, 1)).to.throw(UnitError, /in use/);
        });

        it('registerUnit gives the unit itself back and leaves a new derived unit open', () => {
            const unit = new DerivedUnit(fresh('open'), { baseName: 'linearvelocity' });
            expect(Unit.registerUnit(unit)).to.equal(unit);
            unit.addUnit(LengthUnit.METER, 1).addUnit(TimeUnit.SECOND, -1);
            expect(unit.convert(3.6, 'km/h')).to.be.closeTo(12.96, 1e-12);
        });
    });

    describe('swap', () => {
        it("gives the new unit the name, aliases and prefixes asked for, and this unit's base name by default", () => {
            const name = fresh('kilometer per minute');
            const alias = freshSymbol();
            const swapped = AccelerationUnit.METER_PER_SECOND_SQUARE.swap([LengthUnit.KILOMETER, TimeUnit.MINUTE], {
                name,
                aliases: [alias],
                prefixes: 'decimal',
            });
            expect([swapped.name, swapped.baseName, swapped.aliases, swapped.prefixes]).to.deep.equal([
                name,
                'acceleration',
                [alias],
                'decimal',
            ]);
            expect(swapped.units.map((c) => [c.unit.name, c.power])).to.deep.equal([
                ['kilometer', 1],
                ['minute', -2],
            ]);
            // 1 km/min² = 1000 m / 3600 s²
            expect(swapped.convert(36, AccelerationUnit.METER_PER_SECOND_SQUARE)).to.equal(10);
            const other = AccelerationUnit.METER_PER_SECOND_SQUARE.swap([], { name: fresh('acceleration copy'), baseName: fresh('base') });
            expect(other.units.map((c) => c.unit.name)).to.deep.equal(['meter', 'second']);
            expect(other.baseName).to.not.equal('acceleration');
        });

        it('returns a copy of the components', () => {
            const units = AccelerationUnit.METER_PER_SECOND_SQUARE.units as Array<unknown>;
            units.pop();
            expect(AccelerationUnit.METER_PER_SECOND_SQUARE.units).to.have.length(2);
        });
    });

    describe('clone', () => {
        it('copies an anonymous unit with all its properties', () => {
            const unit = new Unit(undefined, {
                baseName: 'length',
                aliases: ['test clone alias'],
                prefixes: 'decimal',
                definitions: [{ magnitude: 2, unit: LengthUnit.METER }],
            });
            const copy = unit.clone();
            expect(copy).to.not.equal(unit);
            expect(copy).to.be.instanceOf(Unit);
            expect([copy.name, copy.baseName, copy.aliases, copy.prefixes]).to.deep.equal(['', 'length', ['test clone alias'], 'decimal']);
            expect(copy.aliases).to.not.equal(unit.aliases);
            expect(copy.definitions).to.deep.equal(unit.definitions);
            expect(copy.convert(1, LengthUnit.CENTIMETER)).to.equal(200);
        });

        it('copies the components of an anonymous derived unit, apart from the original', () => {
            const unit = new DerivedUnit(undefined, { baseName: 'test clone speed' }).addUnit(LengthUnit.METER, 1);
            const copy = unit.clone();
            expect(copy).to.be.instanceOf(DerivedUnit);
            copy.addUnit(TimeUnit.SECOND, -1);
            expect(unit.units.map((c) => [c.unit.name, c.power])).to.deep.equal([['meter', 1]]);
            expect(copy.units.map((c) => [c.unit.name, c.power])).to.deep.equal([
                ['meter', 1],
                ['second', -1],
            ]);
            expect(() => DerivedUnit.prototype.addUnit.call(new Unit(undefined).clone(), LengthUnit.METER, 1)).to.throw(
                UnitError,
                /is not a derived unit/,
            );
        });
    });

    describe('equals', () => {
        it('compares by name and base name, never equal to undefined or between anonymous units', () => {
            expect(LengthUnit.METER.equals(LengthUnit.METER)).to.equal(true);
            expect(LengthUnit.METER.equals(undefined)).to.equal(false);
            // a unit object of another copy of the classes, as a plain description
            expect(LengthUnit.METER.equals({ name: 'meter', baseName: 'length' } as Unit)).to.equal(true);
            expect(LengthUnit.METER.equals({ name: 'meter', baseName: 'time' } as Unit)).to.equal(false);
            expect(LengthUnit.METER.equals({ name: 'metre', baseName: 'length' } as Unit)).to.equal(false);
            const a = new Unit(undefined, { baseName: 'test equals' });
            const b = new Unit(undefined, { baseName: 'test equals' });
            expect(a.equals(b)).to.equal(false);
            expect(a.equals(a)).to.equal(true);
        });
    });
});

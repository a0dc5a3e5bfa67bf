import { expect } from 'chai';
import {
    AngleUnit,
    LengthUnit,
    MagnetismUnit,
    PressureUnit,
    TemperatureUnit,
    TimeUnit,
    Unit,
    UnitError,
    UnitPrefix,
} from '../../src/units';

let runs = 0;

describe('units: Unit', () => {
    describe('convert', () => {
        it('converts lengths through prefixes and definitions', () => {
            expect(LengthUnit.CENTIMETER.convert(100, LengthUnit.METER)).to.equal(1);
            expect(LengthUnit.METER.convert(1, LengthUnit.CENTIMETER)).to.equal(100);
            expect(LengthUnit.MILLIMETER.convert(2500, LengthUnit.METER)).to.equal(2.5);
            expect(LengthUnit.KILOMETER.convert(1, LengthUnit.MILLIMETER)).to.equal(1e6);
            expect(LengthUnit.INCH.convert(1, LengthUnit.CENTIMETER)).to.equal(2.54);
            expect(LengthUnit.CENTIMETER.convert(2.54, LengthUnit.INCH)).to.equal(1);
            expect(LengthUnit.INCH.convert(1, LengthUnit.METER)).to.equal(0.0254);
            expect(LengthUnit.FOOT.convert(1, LengthUnit.METER)).to.be.closeTo(0.3048, 1e-15);
            expect(LengthUnit.YARD.convert(1, LengthUnit.METER)).to.be.closeTo(0.9144, 1e-15);
            expect(LengthUnit.MILE.convert(1, LengthUnit.KILOMETER)).to.be.closeTo(1.609344, 1e-12);
            expect(LengthUnit.METER.convert(1, LengthUnit.INCH)).to.be.closeTo(39.37007874015748, 1e-12);
        });

        it('converts times', () => {
            expect(TimeUnit.MINUTE.convert(1, TimeUnit.SECOND)).to.equal(60);
            expect(TimeUnit.HOUR.convert(1, TimeUnit.SECOND)).to.equal(3600);
            expect(TimeUnit.DAY.convert(1, TimeUnit.MINUTE)).to.equal(1440);
            expect(TimeUnit.SECOND.convert(1, TimeUnit.MICROSECOND)).to.equal(1e6);
            expect(TimeUnit.MILLISECOND.convert(1, TimeUnit.NANOSECOND)).to.equal(1e6);
            expect(TimeUnit.MICROSECOND.convert(1606501972983302, TimeUnit.MILLISECOND)).to.be.closeTo(1606501972983.302, 1e-3);
        });

        it('converts angles', () => {
            expect(AngleUnit.DEGREE.convert(180, AngleUnit.RADIAN)).to.be.closeTo(Math.PI, 1e-15);
            expect(AngleUnit.RADIAN.convert(Math.PI / 2, AngleUnit.DEGREE)).to.be.closeTo(90, 1e-12);
            expect(AngleUnit.GRADIAN.convert(100, AngleUnit.DEGREE)).to.be.closeTo(90, 1e-12);
            expect(AngleUnit.RADIANS).to.equal(AngleUnit.RADIAN);
        });

        it('converts temperatures with offsets: 0 C = 32 F = 273.15 K', () => {
            const { CELSIUS, FAHRENHEIT, KELVIN } = TemperatureUnit;
            expect(CELSIUS.convert(0, FAHRENHEIT)).to.be.closeTo(32, 1e-9);
            expect(CELSIUS.convert(0, KELVIN)).to.be.closeTo(273.15, 1e-9);
            expect(FAHRENHEIT.convert(32, KELVIN)).to.be.closeTo(273.15, 1e-9);
            expect(FAHRENHEIT.convert(32, CELSIUS)).to.be.closeTo(0, 1e-9);
            expect(KELVIN.convert(273.15, CELSIUS)).to.be.closeTo(0, 1e-9);
            expect(KELVIN.convert(273.15, FAHRENHEIT)).to.be.closeTo(32, 1e-9);
            expect(CELSIUS.convert(100, FAHRENHEIT)).to.be.closeTo(212, 1e-9);
            expect(FAHRENHEIT.convert(212, CELSIUS)).to.be.closeTo(100, 1e-9);
            expect(CELSIUS.convert(-40, FAHRENHEIT)).to.be.closeTo(-40, 1e-9);
            expect(KELVIN.convert(0, FAHRENHEIT)).to.be.closeTo(-459.67, 1e-9);
            expect(CELSIUS.convert(25, 'mK')).to.be.closeTo(298150, 1e-6);
        });

        it('converts pressures and magnetic flux densities', () => {
            expect(PressureUnit.ATMOSPHERE.convert(1, PressureUnit.HECTOPASCAL)).to.be.closeTo(1013.25, 1e-9);
            expect(PressureUnit.BAR.convert(1, PressureUnit.PASCAL)).to.equal(100000);
            expect(PressureUnit.MILLIBAR.convert(1, PressureUnit.HECTOPASCAL)).to.be.closeTo(1, 1e-12);
            expect(PressureUnit.KILOPASCAL.convert(101.325, PressureUnit.ATMOSPHERE)).to.be.closeTo(1, 1e-12);
            expect(MagnetismUnit.GAUSS.convert(1, MagnetismUnit.MICROTESLA)).to.be.closeTo(100, 1e-12);
            expect(MagnetismUnit.TESLA.convert(1, MagnetismUnit.GAUSS)).to.be.closeTo(10000, 1e-9);
            expect(MagnetismUnit.MICROTESLA.convert(1000, MagnetismUnit.NANOTESLA)).to.be.closeTo(1e6, 1e-6);
        });

        it('accepts a name or alias as target, looked up in the base name first', () => {
            expect(LengthUnit.METER.convert(1, 'cm')).to.equal(100);
            expect(LengthUnit.METER.convert(1, 'centimeter')).to.equal(100);
            expect(TimeUnit.SECOND.convert(120, 'm')).to.equal(2); // the minute, not the metre
            expect(LengthUnit.KILOMETER.convert(1, 'm')).to.equal(1000); // the metre
        });

        it('returns the value unchanged for the same unit', () => {
            expect(LengthUnit.METER.convert(1.2345, LengthUnit.METER)).to.equal(1.2345);
        });

        it('throws a UnitError naming both units across base names', () => {
            expect(() => LengthUnit.METER.convert(1, TimeUnit.SECOND))
                .to.throw(UnitError)
                .with.property('message')
                .that.matches(/meter/)
                .and.matches(/second/);
            expect(() => TemperatureUnit.CELSIUS.convert(1, 'm')).to.throw(UnitError, /celsius.*meter/);
        });

        it('throws a UnitError for an unknown target', () => {
            expect(() => LengthUnit.METER.convert(1, 'no such unit')).to.throw(UnitError, /no such unit/);
        });

        it('throws a UnitError between unrelated base units of one base name', () => {
            const stone = new Unit('test stone length', { baseName: 'length' });
            expect(() => stone.convert(1, LengthUnit.METER)).to.throw(UnitError, /test stone length.*meter/);
        });
    });

    describe('specifier', () => {
        it('creates and registers a prefixed unit with prefixed aliases', () => {
            const ms = TimeUnit.SECOND.specifier(UnitPrefix.MILLI);
            expect(ms).to.equal(TimeUnit.MILLISECOND);
            expect(ms.name).to.equal('millisecond');
            expect(ms.aliases).to.include.members(['ms', 'msec', 'milliseconds']);
            expect(ms).to.be.instanceOf(TimeUnit);
            expect(TimeUnit.SECOND.specifier(UnitPrefix.MILLI)).to.equal(ms);
            expect(LengthUnit.CENTIMETER.name).to.equal('centimeter');
            expect(TimeUnit.MICROSECOND.aliases).to.include.members(['µs', 'us']);
        });

        it('creates prefixed units on demand', () => {
            const dam = LengthUnit.METER.specifier(UnitPrefix.DECA);
            expect(dam.name).to.equal('decameter');
            expect(dam.convert(1, LengthUnit.METER)).to.equal(10);
            expect(Unit.findByName('dam')).to.equal(dam);
        });

        it('refuses prefixes the unit does not accept', () => {
            expect(() => TimeUnit.MINUTE.specifier(UnitPrefix.MILLI)).to.throw(UnitError, /minute.*milli/);
            expect(() => LengthUnit.METER.specifier(UnitPrefix.KIBI)).to.throw(UnitError);
            expect(() => LengthUnit.CENTIMETER.specifier(UnitPrefix.MILLI)).to.throw(UnitError);
        });

        it('supports binary prefixes', () => {
            const byte = new Unit('test byte', { baseName: 'test information', aliases: ['B'], prefixes: 'binary' });
            const kib = byte.specifier(UnitPrefix.KIBI);
            expect(kib.name).to.equal('kibitest byte');
            expect(kib.convert(1, byte)).to.equal(1024);
            expect(Unit.findByName('MiB')!.convert(1, kib)).to.equal(1024);
            expect(Unit.findByName('kB', 'test information')).to.equal(undefined);
        });
    });

    describe('findByName', () => {
        it('finds units by name and alias', () => {
            expect(Unit.findByName('meter')).to.equal(LengthUnit.METER);
            expect(Unit.findByName('metres')).to.equal(LengthUnit.METER);
            expect(Unit.findByName('s')).to.equal(TimeUnit.SECOND);
            expect(Unit.findByName('deg')).to.equal(AngleUnit.DEGREE);
            expect(Unit.findByName('°C')).to.equal(TemperatureUnit.CELSIUS);
            expect(Unit.findByName('no such unit')).to.equal(undefined);
            expect(Unit.findByName('')).to.equal(undefined);
        });

        it('resolves aliases within a base name', () => {
            expect(Unit.findByName('m', 'length')).to.equal(LengthUnit.METER);
            expect(Unit.findByName('m', 'time')).to.equal(TimeUnit.MINUTE);
            // without a base name the first registered unit wins: the metre
            expect(Unit.findByName('m')).to.equal(LengthUnit.METER);
            expect(Unit.findByName('meter', 'time')).to.equal(undefined);
        });

        it('resolves prefixed names and symbols', () => {
            expect(Unit.findByName('millisecond')).to.equal(TimeUnit.MILLISECOND);
            expect(Unit.findByName('ms')).to.equal(TimeUnit.MILLISECOND);
            expect(Unit.findByName('centimeter')).to.equal(LengthUnit.CENTIMETER);
            expect(Unit.findByName('cm')).to.equal(LengthUnit.CENTIMETER);
            expect(Unit.findByName('hPa')).to.equal(PressureUnit.HECTOPASCAL);
            expect(Unit.findByName('us')).to.equal(TimeUnit.MICROSECOND);
            expect(Unit.findByName('µs')).to.equal(TimeUnit.MICROSECOND);
            expect(Unit.findByName('kilometers')).to.equal(LengthUnit.KILOMETER);
            expect(Unit.findByName('mbar')).to.equal(PressureUnit.MILLIBAR);
        });

        it('resolves unregistered prefixed units lazily', () => {
            const dm = Unit.findByName('dm')!;
            expect(dm.name).to.equal('decimeter');
            expect(dm).to.be.instanceOf(LengthUnit);
            expect(dm.convert(1, 'cm')).to.equal(10);
            expect(Unit.findByName('decimeter')).to.equal(dm);
            const hm = Unit.findByName('hectometer')!;
            expect(hm.convert(1, LengthUnit.METER)).to.equal(100);
            const ks = Unit.findByName('kiloseconds')!;
            expect(ks.name).to.equal('kilosecond');
            expect(ks.convert(1, TimeUnit.HOUR)).to.be.closeTo(1000 / 3600, 1e-15);
        });

        it('is case-sensitive and respects the base name and prefix family', () => {
            expect(Unit.findByName('Mm')!.convert(1, LengthUnit.METER)).to.equal(1e6);
            expect(Unit.findByName('mm')).to.equal(LengthUnit.MILLIMETER);
            expect(Unit.findByName('km', 'time')).to.equal(undefined); // the minute has no prefixes
            expect(Unit.findByName('ms', 'length')).to.equal(undefined);
            expect(Unit.findByName('kmin')).to.equal(undefined);
            expect(Unit.findByName('kilo')).to.equal(undefined);
        });
    });

    describe('definitions', () => {
        it('chains definitions down to the base unit', () => {
            const fortnight = new TimeUnit('test fortnight', {
                baseName: 'time',
                definitions: [{ magnitude: 14, unit: 'day' }],
            });
            expect(fortnight.convert(1, TimeUnit.SECOND)).to.equal(1209600);
            expect(TimeUnit.MILLISECOND.convert(1209600000, fortnight)).to.equal(1);
            expect(fortnight.definitions[0].unit).to.equal(TimeUnit.DAY);
        });

        it('accepts a prefix in a definition, as object or name', () => {
            const a = new LengthUnit('test a', {
                baseName: 'length',
                definitions: [{ magnitude: 3, unit: 'meter', prefix: 'centi' }],
            });
            const b = new LengthUnit('test b', {
                baseName: 'length',
                definitions: [{ magnitude: 3, unit: LengthUnit.METER, prefix: UnitPrefix.MILLI }],
            });
            expect(a.convert(1, LengthUnit.MILLIMETER)).to.equal(30);
            expect(b.convert(10, a)).to.equal(1);
            expect(() => new LengthUnit('test c', { definitions: [{ unit: 'meter', prefix: 'no such prefix' }] })).to.throw(
                UnitError,
                /no such prefix/,
            );
        });

        it('rejects definitions in unknown units and invalid magnitudes', () => {
            expect(() => new TimeUnit('test d', { baseName: 'time', definitions: [{ magnitude: 2, unit: 'no such unit' }] })).to.throw(
                UnitError,
                /no such unit.*test d/,
            );
            expect(() => new TimeUnit('test e', { baseName: 'time', definitions: [{ magnitude: 0, unit: 's' }] })).to.throw(UnitError);
            expect(Unit.findByName('test d')).to.equal(undefined);
        });

        it('checks that several definitions agree', () => {
            const good = new TimeUnit('test week', {
                baseName: 'time',
                definitions: [
                    { magnitude: 7, unit: 'day' },
                    { magnitude: 168, unit: 'hour' },
                ],
            });
            expect(good.convert(1, 'h')).to.equal(168);
            // a name of its own per run (the unit registry is process-wide, and Stryker runs the specs again in one process)
            const bad = new TimeUnit(`test bad week ${++runs}`, {
                baseName: 'time',
                definitions: [
                    { magnitude: 7, unit: 'day' },
                    { magnitude: 100, unit: 'hour' },
                ],
            });
            expect(() => bad.convert(1, 'h')).to.throw(UnitError, /test bad week/);
        });
    });

    describe('registry', () => {
        it('returns the registered unit when a unit is created again with the same definition', () => {
            const again = new LengthUnit('meter', { baseName: 'length', aliases: ['m'], prefixes: 'decimal' });
            expect(again).to.equal(LengthUnit.METER);
            const hour = new TimeUnit('hour', {
                baseName: 'time',
                definitions: [{ magnitude: 3600, unit: TimeUnit.SECOND }],
            });
            expect(hour).to.equal(TimeUnit.HOUR);
            expect(new Unit('inch', { baseName: 'length', definitions: [{ magnitude: 0.0254, unit: 'm' }] })).to.equal(LengthUnit.INCH);
        });

        it('takes a re-creation without definitions, or under an alias of the base name, as the registered unit', () => {
            // a declaration without definitions states no conversion, so it cannot conflict
            expect(new TimeUnit('minute', { baseName: 'time' })).to.equal(TimeUnit.MINUTE);
            expect(TimeUnit.MINUTE.convert(1, 's')).to.equal(60);
            // 'min' is the minute's alias within 'time': creating it again is the minute
            expect(new TimeUnit('min', { baseName: 'time', definitions: [{ magnitude: 60, unit: 's' }] })).to.equal(TimeUnit.MINUTE);
            expect(() => new TimeUnit('min', { baseName: 'time', definitions: [{ magnitude: 61, unit: 's' }] })).to.throw(
                UnitError,
                /Conflicting definition of unit 'min'/,
            );
            // 'm' in 'time' is the minute, in 'length' the metre
            expect(new Unit('m', { baseName: 'length' })).to.equal(LengthUnit.METER);
            expect(new Unit('m', { baseName: 'time' })).to.equal(TimeUnit.MINUTE);
        });

        it('adds the aliases of a harmless re-creation', () => {
            const y = new TimeUnit('test year', { baseName: 'time', definitions: [{ magnitude: 365, unit: 'd' }] });
            new TimeUnit('test year', {
                baseName: 'time',
                aliases: ['test yr'],
                definitions: [{ magnitude: 365, unit: 'd' }],
            });
            expect(y.aliases).to.deep.equal(['test yr']);
            expect(Unit.findByName('test yr')).to.equal(y);
        });

        it('throws a UnitError when a unit is created again with a conflicting definition', () => {
            expect(() => new TimeUnit('minute', { baseName: 'time', definitions: [{ magnitude: 61, unit: 's' }] })).to.throw(
                UnitError,
                /minute/,
            );
            expect(() => new LengthUnit('second', { baseName: 'length' })).to.throw(UnitError, /second.*time/);
            expect(() => new TemperatureUnit('celsius', { baseName: 'temperature', definitions: [{ unit: 'kelvin' }] })).to.throw(
                UnitError,
                /celsius/,
            );
            expect(TimeUnit.MINUTE.convert(1, 's')).to.equal(60);
        });

        it('keeps an alias for the first unit of a base name', () => {
            const other = new TimeUnit('test other minute', {
                baseName: 'time',
                aliases: ['min', 'test om'],
                definitions: [{ magnitude: 61, unit: 's' }],
            });
            expect(Unit.findByName('min')).to.equal(TimeUnit.MINUTE);
            expect(Unit.findByName('test om')).to.equal(other);
        });

        it('registers units with registerUnit', () => {
            expect(Unit.registerUnit(LengthUnit.METER)).to.equal(LengthUnit.METER);
            expect(() => Unit.registerUnit(new Unit())).to.throw(UnitError);
        });

        it('keeps the table on globalThis under Symbol.for("@openhps/core/units")', () => {
            const table = (globalThis as unknown as Record<symbol, { units: Map<string, Unit> }>)[Symbol.for('@openhps/core/units')];
            expect(table.units.get('meter')).to.equal(LengthUnit.METER);
            expect(table.units.get('degree per minute')!.name).to.equal('degree per minute');
        });
    });

    describe('values', () => {
        it('clones as itself, compares, and prints its name', () => {
            expect(LengthUnit.METER.clone()).to.equal(LengthUnit.METER);
            expect(LengthUnit.METER.equals(Unit.findByName('m'))).to.equal(true);
            expect(LengthUnit.METER.equals(LengthUnit.CENTIMETER)).to.equal(false);
            expect(String(LengthUnit.CENTIMETER)).to.equal('centimeter');
            expect(JSON.stringify({ unit: LengthUnit.CENTIMETER })).to.equal('{"unit":{"name":"centimeter"}}');
        });

        it('has a unitless unit', () => {
            expect(Unit.UNITLESS.name).to.equal('unitless');
            expect(Unit.UNITLESS.convert(3, Unit.UNITLESS)).to.equal(3);
        });

        it('copies anonymous units on clone', () => {
            const anonymous = new Unit(undefined, { baseName: 'x' });
            const copy = anonymous.clone();
            expect(copy).to.not.equal(anonymous);
            expect(copy.baseName).to.equal('x');
        });
    });
});

import { expect } from 'chai';
import { DerivedUnit, LengthUnit, LinearVelocityUnit, TemperatureUnit, TimeUnit, Unit, UnitError, UnitPrefix } from '../../src/units';
import { fresh } from './fresh';

describe('units: conversion arithmetic', () => {
    describe('offset scales', () => {
        const { CELSIUS, FAHRENHEIT, KELVIN } = TemperatureUnit;

        it('converts a unit defined directly on the other through that definition, both ways', () => {
            // °C = (°F - 32) × 5/9: (99 - 32) × 0.5555555555555556 = 37.22222222222222; through the
            // kelvin, (99 + 459.67) × 5/9 - 273.15 rounds to 37.222222222222285
            expect(FAHRENHEIT.convert(99, CELSIUS)).to.equal(37.22222222222222);
            // the other way: 37.22222222222222 / (5/9) - (-32) = 67 + 32
            expect(CELSIUS.convert(37.22222222222222, FAHRENHEIT)).to.equal(99);
            // K = °C + 273.15, and back
            expect(CELSIUS.convert(26.85, KELVIN)).to.equal(26.85 + 273.15);
            expect(KELVIN.convert(300, CELSIUS)).to.equal(300 - 273.15);
        });

        it('converts offset scales without a direct definition through the base', () => {
            // °F to K: (99 + 459.67) × 5/9 = 310.3722...; 459.67 = 32 + 273.15 × 9/5
            expect(FAHRENHEIT.convert(99, KELVIN)).to.be.closeTo((99 + 459.67) * (5 / 9), 1e-12);
            expect(KELVIN.convert(310.3722222222222, FAHRENHEIT)).to.be.closeTo(99, 1e-12);
            expect(KELVIN.convert(0, FAHRENHEIT)).to.be.closeTo(-459.67, 1e-12);
            expect(TemperatureUnit.RANKINE.convert(491.67, CELSIUS)).to.be.closeTo(0, 1e-12);
        });

        it('returns a value in its own offset unit unchanged (no round trip through the base)', () => {
            // (0.1 + 273.15) - 273.15 would be 0.10000000000002274
            expect(CELSIUS.convert(0.1, CELSIUS)).to.equal(0.1);
            expect(CELSIUS.convert(0.1, 'celsius')).to.equal(0.1);
        });

        it('applies the prefix of an offset definition, which the direct shortcut cannot', () => {
            // 1 unit = (v + 10) millikelvin: 0 -> 0.01 K, 990 -> 1 K, and 1 K -> 990
            const unit = new TemperatureUnit(fresh('millikelvin offset'), {
                baseName: 'temperature',
                definitions: [{ offset: 10, unit: KELVIN, prefix: UnitPrefix.MILLI }],
            });
            expect(unit.convert(0, KELVIN)).to.equal(0.01);
            expect(unit.convert(990, KELVIN)).to.equal(1);
            expect(KELVIN.convert(1, unit)).to.equal(990);
            expect(unit.convert(0, CELSIUS)).to.be.closeTo(0.01 - 273.15, 1e-12);
        });

        it('scales the offset of a prefixed offset target by the prefix', () => {
            // the scale: K = t + 100; kilo-scale: K = 1000 k + 100; milli-scale: K = m / 1000 + 100
            const scale = new TemperatureUnit(fresh('offset scale'), {
                baseName: 'temperature',
                prefixes: 'decimal',
                definitions: [{ offset: 100, unit: KELVIN }],
            });
            const kilo = new TemperatureUnit(fresh('kilo offset scale'), {
                baseName: 'temperature',
                definitions: [{ unit: scale, prefix: UnitPrefix.KILO }],
            });
            const milli = new TemperatureUnit(fresh('milli offset scale'), {
                baseName: 'temperature',
                definitions: [{ unit: scale, prefix: UnitPrefix.MILLI }],
            });
            expect(kilo.convert(2, KELVIN)).to.equal(2100);
            expect(KELVIN.convert(2100, kilo)).to.equal(2);
            expect(milli.convert(2000, KELVIN)).to.equal(102);
            expect(KELVIN.convert(102, milli)).to.equal(2000);
            expect(kilo.convert(1, milli)).to.equal(1e6);
        });
    });

    describe('prefixes', () => {
        it('divides by the exact denominator of a fractional prefix', () => {
            // 13 × 0.001 = 0.013000000000000001, 13 / 1000 = 0.013
            expect(LengthUnit.MILLIMETER.convert(13, LengthUnit.METER)).to.equal(0.013);
            expect(LengthUnit.METER.convert(0.013, LengthUnit.MILLIMETER)).to.equal(13);
            expect(LengthUnit.CENTIMETER.convert(7, LengthUnit.MILLIMETER)).to.equal(70);
        });

        it('uses the magnitude of a prefix object without a ratio', () => {
            // a prefix-like object (a prefix of another build, say) has only name and magnitude
            const quad = { name: 'test quad', magnitude: 4, symbols: [] } as unknown as UnitPrefix;
            const unit = new LengthUnit(fresh('quad meter'), {
                baseName: 'length',
                definitions: [{ magnitude: 1.5, unit: LengthUnit.METER, prefix: quad }],
            });
            expect(unit.convert(2, LengthUnit.METER)).to.equal(12);
        });
    });

    describe('derived units', () => {
        it('inverts the conversion of a component with a negative power', () => {
            // 1 km/min = 1000 m / 60 s: 3 km/min = 50 m/s
            const unit = new DerivedUnit(fresh('kilometer per minute'), { baseName: 'linearvelocity' })
                .addUnit(TimeUnit.MINUTE, -1)
                .addUnit(LengthUnit.KILOMETER, 1);
            expect(unit.convert(3, LinearVelocityUnit.METER_PER_SECOND)).to.equal(50);
            expect(LinearVelocityUnit.METER_PER_SECOND.convert(50, unit)).to.equal(3);
        });

        it('raises components to their powers', () => {
            // 1 m² = 10⁴ cm², 1 m⁻² = 10⁻⁴ cm⁻²
            const squareCentimeter = new DerivedUnit(fresh('square centimeter'), { baseName: 'test area' }).addUnit(
                LengthUnit.CENTIMETER,
                2,
            );
            const squareMeter = new DerivedUnit(fresh('square meter'), { baseName: 'test area' }).addUnit(LengthUnit.METER, 2);
            expect(squareMeter.convert(3, squareCentimeter)).to.equal(30000);
            expect(squareCentimeter.convert(25000, squareMeter)).to.equal(2.5);
            const perSquareCentimeter = new DerivedUnit(fresh('per square centimeter'), { baseName: 'test inverse area' }).addUnit(
                LengthUnit.CENTIMETER,
                -2,
            );
            const perSquareMeter = new DerivedUnit(fresh('per square meter'), { baseName: 'test inverse area' }).addUnit(
                LengthUnit.METER,
                -2,
            );
            expect(perSquareCentimeter.convert(3, perSquareMeter)).to.equal(30000);
            expect(perSquareMeter.convert(30000, perSquareCentimeter)).to.equal(3);
        });

        it('cancels a dimension whose powers add up to zero', () => {
            // (m/s)·min is a length: 2 (m/s)·min = 2 m/s × 60 s = 120 m
            const unit = new DerivedUnit(fresh('meter per second minute'), { baseName: 'length' })
                .addUnit(LinearVelocityUnit.METER_PER_SECOND, 1)
                .addUnit(TimeUnit.MINUTE, 1);
            expect(unit.convert(2, LengthUnit.METER)).to.equal(120);
            // 1.2 km = 1200 m = 1200 / 60 units
            expect(LengthUnit.KILOMETER.convert(1.2, unit)).to.equal(20);
        });

        it('does not depend on the order in which the components were added', () => {
            const unit = new DerivedUnit(fresh('per second meter'), { baseName: 'linearvelocity' })
                .addUnit(TimeUnit.SECOND, -1)
                .addUnit(LengthUnit.METER, 1);
            expect(unit.convert(3.6, LinearVelocityUnit.KILOMETER_PER_HOUR)).to.equal(12.96);
        });
    });

    describe('anonymous units', () => {
        it('converts anonymous units defined in one anonymous base unit into each other', () => {
            const base = new Unit(undefined, { baseName: 'test anonymous' });
            const two = new Unit(undefined, { baseName: 'test anonymous', definitions: [{ magnitude: 2, unit: base }] });
            expect(two.convert(1, base)).to.equal(2);
            // defined after the base was first used: 1 three = 3 base = 1.5 two
            const three = new Unit(undefined, { baseName: 'test anonymous', definitions: [{ magnitude: 3, unit: base }] });
            expect(three.convert(1, two)).to.equal(1.5);
            expect(two.convert(3, three)).to.equal(2);
        });

        it('keeps two anonymous base units of one base name apart', () => {
            const a = new Unit(undefined, { baseName: 'test anonymous pair' });
            const b = new Unit(undefined, { baseName: 'test anonymous pair' });
            expect(() => a.convert(1, b)).to.throw(UnitError, /no definition relates them/);
        });
    });
});

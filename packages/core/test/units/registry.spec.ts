import { expect } from 'chai';
import * as path from 'path';
import * as units from '../../src/units';
import { AngularVelocityUnit, LengthUnit, TimeUnit, Unit, UnitPrefix } from '../../src/units';
import { fresh } from './fresh';

describe('units: one table per process', () => {
    it('is shared by a second copy of the module', () => {
        const dir = path.resolve(__dirname, '../../src/units') + path.sep;
        const saved = new Map<string, NodeJS.Module>();
        for (const key of Object.keys(require.cache)) {
            if (key.startsWith(dir)) {
                saved.set(key, require.cache[key]!);
                delete require.cache[key];
            }
        }
        try {
            const copy = require('../../src/units') as typeof units;
            expect(copy.Unit).to.not.equal(Unit); // a real second copy of the classes
            expect(copy.LengthUnit.METER).to.equal(LengthUnit.METER);
            expect(copy.LengthUnit.CENTIMETER).to.equal(LengthUnit.CENTIMETER);
            expect(copy.TimeUnit.MINUTE).to.equal(TimeUnit.MINUTE);
            expect(copy.AngularVelocityUnit.DEGREE_PER_MINUTE).to.equal(AngularVelocityUnit.DEGREE_PER_MINUTE);
            expect(copy.Unit.findByName('cm')).to.equal(LengthUnit.CENTIMETER);
            expect(copy.Unit.UNITLESS).to.equal(Unit.UNITLESS);

            const furlong = new copy.LengthUnit('test furlong', {
                baseName: 'length',
                definitions: [{ magnitude: 201.168, unit: 'm' }],
            });
            expect(Unit.findByName('test furlong')).to.equal(furlong);
            expect(furlong.convert(1, LengthUnit.METER)).to.be.closeTo(201.168, 1e-12);
            expect(LengthUnit.KILOMETER.convert(1, furlong)).to.be.closeTo(1000 / 201.168, 1e-12);

            expect(copy.UnitPrefix.MILLI).to.not.equal(UnitPrefix.MILLI);
            expect(LengthUnit.METER.specifier(copy.UnitPrefix.MILLI)).to.equal(LengthUnit.MILLIMETER);
            expect(() => copy.LengthUnit.METER.convert(1, TimeUnit.SECOND)).to.throw(/different base names/);

            // the copy's classes accept every prefix family, also the binary one that no unit table uses
            const bit = new copy.Unit(fresh('copy bit'), { baseName: 'test copy information', prefixes: 'binary' });
            expect(bit.prefixes).to.equal('binary');
            expect(bit.specifier(copy.UnitPrefix.KIBI).convert(1, bit)).to.equal(1024);
        } finally {
            for (const key of Object.keys(require.cache)) {
                if (key.startsWith(dir)) delete require.cache[key];
            }
            for (const [key, module] of saved) require.cache[key] = module;
        }
    });
});

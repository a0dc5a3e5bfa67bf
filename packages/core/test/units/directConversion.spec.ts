import { expect } from 'chai';
import { TemperatureUnit } from '../../src/units';

describe('units: offset units convert through a definition on the target', () => {
    it('converts °C to °F through the definition of °F in °C', () => {
        // °F = °C / (5/9) + 32: 37 °C = 98.6 °F (through the kelvin it rounds to 98.60000000000002)
        expect(TemperatureUnit.CELSIUS.convert(37, TemperatureUnit.FAHRENHEIT)).to.equal(98.6);
        expect(TemperatureUnit.CELSIUS.convert(0.5, TemperatureUnit.FAHRENHEIT)).to.equal(32.9);
    });
});

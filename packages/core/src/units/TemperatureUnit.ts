import { Unit } from './Unit';

/**
 * Units of temperature (base name `'temperature'`); the kelvin is the base unit. Celsius and
 * Fahrenheit are offset scales: 0 °C = 32 °F = 273.15 K.
 *
 * @example
 * ```typescript
 * TemperatureUnit.CELSIUS.convert(100, TemperatureUnit.FAHRENHEIT); // 212
 * ```
 */
export class TemperatureUnit extends Unit {
    /** kelvin ('kelvin', 'K'), the base unit of temperature; accepts decimal prefixes */
    static readonly KELVIN: TemperatureUnit = new TemperatureUnit('kelvin', {
        baseName: 'temperature',
        aliases: ['K', 'kelvins'],
        prefixes: 'decimal',
    });
    /** degree Celsius ('celsius', '°C'): K = °C + 273.15 */
    static readonly CELSIUS: TemperatureUnit = new TemperatureUnit('celsius', {
        baseName: 'temperature',
        aliases: ['°C', 'degC', 'degree celsius', 'degrees celsius'],
        definitions: [{ offset: 273.15, unit: TemperatureUnit.KELVIN }],
    });
    /** degree Fahrenheit ('fahrenheit', '°F'): °C = (°F − 32) × 5/9 */
    static readonly FAHRENHEIT: TemperatureUnit = new TemperatureUnit('fahrenheit', {
        baseName: 'temperature',
        aliases: ['°F', 'degF', 'degree fahrenheit', 'degrees fahrenheit'],
        definitions: [{ magnitude: 5 / 9, offset: -32, unit: TemperatureUnit.CELSIUS }],
    });
    /** degree Rankine ('rankine', '°R'), the absolute scale in Fahrenheit degrees: K = °R × 5/9 */
    static readonly RANKINE: TemperatureUnit = new TemperatureUnit('rankine', {
        baseName: 'temperature',
        aliases: ['°R', 'degR', 'degree rankine', 'degrees rankine'],
        definitions: [{ magnitude: 5 / 9, unit: TemperatureUnit.KELVIN }],
    });
}

import { UnitValue } from '../../units/UnitValue';
import { Unit } from '../../units/Unit';
import { TemperatureUnit } from '../../units/TemperatureUnit';
import { PressureUnit } from '../../units/PressureUnit';
import { DataSerializer } from '../../serialization/DataSerializer';

/**
 * A temperature reading (default degrees Celsius); convert with `to()`.
 *
 * @example
 * ```ts
 * new Temperature(21.5).to(TemperatureUnit.KELVIN).value; // 294.65
 * ```
 */
export class Temperature extends UnitValue<TemperatureUnit> {
    constructor(value = 0, unit: TemperatureUnit = TemperatureUnit.CELSIUS) {
        super(value, unit);
    }
}

/**
 * An air pressure reading (default pascal), e.g. from a barometer.
 *
 * @example
 * ```ts
 * new Pressure(1013.25, PressureUnit.HECTOPASCAL).to(PressureUnit.PASCAL).value; // 101325
 * ```
 */
export class Pressure extends UnitValue<PressureUnit> {
    constructor(value = 0, unit: PressureUnit = PressureUnit.PASCAL) {
        super(value, unit);
    }
}

/**
 * A relative humidity reading in percent (0 to 100).
 *
 * @example
 * ```ts
 * new Humidity(45).value; // 45 (%)
 * ```
 */
export class Humidity extends UnitValue<Unit> {
    constructor(value = 0) {
        super(value, Unit.UNITLESS);
    }
}

for (const [ctor, name] of [
    [Temperature, 'Temperature'],
    [Pressure, 'Pressure'],
    [Humidity, 'Humidity'],
] as const) {
    DataSerializer.registerType(ctor, { name, members: { value: Number, unit: Unit } });
}

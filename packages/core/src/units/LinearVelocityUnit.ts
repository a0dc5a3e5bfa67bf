import { DerivedUnit } from './DerivedUnit';
import { LengthUnit } from './LengthUnit';
import { TimeUnit } from './TimeUnit';

/**
 * Units of linear velocity (base name `'linearvelocity'`): a length per time.
 *
 * @example
 * ```typescript
 * LinearVelocityUnit.METER_PER_SECOND.convert(1, LinearVelocityUnit.KILOMETER_PER_HOUR); // 3.6
 * ```
 */
export class LinearVelocityUnit extends DerivedUnit {
    /** metre per second ('meter per second', 'm/s') */
    static readonly METER_PER_SECOND: LinearVelocityUnit = new LinearVelocityUnit('meter per second', {
        baseName: 'linearvelocity',
        aliases: ['m/s', 'meters per second', 'metres per second'],
    })
        .addUnit(LengthUnit.METER, 1)
        .addUnit(TimeUnit.SECOND, -1);
    /** centimetre per second ('centimeter per second', 'cm/s') */
    static readonly CENTIMETER_PER_SECOND: LinearVelocityUnit = LinearVelocityUnit.METER_PER_SECOND.swap([LengthUnit.CENTIMETER], {
        name: 'centimeter per second',
        aliases: ['cm/s', 'centimeters per second', 'centimetres per second'],
    });
    /** millimetre per second ('millimeter per second', 'mm/s') */
    static readonly MILLIMETER_PER_SECOND: LinearVelocityUnit = LinearVelocityUnit.METER_PER_SECOND.swap([LengthUnit.MILLIMETER], {
        name: 'millimeter per second',
        aliases: ['mm/s', 'millimeters per second', 'millimetres per second'],
    });
    /** kilometre per hour ('kilometer per hour', 'km/h') */
    static readonly KILOMETER_PER_HOUR: LinearVelocityUnit = LinearVelocityUnit.METER_PER_SECOND.swap(
        [LengthUnit.KILOMETER, TimeUnit.HOUR],
        {
            name: 'kilometer per hour',
            aliases: ['km/h', 'kph', 'kilometers per hour', 'kilometres per hour'],
        },
    );
    /** mile per hour ('mile per hour', 'mph') */
    static readonly MILE_PER_HOUR: LinearVelocityUnit = LinearVelocityUnit.METER_PER_SECOND.swap([LengthUnit.MILE, TimeUnit.HOUR], {
        name: 'mile per hour',
        aliases: ['mph', 'mi/h', 'miles per hour'],
    });
    /** foot per second ('foot per second', 'ft/s') */
    static readonly FOOT_PER_SECOND: LinearVelocityUnit = LinearVelocityUnit.METER_PER_SECOND.swap([LengthUnit.FOOT], {
        name: 'foot per second',
        aliases: ['ft/s', 'feet per second'],
    });
}

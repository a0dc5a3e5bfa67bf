import { DerivedUnit } from './DerivedUnit';
import { AngleUnit } from './AngleUnit';
import { TimeUnit } from './TimeUnit';

/**
 * Units of angular velocity (base name `'angularvelocity'`): an angle per time. These are the
 * units of the paper's derived unit listing.
 *
 * @example
 * ```typescript
 * AngularVelocityUnit.RADIAN_PER_SECOND.convert(1, AngularVelocityUnit.DEGREE_PER_SECOND); // 57.2958
 * ```
 */
export class AngularVelocityUnit extends DerivedUnit {
    /** radian per second ('radian per second', 'rad/s') */
    static readonly RADIAN_PER_SECOND: AngularVelocityUnit = new AngularVelocityUnit('radian per second', {
        baseName: 'angularvelocity',
        aliases: ['rad/s', 'radians per second'],
    })
        .addUnit(AngleUnit.RADIAN, 1)
        .addUnit(TimeUnit.SECOND, -1);
    /** degree per second ('degree per second', 'deg/s') */
    static readonly DEGREE_PER_SECOND: AngularVelocityUnit = AngularVelocityUnit.RADIAN_PER_SECOND.swap([AngleUnit.DEGREE], {
        baseName: 'angularvelocity',
        name: 'degree per second',
        aliases: ['deg/s', 'degrees per second'],
    });
    /** radian per minute ('radian per minute', 'rad/min') */
    static readonly RADIAN_PER_MINUTE: AngularVelocityUnit = AngularVelocityUnit.RADIAN_PER_SECOND.swap([TimeUnit.MINUTE], {
        baseName: 'angularvelocity',
        name: 'radian per minute',
        aliases: ['rad/min', 'radians per minute'],
    });
    /** degree per minute ('degree per minute', 'deg/min') */
    static readonly DEGREE_PER_MINUTE: AngularVelocityUnit = AngularVelocityUnit.RADIAN_PER_SECOND.swap(
        [AngleUnit.DEGREE, TimeUnit.MINUTE],
        {
            baseName: 'angularvelocity',
            name: 'degree per minute',
            aliases: ['deg/min', 'degrees per minute'],
        },
    );
}

import { expect } from 'chai';
import { TimeUnit, Unit, UnitError } from '../../src/units';
import { fresh } from './fresh';

describe('units: descriptions of definitions in errors', () => {
    it('describes a unit of factor 1 in another base unit as that unit, not as a base unit', () => {
        // another base unit of 'time': the second re-defined as 1 × it conflicts
        const tick = fresh('tick base');
        new Unit(tick, { baseName: 'time' });
        expect(() => new TimeUnit('second', { baseName: 'time', definitions: [{ unit: tick }] }))
            .to.throw(UnitError)
            .with.property(
                'message',
                `Conflicting definition of unit 'second': it is registered as a base unit of 'time', not 1 × ${tick}`,
            );
    });
});

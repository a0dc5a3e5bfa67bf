import { LengthUnit } from '../../units';
import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { ReferenceObject, RelativePosition } from './RelativePosition';

/**
 * A distance to a reference object (a landmark, a beacon, an access point).
 *
 * @example
 * ```ts
 * receiver.addRelativePosition(new RelativeDistance('beacon-a', 2.5, LengthUnit.METER));
 * ```
 */
@SerializableObject({ name: 'RelativeDistance' })
export class RelativeDistance extends RelativePosition<number, LengthUnit> {
    @SerializableMember({ type: Number })
    public referenceValue: number;

    constructor(referenceObjectUID: string | ReferenceObject = '', distance = 0, unit: LengthUnit = LengthUnit.METER) {
        super(referenceObjectUID, unit);
        this.referenceValue = distance;
    }

    /** The distance in `unit`. */
    public distanceIn(unit: LengthUnit): number {
        return (this.unit ?? LengthUnit.METER).convert(this.referenceValue, unit);
    }
}

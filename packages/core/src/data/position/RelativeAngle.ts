import { AngleUnit } from '../../units';
import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { ReferenceObject, RelativePosition } from './RelativePosition';

/**
 * The angle of arrival of a reference object, measured from the object's own heading
 * (counter-clockwise), e.g. from an antenna array or a camera bearing.
 */
@SerializableObject({ name: 'RelativeAngle' })
export class RelativeAngle extends RelativePosition<number, AngleUnit> {
    @SerializableMember({ type: Number })
    public referenceValue: number;

    constructor(referenceObjectUID: string | ReferenceObject = '', angle = 0, unit: AngleUnit = AngleUnit.RADIAN) {
        super(referenceObjectUID, unit);
        this.referenceValue = angle;
    }

    /** The angle in `unit`. */
    public angleIn(unit: AngleUnit): number {
        return (this.unit ?? AngleUnit.RADIAN).convert(this.referenceValue, unit);
    }
}

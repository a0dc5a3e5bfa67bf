import { LengthUnit } from '../../units';
import { Vector3 } from '../../math/Vector3';
import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { ReferenceObject, RelativePosition } from './RelativePosition';

/** An (x, y) offset from a reference object, in the reference object's frame. */
@SerializableObject({ name: 'Relative2DPosition' })
export class Relative2DPosition extends RelativePosition<Vector3, LengthUnit> {
    @SerializableMember({ type: Vector3 })
    public referenceValue: Vector3;

    constructor(referenceObjectUID: string | ReferenceObject = '', x = 0, y = 0, unit: LengthUnit = LengthUnit.METER) {
        super(referenceObjectUID, unit);
        this.referenceValue = new Vector3(x, y, 0);
    }
}

import { LengthUnit } from '../../units';
import { Vector3 } from '../../math/Vector3';
import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { ReferenceObject, RelativePosition } from './RelativePosition';

/** An (x, y, z) offset from a reference object, in the reference object's frame. */
@SerializableObject({ name: 'Relative3DPosition' })
export class Relative3DPosition extends RelativePosition<Vector3, LengthUnit> {
    @SerializableMember({ type: Vector3 })
    public referenceValue: Vector3;

    constructor(referenceObjectUID: string | ReferenceObject = '', x = 0, y = 0, z = 0, unit: LengthUnit = LengthUnit.METER) {
        super(referenceObjectUID, unit);
        this.referenceValue = new Vector3(x, y, z);
    }
}

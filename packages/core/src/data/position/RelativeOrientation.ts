import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { ReferenceObject, RelativePosition } from './RelativePosition';
import { Orientation } from '../values/Orientation';

/** The orientation of an object relative to a reference object. */
@SerializableObject({ name: 'RelativeOrientation' })
export class RelativeOrientation extends RelativePosition<Orientation> {
    @SerializableMember({ type: Orientation })
    public referenceValue: Orientation;

    constructor(referenceObjectUID: string | ReferenceObject = '', orientation: Orientation = new Orientation()) {
        super(referenceObjectUID);
        this.referenceValue = orientation;
    }
}

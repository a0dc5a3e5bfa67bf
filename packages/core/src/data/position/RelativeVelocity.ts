import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { ReferenceObject, RelativePosition } from './RelativePosition';
import { Velocity } from '../values/Velocity';

/** The velocity of an object relative to a reference object. */
@SerializableObject({ name: 'RelativeVelocity' })
export class RelativeVelocity extends RelativePosition<Velocity> {
    @SerializableMember({ type: Velocity })
    public referenceValue: Velocity;

    constructor(referenceObjectUID: string | ReferenceObject = '', velocity: Velocity = new Velocity()) {
        super(referenceObjectUID);
        this.referenceValue = velocity;
    }
}

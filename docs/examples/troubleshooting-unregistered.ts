// What happens to a class that DataSerializer does not know, and how registering it helps.
import { DataFrame, DataObject, DataSerializer, DeserializationError, SerializableObject, SerializableMember } from '@openhps/core';

/** Not registered: it crosses a worker or a remote link as its registered superclass, DataObject. */
class Beacon extends DataObject {
    public txPower = -59;
}

/** Registered with an explicit name (never constructor.name: minifiers rename classes). */
@SerializableObject({ name: 'RegisteredBeacon' })
class RegisteredBeacon extends DataObject {
    @SerializableMember({ type: Number })
    public txPower = -59;
}

// a frame crossing a thread or a link is serialised and deserialised, as here
const roundTrip = (frame: DataFrame): DataFrame => DataSerializer.deserialize<DataFrame>(DataSerializer.serialize(frame));

const lost = roundTrip(new DataFrame(new Beacon('b1'))).source;
console.log('unregistered:', lost.constructor.name, lost instanceof Beacon);

const kept = roundTrip(new DataFrame(new RegisteredBeacon('b2'))).source;
console.log('registered:', kept.constructor.name, kept instanceof RegisteredBeacon, (kept as RegisteredBeacon).txPower);

try {
    // a document from a process that registered a class this one does not know
    DataSerializer.deserialize({ __type: 'WifiAccessPoint', uid: 'ap1' });
} catch (e) {
    console.log(e instanceof DeserializationError, (e as Error).message);
}

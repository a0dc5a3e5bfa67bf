import { SerializableMember, SerializableObject } from '../../serialization/decorators';
import { ReferenceObject, RelativePosition } from './RelativePosition';

/**
 * The received signal strength (RSSI) of a reference object (a BLE beacon, a Wi-Fi access point),
 * in dBm, as measured by the object that holds it. It has no unit object: the value is always in
 * dBm (a logarithmic power, which the unit system does not model). Its `accuracy`, when set, is
 * read as a standard deviation in dB.
 *
 * `RelativeRSSIProcessing` turns it into a `RelativeDistance` with a path-loss model;
 * `FingerprintingNode` uses it as a feature.
 *
 * @example
 * ```ts
 * phone.addRelativePosition(new RelativeRSSI('beacon-a', -71));
 * phone.getRelativePosition('beacon-a', RelativeRSSI)!.referenceValue; // -71 (dBm)
 * ```
 */
@SerializableObject({ name: 'RelativeRSSI' })
export class RelativeRSSI extends RelativePosition<number> {
    /** The received signal strength in dBm. */
    @SerializableMember({ type: Number })
    public referenceValue: number;

    constructor(referenceObjectUID: string | ReferenceObject = '', rssi = 0) {
        super(referenceObjectUID);
        this.referenceValue = rssi;
    }

    /** The received signal strength in dBm (alias of {@link referenceValue}). */
    public get rssi(): number {
        return this.referenceValue;
    }

    public set rssi(value: number) {
        this.referenceValue = value;
    }
}

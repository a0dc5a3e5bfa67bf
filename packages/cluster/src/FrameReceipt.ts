import { SerializableArrayMember, SerializableMember, SerializableObject } from '@openhps/core';

/**
 * The record of a frame stored by a {@link ClusterSinkNode}, by frame uid: the sink stores a
 * frame only when it has no receipt for it, and the source skips (acknowledges) a redelivered
 * frame that has one. Keep the receipts in a DataService on a driver all replicas share.
 */
@SerializableObject({ name: 'FrameReceipt' })
export class FrameReceipt {
    /** The frame uid. */
    @SerializableMember({ type: String })
    public uid: string;
    /** The uids of the frame's objects. */
    @SerializableArrayMember(String)
    public objectUIDs: string[];
    /** When the sink stored it (the model's time). */
    @SerializableMember({ type: Number })
    public storedAt: number;
    /** Whatever the sink's `receipt` option kept about the frame (e.g. the estimate). */
    @SerializableMember({ type: Object })
    public data?: any;

    constructor(uid = '', objectUIDs: string[] = [], storedAt = 0, data?: any) {
        this.uid = uid;
        this.objectUIDs = objectUIDs;
        this.storedAt = storedAt;
        this.data = data;
    }
}

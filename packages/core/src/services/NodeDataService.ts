import { DataService } from './DataService';
import { DataServiceDriver } from './DataServiceDriver';
import { MemoryDataService } from './MemoryDataService';
import { NodeData } from './NodeData';
import type { DataObject } from '../data/object/DataObject';

/** An object's uid, given the object or its uid. */
const uidOf = (object: DataObject | string): string => (typeof object === 'string' ? object : object.uid);

/**
 * Per node, per object state: filters (SMA, Kalman) keep each object's history here, so state
 * survives worker hand-offs and can be persisted. Every model has one.
 *
 * @example
 * ```ts
 * const service = this.model.findDataService(NodeData) as NodeDataService;
 * const state = (await service.findData(this.uid, object.uid)) ?? { values: [] };
 * await service.insertData(this.uid, object.uid, state);
 * ```
 */
export class NodeDataService extends DataService<string, NodeData> {
    constructor(driver?: DataServiceDriver<string, NodeData>) {
        super(driver ?? new MemoryDataService<string, NodeData>(NodeData));
    }

    /** The state a node keeps about an object (the object or its uid), if any. */
    public async findData<T = any>(nodeUID: string, object: DataObject | string): Promise<T | undefined> {
        const d = await this.findByUID(`${nodeUID}:${uidOf(object)}`);
        return d?.data as T | undefined;
    }

    /** Store the state a node keeps about an object (the object or its uid). */
    public async insertData<T = any>(nodeUID: string, object: DataObject | string, data: T): Promise<T> {
        const objectUID = uidOf(object);
        await this.insert(`${nodeUID}:${objectUID}`, new NodeData(nodeUID, objectUID, data));
        return data;
    }

    /** Remove a node's state about one object (the object or its uid), or about every object. */
    public async deleteData(nodeUID: string, object?: DataObject | string): Promise<void> {
        if (object !== undefined) await this.delete(`${nodeUID}:${uidOf(object)}`);
        else await this.deleteAll({ nodeUID });
    }
}

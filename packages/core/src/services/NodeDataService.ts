import { DataService } from './DataService';
import { DataServiceDriver } from './DataServiceDriver';
import { MemoryDataService } from './MemoryDataService';
import { NodeData } from './NodeData';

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

    /** The state a node keeps about an object, if any. */
    public async findData<T = any>(nodeUID: string, objectUID: string): Promise<T | undefined> {
        const d = await this.findByUID(`${nodeUID}:${objectUID}`);
        return d?.data as T | undefined;
    }

    /** Store the state a node keeps about an object. */
    public async insertData<T = any>(nodeUID: string, objectUID: string, data: T): Promise<T> {
        await this.insert(`${nodeUID}:${objectUID}`, new NodeData(nodeUID, objectUID, data));
        return data;
    }

    /** Remove a node's state about one object, or about every object. */
    public async deleteData(nodeUID: string, objectUID?: string): Promise<void> {
        if (objectUID !== undefined) await this.delete(`${nodeUID}:${objectUID}`);
        else await this.deleteAll({ nodeUID });
    }
}

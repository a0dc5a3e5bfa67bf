import { Node } from '../../graph/Node';
import { PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';

/**
 * Distributes frames over its outlets round robin (skipping outlets whose node is busier than
 * the others), instead of pushing every frame to every outlet.
 *
 * @example
 * ```ts
 * .balance(new HeavyNode(), new HeavyNode()) // each frame goes through one of the two
 * ```
 */
export class BalanceNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    protected index = 0;

    protected handlePush(frame: In | In[], options: PushOptions): Promise<void> {
        const outlets = this.outlets;
        if (outlets.length === 0) return Promise.resolve();
        // round robin, preferring the least busy outlet from the current position
        let best = this.index % outlets.length;
        let load = Infinity;
        for (let i = 0; i < outlets.length; i++) {
            const j = (this.index + i) % outlets.length;
            const node = outlets[j].outputNode;
            const l = node.activePushes + node.queuedPushes;
            if (l < load) {
                load = l;
                best = j;
            }
        }
        this.index = best + 1;
        // not awaited: a failure is reported by the node that failed (through this node's onDownstreamError)
        void outlets[best].push(frame, { ...options, sourceNode: this.uid, lastNode: this.uid });
        return Promise.resolve();
    }
}

import type { Node } from './Node';
import type { DataFrame } from '../data/DataFrame';
import type { PushOptions } from './options';

/**
 * A directed connection between two nodes. Edges are internal: users never push into a
 * specific edge, only into nodes.
 * @internal
 */
export class Edge {
    constructor(
        public readonly inputNode: Node<any, any>,
        public readonly outputNode: Node<any, any>,
    ) {}

    /** Deliver a frame to the output node (announced as `output` on the input node when listened to). */
    public push(frame: DataFrame | DataFrame[], options: PushOptions = {}): Promise<void> {
        const from = this.inputNode;
        if (from.listenerCount('output') !== 0) from.emit('output', frame, this.outputNode);
        return this.outputNode.push(frame, options);
    }
}

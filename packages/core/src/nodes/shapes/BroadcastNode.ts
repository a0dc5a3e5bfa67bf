import { Node } from '../../graph/Node';
import { PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';

/**
 * Pushes every frame to every outlet, each outlet getting its own deep copy, so parallel
 * branches cannot change each other's objects. (A plain node shares one frame among its outlets.)
 *
 * @example
 * ```ts
 * .broadcast(new FilterA(), new FilterB())
 * ```
 */
export class BroadcastNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    protected handlePush(frame: In | In[], options: PushOptions): void {
        const opts = { ...options, sourceNode: this.uid, lastNode: this.uid };
        // copy before the first push: a branch may change the frame synchronously
        const copies = this.outlets.map((_, i) => (i === 0 ? frame : Array.isArray(frame) ? frame.map((f) => f.clone()) : frame.clone()));
        // not awaited: a failure is reported by the node that failed (through this node's onDownstreamError)
        this.outlets.forEach((outlet, i) => void outlet.push(copies[i], opts));
    }
}

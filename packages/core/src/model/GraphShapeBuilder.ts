import { Node } from '../graph/Node';
import type { GraphBuilder } from './GraphBuilder';
import { OUTLET, NodeRef } from './refs';
import { DataFrame } from '../data/DataFrame';
import { DataObject } from '../data/object/DataObject';
import { ReferenceSpace } from '../data/space/ReferenceSpace';
import { PushOptions } from '../graph/options';
import { TimeUnit, LengthUnit } from '../units';
import {
    FrameFilterNode,
    ObjectFilterNode,
    CloneNode,
    CloneOptions,
    FrameChunkNode,
    FrameFlattenNode,
    MemoryBufferNode,
    MemoryBufferOptions,
    DebounceNode,
    DebounceOptions,
    ThrottleNode,
    ThrottleOptions,
    DelayNode,
    SampleNode,
    TimedPullNode,
    TimedPullOptions,
    BalanceNode,
    BroadcastNode,
    TimeSyncNode,
    TimeSyncOptions,
    ReferenceSpaceConversionNode,
    UnitConversionNode,
    MergeNode,
    MergeOptions,
} from '../nodes/shapes';

/**
 * The builder of one flow within a graph: `from(...)` returns it, `via(...)` adds nodes after
 * the current ones, and `to(...)` ends the flow and returns the graph builder (or model
 * builder) it came from. Flow shapes (`merge`, `debounce`, `filter`, ...) are methods too.
 *
 * Several nodes in one `via` run in parallel: each current node connects to each of them.
 */
export class GraphShapeBuilder<Builder extends GraphBuilder<any, any> = GraphBuilder<any, any>> {
    /** @internal */
    public readonly builder: Builder;
    /** @internal the nodes the next via() connects from */
    public previous: NodeRef[];

    constructor(builder: Builder, previous: NodeRef[]) {
        this.builder = builder;
        this.previous = previous;
    }

    /** Continue the flow through one or more nodes (instances or names). */
    public via(...nodes: Array<Node<any, any> | string>): this {
        if (nodes.length === 0) return this;
        const refs = nodes.map((n) => this.builder._ref(n));
        for (const prev of this.previous) for (const ref of refs) this.builder._connect(prev, ref);
        this.previous = refs;
        return this;
    }

    /**
     * Merge frames about the same objects arriving from the nodes before this one. See {@link MergeNode}.
     * @param key names the contributor slot, e.g. `(frame, options) => options.sourceNode`
     */
    public merge(key?: (frame: DataFrame, options: PushOptions) => unknown, options?: MergeOptions): this {
        return this.via(new MergeNode(key, options));
    }

    /** Pass the first frame and drop those that follow within `interval`. See {@link DebounceNode}. */
    public debounce(interval?: number, unit?: TimeUnit, options?: DebounceOptions): this {
        return this.via(new DebounceNode(interval, unit, options));
    }

    /** Replace frames by deep copies (`repack`: new uid and timestamp). See {@link CloneNode}. */
    public clone(options?: CloneOptions): this {
        return this.via(new CloneNode(options));
    }

    /** Keep only the frames for which `fn` is true. See {@link FrameFilterNode}. */
    public filter(fn: (frame: DataFrame, options?: PushOptions) => boolean | Promise<boolean>): this {
        return this.via(new FrameFilterNode(fn));
    }

    /** Keep only the objects for which `fn` is true. See {@link ObjectFilterNode}. */
    public filterObjects(fn: (object: DataObject, frame: DataFrame) => boolean): this {
        return this.via(new ObjectFilterNode(fn));
    }

    /** Group frames into arrays of `size` (or fewer after `timeout`). See {@link FrameChunkNode}. */
    public chunk(size: number, timeout?: number, unit?: TimeUnit): this {
        return this.via(new FrameChunkNode(size, timeout, unit));
    }

    /** Turn arrays of frames into single frames. See {@link FrameFlattenNode}. */
    public flatten(): this {
        return this.via(new FrameFlattenNode());
    }

    /** Hold frames until they are pulled. See {@link MemoryBufferNode}. */
    public buffer(options?: MemoryBufferOptions): this {
        return this.via(new MemoryBufferNode(options));
    }

    /** Let frames through at least `interval` apart, in order. See {@link ThrottleNode}. */
    public throttle(interval: number, unit?: TimeUnit, options?: ThrottleOptions): this {
        return this.via(new ThrottleNode(interval, unit, options));
    }

    /** Delay every frame. See {@link DelayNode}. */
    public delay(duration: number, unit?: TimeUnit): this {
        return this.via(new DelayNode(duration, unit));
    }

    /** Distribute frames over `nodes` round robin. See {@link BalanceNode}. */
    public balance(...nodes: Node<any, any>[]): this {
        return this.via(new BalanceNode()).via(...nodes);
    }

    /** Push a copy of every frame to each of `nodes`. See {@link BroadcastNode}. */
    public broadcast(...nodes: Node<any, any>[]): this {
        return this.via(new BroadcastNode()).via(...nodes);
    }

    /** Pull the nodes before this one every `interval`. See {@link TimedPullNode}. */
    public timedPull(interval: number, unit?: TimeUnit, options?: TimedPullOptions): this {
        return this.via(new TimedPullNode(interval, unit, options));
    }

    /** Push the latest frame once every `interval`. See {@link SampleNode}. */
    public sample(interval: number, unit?: TimeUnit): this {
        return this.via(new SampleNode(interval, unit));
    }

    /** Put frames from several sources back in time order. See {@link TimeSyncNode}. */
    public timeSync(options?: TimeSyncOptions): this {
        return this.via(new TimeSyncNode(options));
    }

    /** Store positions given in `space` as global positions. See {@link ReferenceSpaceConversionNode}. */
    public convertFromSpace(space: ReferenceSpace | string): this {
        return this.via(new ReferenceSpaceConversionNode(space, { direction: 'from' }));
    }

    /** Express positions in `space`. See {@link ReferenceSpaceConversionNode}. */
    public convertToSpace(space: ReferenceSpace | string): this {
        return this.via(new ReferenceSpaceConversionNode(space, { direction: 'to' }));
    }

    /** Convert positions to a length unit. See {@link UnitConversionNode}. */
    public convertUnit(unit: LengthUnit): this {
        return this.via(new UnitConversionNode(unit));
    }

    /** End the flow at the model's outlet, which stores the objects and emits `completed` (the same as `to()`). */
    public store(): Builder {
        return this.to();
    }

    /** End the flow at one or more nodes (instances or names); without arguments at the model's outlet. */
    public to(...nodes: Array<Node<any, any> | string>): Builder {
        if (nodes.length === 0) {
            for (const prev of this.previous) this.builder._connect(prev, OUTLET);
        } else {
            this.via(...nodes);
        }
        return this.builder;
    }
}

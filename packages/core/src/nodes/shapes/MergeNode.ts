import { Node } from '../../graph/Node';
import { NodeOptions, PushOptions } from '../../graph/options';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import type { RelativePosition } from '../../data/position/RelativePosition';
import { TimeUnit } from '../../units';
import { InvalidValueError } from '../../utils/errors';
import { MergeContext, MergeStrategy, mostAccurate, newest, weightedAverage } from './MergeStrategy';

/** Options of a {@link MergeNode}. */
export interface MergeOptions extends NodeOptions {
    /** How long a group waits for the missing contributors. Default 100. */
    timeout?: number;
    /** Unit of `timeout`. Default milliseconds. */
    timeoutUnit?: TimeUnit;
    /**
     * Contributors a group needs at the timeout to be pushed; with fewer it is dropped. Default 1.
     * With 2 or more the merge can break a feedback loop (a lone feedback frame is not re-emitted).
     */
    minCount?: number;
    /**
     * Which objects are merged: frames are grouped per matching object uid (e.g. `obj => obj.uid
     * === 'sphero'`). Without it frames are grouped by frame uid (the same frame processed along
     * parallel branches). Frames without a matching object pass on unchanged.
     */
    objectFilter?: (object: DataObject, frame?: DataFrame) => boolean;
    /** Contributors that complete a group. Default: the number of nodes pushing into the merge. */
    expected?: number;
    /**
     * `weighted-average` (default): positions, velocities and orientations weighted by
     * 1/accuracy; `most-accurate`: the object with the smallest accuracy; `newest`: the latest
     * position; or your own function.
     */
    strategy?: 'weighted-average' | 'most-accurate' | 'newest' | MergeStrategy;
    /**
     * Bring every contributor to the time of the newest position before merging: positions are
     * dead-reckoned by their own velocity (and their accuracy grows with the distance, as in the
     * VelocityProcessingNode) so an older estimate does not pull the result back. Default true.
     */
    timeAlign?: boolean;
    /** Accuracy growth per unit of distance when time-aligning. Default 0.1. */
    accuracyGrowth?: number;
    /**
     * What a second frame from a slot that already contributed to the open group does.
     * `flush` (default): if the group already has `minCount` contributors it is pushed first and
     * the new frame starts the next group, so no complete group is lost; with fewer the new frame
     * replaces the pending one. `replace`: the new frame always replaces the pending one.
     */
    sameSlot?: 'flush' | 'replace';
}

interface Group {
    slots: Map<unknown, DataFrame>;
    timer?: unknown;
    options: PushOptions;
}

/**
 * Merges frames about the same object that arrive from different nodes into one frame. The key
 * function names the contributor slot (the paper uses the node that pushed,
 * `(frame, options) => options.sourceNode`). A group is pushed when every inlet has contributed,
 * or at the timeout if it has at least `minCount` contributors (else it is dropped). A second
 * frame from a slot that already contributed pushes the open group first when it has `minCount`
 * contributors and then starts the next group; with fewer it replaces the pending frame (option
 * `sameSlot: 'replace'` always replaces).
 *
 * The output frame is a copy of the newest contributor (its `createdTimestamp`), its source the
 * merged object. Contributors are first brought to the newest position's time by their own
 * velocity (`timeAlign`). By default positions (converted to one unit, in slot order), accuracies,
 * velocities and orientations (a proper quaternion average) are averaged with weights
 * 1/accuracy; the merged accuracy is the same weighted mean of the accuracies. The merged
 * object keeps the relative positions of every contributor (to beacon a from one frame, to b
 * from another); of two to the same reference, the merged object's own wins.
 *
 * A key function that throws rejects the push with a NodeError naming the merge.
 *
 * @example
 * ```ts
 * GraphBuilder.create()
 *   .from("video", "input", "feedback")
 *   .merge((frame, options) => options.sourceNode, {
 *     timeout: 20, timeoutUnit: TimeUnit.MILLISECOND, minCount: 2,
 *     objectFilter: (obj) => obj.uid === 'sphero',
 *   })
 *   .to();
 * ```
 */
export class MergeNode<In extends DataFrame = DataFrame> extends Node<In, In> {
    declare public options: MergeOptions;
    protected groups = new Map<string, Group>();
    protected strategy: MergeStrategy;

    constructor(
        protected keyFn: (frame: In, options: PushOptions) => unknown = (_f, o) => o.sourceNode,
        options: MergeOptions = {},
    ) {
        super({ breaksCycles: (options.minCount ?? 1) >= 2, ...options });
        if (options.sameSlot !== undefined && options.sameSlot !== 'flush' && options.sameSlot !== 'replace') {
            throw new InvalidValueError(`Merge option sameSlot must be 'flush' or 'replace', not ${JSON.stringify(options.sameSlot)}`);
        }
        const s = options.strategy ?? 'weighted-average';
        this.strategy = typeof s === 'function' ? s : s === 'most-accurate' ? mostAccurate : s === 'newest' ? newest : weightedAverage;
        this.on('destroy', () => {
            for (const g of this.groups.values()) if (g.timer !== undefined) this.model?.timeService.clearTimeout(g.timer);
            this.groups.clear();
        });
    }

    /** Number of groups waiting for contributors. */
    public get pendingGroups(): number {
        return this.groups.size;
    }

    protected handlePush(frame: In | In[], options: PushOptions): void {
        for (const f of Array.isArray(frame) ? frame : [frame]) this.add(f, options);
    }

    protected add(frame: In, options: PushOptions): void {
        let slot: unknown;
        try {
            slot = this.keyFn(frame, options);
        } catch (e) {
            throw new InvalidValueError(`The merge key function threw: ${(e as Error).message}`, e);
        }
        const keys = this.groupKeys(frame);
        if (keys.length === 0) {
            this.forward(frame, options);
            return;
        }
        const expected = this.options.expected ?? Math.max(1, this.inlets.length);
        for (const key of keys) {
            let group = this.groups.get(key);
            if (!group) {
                group = { slots: new Map(), options };
                this.groups.set(key, group);
            }
            if (group.slots.has(slot) && this.options.sameSlot !== 'replace' && group.slots.size >= (this.options.minCount ?? 1)) {
                // the group is complete enough: push it before this frame starts the next one
                this.flush(key);
                group = this.groups.get(key); // a frame the flush fed back may have opened the next group
                if (!group) {
                    group = { slots: new Map(), options };
                    this.groups.set(key, group);
                }
            }
            group.slots.set(slot, frame);
            if (group.slots.size >= expected) {
                this.flush(key);
            } else if (group.timer === undefined && this.model) {
                const time = this.model.timeService;
                group.timer = time.setTimeout(
                    () => this.onTimeout(key),
                    this.options.timeout ?? 100,
                    this.options.timeoutUnit ?? TimeUnit.MILLISECOND,
                );
            }
        }
    }

    /**
     * The groups a frame contributes to: one per object the `objectFilter` selects (`o:uid`), else
     * the frame's own uid (`f:uid`). No key: the frame passes on unchanged.
     */
    protected groupKeys(frame: In): string[] {
        const filter = this.options.objectFilter;
        return filter
            ? frame
                  .getObjects()
                  .filter((o) => filter(o, frame))
                  .map((o) => `o:${o.uid}`)
            : [`f:${frame.uid}`];
    }

    protected onTimeout(key: string): void {
        const group = this.groups.get(key);
        if (!group) return;
        group.timer = undefined;
        if (group.slots.size >= (this.options.minCount ?? 1)) {
            this.flush(key);
        } else {
            this.groups.delete(key);
            for (const f of group.slots.values()) this.emit('drop', f);
        }
    }

    protected flush(key: string): void {
        const group = this.groups.get(key)!;
        this.groups.delete(key);
        if (group.timer !== undefined) this.model?.timeService.clearTimeout(group.timer);
        this.forward(this.merge(Array.from(group.slots.values()), key, Array.from(group.slots.keys())) as In, group.options);
    }

    /** Build the merged frame of a group's frames (in slot order). */
    protected merge(frames: DataFrame[], key: string, slots: unknown[] = []): DataFrame {
        let newest = frames[0];
        for (const f of frames) if (f.createdTimestamp >= newest.createdTimestamp) newest = f;
        const out = newest.clone();
        if (frames.length === 1) return out;
        // objects only some contributors carry are kept (the newest version wins)
        for (const f of frames) {
            for (const o of f.getObjects()) if (!out.hasObject(o.uid)) out.addObject(o.clone());
        }
        const uids = key.startsWith('o:') ? [key.slice(2)] : Array.from(new Set(frames.flatMap((f) => f.getObjects().map((o) => o.uid))));
        for (const uid of uids) {
            const context: MergeContext = { slots: [], frames: [] };
            const objects: DataObject[] = [];
            frames.forEach((f, i) => {
                const o = f.getObjectByUID(uid);
                if (!o) return;
                objects.push(o.clone());
                context.slots.push(slots[i]);
                context.frames.push(f);
            });
            if (objects.length < 2) continue;
            if (this.options.timeAlign !== false) this.align(objects);
            const merged = this.strategy(objects, context);
            keepRelativePositions(merged, objects);
            if (key.startsWith('o:') || out.source?.uid === uid) out.source = merged;
            else out.addObject(merged);
        }
        return out;
    }

    /** Dead-reckon every position to the newest position's timestamp. */
    protected align(objects: DataObject[]): void {
        let newestTime = -Infinity;
        for (const o of objects) if (o.position && o.position.timestamp > newestTime) newestTime = o.position.timestamp;
        const unit = this.model?.timeService.unit ?? TimeUnit.MILLISECOND;
        for (const o of objects) {
            const p = o.position;
            if (!p || p.timestamp >= newestTime) continue;
            const dt = unit.convert(newestTime - p.timestamp, TimeUnit.SECOND);
            const moved = p.extrapolate(dt, this.options.accuracyGrowth ?? 0.1);
            moved.timestamp = newestTime;
            o.position = moved;
        }
    }
}

/**
 * The merged object holds the relative positions of every contributor, in the order the
 * contributors carry them; for one kind to one reference object, the merged object's own wins,
 * else the first contributor's.
 */
function keepRelativePositions(merged: DataObject, objects: DataObject[]): void {
    const own = merged.getRelativePositions();
    own.forEach((r) => merged.removeRelativePositions(r.referenceObjectUID));
    const has = (r: RelativePosition) =>
        merged.getRelativePositions().some((x) => x.referenceObjectUID === r.referenceObjectUID && x.constructor === r.constructor);
    objects.forEach((o) => o.getRelativePositions().forEach((r) => has(r) || merged.addRelativePosition(r)));
    own.forEach((r) => merged.addRelativePosition(r));
}

import type { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { AbsolutePosition } from '../../data/position/AbsolutePosition';
import { Accuracy1D } from '../../data/values/Accuracy1D';
import { Orientation } from '../../data/values/Orientation';
import { LinearVelocity } from '../../data/values/LinearVelocity';
import { AngularVelocity } from '../../data/values/AngularVelocity';
import { Vector3 } from '../../math/Vector3';
import { averageQuaternions } from '../../math/averageQuaternions';

// The merge strategies of a MergeNode: how the objects of one group are combined.

/** Where the objects given to a {@link MergeStrategy} came from. */
export interface MergeContext {
    /** The contributor slot of each object (what the key function returned), in the same order. */
    slots: unknown[];
    /** The frame each object came from, in the same order. */
    frames: DataFrame[];
}

/**
 * How the objects of one group are combined. Gets the objects in slot order (the order in which
 * the slots first contributed) with where each came from, and returns the merged object.
 */
export type MergeStrategy = (objects: DataObject[], context: MergeContext) => DataObject;

function positioned(objects: DataObject[]): DataObject[] {
    return objects.filter((o) => o.position !== undefined);
}

function newestObject(objects: DataObject[]): DataObject {
    let best = objects[objects.length - 1];
    for (const o of objects) if ((o.position?.timestamp ?? -Infinity) > (best.position?.timestamp ?? -Infinity)) best = o;
    return best;
}

/** The object whose position has the smallest accuracy. */
export const mostAccurate: MergeStrategy = (objects) => {
    const list = positioned(objects);
    if (list.length === 0) return objects[objects.length - 1];
    const unit = list[0].position!.unit;
    let best = list[0];
    for (const o of list) if (o.position!.accuracy.valueIn(unit as any) < best.position!.accuracy.valueIn(unit as any)) best = o;
    return best;
};

/** The object with the newest position. */
export const newest: MergeStrategy = (objects) => newestObject(objects);

/**
 * Weighted average (weights 1/accuracy) of positions, velocities and orientations; the merged
 * accuracy is the same weighted mean of the accuracies.
 */
export const weightedAverage: MergeStrategy = (objects) => {
    const list = positioned(objects);
    const result = newestObject(objects);
    if (list.length < 2) return list.length === 1 ? list[0] : result;
    const first = list[0].position!;
    const unit = first.unit;
    const sum = new Vector3();
    const linear = new Vector3();
    const angular = new Vector3();
    let wsum = 0;
    let accSum = 0;
    let timestamp = -Infinity;
    const qs: Orientation[] = [];
    const qw: number[] = [];
    for (const o of list) {
        const p = o.position!;
        const acc = Math.max(p.accuracy.valueIn(unit as any), 1e-12);
        const w = 1 / acc;
        wsum += w;
        accSum += w * acc;
        sum.add(p.toVector3(unit).multiplyScalar(w));
        linear.add(p.velocity.linear.clone().multiplyScalar(w));
        angular.add(p.velocity.angular.clone().multiplyScalar(w));
        if (p.orientation) {
            qs.push(p.orientation);
            qw.push(w);
        }
        timestamp = Math.max(timestamp, p.timestamp);
    }
    const merged: AbsolutePosition = first.clone();
    merged.fromVector(sum.divideScalar(wsum), unit);
    merged.timestamp = timestamp;
    merged.accuracy = new Accuracy1D(accSum / wsum, unit);
    merged.velocity.linear = new LinearVelocity().copy(linear.divideScalar(wsum));
    merged.velocity.angular = new AngularVelocity().copy(angular.divideScalar(wsum));
    merged.orientation = qs.length > 0 ? Orientation.fromQuaternion(averageQuaternions(qs, qw)) : undefined;
    result.position = merged;
    return result;
};

import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../ObjectProcessingNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { Accuracy1D } from '../../data/values/Accuracy1D';
import { Unit } from '../../units';
import { InvalidValueError } from '../../utils/errors';

const NUMERIC: string[] = ['value', 'factor', 'offset', 'min', 'max', 'magnitude', 'defaultValue'];
const UPSTREAM: string[] = ['magnitude', 'offsetUnit', 'defaultValue'];
const OTHER: string[] = [...UPSTREAM, 'unit', 'uid', 'name', 'concurrency', 'queueSize', 'overflow', 'breaksCycles', 'objectFilter'];

/**
 * Options of an {@link AccuracyModifierNode}: new = clamp((value ?? old) * factor + offset, min, max).
 * Upstream 1.x's options are accepted too: `magnitude` (= factor), `offsetUnit`, `defaultValue`.
 */
export interface AccuracyModifierOptions extends ObjectProcessingNodeOptions {
    /** Replace the accuracy by this value (in `unit`). */
    value?: number;
    /** Multiply the accuracy. Default 1. */
    factor?: number;
    /** Add to the accuracy (in `unit`). Default 0. */
    offset?: number;
    /** Lower bound (in `unit`). */
    min?: number;
    /** Upper bound (in `unit`). */
    max?: number;
    /** Unit of value, offset, min and max. Default: the accuracy's own unit. */
    unit?: Unit;
    /** Upstream 1.x's name of `factor`. */
    magnitude?: number;
    /** Upstream 1.x: the unit of `offset` alone (`unit` is the unit of value, offset, min and max). */
    offsetUnit?: Unit;
    /** Upstream 1.x: the accuracy of a position that has none (here every position has one, default 1). */
    defaultValue?: number;
}

/**
 * Sets or scales the accuracy of positions, e.g. to tell a merge how much to trust a source.
 *
 * @example
 * ```ts
 * .via(new AccuracyModifierNode({ value: 5, unit: LengthUnit.CENTIMETER })) // this source is good to 5 cm
 * ```
 */
export class AccuracyModifierNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    declare public options: AccuracyModifierOptions;

    /**
     * @throws InvalidValueError for an option name the node does not know (a typo would otherwise
     *   leave the accuracy unchanged) or a value that is not a finite number / a unit
     */
    constructor(options: AccuracyModifierOptions = {}) {
        super(options);
        for (const k of Object.keys(options) as (keyof AccuracyModifierOptions)[]) {
            const v = options[k];
            const numeric = NUMERIC.includes(k);
            if (!numeric && !OTHER.includes(k)) throw new InvalidValueError(`AccuracyModifierNode: unknown option "${k}"`);
            if (v !== undefined && (numeric ? !Number.isFinite(v) : (k === 'unit' || k === 'offsetUnit') && !(v instanceof Unit)))
                throw new InvalidValueError(`AccuracyModifierNode: invalid ${k} ${String(v)}`);
        }
        if (options.min! > options.max!) throw new InvalidValueError('AccuracyModifierNode: min > max');
        if (options.magnitude !== undefined && options.factor !== undefined)
            throw new InvalidValueError('AccuracyModifierNode: factor or magnitude, not both');
    }

    public processObject(object: DataObject): DataObject {
        const p = object.position;
        if (!p) return object;
        const o = this.options;
        const current = p.accuracy;
        const unit = o.unit ?? current?.unit ?? p.unit;
        const offset = o.offset === undefined ? 0 : o.offsetUnit ? o.offsetUnit.convert(o.offset, unit) : o.offset;
        let value = o.value ?? current?.valueIn(unit) ?? o.defaultValue ?? 1;
        value = value * (o.factor ?? o.magnitude ?? 1) + offset;
        if (o.min !== undefined) value = Math.max(o.min, value);
        if (o.max !== undefined) value = Math.min(o.max, value);
        p.accuracy = new Accuracy1D(Math.max(0, value), unit);
        return object;
    }
}

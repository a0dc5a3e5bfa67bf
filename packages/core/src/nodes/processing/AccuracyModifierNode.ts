import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../ObjectProcessingNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { Accuracy1D } from '../../data/values/Accuracy1D';
import { Unit } from '../../units';
import { InvalidValueError } from '../../utils/errors';

const NODE_OPTIONS = ['uid', 'name', 'concurrency', 'queueSize', 'overflow', 'breaksCycles', 'objectFilter'];
const KNOWN_OPTIONS = ['value', 'factor', 'offset', 'min', 'max', 'unit', ...NODE_OPTIONS];

/** Options of an {@link AccuracyModifierNode}: new = clamp((value ?? old) * factor + offset, min, max). */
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
        const unknown = Object.keys(options).filter((k) => !KNOWN_OPTIONS.includes(k));
        if (unknown.length > 0) {
            throw new InvalidValueError(
                `AccuracyModifierNode: unknown option(s) ${unknown.map((k) => `"${k}"`).join(', ')} ` +
                    `(known: value, factor, offset, min, max, unit, and the node options ${NODE_OPTIONS.join(', ')})`,
            );
        }
        for (const k of ['value', 'factor', 'offset', 'min', 'max'] as const) {
            const v = options[k];
            if (v !== undefined && !(typeof v === 'number' && Number.isFinite(v)))
                throw new InvalidValueError(`AccuracyModifierNode: ${k} must be a finite number (got ${String(v)})`);
        }
        if (options.unit !== undefined && !(options.unit instanceof Unit))
            throw new InvalidValueError('AccuracyModifierNode: unit must be a Unit (e.g. LengthUnit.CENTIMETER)');
        if (options.min !== undefined && options.max !== undefined && options.min > options.max)
            throw new InvalidValueError(`AccuracyModifierNode: min ${options.min} is larger than max ${options.max}`);
    }

    public processObject(object: DataObject): DataObject {
        const p = object.position;
        if (!p) return object;
        const o = this.options;
        const current = p.accuracy;
        const unit = o.unit ?? current.unit;
        let value = o.value ?? current.valueIn(unit);
        value = value * (o.factor ?? 1) + (o.offset ?? 0);
        if (o.min !== undefined) value = Math.max(o.min, value);
        if (o.max !== undefined) value = Math.min(o.max, value);
        p.accuracy = new Accuracy1D(Math.max(0, value), unit);
        return object;
    }
}

import { PropertyFilterNode, PropertyModifier, PropertySelector } from './PropertyFilterNode';
import { ObjectProcessingNodeOptions } from '../../ObjectProcessingNode';
import { DataFrame } from '../../../data/DataFrame';
import { InvalidValueError } from '../../../utils/errors';

/** Options of an {@link SMAFilterNode}. */
export interface SMAFilterOptions extends ObjectProcessingNodeOptions {
    /** Number of values averaged (the window). Default 10. */
    taps?: number;
}

/**
 * Simple moving average of the last `taps` values of each selected property.
 *
 * @example
 * ```ts
 * new SMAFilterNode(
 *   (obj) => [{ key: 'x', value: obj.position.x }, { key: 'y', value: obj.position.y }],
 *   (key, value, obj) => { obj.position[key] = value; },
 *   { taps: 40 });
 * ```
 */
export class SMAFilterNode<In extends DataFrame = DataFrame> extends PropertyFilterNode<number[], In> {
    protected taps: number;

    constructor(selector: PropertySelector, modifier: PropertyModifier, options: SMAFilterOptions = {}) {
        super(selector, modifier, options);
        this.taps = options.taps ?? 10;
        if (!(Number.isInteger(this.taps) && this.taps >= 1))
            throw new InvalidValueError(`SMA taps must be a positive integer (got ${options.taps})`);
    }

    protected initState(value: number): { state: number[]; value: number } {
        return { state: [value], value };
    }

    protected step(state: number[], value: number): { state: number[]; value: number } {
        state.push(value);
        if (state.length > this.taps) state.splice(0, state.length - this.taps);
        return { state, value: state.reduce((a, b) => a + b, 0) / state.length };
    }
}

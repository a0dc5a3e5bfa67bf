import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../ObjectProcessingNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { LengthUnit } from '../../units';

/**
 * Converts the positions (and their accuracies) of a frame's objects to one length unit.
 *
 * @example
 * ```ts
 * .convertUnit(LengthUnit.METER)
 * ```
 */
export class UnitConversionNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    constructor(
        protected unit: LengthUnit,
        options: ObjectProcessingNodeOptions = {},
    ) {
        super(options);
    }

    public processObject(object: DataObject): DataObject {
        object.position?.convertTo(this.unit);
        return object;
    }
}

import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../ObjectProcessingNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { ReferenceSpace } from '../../data/space/ReferenceSpace';
import { ServiceNotFoundError } from '../../utils/errors';

/** Options of a {@link ReferenceSpaceConversionNode}. */
export interface ReferenceSpaceConversionOptions extends ObjectProcessingNodeOptions {
    /**
     * `from` (default): positions arrive expressed in the space and are stored in global
     * coordinates (`setPosition(p, space)`). `to`: global positions are replaced by their
     * coordinates in the space, for nodes that work in that space.
     */
    direction?: 'from' | 'to';
}

/**
 * Converts the positions of a frame's objects from a reference space to the global space
 * (`convertFromSpace`) or into it (`convertToSpace`). The space is given as an object or by uid
 * (then looked up in the model's data object service at build).
 *
 * @example
 * ```ts
 * GraphBuilder.create().from(camera).via(new BlobDetectionNode()).convertFromSpace(videoSpace).to();
 * ```
 */
export class ReferenceSpaceConversionNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    declare public options: ReferenceSpaceConversionOptions;
    protected space?: ReferenceSpace;

    constructor(space: ReferenceSpace | string, options: ReferenceSpaceConversionOptions = {}) {
        super(options);
        if (typeof space === 'string') {
            this.on('build', async () => {
                const found = await this.model!.findDataService(ReferenceSpace)?.findByUID(space);
                if (!(found instanceof ReferenceSpace))
                    throw new ServiceNotFoundError(`Reference space "${space}" is not stored in the model`);
                this.space = found;
            });
        } else {
            this.space = space;
        }
    }

    public processObject(object: DataObject): DataObject {
        const position = object.position;
        if (!position || !this.space) return object;
        if (this.options.direction === 'to') object.position = this.space.transform(position);
        else object.setPosition(position, this.space);
        return object;
    }
}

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
 * (then looked up for each positioned object: among the frame's objects, else in the model's store).
 *
 * @example
 * ```ts
 * GraphBuilder.create().from(camera).via(new BlobDetectionNode()).convertFromSpace(videoSpace).to();
 * ```
 */
export class ReferenceSpaceConversionNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    declare public options: ReferenceSpaceConversionOptions;
    /** The space, or its uid (then looked up for each object). */
    protected space: ReferenceSpace | string;

    constructor(space: ReferenceSpace | string, options: ReferenceSpaceConversionOptions = {}) {
        super(options);
        this.space = space;
    }

    /**
     * A space given by uid is the frame's object with that uid (`frame.addReferenceSpace(space)`),
     * else the one stored in the model; a ServiceNotFoundError when it is neither.
     */
    public async processObject(object: DataObject, frame: In): Promise<DataObject> {
        const position = object.position;
        if (!position) return object;
        let space = this.space;
        if (typeof space === 'string') {
            const uid = space;
            space = frame.getObjectByUID(uid) ?? (await this.model!.findDataService(ReferenceSpace)!.findByUID(uid));
            if (!(space instanceof ReferenceSpace)) throw new ServiceNotFoundError(`No reference space "${uid}"`);
        }
        if (this.options.direction === 'to') object.position = space.transform(position);
        else object.setPosition(position, space);
        return object;
    }
}

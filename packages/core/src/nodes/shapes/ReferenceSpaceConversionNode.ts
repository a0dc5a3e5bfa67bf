import { ObjectProcessingNode, ObjectProcessingNodeOptions } from '../ObjectProcessingNode';
import { DataFrame } from '../../data/DataFrame';
import { DataObject } from '../../data/object/DataObject';
import { ReferenceSpace } from '../../data/space/ReferenceSpace';
import { ServiceNotFoundError } from '../../utils/errors';
import { PushOptions } from '../../graph/options';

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
 * (then looked up for each frame: among the frame's objects, else in the model's store).
 *
 * @example
 * ```ts
 * GraphBuilder.create().from(camera).via(new BlobDetectionNode()).convertFromSpace(videoSpace).to();
 * ```
 */
export class ReferenceSpaceConversionNode<In extends DataFrame = DataFrame> extends ObjectProcessingNode<In> {
    declare public options: ReferenceSpaceConversionOptions;
    protected space?: ReferenceSpace;
    /** The uid of a space given by uid, looked up for every frame. */
    protected spaceUID?: string;

    constructor(space: ReferenceSpace | string, options: ReferenceSpaceConversionOptions = {}) {
        super(options);
        if (typeof space === 'string') this.spaceUID = space;
        else this.space = space;
    }

    /**
     * A space given by uid is the frame's object with that uid (`frame.addReferenceSpace(space)`),
     * else the one stored in the model; a ServiceNotFoundError when it is neither.
     */
    public async process(frame: In, options?: PushOptions): Promise<In> {
        const uid = this.spaceUID;
        if (uid !== undefined) {
            const carried = frame.getObjectByUID(uid);
            const found = carried instanceof ReferenceSpace ? carried : await this.model?.findDataService(ReferenceSpace)?.findByUID(uid);
            if (!(found instanceof ReferenceSpace))
                throw new ServiceNotFoundError(`Reference space "${uid}" is neither in the frame nor stored in the model`);
            this.space = found;
        }
        return super.process(frame, options);
    }

    public processObject(object: DataObject): DataObject {
        const position = object.position;
        if (!position || !this.space) return object;
        if (this.options.direction === 'to') object.position = this.space.transform(position);
        else object.setPosition(position, this.space);
        return object;
    }
}

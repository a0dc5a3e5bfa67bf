import type { NodeOptions } from '@openhps/core';
import type { CvImage } from '../backend/CvImage';
import { ImageProcessingNode } from './ImageProcessingNode';

/** Resizes the image. */
export class ResizeNode extends ImageProcessingNode {
    constructor(
        protected width: number,
        protected height: number,
        options: NodeOptions = {},
    ) {
        super(options);
    }

    public processImage(image: CvImage): CvImage {
        return image.backend.resize(image, this.width, this.height);
    }
}

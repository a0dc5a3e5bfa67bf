import type { NodeOptions } from '@openhps/core';
import type { CvImage } from '../backend/CvImage';
import { ImageProcessingNode } from './ImageProcessingNode';

/** Dilates the image (fills holes of a mask). */
export class DilateNode extends ImageProcessingNode {
    constructor(
        protected kernelSize = 3,
        protected iterations = 1,
        options: NodeOptions = {},
    ) {
        super(options);
    }

    public processImage(image: CvImage): CvImage {
        return image.backend.dilate(image, this.kernelSize, this.iterations);
    }
}

import type { NodeOptions } from '@openhps/core';
import type { CvImage } from '../backend/CvImage';
import { ImageProcessingNode } from './ImageProcessingNode';

/** Erodes the image (removes speckles of a mask). */
export class ErodeNode extends ImageProcessingNode {
    constructor(
        protected kernelSize = 3,
        protected iterations = 1,
        options: NodeOptions = {},
    ) {
        super(options);
    }

    public processImage(image: CvImage): CvImage {
        return image.backend.erode(image, this.kernelSize, this.iterations);
    }
}

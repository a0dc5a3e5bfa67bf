import type { NodeOptions } from '@openhps/core';
import type { CvImage } from '../backend/CvImage';
import { ImageProcessingNode } from './ImageProcessingNode';

/** Box-blurs the image. */
export class BlurNode extends ImageProcessingNode {
    constructor(
        protected kernelSize = 5,
        options: NodeOptions = {},
    ) {
        super(options);
    }

    public processImage(image: CvImage): CvImage {
        return image.backend.blur(image, this.kernelSize);
    }
}

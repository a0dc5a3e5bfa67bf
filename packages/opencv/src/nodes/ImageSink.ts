import * as fs from 'fs';
import * as path from 'path';
import { SinkNode, SinkNodeOptions } from '@openhps/core';
import { ImageFrame } from './ImageFrame';

/**
 * Writes the image of each frame it receives as a PNG file into a folder
 * (`<prefix><n>.png`, n counting from 0). The folder must exist when the model is built.
 *
 * @example
 * ```ts
 * .to(new ImageSink('out/frames', 'mask-'))
 * ```
 */
export class ImageSink<In extends ImageFrame = ImageFrame> extends SinkNode<In> {
    /** Images written. */
    public written = 0;

    constructor(
        protected folder: string,
        protected prefix = 'frame-',
        options: SinkNodeOptions = {},
    ) {
        super(options);
        this.on('build', () => {
            if (!fs.existsSync(folder) || !fs.statSync(folder).isDirectory())
                throw new Error(`ImageSink: folder "${folder}" does not exist`);
        });
    }

    public async onPush(frame: In | In[]): Promise<void> {
        for (const f of Array.isArray(frame) ? frame : [frame]) {
            const png = f.image.backend.encodePng(f.image);
            await fs.promises.writeFile(path.join(this.folder, `${this.prefix}${this.written++}.png`), png);
        }
    }
}

import { ProcessingNode, DataFrame, NodeOptions, PushOptions } from '@openhps/core';

/** Drops frames whose source has no position, and shifts the others by `dx` along x (in the position's unit). */
export class ShiftNode<In extends DataFrame = DataFrame> extends ProcessingNode<In, In> {
    constructor(private dx: number, options: NodeOptions = {}) {
        super(options);
    }

    public process(frame: In, _options?: PushOptions): In | null {
        const p = frame.source.getPosition();
        if (!p) return null;
        const v = p.toVector3();
        v.x += this.dx;
        frame.source.setPosition(p.fromVector(v));
        return frame;
    }
}

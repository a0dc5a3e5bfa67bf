import { SourceNode, DataFrame, DataObject, Absolute2DPosition } from '@openhps/core';

/** A pull-based source: each pull yields the walker one step further along y, for `steps` pulls. */
export class WalkSource extends SourceNode<DataFrame> {
    private step = 0;

    constructor(private steps: number) {
        super(new DataObject('walker'));
    }

    public async onPull(): Promise<DataFrame | undefined> {
        if (this.step >= this.steps) return undefined;   // no data: nothing is pushed
        this.step++;
        const walker = new DataObject('walker').setPosition(new Absolute2DPosition(0, this.step));
        return new DataFrame(walker);
    }
}

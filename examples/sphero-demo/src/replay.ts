import { EventEmitter } from 'events';
import {
    SourceNode, DataFrame, TimeService, TimeUnit, Absolute2DPosition, LengthUnit, Accuracy1D,
} from '@openhps/core';
import type { SpheroSensorEvent, SpheroSensorStream } from '@openhps/sphero';
import { SpheroDataObject } from '@openhps/sphero';
import { SPHERO } from './model';

/** A video detection of the Sphero in global coordinates (cm), with its accuracy (cm). */
export interface Detection {
    t: number;
    x: number;
    y: number;
    accuracy: number;
    /** The same blob through the other video mapping (see `VideoSetup.otherMapping`), cm. */
    other?: { x: number; y: number; accuracy: number };
}

/**
 * Replays recorded Sphero sensor notifications at their original (virtual) times, as the
 * `SpheroSensorStream` that `SpheroSensorSource` reads. The samples are the ones the
 * real driver decoded from the simulator's bytes.
 */
export class ReplayDriver extends EventEmitter implements SpheroSensorStream {
    public closed = false;
    private handles: unknown[] = [];

    constructor(private readonly time: TimeService, private readonly events: SpheroSensorEvent[]) {
        super();
    }

    public async wake(): Promise<void> {
        return;
    }

    /** Start emitting the recorded samples, each at its recorded time. */
    public async startSensorStreaming(): Promise<void> {
        const now = this.time.now();
        for (const e of this.events) {
            if (e.timestamp < now) continue;
            this.handles.push(this.time.setTimeout(() => this.emit('sensor', { ...e, timestamp: this.time.now() }), e.timestamp - now, TimeUnit.MILLISECOND));
        }
    }

    public async stopSensorStreaming(): Promise<void> {
        for (const h of this.handles) this.time.clearTimeout(h);
        this.handles = [];
    }
}

/**
 * Replays recorded video detections as frames at their original times (the output of the
 * paper's video shape), dropping those inside blind spots.
 */
export class DetectionReplaySource extends SourceNode<DataFrame> {
    constructor(
        private readonly detections: Detection[],
        private readonly blind: (d: Detection) => boolean = () => false,
    ) {
        super(new SpheroDataObject(SPHERO), { persistence: false, name: 'video-replay' });
        this.on('ready', () => {
            const time = this.model!.timeService;
            const now = time.now();
            for (const d of this.detections) {
                if (d.t < now || this.blind(d)) continue;
                time.setTimeout(() => this.push(this.frameOf(d)), d.t - now, TimeUnit.MILLISECOND);
            }
        });
    }

    private frameOf(d: Detection): DataFrame {
        const object = new SpheroDataObject(SPHERO);
        const p = new Absolute2DPosition(d.x, d.y, LengthUnit.CENTIMETER);
        p.accuracy = new Accuracy1D(d.accuracy, LengthUnit.CENTIMETER);
        p.timestamp = d.t;
        object.setPosition(p);
        const frame = new DataFrame(object);
        frame.createdTimestamp = d.t;
        return frame;
    }

    public onPull(): Promise<DataFrame | undefined> {
        return Promise.resolve(undefined);
    }
}

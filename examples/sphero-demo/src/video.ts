import type { GraphBuilder, TimeService } from '@openhps/core';
import type { SpheroMiniSimulator } from '@openhps/sphero';
import type { Detection } from './replay';

/** The video part of a live run. */
export interface LiveVideo {
    /** The video shape, from the camera to detections in the global space, ending in `.to("video")`. */
    shape: GraphBuilder<any, any>;
    /** Release the camera. */
    close(): Promise<void>;
}

/**
 * How the video space maps a blob to the floor: `calibrated` onto the plane of the ball's centre
 * (a PerspectivePlaneSpace with the camera's pose and the ball's height), `floor-plane` onto the
 * floor (the paper's video space).
 */
export type VideoMapping = 'calibrated' | 'floor-plane';

/** Makes the video part of a live run: a simulated camera looking at the simulator, or a real one. */
export interface VideoSetup {
    /** The mapping of the live run's video space. */
    mapping: VideoMapping;
    /** The other mapping, recorded for every detection as `Detection.other` (undefined: not known, e.g. a real camera). */
    otherMapping?: VideoMapping;
    /**
     * @param time the model's time service
     * @param sim the simulated toy (undefined with real hardware)
     * @param record called with every detection (for the evaluation's replays)
     */
    live(time: TimeService, sim: SpheroMiniSimulator | undefined, record: (d: Detection) => void): Promise<LiveVideo>;
}

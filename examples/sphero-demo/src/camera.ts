import {
    GraphBuilder, ReferenceSpace, Euler, AngleUnit, CallbackNode, LengthUnit, TimeService, DataFrame, PerspectivePlaneSpace, Absolute2DPosition,
    Accuracy1D,
} from '@openhps/core';
import {
    OpenCV, VideoSource, CameraObject, ImageTransformNode, ColorMaskProcessing, BlobDetectionNode, FloorScene, CvImage, OpenCVBackend,
    RegionTracker,
} from '@openhps/opencv';
import type { SpheroMiniSimulator } from '@openhps/sphero';
import type { VideoSetup, LiveVideo, VideoMapping } from './video';
import type { Detection } from './replay';
import { SPHERO } from './model';
import { START } from './floor';

/** Radius of the Sphero Mini (42 mm diameter), cm: the height of the ball's centre above the floor. */
export const BALL_RADIUS_CM = 2.1;

/**
 * The resolution of the simulated video. `paper`: the listing's numbers (a 1920x1080 camera scaled
 * to 1280x720 here, warped to 1040x800 = 4 px per cm). `fast` (the default of the simulation):
 * a 960x540 camera warped to 520x400 (2 px per cm), a quarter of the pixels for the same floor,
 * which keeps the whole demo within half a minute on two cores.
 */
export interface VideoResolution {
    /** Camera size relative to the paper's 1920x1080. */
    cameraScale: number;
    /** Warped pixels per cm of floor. */
    pxPerCm: number;
}

/** The resolutions by name. */
export const RESOLUTIONS: Record<'paper' | 'fast', VideoResolution> = {
    paper: { cameraScale: 2 / 3, pxPerCm: 4 },
    fast: { cameraScale: 1 / 2, pxPerCm: 2 },
};
/** Where the camera hangs, in floor cm: 1.2 m in front of the near (y = 0) edge, 2 m up (a tripod on a table). */
export const CAMERA_POSITION = { x: 130, y: -120, z: 200 };
/** Standard deviation of the blob centre's jitter (sensor noise, lighting), cm. */
const JITTER_CM = 0.8;

/** A small seeded PRNG (mulberry32) with a Gaussian draw. */
class Random {
    private s: number;
    constructor(seed: number) {
        this.s = seed >>> 0 || 1;
    }
    public next(): number {
        let t = (this.s = (this.s + 0x6d2b79f5) >>> 0);
        t = Math.imul(t ^ (t >>> 15), t | 1);
        t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
        return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
    }
    public gauss(): number {
        return Math.sqrt(-2 * Math.log(this.next() || 1e-12)) * Math.cos(2 * Math.PI * this.next());
    }
}

/**
 * The paper's video space: warped pixels to the floor in cm, the toy's start corner as origin
 * (`translation(1040, 800)`, `Euler(180, 180, 0, 'ZXY')`, `scale(4, 4)` at 4 px per cm).
 */
export function videoSpace(defaultSpace?: ReferenceSpace, pxPerCm = 4): ReferenceSpace {
    return new ReferenceSpace(defaultSpace)
        .translation(260 * pxPerCm, 200 * pxPerCm)
        .rotation(new Euler(180, 180, 0, 'ZXY', AngleUnit.DEGREE))
        .scale(pxPerCm, pxPerCm);
}

/**
 * The video space of a calibrated camera: the paper's video space nested in a
 * {@link PerspectivePlaneSpace} with the camera's centre and the height of the ball's centre, so
 * that a blob is mapped onto the plane of the ball's centre instead of onto the floor.
 */
export function calibratedVideoSpace(pxPerCm = 4, camera = CAMERA_POSITION, height = BALL_RADIUS_CM): ReferenceSpace {
    const plane = new PerspectivePlaneSpace(undefined, { camera, height }).unit(LengthUnit.CENTIMETER);
    return videoSpace(plane, pxPerCm);
}

/** The video space of a mapping: `calibrated` ({@link calibratedVideoSpace}) or `floor-plane` (the paper's). */
export function videoSpaceFor(mapping: VideoMapping, pxPerCm = 4): ReferenceSpace {
    return mapping === 'calibrated' ? calibratedVideoSpace(pxPerCm) : videoSpace(undefined, pxPerCm);
}

/**
 * A simulated camera over the floor: renders, with OpenCV primitives, what the paper's camera
 * saw (the floor in perspective, four yellow markers, the blue ball where the simulator's
 * ground truth puts it), with seeded sensor noise and lighting jitter.
 */
export class SimulatedCamera {
    public readonly scene: FloorScene;
    private readonly random: Random;

    constructor(private readonly sim: SpheroMiniSimulator, seed: number, private readonly resolution: VideoResolution = RESOLUTIONS.fast) {
        const k = resolution.pxPerCm;
        this.scene = FloorScene.scaled(resolution.cameraScale, {
            discRadius: BALL_RADIUS_CM * k,
            markerRadius: 2.5 * k,
            floorWidth: 260 * k,
            floorHeight: 200 * k,
        });
        this.random = new Random(seed ^ 0x5eed);
    }

    /**
     * Where the ball appears on the floor, in warped (top-down) pixels (u = k (260 - x),
     * v = k (200 - y) for floor cm x, y at k px per cm). The camera sees the ball's centre, 2.1 cm above the floor,
     * so the inverse perspective puts it a little further from the camera than it is: the
     * systematic error of the paper's video source.
     */
    public ballInFloorPixels(): { x: number; y: number } {
        const s = this.sim.state();
        const x = START.x + s.y * 100;
        const y = START.y - s.x * 100;
        const c = CAMERA_POSITION;
        const k = c.z / (c.z - BALL_RADIUS_CM); // ray from the camera through the centre, down to the floor
        const ax = c.x + (x - c.x) * k;
        const ay = c.y + (y - c.y) * k;
        const px = this.resolution.pxPerCm;
        return { x: px * (260 - ax), y: px * (200 - ay) };
    }

    /** Render the current view. */
    public render(backend: OpenCVBackend): CvImage {
        const r = this.random;
        const light = 1 + 0.06 * r.gauss();
        const shade = (c: readonly number[]) => c.map((v) => Math.max(0, Math.min(255, Math.round(v * light)))) as [number, number, number];
        const scene = this.scene as any;
        const colors = scene.colors;
        const saved = { ...colors };
        colors.floor = shade(FloorScene.FLOOR);
        colors.background = shade(FloorScene.BACKGROUND);
        colors.disc = shade(FloorScene.DISC);
        const ball = this.ballInFloorPixels();
        // sensor noise and lighting: the blob's centre wanders
        ball.x += this.resolution.pxPerCm * JITTER_CM * r.gauss();
        ball.y += this.resolution.pxPerCm * JITTER_CM * r.gauss();
        try {
            return this.scene.render(backend, [ball]);
        } finally {
            Object.assign(colors, saved);
        }
    }
}

/**
 * The paper's video shape (ImageTransformNode, ColorMaskProcessing, blob detection, convertFromSpace),
 * warping and masking only the 25 x 25 cm around the last detection (a RegionTracker) once the
 * ball was found: the same detections for about 1% of the pixels.
 */
function videoShape(
    source: VideoSource,
    markers: { x: number; y: number }[],
    record: (d: Detection) => void,
    pxPerCm: number,
    space: ReferenceSpace,
    other?: ReferenceSpace,
): GraphBuilder<any, any> {
    // the ball moves 2 cm per frame at 30 fps: 12 cm around it leaves it in the region
    const tracker = new RegionTracker({ radius: 12 * pxPerCm });
    return GraphBuilder.create()
        .from(source)
        .via(new ImageTransformNode({
            src: markers.map((p) => new OpenCV.Point2(p.x, p.y)),
            height: 200 * pxPerCm, // 200cm
            width: 260 * pxPerCm, // 260cm
            tracker,
        }))
        .via(new ColorMaskProcessing({
            minRange: [90, 50, 50],
            maxRange: [140, 255, 255],
        }))
        .via(new BlobDetectionNode({ target: SPHERO, minArea: 5 * pxPerCm, tracker }))
        .convertFromSpace(space)
        .via(new CallbackNode((frame: DataFrame) => {
            const p = frame.getObjectByUID(SPHERO)?.position;
            (frame as any).release?.(); // the mask is not needed after the detection
            if (!p) return null;
            const v = p.toVector3(LengthUnit.CENTIMETER);
            const d: Detection = { t: frame.createdTimestamp, x: v.x, y: v.y, accuracy: p.accuracy.valueIn(LengthUnit.CENTIMETER) };
            if (other) {
                // the same blob through the other mapping (for the report's second mapping)
                const global = new Absolute2DPosition(v.x, v.y, LengthUnit.CENTIMETER);
                global.accuracy = new Accuracy1D(d.accuracy, LengthUnit.CENTIMETER);
                const o = other.transform(space.transform(global), { inverse: true });
                const w = o.toVector3(LengthUnit.CENTIMETER);
                d.other = { x: w.x, y: w.y, accuracy: o.accuracy.valueIn(LengthUnit.CENTIMETER) };
            }
            record(d);
            return frame;
        }))
        .to('video');
}

/**
 * The video part of the demonstrator: `sim` renders the simulated floor; else a file or device.
 * `mapping`: `calibrated` (default; the simulated camera's pose and the ball's height are known)
 * maps the blob onto the plane of the ball's centre, `floor-plane` is the paper's video space.
 * A real camera's pose is not known here: it always uses the paper's floor-plane mapping.
 */
export async function videoSetup(
    camera: string,
    seed: number,
    resolution: keyof typeof RESOLUTIONS = 'fast',
    mapping: VideoMapping = 'calibrated',
): Promise<VideoSetup> {
    await OpenCV.load();
    const used: VideoMapping = camera === 'sim' ? mapping : 'floor-plane';
    const otherMapping: VideoMapping | undefined = camera === 'sim' ? (used === 'calibrated' ? 'floor-plane' : 'calibrated') : undefined;
    return {
        mapping: used,
        otherMapping,
        async live(_time: TimeService, sim: SpheroMiniSimulator | undefined, record: (d: Detection) => void): Promise<LiveVideo> {
            const cameraObject = new CameraObject('sphero_video');
            let markers: { x: number; y: number }[];
            let source: VideoSource;
            if (camera === 'sim') {
                if (!sim) throw new Error('the simulated camera needs the simulated Sphero (use --camera FILE|DEVICE with real hardware)');
                const cam = new SimulatedCamera(sim, seed, RESOLUTIONS[resolution]);
                markers = cam.scene.markers.map((p) => ({ x: p.x, y: p.y }));
                source = new VideoSource(cameraObject, { autoPlay: true, fps: 30, throttleRead: true, source: cameraObject, persistence: false })
                    .load((_i, backend) => cam.render(backend));
            } else {
                markers = FloorScene.PAPER_MARKERS.map((p) => ({ x: p.x, y: p.y }));
                source = new VideoSource(cameraObject, { autoPlay: true, fps: 30, throttleRead: true, source: cameraObject, persistence: false, timestamps: 'clock' })
                    .load(/^\d+$/.test(camera) ? Number(camera) : camera);
            }
            const px = camera === 'sim' ? RESOLUTIONS[resolution].pxPerCm : 4;
            const other = otherMapping ? videoSpaceFor(otherMapping, px) : undefined;
            return { shape: videoShape(source, markers, record, px, videoSpaceFor(used, px), other), close: async () => undefined };
        },
    };
}

import {
    SourceNode,
    SourceNodeOptions,
    DataFrame,
    DataObject,
    Absolute2DPosition,
    LengthUnit,
    Orientation,
    LinearVelocity,
    AngularVelocity,
    ReferenceSpace,
    Accuracy1D,
    AbsolutePosition,
    TimeUnit,
} from '@openhps/core';
import type { SpheroDriver } from '../driver/SpheroDriver';
import { SpheroHeading } from '../driver/SpheroHeading';
import { SpheroDataObject } from './SpheroDataObject';

/** Options of a {@link SpheroInputSource}. */
export interface SpheroInputSourceOptions extends SourceNodeOptions {
    /** Where the commands go: a `SpheroDriver` (or anything that rolls like one). Leave out to only model the commands (no toy). */
    driver?: Pick<SpheroDriver, 'roll'>;
    /** The tracked object. Default `new SpheroDataObject('sphero')`. */
    object?: SpheroDataObject;
    /** Top speed at speed 255, in m/s. Default 1 (the Sphero Mini's documented top speed). */
    topSpeed?: number;
    /** How often a rolling command is pushed, in ms. Default 50. */
    updateInterval?: number;
    /** The toy's own space (aim frame); commanded headings are relative to its aim. Default: global. */
    referenceSpace?: ReferenceSpace;
    /** Accuracy of the first position when none is known, in cm. Default 1. */
    accuracy?: number;
    /**
     * Also push a frame when a roll starts, carrying the new command (the other frames carry the
     * command in force since the previous frame): for consumers that take a frame's command as in
     * force from its time on, such as a StateEstimationNode control input. Default false.
     */
    announce?: boolean;
}

/**
 * The input control of the demonstrator: `roll(speed, heading, duration)` sends the drive command
 * to the toy and pushes the commanded motion while it lasts: a frame every `updateInterval`
 * with the Sphero's last known position, its commanded heading as orientation and speed/255
 * times the top speed as forward velocity. Each frame carries the command that was in force
 * since the previous one (the first frame of a roll closes the previous command, the last one
 * closes this roll), so a `VelocityProcessingNode` after it integrates exactly what was commanded.
 * With `announce` a roll also pushes its own command at its start, for consumers that take a
 * frame's command as in force from the frame's time on (a StateEstimationNode control input):
 * without it they would learn of each command one `updateInterval` late.
 *
 * @example
 * ```ts
 * const input = new SpheroInputSource({ driver });
 * GraphBuilder.create().from(input).via(new VelocityProcessingNode()).to("input");
 * await input.roll(150, 90, 4200); // 0.588 m/s to the right of the aim for 4.2 s
 * ```
 */
export class SpheroInputSource extends SourceNode<DataFrame> {
    declare public options: SpheroInputSourceOptions;
    protected command = { speed: 0, heading: 0 };
    protected stopTicks?: () => void;

    constructor(options: SpheroInputSourceOptions = {}) {
        super(options.object ?? new SpheroDataObject('sphero'), { persistence: false, ...options });
        this.on('destroy', () => this.stopTicks?.());
    }

    /** Forward speed in m/s of a Sphero speed value (0-255). */
    public speedOf(speed: number): number {
        return (Math.max(-255, Math.min(255, speed)) / 255) * (this.options.topSpeed ?? 1);
    }

    public onPull(): Promise<DataFrame | undefined> {
        return this.command.speed === 0 ? Promise.resolve(undefined) : this.frame();
    }

    /**
     * Roll at `speed` (0-255) towards `heading` (degrees clockwise from the aim) for `duration` ms,
     * then stop. Resolves when the roll is over.
     */
    public async roll(speed: number, heading: number, duration: number): Promise<void> {
        const time = this.model!.timeService;
        this.stopTicks?.();
        // close the interval of the previous command, then switch
        await this.pushNow();
        this.command = { speed, heading };
        if (this.options.announce) await this.pushNow();
        this.stopTicks = time.setInterval(() => this.pushNow(), this.options.updateInterval ?? 50, TimeUnit.MILLISECOND);
        const driving = this.options.driver ? this.options.driver.roll(speed, heading, duration) : Promise.resolve();
        await Promise.all([driving, new Promise<void>((r) => time.setTimeout(r, duration, TimeUnit.MILLISECOND))]);
        this.stopTicks?.();
        this.stopTicks = undefined;
        await this.pushNow();
        this.command = { speed: 0, heading };
    }

    protected async pushNow(): Promise<void> {
        const frame = await this.frame();
        await this.push(frame);
    }

    /** A frame with the commanded motion applied to the last known position. */
    protected async frame(): Promise<DataFrame> {
        const object = this.source as DataObject;
        const time = this.model!.timeService;
        const stored = await this.model!.findDataService(object)?.findByUID(object.uid);
        const space = this.options.referenceSpace;
        let p: AbsolutePosition;
        if (stored?.position) {
            p = space ? space.transform(stored.position) : stored.position.clone();
        } else {
            p = new Absolute2DPosition(0, 0, LengthUnit.CENTIMETER);
            p.accuracy = new Accuracy1D(this.options.accuracy ?? 1, LengthUnit.CENTIMETER);
            p.timestamp = time.now();
        }
        p.orientation = Orientation.fromEuler({ yaw: SpheroHeading.toYaw(this.command.heading) });
        p.velocity.linear = new LinearVelocity(this.speedOf(this.command.speed), 0, 0);
        p.velocity.angular = new AngularVelocity();
        const copy = object.clone();
        if (space) copy.setPosition(p, space);
        else copy.setPosition(p);
        const frame = new DataFrame(copy);
        frame.createdTimestamp = time.now();
        return frame;
    }
}

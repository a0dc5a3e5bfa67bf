import { defaultLogger, Logger, TimeService, TimeUnit } from '@openhps/core';
import { SpheroCollision } from '../protocol/SpheroCollision';
import { SpheroCollisionMethod } from '../protocol/SpheroCommands';
import { ApiCommandId, DriveCommandId, IOCommandId, PowerCommandId, SensorCommandId } from '../protocol/SpheroCommandIds';
import { SpheroDeviceId } from '../protocol/SpheroDeviceId';
import { SpheroDriveFlag } from '../protocol/SpheroDriveFlag';
import { SpheroErrorCode } from '../protocol/SpheroErrorCode';
import { SpheroFlag } from '../protocol/SpheroFlag';
import { NOTIFICATION_SEQUENCE, SpheroPacket } from '../protocol/SpheroPacket';
import { SpheroPacketCodec } from '../protocol/SpheroPacketCodec';
import { SpheroDecoderStats, SpheroPacketDecoder } from '../protocol/SpheroPacketDecoder';
import { SpheroSensorLayout } from '../protocol/SpheroSensorLayout';
import { SpheroSensorMasks, SpheroSensorSample } from '../protocol/SpheroSensorSample';
import { SpheroTargetId } from '../protocol/SpheroTargetId';
import { SpheroTransport } from '../transport/SpheroTransport';
import { SpheroHeading } from '../driver/SpheroHeading';
import { SeededRandom } from './SeededRandom';
import { SpheroMotionModel, SpheroMotionOptions } from './SpheroMotionModel';
import { SpheroDriftOptions, SpheroOdometry } from './SpheroOdometry';

/** The unit this file reads and schedules its clock in. */
const MS = TimeUnit.MILLISECOND;

/** Noise of the simulated IMU (standard deviations). Every field is optional. */
export interface SpheroImuNoiseOptions {
    /** Accelerometer noise, g. Default 0.002. */
    accelerometer?: number;
    /** Gyroscope noise, degrees per second. Default 0.2. */
    gyroscope?: number;
    /** Attitude noise, degrees. Default 0.05. */
    attitude?: number;
}

/** A rectangular play area with walls, in the simulator's world frame (metres). */
export interface SpheroArena {
    minX: number;
    maxX: number;
    minY: number;
    maxY: number;
}

/** Options of a `SpheroMiniSimulator`. Every field is optional. */
export interface SpheroMiniSimulatorOptions {
    /**
     * Time source: a model's TimeService, or core's `VirtualTimeService` to run faster than real
     * time, in any unit (the simulator reads and schedules it in ms). Default: a new real-time `TimeService`.
     */
    clock?: TimeService;
    /** Seed of all noise. Default 1. */
    seed?: number;
    /** Kinematic limits (top speed 1 m/s, 2 m/s², 360 deg/s by default). */
    motion?: SpheroMotionOptions;
    /** Locator drift (2 % scale error, 1 degree bias, 0.005 m/√m noise by default). */
    drift?: SpheroDriftOptions;
    /** IMU noise. */
    imuNoise?: SpheroImuNoiseOptions;
    /** Integration step, ms. Default 10. */
    stepMs?: number;
    /** Battery voltage reported, V. Default 4.1. */
    batteryVoltage?: number;
    /** Start awake; default false (soft sleep: send wake first, as with a real Mini). */
    startAwake?: boolean;
    /** Stop when no drive command came for this many ms (0 = never, the default). */
    driveTimeoutMs?: number;
    /** Walls: the toy stops at them and reports a collision (if collision detection is on). */
    arena?: SpheroArena;
    /** Record the ground truth at every step (default true). */
    recordTruth?: boolean;
    /** Where problems are logged (once per kind), at level `warn`. Default: core's `defaultLogger` (warnings to the console). */
    logger?: Logger;
}

/** One ground-truth sample. */
export interface SpheroGroundTruthSample {
    /** Clock time, ms. */
    timestamp: number;
    /** True x, m (world frame: right of the initial aim). */
    x: number;
    /** True y, m (world frame: along the initial aim). */
    y: number;
    /** True body heading, degrees clockwise from world +Y. */
    heading: number;
    /** The same heading as an OpenHPS yaw: radians counter-clockwise from world +X. */
    yaw: number;
    /** True signed speed along the body's forward direction, m/s. */
    speed: number;
}

/** Counters of a `SpheroMiniSimulator`. */
export interface SpheroSimulatorStats extends SpheroDecoderStats {
    /** Requests handled. */
    requests: number;
    /** Responses sent. */
    responses: number;
    /** Responses with a non-zero error code. */
    errorResponses: number;
    /** Requests for unknown device/command pairs. */
    unknownCommands: number;
    /** Notifications sent (sensor data and collisions). */
    notificationsSent: number;
    /** Packets from the host that were not requests (ignored). */
    ignoredPackets: number;
    /** Writes to the host that failed (link closed). */
    droppedWrites: number;
}

interface CommandResult {
    code: SpheroErrorCode;
    payload?: ArrayLike<number>;
}

const OK: CommandResult = { code: SpheroErrorCode.SUCCESS };

/**
 * One command the simulator answers: the payload length it requires (checked before `run`;
 * undefined: any length, `run` checks) and what it does. `run` returns its result, or nothing
 * for SUCCESS without a payload.
 */
interface CommandHandler {
    length?: number;
    run(payload: Uint8Array): CommandResult | void;
}

function commandKey(deviceId: number, commandId: number): number {
    return (deviceId << 8) | commandId;
}

/**
 * A simulated Sphero Mini that speaks the API v2 wire protocol over any `SpheroTransport`.
 *
 * It answers wake, sleep, battery voltage, ping, drive with heading, reset yaw, stabilisation,
 * LEDs, sensor streaming (main and extended masks), reset locator, locator flags and collision
 * detection;
 * unknown devices get BAD_DEVICE_ID, unknown commands BAD_COMMAND_ID, wrong payload lengths
 * BAD_DATA_LENGTH, out-of-range values BAD_PARAMETER_VALUE, and drive/sensor/IO commands while
 * asleep TARGET_UNAVAILABLE.
 *
 * Model: kinematics with acceleration and turn-rate limits (`SpheroMotionModel`, speed 255 =
 * `topSpeed`), a drifting locator (`SpheroOdometry`), IMU values consistent with the motion,
 * and streaming at the configured interval on the injected clock.
 *
 * Frames and signs: the world frame has +Y along the aim at start-up and +X to its right
 * (right-handed, z up); the ground truth is in it. The heading frame is the world frame rotated
 * by the aim offset (changed by reset yaw); drive headings, the locator and the velocity are in
 * it, so with no yaw reset locator (x, y) ≈ world (x, y) and heading h is OpenHPS yaw 90° - h
 * (`SpheroHeading.toYaw`). Attitude yaw is counter-clockwise positive: `-heading` wrapped to
 * [-180, 180); gyroscope z is the counter-clockwise turn rate. Accelerometer and gyroscope are in
 * the body frame (x right, y forward, z up; z reads +1 g at rest); pitch and roll stay at 0 plus
 * noise (the inner carriage is stabilised). `accelOne` is the acceleration magnitude in milli-g,
 * `coreTime` ms since the simulator started. The drive REVERSE flag is read as the driver reads
 * it: travel along the commanded heading with the back leading (body heading + 180); real
 * hardware decides whether that is right (see `SpheroDriver.roll`).
 *
 * @example
 * const clock = new VirtualTimeService(); // @openhps/core
 * const [host, toy] = InProcessTransport.pair();
 * const sim = new SpheroMiniSimulator({ clock, seed: 42 });
 * sim.attach(toy);
 * const driver = new SpheroDriver(host, { clock });
 */
export class SpheroMiniSimulator {
    /** The simulator's clock. */
    readonly clock: TimeService;
    /** Ground-truth kinematics. */
    readonly motion: SpheroMotionModel;
    /** The drifting locator. */
    readonly odometry: SpheroOdometry;
    /**
     * Decides whether a request gets its response (default: all do). Replace it to simulate
     * lost responses.
     */
    shouldRespond: (request: SpheroPacket) => boolean = () => true;

    private readonly logger: Logger;
    private readonly imuRandom: SeededRandom;
    private readonly imuNoise: Required<SpheroImuNoiseOptions>;
    private readonly stepMs: number;
    private readonly batteryVoltage: number;
    private readonly driveTimeoutMs: number;
    private readonly arena?: SpheroArena;
    private readonly recordTruth: boolean;
    private readonly startTime: number;
    private readonly warned = new Set<string>();
    private readonly truth: SpheroGroundTruthSample[] = [];
    private readonly leds = new Array<number>(16).fill(0);
    private readonly commands = this.commandTable();
    private readonly counters = {
        requests: 0,
        responses: 0,
        errorResponses: 0,
        unknownCommands: 0,
        notificationsSent: 0,
        ignoredPackets: 0,
        droppedWrites: 0,
    };
    private decoder: SpheroPacketDecoder;
    private transport?: SpheroTransport;
    private time: number;
    private isAwake: boolean;
    private aimOffset = 0;
    private stabilization = true;
    private locatorFlagBits = 0;
    private streamInterval = 0;
    private streamCount = 0;
    private streamSent = 0;
    private streamStart = 0;
    private masks: SpheroSensorMasks = { mask: 0, extendedMask: 0 };
    private streamTimer: unknown;
    private driveTimer: unknown;
    private physicsTimer: unknown;
    private collisionMethod = SpheroCollisionMethod.NONE;
    private collisionDeadTimeMs = 100;
    private collisionQuietUntil = -Infinity;

    /**
     * @param options clock, seed, model parameters
     */
    constructor(options: SpheroMiniSimulatorOptions = {}) {
        this.clock = options.clock ?? new TimeService();
        this.logger = options.logger ?? defaultLogger;
        const seed = options.seed ?? 1;
        this.motion = new SpheroMotionModel(options.motion);
        this.odometry = new SpheroOdometry(options.drift ?? {}, new SeededRandom(SeededRandom.hash(seed) ^ 0x1)); // locator stream
        this.imuRandom = new SeededRandom(SeededRandom.hash(seed) ^ 0x2);
        this.imuNoise = {
            accelerometer: options.imuNoise?.accelerometer ?? 0.002,
            gyroscope: options.imuNoise?.gyroscope ?? 0.2,
            attitude: options.imuNoise?.attitude ?? 0.05,
        };
        this.stepMs = options.stepMs ?? 10;
        if (!(this.stepMs > 0)) throw new RangeError(`stepMs must be > 0, got ${this.stepMs}`);
        this.batteryVoltage = options.batteryVoltage ?? 4.1;
        this.driveTimeoutMs = options.driveTimeoutMs ?? 0;
        this.arena = options.arena;
        this.recordTruth = options.recordTruth ?? true;
        this.isAwake = options.startAwake ?? false;
        this.time = this.clock.now(MS);
        this.startTime = this.time;
        this.decoder = this.newDecoder();
        this.record();
    }

    /**
     * Connects the simulator to the toy's end of a transport (replacing any previous one).
     * @param transport the toy's end
     */
    attach(transport: SpheroTransport): void {
        this.detach();
        this.transport = transport;
        this.decoder = this.newDecoder();
        transport.on('data', this.onData);
        transport.on('close', this.onClose);
        if (transport.closed) this.onClose();
    }

    /** Disconnects from the transport and stops streaming (the transport is not closed). */
    detach(): void {
        const t = this.transport;
        if (!t) return;
        t.off('data', this.onData);
        t.off('close', this.onClose);
        this.transport = undefined;
        this.stopStreaming();
    }

    /** Disconnects and cancels every timer. */
    destroy(): void {
        this.detach();
        this.cancel('driveTimer');
        this.cancel('physicsTimer');
    }

    /** Counters: decoder problems, requests, responses, notifications. */
    get stats(): Readonly<SpheroSimulatorStats> {
        return { ...this.decoder.stats, ...this.counters };
    }

    /** True when awake (not in soft sleep). */
    get awake(): boolean {
        return this.isAwake;
    }

    /** Current streaming configuration. */
    get streaming(): { intervalMs: number; count: number; masks: SpheroSensorMasks } {
        return { intervalMs: this.streamInterval, count: this.streamCount, masks: { ...this.masks } };
    }

    /** LED values by LED index (see `SpheroMiniLed`). */
    get ledValues(): readonly number[] {
        return [...this.leds];
    }

    /**
     * The last locator flags set (`SpheroLocatorFlag` bits; 0 at start). They are recorded, not
     * modelled: the simulated locator frame follows the aim (heading 0 after reset yaw) whatever
     * they are, as the flags' effect on an API v2 Mini is not publicly documented.
     */
    get locatorFlags(): number {
        return this.locatorFlagBits;
    }

    /** Stabilisation state. */
    get stabilized(): boolean {
        return this.stabilization;
    }

    /** The aim offset: world heading of heading 0, degrees (changed by reset yaw). */
    get aim(): number {
        return this.aimOffset;
    }

    /**
     * Advances the model to `clock.now()`.
     */
    update(): void {
        const now = this.clock.now(MS);
        while (this.time < now) {
            const gridNext = (Math.floor((this.time - this.startTime) / this.stepMs) + 1) * this.stepMs + this.startTime;
            const next = Math.min(gridNext, now);
            this.integrate((next - this.time) / 1000, next);
            this.time = next;
            if (next === gridNext) this.record();
        }
    }

    /**
     * The current true state.
     * @returns a ground-truth sample at `clock.now()`
     */
    state(): SpheroGroundTruthSample {
        this.update();
        return this.sample(this.time);
    }

    /**
     * The recorded ground-truth trajectory, up to now (one sample per step, from the start).
     * @returns the samples (a copy)
     */
    groundTruth(): SpheroGroundTruthSample[] {
        this.update();
        const last = this.truth[this.truth.length - 1];
        const out = this.truth.slice();
        if (!last || last.timestamp !== this.time) out.push(this.sample(this.time));
        return out;
    }

    /** Forgets the recorded trajectory (the current state stays). */
    clearGroundTruth(): void {
        this.truth.length = 0;
    }

    /**
     * The simulated locator's current reading.
     * @returns x and y in metres, heading frame
     */
    locator(): { x: number; y: number } {
        this.update();
        return { x: this.odometry.x, y: this.odometry.y };
    }

    /**
     * Builds the sensor sample the toy would stream now (all groups).
     * @returns the sample in firmware units
     */
    sensorSample(): SpheroSensorSample {
        this.update();
        const n = this.imuNoise;
        const r = this.imuRandom;
        const m = this.motion;
        const g = 9.80665;
        const headingInFrame = SpheroHeading.wrapDegrees(m.heading - this.aimOffset);
        let yaw = -headingInFrame;
        if (yaw < -180) yaw += 360;
        yaw += r.gaussian(0, n.attitude);
        const pitch = r.gaussian(0, n.attitude);
        const roll = r.gaussian(0, n.attitude);
        const ax = m.lateralAcceleration / g + r.gaussian(0, n.accelerometer);
        const ay = m.acceleration / g + r.gaussian(0, n.accelerometer);
        const az = 1 + r.gaussian(0, n.accelerometer);
        const vn = this.odometry.options.velocityNoise;
        const vx = this.odometry.vx + r.gaussian(0, vn);
        const vy = this.odometry.vy + r.gaussian(0, vn);
        return {
            quaternion: quaternionFromAttitude(pitch, roll, yaw),
            attitude: { pitch, roll, yaw },
            accelerometer: { x: ax, y: ay, z: az },
            accelOne: 1000 * Math.hypot(ax, ay, az),
            locator: { x: this.odometry.x, y: this.odometry.y },
            velocity: { x: vx, y: vy },
            speed: Math.hypot(vx, vy),
            coreTime: this.time - this.startTime,
            gyroscope: {
                x: r.gaussian(0, n.gyroscope),
                y: r.gaussian(0, n.gyroscope),
                z: -m.yawRate + r.gaussian(0, n.gyroscope),
            },
        };
    }

    /**
     * Writes raw bytes to the host (for tests of bad input: garbage, corrupt packets).
     * @param bytes the bytes
     */
    sendRaw(bytes: ArrayLike<number>): void {
        this.write(Uint8Array.from(bytes));
    }

    private newDecoder(): SpheroPacketDecoder {
        return new SpheroPacketDecoder({
            onInvalid: (problem, detail) => this.warn(problem, `invalid bytes from the host (${problem}): ${detail}`),
        });
    }

    private readonly onData = (bytes: Uint8Array): void => {
        for (const packet of this.decoder.push(bytes)) {
            try {
                this.handlePacket(packet);
            } catch (e) {
                this.warn('internal', `failed to handle ${packet.toString()}: ${(e as Error).message}`);
            }
        }
    };

    private readonly onClose = (): void => {
        this.detach();
    };

    private handlePacket(packet: SpheroPacket): void {
        if (packet.isResponse || packet.isNotification) {
            this.counters.ignoredPackets++;
            this.warn('ignored', `ignoring a packet that is not a request: ${packet.toString()}`);
            return;
        }
        this.counters.requests++;
        this.update();
        let result: CommandResult;
        try {
            result = this.execute(packet);
        } catch (e) {
            this.warn('command-failed', `${packet.toString()} failed: ${(e as Error).message}`);
            result = { code: SpheroErrorCode.COMMAND_FAILED };
        }
        if (result.code !== SpheroErrorCode.SUCCESS) this.counters.errorResponses++;
        const wants = packet.requestsResponse || (packet.requestsOnlyErrorResponse && result.code !== SpheroErrorCode.SUCCESS);
        if (!wants || !this.shouldRespond(packet)) return;
        const response = new SpheroPacket({
            flags: SpheroFlag.IS_RESPONSE,
            targetId: packet.sourceId,
            sourceId: packet.targetId,
            deviceId: packet.deviceId,
            commandId: packet.commandId,
            sequence: packet.sequence,
            errorCode: result.code,
            payload: result.payload ?? [],
        });
        this.counters.responses++;
        this.write(SpheroPacketCodec.encode(response));
    }

    private execute(p: SpheroPacket): CommandResult {
        const handler = this.commands.get(commandKey(p.deviceId, p.commandId));
        const needsAwake = p.deviceId === SpheroDeviceId.DRIVE || p.deviceId === SpheroDeviceId.SENSOR || p.deviceId === SpheroDeviceId.IO;
        if (needsAwake && !this.isAwake) return { code: SpheroErrorCode.TARGET_UNAVAILABLE };
        if (!handler) {
            this.counters.unknownCommands++;
            const known = (Object.values(SpheroDeviceId) as unknown[]).includes(p.deviceId);
            const code = known ? SpheroErrorCode.BAD_COMMAND_ID : SpheroErrorCode.BAD_DEVICE_ID;
            this.warn('unknown-command', `unknown command ${p.toString()}: answering ${SpheroErrorCode[code]}`);
            return { code };
        }
        if (handler.length !== undefined && p.payload.length !== handler.length) return { code: SpheroErrorCode.BAD_DATA_LENGTH };
        return handler.run(p.payload) ?? OK;
    }

    /** The commands the simulated toy answers, by device and command id. */
    private commandTable(): Map<number, CommandHandler> {
        const table = new Map<number, CommandHandler>();
        const on = (deviceId: SpheroDeviceId, commandId: number, handler: CommandHandler): void => {
            table.set(commandKey(deviceId, commandId), handler);
        };
        const uint32 = (payload: Uint8Array, offset: number): number => new DataView(payload.buffer, payload.byteOffset).getUint32(offset);

        on(SpheroDeviceId.API_AND_SHELL, ApiCommandId.PING, { run: (payload) => ({ code: SpheroErrorCode.SUCCESS, payload }) });

        on(SpheroDeviceId.POWER, PowerCommandId.WAKE, { length: 0, run: () => void (this.isAwake = true) });
        on(SpheroDeviceId.POWER, PowerCommandId.SLEEP, { run: () => this.goToSleep() });
        on(SpheroDeviceId.POWER, PowerCommandId.DEEP_SLEEP, { run: () => this.goToSleep() });
        on(SpheroDeviceId.POWER, PowerCommandId.GET_BATTERY_VOLTAGE, {
            length: 0,
            run: () => {
                const cv = Math.max(0, Math.min(0xffff, Math.round(this.batteryVoltage * 100)));
                return { code: SpheroErrorCode.SUCCESS, payload: [cv >> 8, cv & 0xff] };
            },
        });

        on(SpheroDeviceId.DRIVE, DriveCommandId.DRIVE_WITH_HEADING, {
            length: 4,
            run: (payload) => {
                const heading = (payload[1] << 8) | payload[2];
                if (heading > 359) return { code: SpheroErrorCode.BAD_PARAMETER_VALUE };
                this.drive(payload[0], heading, payload[3]);
            },
        });
        on(SpheroDeviceId.DRIVE, DriveCommandId.RESET_YAW, { length: 0, run: () => void (this.aimOffset = this.motion.heading) });
        on(SpheroDeviceId.DRIVE, DriveCommandId.SET_STABILIZATION, {
            length: 1,
            run: (payload) => void (this.stabilization = payload[0] !== 0),
        });

        on(SpheroDeviceId.SENSOR, SensorCommandId.SET_SENSOR_STREAMING_MASK, {
            length: 7,
            run: (payload) => this.configureStreaming((payload[0] << 8) | payload[1], payload[2], uint32(payload, 3)),
        });
        on(SpheroDeviceId.SENSOR, SensorCommandId.SET_EXTENDED_SENSOR_STREAMING_MASK, {
            length: 4,
            run: (payload) => {
                this.masks = { ...this.masks, extendedMask: uint32(payload, 0) };
                this.checkMaskBits();
                if (this.streamInterval > 0 && this.streamTimer === undefined)
                    this.configureStreaming(this.streamInterval, this.streamCount, this.masks.mask);
            },
        });
        on(SpheroDeviceId.SENSOR, SensorCommandId.RESET_LOCATOR_X_AND_Y, { length: 0, run: () => this.odometry.reset() });
        on(SpheroDeviceId.SENSOR, SensorCommandId.SET_LOCATOR_FLAGS, {
            length: 1,
            run: (payload) => void (this.locatorFlagBits = payload[0]),
        });
        on(SpheroDeviceId.SENSOR, SensorCommandId.CONFIGURE_COLLISION_DETECTION, {
            length: 6,
            run: (payload) => {
                if (payload[0] > SpheroCollisionMethod.HYBRID) return { code: SpheroErrorCode.BAD_PARAMETER_VALUE };
                this.collisionMethod = payload[0];
                this.collisionDeadTimeMs = payload[5] * 10;
                this.schedulePhysics();
            },
        });

        on(SpheroDeviceId.IO, IOCommandId.SET_ALL_LEDS_WITH_16_BIT_MASK, {
            run: (payload) => {
                if (payload.length < 2) return { code: SpheroErrorCode.BAD_DATA_LENGTH };
                const mask = (payload[0] << 8) | payload[1];
                const indexes: number[] = [];
                for (let i = 0; i < 16; i++) if (mask & (1 << i)) indexes.push(i);
                if (payload.length !== 2 + indexes.length) return { code: SpheroErrorCode.BAD_DATA_LENGTH };
                indexes.forEach((led, k) => (this.leds[led] = payload[2 + k]));
            },
        });
        return table;
    }

    private drive(speed: number, heading: number, flags: number): void {
        const reverse = (flags & SpheroDriveFlag.REVERSE) !== 0;
        const top = this.motion.options.topSpeed;
        this.motion.setTarget(((reverse ? -speed : speed) / 255) * top, heading + this.aimOffset + (reverse ? 180 : 0));
        this.cancel('driveTimer');
        if (this.driveTimeoutMs > 0 && speed > 0) {
            this.driveTimer = this.clock.setTimeout(
                () => {
                    this.driveTimer = undefined;
                    this.update();
                    this.motion.setTarget(0, this.motion.targetHeading);
                },
                this.driveTimeoutMs,
                MS,
            );
        }
        this.schedulePhysics();
    }

    private goToSleep(): void {
        this.isAwake = false;
        this.motion.setTarget(0, this.motion.targetHeading);
        this.cancel('driveTimer');
        this.stopStreaming();
    }

    private configureStreaming(intervalMs: number, count: number, mask: number): void {
        this.cancel('streamTimer');
        this.masks = { ...this.masks, mask };
        this.checkMaskBits();
        this.streamInterval = intervalMs;
        this.streamCount = count;
        this.streamSent = 0;
        this.streamStart = this.clock.now(MS);
        if (intervalMs > 0 && SpheroSensorLayout.fields(this.masks).length > 0 && this.transport) this.scheduleStream(1);
    }

    private stopStreaming(): void {
        this.cancel('streamTimer');
        this.streamInterval = 0;
        this.streamSent = 0;
    }

    private scheduleStream(k: number): void {
        const due = this.streamStart + k * this.streamInterval;
        this.streamTimer = this.clock.setTimeout(() => this.streamTick(k), due - this.clock.now(MS), MS);
    }

    private streamTick(k: number): void {
        this.streamTimer = undefined;
        if (!this.isAwake || !this.transport || this.streamInterval <= 0) return;
        const fields = SpheroSensorLayout.fields(this.masks);
        if (fields.length > 0) {
            const payload = SpheroSensorLayout.encode(this.sensorSample(), this.masks);
            this.notify(SpheroDeviceId.SENSOR, SensorCommandId.SENSOR_STREAMING_DATA_NOTIFY, payload);
            this.streamSent++;
        }
        if (this.streamCount === 0 || this.streamSent < this.streamCount) this.scheduleStream(k + 1);
    }

    private notify(deviceId: number, commandId: number, payload: Uint8Array): void {
        const packet = new SpheroPacket({
            flags: 0,
            sourceId: deviceId === SpheroDeviceId.POWER ? SpheroTargetId.PRIMARY : SpheroTargetId.SECONDARY,
            deviceId,
            commandId,
            sequence: NOTIFICATION_SEQUENCE,
            payload,
        });
        this.counters.notificationsSent++;
        this.write(SpheroPacketCodec.encode(packet));
    }

    private write(bytes: Uint8Array): void {
        const t = this.transport;
        if (!t || t.closed) {
            this.counters.droppedWrites++;
            return;
        }
        t.write(bytes).catch((e: Error) => {
            this.counters.droppedWrites++;
            this.warn('write-failed', `write to the host failed: ${e.message}`);
        });
    }

    /** Keeps the physics ticking while moving, so wall collisions are reported on time. */
    private schedulePhysics(): void {
        if (!this.arena || this.collisionMethod === SpheroCollisionMethod.NONE || this.physicsTimer !== undefined) return;
        if (!this.motion.moving) return;
        this.physicsTimer = this.clock.setTimeout(
            () => {
                this.physicsTimer = undefined;
                this.update();
                this.schedulePhysics();
            },
            Math.max(this.stepMs, 20),
            MS,
        );
    }

    private integrate(dt: number, timeAtEnd: number): void {
        if (dt <= 0) return;
        const m = this.motion;
        const beforeX = m.x;
        const beforeY = m.y;
        const step = m.step(dt);
        let distance = step.distance;
        const a = this.arena;
        if (a && (m.x < a.minX || m.x > a.maxX || m.y < a.minY || m.y > a.maxY)) {
            const hitX = m.x < a.minX || m.x > a.maxX;
            const hitY = m.y < a.minY || m.y > a.maxY;
            const impactSpeed = m.speed;
            m.x = Math.max(a.minX, Math.min(a.maxX, m.x));
            m.y = Math.max(a.minY, Math.min(a.maxY, m.y));
            distance = Math.sign(distance) * Math.hypot(m.x - beforeX, m.y - beforeY);
            m.halt();
            this.collide(hitX, hitY, impactSpeed, timeAtEnd);
        }
        this.odometry.integrate(distance, step.heading - this.aimOffset, dt);
    }

    private collide(hitX: boolean, hitY: boolean, impactSpeed: number, time: number): void {
        if (this.collisionMethod === SpheroCollisionMethod.NONE || !this.isAwake || time < this.collisionQuietUntil) return;
        this.collisionQuietUntil = time + this.collisionDeadTimeMs;
        const decel = Math.abs(impactSpeed) / 0.05 / 9.80665; // stopped within ~50 ms
        const h = ((this.motion.heading - this.aimOffset) * Math.PI) / 180;
        const collision = new SpheroCollision(
            { x: -decel * Math.sin(h), y: -decel * Math.cos(h), z: 1 },
            hitX,
            hitY,
            { x: Math.round(decel * 100 * Math.abs(Math.sin(h))), y: Math.round(decel * 100 * Math.abs(Math.cos(h))), z: 0 },
            (Math.abs(impactSpeed) / this.motion.options.topSpeed) * 255,
            time - this.startTime,
        );
        if (this.transport) this.notify(SpheroDeviceId.SENSOR, SensorCommandId.COLLISION_DETECTED_NOTIFY, collision.encode());
    }

    private record(): void {
        if (this.recordTruth) this.truth.push(this.sample(this.time));
    }

    private sample(timestamp: number): SpheroGroundTruthSample {
        const m = this.motion;
        return { timestamp, x: m.x, y: m.y, heading: m.heading, yaw: SpheroHeading.toYaw(m.heading), speed: m.speed };
    }

    private checkMaskBits(): void {
        const unknown = SpheroSensorLayout.unknownBits(this.masks);
        if (unknown.mask || unknown.extendedMask) {
            this.warn(
                'unknown-mask-bits',
                `mask bits 0x${unknown.mask.toString(16)}/0x${unknown.extendedMask.toString(16)} are not streamed by a Sphero Mini (ignored)`,
            );
        }
    }

    private cancel(timer: 'streamTimer' | 'driveTimer' | 'physicsTimer'): void {
        if (this[timer] !== undefined) {
            this.clock.clearTimeout(this[timer]);
            this[timer] = undefined;
        }
    }

    private warn(kind: string, message: string): void {
        if (this.warned.has(kind)) return;
        this.warned.add(kind);
        try {
            this.logger('warn', `[SpheroMiniSimulator] ${message} (logged once; further ${kind} problems are only counted)`);
        } catch {
            // a failing logger must not break the simulator
        }
    }
}

/** Quaternion (x, y, z, w) of yaw about z, then pitch about x, then roll about y, in degrees. */
function quaternionFromAttitude(pitchDeg: number, rollDeg: number, yawDeg: number): { x: number; y: number; z: number; w: number } {
    const h = Math.PI / 360; // half-angle, radians per degree
    const cz = Math.cos(yawDeg * h);
    const sz = Math.sin(yawDeg * h);
    const cx = Math.cos(pitchDeg * h);
    const sx = Math.sin(pitchDeg * h);
    const cy = Math.cos(rollDeg * h);
    const sy = Math.sin(rollDeg * h);
    // q = qz * qx * qy
    const w1 = cz * cx;
    const x1 = cz * sx;
    const y1 = sz * sx;
    const z1 = sz * cx;
    return {
        w: w1 * cy - y1 * sy,
        x: x1 * cy - z1 * sy,
        y: w1 * sy + y1 * cy,
        z: z1 * cy + x1 * sy,
    };
}

import { EventEmitter } from 'events';
import { defaultLogger, Logger, TimeService, TimeUnit } from '@openhps/core';
import { SpheroCommand } from '../protocol/SpheroCommand';
import { SpheroCommands, SpheroCollisionOptions } from '../protocol/SpheroCommands';
import { SensorCommandId } from '../protocol/SpheroCommandIds';
import { SpheroCollision } from '../protocol/SpheroCollision';
import { SpheroDeviceId } from '../protocol/SpheroDeviceId';
import { SpheroDriveFlag } from '../protocol/SpheroDriveFlag';
import { SpheroFlag } from '../protocol/SpheroFlag';
import { SpheroLocatorFlag } from '../protocol/SpheroLocatorFlag';
import { SpheroPacket } from '../protocol/SpheroPacket';
import { SpheroPacketCodec } from '../protocol/SpheroPacketCodec';
import { SpheroDecoderStats, SpheroPacketDecoder } from '../protocol/SpheroPacketDecoder';
import { SpheroSensorLayout } from '../protocol/SpheroSensorLayout';
import { SpheroSensorGroup, SpheroSensorMasks, SpheroSensorSample } from '../protocol/SpheroSensorSample';
import { SpheroTransport } from '../transport/SpheroTransport';
import { SpheroTransportClosedError } from '../transport/SpheroTransportClosedError';
import { SpheroHeading } from './SpheroHeading';
import { SpheroResponseError } from './SpheroResponseError';
import type { SpheroSensorStream } from './SpheroSensorStream';
import { SpheroTimeoutError } from './SpheroTimeoutError';

/** The unit this file reads and schedules its clock in. */
const MS = TimeUnit.MILLISECOND;

/** Options of a `SpheroDriver`. Every field is optional. */
export interface SpheroDriverOptions {
    /**
     * Time source for timestamps, timeouts and roll durations: a model's TimeService (or core's
     * `VirtualTimeService` in tests), in any unit; the driver reads and schedules it in ms.
     * Default: a new real-time `TimeService`.
     */
    clock?: TimeService;
    /** Response timeout per command, ms. Default 2000. */
    timeoutMs?: number;
    /** Where problems are logged (once per kind), at level `warn`. Default: core's `defaultLogger` (warnings to the console). */
    logger?: Logger;
    /**
     * Send target ids (0x11 power and API, 0x12 drive, sensor and IO; the split of the
     * protocol's worked examples). Default false: no target ids, as spherov2 (Python) 0.12.1
     * addresses a Mini. The other references differ: pysphero sends 0x12 on drive and sensor
     * commands only, spherov2.js 0x12 on drive and 0x11 on wake, sleep and battery voltage.
     */
    useTargetIds?: boolean;
    /** Source id to put in requests; default none (as in the protocol's worked examples). */
    sourceId?: number;
    /** `roll` re-sends its drive command every this many ms while rolling (0 = never). Default 1000. */
    keepAliveMs?: number;
}

/** Options of `SpheroDriver.send`. */
export interface SpheroSendOptions {
    /** Response timeout, ms; default the driver's `timeoutMs`. */
    timeoutMs?: number;
    /**
     * Request flags. Default REQUESTS_RESPONSE | RESETS_INACTIVITY. Without REQUESTS_RESPONSE the
     * promise resolves once the bytes are written (an error response then only counts as unmatched).
     */
    flags?: number;
}

/** Options of `SpheroDriver.startSensorStreaming`. */
export interface SpheroStreamingOptions {
    /** Interval between samples, ms (1-65535). */
    intervalMs: number;
    /** Sensor groups; default attitude, accelerometer, gyroscope, locator, velocity. */
    sensors?: readonly SpheroSensorGroup[];
    /** Number of samples (0 = until stopped, the default). */
    count?: number;
}

/** Options of `SpheroDriver.roll`. */
export interface SpheroRollOptions {
    /** Extra `SpheroDriveFlag` bits. */
    flags?: number;
    /** Keep-alive period, ms; default the driver's `keepAliveMs`. */
    keepAliveMs?: number;
}

/** A decoded sensor sample, stamped with the driver clock's time of arrival. */
export interface SpheroSensorEvent {
    /** `clock.now()` when the notification arrived, ms. */
    timestamp: number;
    /** The values, in the firmware's units. */
    sample: SpheroSensorSample;
    /** The masks it was decoded with. */
    masks: SpheroSensorMasks;
}

/** A collision, stamped with the driver clock's time of arrival. */
export interface SpheroCollisionEvent {
    /** `clock.now()` when the notification arrived, ms. */
    timestamp: number;
    /** The decoded collision. */
    collision: SpheroCollision;
}

/** Any asynchronous notification, as received. */
export interface SpheroNotificationEvent {
    /** `clock.now()` when it arrived, ms. */
    timestamp: number;
    /** The packet. */
    packet: SpheroPacket;
}

/** A problem the driver handled (also logged once per kind). */
export interface SpheroWarningEvent {
    /** Kind, e.g. `garbage`, `checksum`, `unmatched-response`, `unknown-notification`. */
    kind: string;
    /** Description. */
    message: string;
}

/** Counters of a `SpheroDriver`. */
export interface SpheroDriverStats extends SpheroDecoderStats {
    /** Request packets written. */
    sentPackets: number;
    /** Responses matched to a request. */
    responses: number;
    /** Matched responses with a non-zero error code. */
    errorResponses: number;
    /** Requests that timed out. */
    timeouts: number;
    /** Responses that matched no pending request (late, duplicate or unknown). */
    unmatchedResponses: number;
    /** Notifications received. */
    notifications: number;
    /** Sensor samples emitted. */
    sensorSamples: number;
    /** Sensor notifications that did not fit the streaming masks (dropped). */
    malformedNotifications: number;
    /** Notifications of unknown device/command pairs. */
    unknownNotifications: number;
    /** Packets from the toy that were neither responses nor notifications. */
    unexpectedPackets: number;
    /** Requests rejected because the transport closed. */
    rejectedOnClose: number;
    /** Exceptions thrown by event listeners (caught). */
    listenerErrors: number;
}

interface PendingRequest {
    command: SpheroCommand;
    packet: SpheroPacket;
    timer: unknown;
    resolve: (p: SpheroPacket) => void;
    reject: (e: Error) => void;
}

const DEFAULT_SENSORS: readonly SpheroSensorGroup[] = ['attitude', 'accelerometer', 'gyroscope', 'locator', 'velocity'];

/**
 * Drives a Sphero (Mini) over any `SpheroTransport`: numbers commands, matches responses by
 * (device id, command id, sequence), times them out, and turns notifications into events.
 *
 * Events: `sensor` (`SpheroSensorEvent`), `collision` (`SpheroCollisionEvent`), `notification`
 * (`SpheroNotificationEvent`, every notification), `warning` (`SpheroWarningEvent`) and `close`
 * (`Error | undefined`). It never emits `error`; bad input is counted in `stats`, logged once
 * per kind, and requests fail with typed errors (`SpheroTimeoutError`, `SpheroResponseError`,
 * `SpheroTransportClosedError`).
 *
 * @example
 * const driver = new SpheroDriver(transport, { clock });
 * await driver.wake();
 * driver.on('sensor', ({ timestamp, sample }) => console.log(timestamp, sample.locator));
 * await driver.startSensorStreaming({ intervalMs: 100 });
 * await driver.roll(150, 90, 4200);
 */
export class SpheroDriver extends EventEmitter implements SpheroSensorStream {
    /** The driver's clock. */
    readonly clock: TimeService;
    private readonly transport: SpheroTransport;
    private readonly logger: Logger;
    private readonly timeoutMs: number;
    private readonly useTargetIds: boolean;
    private readonly sourceId?: number;
    private readonly keepAliveMs: number;
    private readonly decoder: SpheroPacketDecoder;
    private readonly pending = new Map<string, PendingRequest>();
    private readonly closeWaiters = new Set<(e: Error) => void>();
    private readonly warned = new Set<string>();
    private readonly counters = {
        sentPackets: 0,
        responses: 0,
        errorResponses: 0,
        timeouts: 0,
        unmatchedResponses: 0,
        notifications: 0,
        sensorSamples: 0,
        malformedNotifications: 0,
        unknownNotifications: 0,
        unexpectedPackets: 0,
        rejectedOnClose: 0,
        listenerErrors: 0,
    };
    private sequence = 0;
    private isClosed = false;
    private closeError?: Error;
    private masks: SpheroSensorMasks = { mask: 0, extendedMask: 0 };
    private heading = 0;

    /**
     * @param transport the link to the toy
     * @param options clock, timeouts, logging
     */
    constructor(transport: SpheroTransport, options: SpheroDriverOptions = {}) {
        super();
        this.transport = transport;
        this.clock = options.clock ?? new TimeService();
        this.logger = options.logger ?? defaultLogger;
        this.timeoutMs = options.timeoutMs ?? 2000;
        this.useTargetIds = options.useTargetIds ?? false;
        this.sourceId = options.sourceId;
        this.keepAliveMs = options.keepAliveMs ?? 1000;
        this.decoder = new SpheroPacketDecoder({
            onInvalid: (problem, detail) => this.warn(problem, `invalid bytes from the toy (${problem}): ${detail}`),
        });
        transport.on('data', this.onData);
        transport.on('close', this.onClose);
        if (transport.closed) this.onClose();
    }

    /** Counters: decoder problems, requests, responses, notifications. */
    get stats(): Readonly<SpheroDriverStats> {
        return { ...this.decoder.stats, ...this.counters };
    }

    /** True once the transport has closed. */
    get closed(): boolean {
        return this.isClosed;
    }

    /** The streaming masks the driver decodes sensor notifications with. */
    get streamingMasks(): Readonly<SpheroSensorMasks> {
        return { ...this.masks };
    }

    /** Number of requests waiting for a response. */
    get pendingRequests(): number {
        return this.pending.size;
    }

    /** The last commanded heading, degrees clockwise from the aim. */
    get lastHeading(): number {
        return this.heading;
    }

    /**
     * Sends a command and resolves with its response.
     * @param command the command (see `SpheroCommands`)
     * @param options timeout and flags
     * @returns the response packet (or the request packet if no response was requested)
     * @throws SpheroTimeoutError, SpheroResponseError, SpheroTransportClosedError
     */
    send(command: SpheroCommand, options: SpheroSendOptions = {}): Promise<SpheroPacket> {
        if (this.isClosed) {
            return Promise.reject(new SpheroTransportClosedError(`cannot send ${command.name}`, this.closeError));
        }
        const cmd = this.useTargetIds ? command : command.withTarget(undefined);
        const flags = options.flags ?? SpheroCommand.DEFAULT_FLAGS;
        const packet = cmd.toPacket(this.nextSequence(cmd), flags, this.sourceId);
        const expectResponse = (flags & SpheroFlag.REQUESTS_RESPONSE) !== 0;
        const bytes = SpheroPacketCodec.encode(packet);
        return new Promise<SpheroPacket>((resolve, reject) => {
            const key = packet.key;
            if (expectResponse) {
                const timeoutMs = options.timeoutMs ?? this.timeoutMs;
                const timer = this.clock.setTimeout(
                    () => {
                        if (this.pending.get(key)?.packet !== packet) return;
                        this.pending.delete(key);
                        this.counters.timeouts++;
                        this.warn('timeout', `no response to ${cmd.name} (seq ${packet.sequence}) within ${timeoutMs} ms`);
                        reject(new SpheroTimeoutError(cmd.name, packet.deviceId, packet.commandId, packet.sequence, timeoutMs));
                    },
                    timeoutMs,
                    MS,
                );
                this.pending.set(key, { command: cmd, packet, timer, resolve, reject });
            }
            this.counters.sentPackets++;
            this.transport.write(bytes).then(
                () => {
                    if (!expectResponse) resolve(packet);
                },
                (err: Error) => {
                    const p = this.pending.get(key);
                    if (p && p.packet === packet) {
                        this.clock.clearTimeout(p.timer);
                        this.pending.delete(key);
                    } else if (expectResponse) return; // already settled (closed or timed out)
                    reject(
                        err instanceof SpheroTransportClosedError ? err : new SpheroTransportClosedError(`writing ${cmd.name} failed`, err),
                    );
                },
            );
        });
    }

    /**
     * Ping: the toy echoes the bytes.
     * @param data bytes to echo
     * @returns the echoed bytes
     */
    async ping(data: ArrayLike<number> = []): Promise<Uint8Array> {
        return (await this.send(SpheroCommands.ping(data))).payload;
    }

    /** Wakes the toy from soft sleep (needed before driving or streaming). */
    async wake(): Promise<void> {
        await this.send(SpheroCommands.wake());
    }

    /** Puts the toy to soft sleep: it stops and stops streaming. */
    async sleep(): Promise<void> {
        await this.send(SpheroCommands.sleep());
    }

    /**
     * Reads the battery voltage.
     * @returns volts
     */
    async getBatteryVoltage(): Promise<number> {
        return SpheroCommands.parseBatteryVoltage((await this.send(SpheroCommands.getBatteryVoltage())).payload);
    }

    /**
     * Drives with a heading until told otherwise.
     * @param speed 0-255 (rounded; 255 is the top speed, 1 m/s for the Mini)
     * @param heading degrees clockwise from the aim (any value; wrapped to 0-359)
     * @param flags `SpheroDriveFlag` bits
     */
    async drive(speed: number, heading: number, flags = 0): Promise<void> {
        const s = Math.round(speed);
        if (!(s >= 0 && s <= 255)) throw new RangeError(`speed must be 0-255, got ${speed}`);
        const h = Math.round(SpheroHeading.wrapDegrees(heading)) % 360;
        this.heading = h;
        await this.send(SpheroCommands.driveWithHeading(s, h, flags));
    }

    /**
     * Rolls at a speed and heading for a duration (on the driver's clock), then stops facing
     * the same heading. While rolling, the command is re-sent every `keepAliveMs`.
     *
     * A negative speed is sent as the REVERSE flag with heading + 180: `roll(-100, 0, t)` sends
     * speed 100, heading 180, REVERSE. This package (driver and simulator) reads REVERSE as "travel
     * along the commanded heading with the back leading", so the toy travels towards heading 180
     * while it faces heading 0: backwards. spherov2 0.12.1 sends the same bytes from
     * `DriveControl.roll_start` and the Edu `set_speed`, but its Edu `roll` flips the heading
     * before `roll_start` flips it back, so it sends heading 0 with REVERSE, which is backwards
     * only under the other reading (REVERSE = motors reversed: face the heading, travel away from
     * it). Real hardware decides which reading holds. To check a Mini, send
     * `8D 0A 16 07 00 64 00 00 01 73 D8` (speed 100, heading 0, REVERSE, no target id) after a
     * wake: under this package's reading it rolls towards heading 0 tail first; under the other it
     * rolls towards heading 180 facing heading 0.
     * @param speed -255 to 255
     * @param heading degrees clockwise from the aim
     * @param durationMs how long to roll, ms
     * @param options extra flags, keep-alive period
     */
    async roll(speed: number, heading: number, durationMs: number, options: SpheroRollOptions = {}): Promise<void> {
        let flags = options.flags ?? 0;
        let s = Math.round(speed);
        let h = heading;
        if (s < 0) {
            s = -s;
            flags |= SpheroDriveFlag.REVERSE;
            h = heading + 180;
        }
        s = Math.min(255, s);
        await this.drive(s, h, flags);
        const keepAlive = options.keepAliveMs ?? this.keepAliveMs;
        const end = this.clock.now(MS) + durationMs;
        let timer: unknown;
        const tick = (): void => {
            timer = undefined;
            if (this.clock.now(MS) + keepAlive < end) timer = this.clock.setTimeout(tick, keepAlive, MS);
            this.drive(s, h, flags).catch((e: Error) => this.warn('keep-alive', `keep-alive drive command failed: ${e.message}`));
        };
        if (keepAlive > 0 && keepAlive < durationMs) timer = this.clock.setTimeout(tick, keepAlive, MS);
        try {
            await this.delay(durationMs);
        } finally {
            if (timer !== undefined) this.clock.clearTimeout(timer);
        }
        await this.drive(0, h, flags);
    }

    /**
     * Stops, keeping a heading.
     * @param heading degrees; default the last commanded heading
     */
    async stop(heading: number = this.heading): Promise<void> {
        await this.drive(0, heading);
    }

    /**
     * Turns in place to a heading (drive with speed 0).
     * @param heading degrees clockwise from the aim
     */
    async setHeading(heading: number): Promise<void> {
        await this.drive(0, heading);
    }

    /** Makes the current heading the new heading 0 (the aim). */
    async resetYaw(): Promise<void> {
        await this.send(SpheroCommands.resetYaw());
        this.heading = 0;
    }

    /** Sets the locator's position to (0, 0). */
    async resetLocator(): Promise<void> {
        await this.send(SpheroCommands.resetLocator());
    }

    /**
     * Sets the locator flags (sensor device 0x18, command 0x17), which spherov2 sends (0) on
     * every start.
     * @param flags `SpheroLocatorFlag` bits (0-255); default NONE
     */
    async setLocatorFlags(flags: number = SpheroLocatorFlag.NONE): Promise<void> {
        await this.send(SpheroCommands.setLocatorFlags(flags));
    }

    /**
     * Sets the main LED colour.
     * @param red 0-255
     * @param green 0-255
     * @param blue 0-255
     */
    async setMainLed(red: number, green: number, blue: number): Promise<void> {
        await this.send(SpheroCommands.setMainLed(red, green, blue));
    }

    /**
     * Sets the back (aiming) LED brightness.
     * @param brightness 0-255
     */
    async setBackLed(brightness: number): Promise<void> {
        await this.send(SpheroCommands.setBackLed(brightness));
    }

    /**
     * Turns stabilisation on or off.
     * @param enabled true for the full control system
     */
    async setStabilization(enabled: boolean): Promise<void> {
        await this.send(SpheroCommands.setStabilization(enabled));
    }

    /**
     * Sets the main streaming mask (raw). Sensor notifications are decoded with it from now on.
     * @param intervalMs interval, ms (0 stops streaming)
     * @param mask `SpheroSensorMask` bits
     * @param count number of samples (0 = until stopped)
     */
    async setSensorStreamingMask(intervalMs: number, mask: number, count = 0): Promise<void> {
        const command = SpheroCommands.setSensorStreamingMask(intervalMs, count, mask);
        this.checkUnknownBits({ mask, extendedMask: 0 });
        const previous = this.masks.mask;
        this.masks = { ...this.masks, mask: mask >>> 0 };
        try {
            await this.send(command);
        } catch (e) {
            this.masks = { ...this.masks, mask: previous };
            throw e;
        }
    }

    /**
     * Sets the extended streaming mask (raw; the Mini's gyroscope).
     * @param extendedMask `SpheroExtendedSensorMask` bits
     */
    async setExtendedSensorStreamingMask(extendedMask: number): Promise<void> {
        const command = SpheroCommands.setExtendedSensorStreamingMask(extendedMask);
        this.checkUnknownBits({ mask: 0, extendedMask });
        const previous = this.masks.extendedMask;
        this.masks = { ...this.masks, extendedMask: extendedMask >>> 0 };
        try {
            await this.send(command);
        } catch (e) {
            this.masks = { ...this.masks, extendedMask: previous };
            throw e;
        }
    }

    /**
     * Starts streaming whole sensor groups: stops streaming, sets the extended mask, then sets
     * the main mask with the interval (the sequence spherov2 uses). Samples arrive as `sensor`
     * events.
     * @param options interval, sensor groups, count
     * @returns the masks in effect
     */
    async startSensorStreaming(options: SpheroStreamingOptions): Promise<SpheroSensorMasks> {
        const sensors = options.sensors ?? DEFAULT_SENSORS;
        const masks = SpheroSensorLayout.masksFor(sensors);
        const count = options.count ?? 0;
        if (!Number.isInteger(options.intervalMs) || options.intervalMs < 1 || options.intervalMs > 0xffff) {
            throw new RangeError(`intervalMs must be an integer 1-65535, got ${options.intervalMs}`);
        }
        await this.setSensorStreamingMask(0, masks.mask, count);
        await this.setExtendedSensorStreamingMask(masks.extendedMask);
        await this.setSensorStreamingMask(options.intervalMs, masks.mask, count);
        return masks;
    }

    /** Stops sensor streaming and clears both masks. */
    async stopSensorStreaming(): Promise<void> {
        await this.setSensorStreamingMask(0, 0, 0);
        await this.setExtendedSensorStreamingMask(0);
    }

    /**
     * Configures collision detection; collisions arrive as `collision` events.
     * @param options method, thresholds, dead time
     */
    async configureCollisionDetection(options: SpheroCollisionOptions = {}): Promise<void> {
        await this.send(SpheroCommands.configureCollisionDetection(options));
    }

    /**
     * Waits on the driver's clock; rejects with `SpheroTransportClosedError` if the transport
     * closes first.
     * @param ms how long, ms
     */
    delay(ms: number): Promise<void> {
        if (this.isClosed) return Promise.reject(new SpheroTransportClosedError('delay interrupted', this.closeError));
        return new Promise<void>((resolve, reject) => {
            const onClose = (e: Error): void => {
                this.clock.clearTimeout(timer);
                reject(e);
            };
            const timer = this.clock.setTimeout(
                () => {
                    this.closeWaiters.delete(onClose);
                    resolve();
                },
                ms,
                MS,
            );
            this.closeWaiters.add(onClose);
        });
    }

    /** Closes the transport; pending requests are rejected with `SpheroTransportClosedError`. */
    async close(): Promise<void> {
        if (!this.isClosed) await this.transport.close();
        this.onClose();
    }

    /** Subscribes to sensor samples. */
    on(event: 'sensor', listener: (event: SpheroSensorEvent) => void): this;
    /** Subscribes to collisions. */
    on(event: 'collision', listener: (event: SpheroCollisionEvent) => void): this;
    /** Subscribes to every notification. */
    on(event: 'notification', listener: (event: SpheroNotificationEvent) => void): this;
    /** Subscribes to handled problems. */
    on(event: 'warning', listener: (event: SpheroWarningEvent) => void): this;
    /** Subscribes to the end of the transport. */
    on(event: 'close', listener: (error?: Error) => void): this;
    /**
     * Subscribes to an event.
     * @param event event name
     * @param listener listener
     * @returns this
     */
    on(event: string | symbol, listener: (...args: any[]) => void): this {
        return super.on(event, listener);
    }

    private readonly onData = (bytes: Uint8Array): void => {
        for (const packet of this.decoder.push(bytes)) this.handlePacket(packet);
    };

    private readonly onClose = (error?: Error): void => {
        if (this.isClosed) return;
        this.isClosed = true;
        this.closeError = error;
        this.transport.off('data', this.onData);
        this.transport.off('close', this.onClose);
        const pending = [...this.pending.values()];
        this.pending.clear();
        for (const p of pending) {
            this.clock.clearTimeout(p.timer);
            this.counters.rejectedOnClose++;
            p.reject(new SpheroTransportClosedError(`${p.command.name} (seq ${p.packet.sequence}) interrupted: transport closed`, error));
        }
        if (pending.length > 0) this.warn('closed-with-pending', `transport closed with ${pending.length} pending request(s)`);
        const waiters = [...this.closeWaiters];
        this.closeWaiters.clear();
        for (const w of waiters) w(new SpheroTransportClosedError('delay interrupted: transport closed', error));
        this.safeEmit('close', error);
    };

    private handlePacket(packet: SpheroPacket): void {
        if (packet.isResponse) {
            const p = this.pending.get(packet.key);
            if (!p) {
                this.counters.unmatchedResponses++;
                this.warn('unmatched-response', `response matches no pending request: ${packet.toString()}`);
                return;
            }
            this.pending.delete(packet.key);
            this.clock.clearTimeout(p.timer);
            this.counters.responses++;
            if (packet.errorCode) {
                this.counters.errorResponses++;
                p.reject(new SpheroResponseError(p.command.name, packet.deviceId, packet.commandId, packet.errorCode));
            } else p.resolve(packet);
            return;
        }
        if (!packet.isNotification) {
            this.counters.unexpectedPackets++;
            this.warn('unexpected-packet', `packet from the toy is neither a response nor a notification: ${packet.toString()}`);
            return;
        }
        this.counters.notifications++;
        const timestamp = this.clock.now(MS);
        this.safeEmit('notification', { timestamp, packet } as SpheroNotificationEvent);
        if (packet.deviceId === SpheroDeviceId.SENSOR && packet.commandId === SensorCommandId.SENSOR_STREAMING_DATA_NOTIFY) {
            let sample: SpheroSensorSample;
            try {
                sample = SpheroSensorLayout.decode(packet.payload, this.masks);
            } catch (e) {
                this.counters.malformedNotifications++;
                this.warn('malformed-notification', `sensor notification dropped: ${(e as Error).message}`);
                return;
            }
            this.counters.sensorSamples++;
            this.safeEmit('sensor', { timestamp, sample, masks: { ...this.masks } } as SpheroSensorEvent);
        } else if (packet.deviceId === SpheroDeviceId.SENSOR && packet.commandId === SensorCommandId.COLLISION_DETECTED_NOTIFY) {
            let collision: SpheroCollision;
            try {
                collision = SpheroCollision.decode(packet.payload);
            } catch (e) {
                this.counters.malformedNotifications++;
                this.warn('malformed-notification', `collision notification dropped: ${(e as Error).message}`);
                return;
            }
            this.safeEmit('collision', { timestamp, collision } as SpheroCollisionEvent);
        } else {
            this.counters.unknownNotifications++;
            this.warn('unknown-notification', `unhandled notification: ${packet.toString()}`);
        }
    }

    private nextSequence(command: SpheroCommand): number {
        for (let i = 0; i < 255; i++) {
            const seq = this.sequence;
            this.sequence = (this.sequence + 1) % 255;
            if (!this.pending.has(SpheroPacket.key(command.deviceId, command.commandId, seq))) return seq;
        }
        throw new RangeError(`255 ${command.name} requests are already pending`);
    }

    private checkUnknownBits(masks: SpheroSensorMasks): void {
        const unknown = SpheroSensorLayout.unknownBits(masks);
        if (unknown.mask || unknown.extendedMask) {
            this.warn(
                'unknown-mask-bits',
                `streaming mask bits 0x${unknown.mask.toString(16)}/0x${unknown.extendedMask.toString(16)} are not streamed by the Sphero Mini and are ignored (its gyroscope is in the extended mask)`,
            );
        }
    }

    private warn(kind: string, message: string): void {
        if (!this.warned.has(kind)) {
            this.warned.add(kind);
            try {
                this.logger('warn', `[SpheroDriver] ${message} (logged once; further ${kind} problems are only counted)`);
            } catch {
                // a failing logger must not break the driver
            }
        }
        this.safeEmit('warning', { kind, message } as SpheroWarningEvent);
    }

    private safeEmit(event: string, arg: unknown): void {
        try {
            this.emit(event, arg);
        } catch (e) {
            this.counters.listenerErrors++;
            if (event !== 'warning') this.warn('listener-error', `a '${event}' listener threw: ${(e as Error).message}`);
        }
    }
}

import { Logger, VirtualTimeService } from '@openhps/core';
import {
    InProcessTransport,
    SerialTransport,
    SimulatedSerialBinding,
    SpheroDriver,
    SpheroDriverOptions,
    SpheroMiniSimulator,
    SpheroMiniSimulatorOptions,
    SpheroTransport,
} from '../src';

/** A logger that keeps its messages (and keeps test output quiet). */
export type CollectingLogger = Logger & { readonly messages: string[] };

/** A new {@link CollectingLogger}. */
export function collectingLogger(): CollectingLogger {
    const messages: string[] = [];
    return Object.assign((_level: string, message: string) => void messages.push(message), { messages });
}

export interface Rig {
    kind: string;
    clock: VirtualTimeService;
    sim: SpheroMiniSimulator;
    driver: SpheroDriver;
    host: SpheroTransport;
    driverLog: CollectingLogger;
    simLog: CollectingLogger;
    link?: SimulatedSerialBinding;
    toy?: InProcessTransport;
}

export interface RigOptions {
    sim?: SpheroMiniSimulatorOptions;
    driver?: SpheroDriverOptions;
}

export async function inProcessRig(options: RigOptions = {}): Promise<Rig> {
    const clock = new VirtualTimeService();
    const simLog = collectingLogger();
    const driverLog = collectingLogger();
    const [host, toy] = InProcessTransport.pair();
    const sim = new SpheroMiniSimulator({ clock, logger: simLog, ...options.sim });
    sim.attach(toy);
    const driver = new SpheroDriver(host, { clock, logger: driverLog, ...options.driver });
    return { kind: 'in-process pair', clock, sim, driver, host, driverLog, simLog, toy };
}

export async function serialRig(options: RigOptions = {}): Promise<Rig> {
    const clock = new VirtualTimeService();
    const simLog = collectingLogger();
    const driverLog = collectingLogger();
    const link = new SimulatedSerialBinding();
    const sim = new SpheroMiniSimulator({ clock, logger: simLog, ...options.sim });
    sim.attach(link.device);
    const host = await SerialTransport.open({ path: link.path, binding: link.binding });
    const driver = new SpheroDriver(host, { clock, logger: driverLog, ...options.driver });
    return { kind: 'mock serial binding', clock, sim, driver, host, driverLog, simLog, link };
}

export const rigs: Array<[string, (o?: RigOptions) => Promise<Rig>]> = [
    ['in-process pair', inProcessRig],
    ['mock serial binding', serialRig],
];

/** Runs `promise` to completion while advancing virtual time in steps. */
export async function runFor<T>(clock: VirtualTimeService, promise: Promise<T>, maxMs = 60000, stepMs = 50): Promise<T> {
    let done = false;
    let value: T | undefined;
    let error: unknown;
    let failed = false;
    promise.then(
        (v) => {
            done = true;
            value = v;
        },
        (e) => {
            done = true;
            failed = true;
            error = e;
        },
    );
    await clock.whenIdle();
    for (let t = 0; !done && t < maxMs; t += stepMs) await clock.advance(stepMs);
    if (!done) throw new Error(`still pending after ${maxMs} ms of virtual time`);
    if (failed) throw error;
    return value as T;
}

/** Waits two turns of the event loop: queued promise callbacks, `nextTick`s and immediate I/O run. */
export async function settle(): Promise<void> {
    for (let i = 0; i < 2; i++) await new Promise<void>((resolve) => setImmediate(resolve));
}

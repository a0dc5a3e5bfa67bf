import { Service } from './Service';
import { TimeUnit } from '../units';
import { InvalidValueError } from '../utils/errors';

/** A source of the current time, in the unit of the {@link TimeService} that uses it. */
export type Clock = () => number;

/** Something that runs callbacks later. Delays are in the unit of its TimeService. */
export interface Scheduler {
    /** Run `callback` after `delay` (in the time service unit). Returns a handle for clearTimeout. */
    setTimeout(callback: () => void, delay: number): unknown;
    /** Cancel a callback scheduled with setTimeout. */
    clearTimeout(handle: unknown): void;
}

/** Options of a {@link TimeService}. */
export interface TimeServiceOptions {
    /** The clock, returning integers in `unit`. Default: `Date.now` (milliseconds). */
    clock?: Clock;
    /** The unit of the clock's timestamps. Default: TimeUnit.MILLISECOND. */
    unit?: TimeUnit;
    /** The scheduler. Default: the host's setTimeout (delays converted to milliseconds). */
    scheduler?: Scheduler;
}

const GLOBAL_KEY = Symbol.for('@openhps/core/TimeService.default');

/**
 * The single source of time of a model. Nodes never call `Date.now()` or `setTimeout`
 * themselves: they ask the model's TimeService, so a model can run on a virtual clock
 * ({@link VirtualTimeService}) faster than real time and deterministically.
 *
 * Timestamps are integers in {@link TimeService.unit} (milliseconds unless another clock is given).
 *
 * @example
 * ```ts
 * const micro = TimeService.microtime();   // opt-in microsecond clock (needs `microtime`)
 * ModelBuilder.create().addService(micro)...
 * const t = model.timeService.now();
 * model.timeService.setTimeout(() => {}, 10, TimeUnit.MILLISECOND);
 * ```
 */
export class TimeService extends Service {
    protected clock: Clock;
    protected scheduler: Scheduler;
    /** The unit of every timestamp this service returns. */
    public readonly unit: TimeUnit;

    /**
     * @param optionsOrClock the options, or a clock function as upstream's `new TimeService(fn, unit)` takes it
     * @param unit the clock's unit when a clock function is given (default milliseconds)
     * @throws InvalidValueError for a clock that is not a function
     *
     * @example
     * ```ts
     * new TimeService(() => performance.now() * 1000, TimeUnit.MICROSECOND);
     * new TimeService({ clock: () => Date.now() });
     * ```
     */
    constructor(optionsOrClock: TimeServiceOptions | Clock = {}, unit?: TimeUnit) {
        super();
        const options: TimeServiceOptions = typeof optionsOrClock === 'function' ? { clock: optionsOrClock, unit } : optionsOrClock;
        if (typeof (options.clock ?? Date.now) !== 'function') throw new InvalidValueError('TimeService: the clock must be a function');
        this.unit = options.unit ?? TimeUnit.MILLISECOND;
        this.clock = options.clock ?? (() => Date.now());
        if (options.scheduler) {
            this.scheduler = options.scheduler;
        } else {
            const toMs = (d: number) => this.unit.convert(d, TimeUnit.MILLISECOND);
            this.scheduler = {
                setTimeout: (cb, delay) => setTimeout(cb, Math.max(0, toMs(delay))),
                clearTimeout: (h) => clearTimeout(h as any),
            };
        }
    }

    /**
     * A real-time service with microsecond timestamps from the optional `microtime` package.
     * Throws an error that says how to install it when the package is missing.
     */
    public static microtime(): TimeService {
        let microtime: { now(): number };
        try {
            microtime = require('microtime');
        } catch (e) {
            throw new InvalidValueError('TimeService.microtime() needs the optional package "microtime" (npm install microtime)', e);
        }
        return new TimeService({ clock: () => microtime.now(), unit: TimeUnit.MICROSECOND });
    }

    /** The current time in {@link unit}. */
    public now(): number {
        return this.clock();
    }

    /**
     * Convert a duration to this service's unit.
     * @param value duration
     * @param unit unit of the duration (default: this service's unit)
     */
    public toUnit(value: number, unit?: TimeUnit): number {
        return unit === undefined || unit === this.unit ? value : unit.convert(value, this.unit);
    }

    /** Run `callback` after `delay` (in `unit`, default this service's unit). */
    public setTimeout(callback: () => void, delay: number, unit?: TimeUnit): unknown {
        if (!Number.isFinite(delay)) throw new InvalidValueError(`Invalid delay ${delay}`);
        return this.scheduler.setTimeout(callback, this.toUnit(delay, unit));
    }

    /** Cancel a scheduled callback. */
    public clearTimeout(handle: unknown): void {
        this.scheduler.clearTimeout(handle);
    }

    /** Run `callback` every `interval`; returns a function that stops it. */
    public setInterval(callback: () => void, interval: number, unit?: TimeUnit): () => void {
        const delay = this.toUnit(interval, unit);
        if (!(delay > 0)) throw new InvalidValueError(`Invalid interval ${interval}`);
        let handle: unknown;
        let stopped = false;
        const start = this.now();
        let n = 0;
        const tick = () => {
            if (stopped) return;
            n++;
            // schedule against the start time so intervals do not drift
            handle = this.scheduler.setTimeout(tick, Math.max(0, start + (n + 1) * delay - this.now()));
            callback();
        };
        handle = this.scheduler.setTimeout(tick, delay);
        return () => {
            stopped = true;
            this.scheduler.clearTimeout(handle);
        };
    }

    /**
     * Resolve once every task this service knows of is done. The real-time service has nothing to
     * wait for; {@link VirtualTimeService} overrides this.
     */
    public async whenIdle(): Promise<void> {
        return;
    }

    /** The process-wide default time service (the one of the last built model, or a real ms clock). */
    public static get default(): TimeService {
        const g = globalThis as any;
        if (!g[GLOBAL_KEY]) g[GLOBAL_KEY] = new TimeService();
        return g[GLOBAL_KEY];
    }

    public static set default(service: TimeService) {
        (globalThis as any)[GLOBAL_KEY] = service;
    }

    /** The current time of the default time service. Used where no model is at hand (new frames). */
    public static now(): number {
        return TimeService.default.now();
    }
}

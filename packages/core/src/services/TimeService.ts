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

/** Where the current and the fallback time service live (one per process, also across CJS/ESM builds). */
interface Ambient {
    /** The time service of the model whose node is running right now. */
    current?: TimeService;
    /** The clock for code outside any model: a real-time ms clock unless set explicitly. */
    fallback?: TimeService;
}
const AMBIENT_KEY = Symbol.for('@openhps/core/TimeService.ambient');
const ambient: Ambient = ((globalThis as any)[AMBIENT_KEY] ??= {});

/** Run a timer callback with `service` as the current time service (no closure per timer). */
function runTimer(service: TimeService, callback: () => void): void {
    const previous = ambient.current;
    ambient.current = service;
    try {
        callback();
    } finally {
        ambient.current = previous;
    }
}

/**
 * The single source of time of a model. Nodes never call `Date.now()` or `setTimeout`
 * themselves: they ask the model's TimeService, so a model can run on a virtual clock
 * ({@link VirtualTimeService}) faster than real time and deterministically.
 *
 * Timestamps are integers in {@link TimeService.unit} (milliseconds unless another clock is given).
 *
 * Time belongs to a model: while a node of a model handles a push or a pull, and while a timer
 * of a time service runs, that service is {@link TimeService.current}, and frames, objects and
 * positions created there take their timestamps from it. A timestamp that is not given stays
 * unset until the frame enters a node (the node's model stamps it) or until it is first read
 * (then the current service, or outside any model the {@link TimeService.default} real-time
 * clock, gives it). Building a model never changes the default, so two models on different
 * clocks in one process never stamp each other's frames.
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
            const scheduler = options.scheduler;
            this.scheduler = {
                setTimeout: (cb, delay) => scheduler.setTimeout(() => runTimer(this, cb), delay),
                clearTimeout: (h) => scheduler.clearTimeout(h),
            };
        } else {
            const toMs = (d: number) => this.unit.convert(d, TimeUnit.MILLISECOND);
            this.scheduler = {
                setTimeout: (cb, delay) => setTimeout(runTimer, Math.max(0, toMs(delay)), this, cb),
                clearTimeout: (h) => clearTimeout(h as any),
            };
        }
    }

    /**
     * Run `fn` with this service as {@link TimeService.current}: what it creates without a
     * timestamp is stamped with this service's time.
     *
     * @example
     * ```ts
     * const frame = model.timeService.run(() => new DataFrame()); // stamped with the model's time
     * ```
     */
    public run<T>(fn: () => T): T {
        const previous = ambient.current;
        ambient.current = this;
        try {
            return fn();
        } finally {
            ambient.current = previous;
        }
    }

    /**
     * The time service of the model whose node is running right now (during the synchronous part
     * of a push, a pull or a timer callback), or undefined outside any model.
     */
    public static get current(): TimeService | undefined {
        return ambient.current;
    }

    /**
     * The time of {@link TimeService.current}, or undefined outside any model. Constructors use it:
     * what is created while a model runs takes that model's time at once, anything else stays
     * unstamped until a model handles it.
     */
    public static currentTime(): number | undefined {
        const current = ambient.current;
        return current === undefined ? undefined : current.now();
    }

    /**
     * @internal Make `service` the current time service (nodes do this around a push).
     * @returns the previous one, to give back to {@link TimeService.leave}
     */
    public static enter(service: TimeService | undefined): TimeService | undefined {
        const previous = ambient.current;
        if (service !== undefined) ambient.current = service;
        return previous;
    }

    /** @internal Restore the time service that {@link TimeService.enter} returned. */
    public static leave(previous: TimeService | undefined): void {
        ambient.current = previous;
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

    /**
     * The current time.
     * @param unit the unit to return it in (default this service's {@link unit})
     */
    public now(unit?: TimeUnit): number {
        const time = this.clock();
        return unit === undefined || unit === this.unit ? time : this.unit.convert(time, unit);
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

    /**
     * The clock for code outside any model: a real-time millisecond service. Building a model
     * does not change it (time belongs to a model); set it only to give code that runs outside
     * every model an explicit clock.
     */
    public static get default(): TimeService {
        return (ambient.fallback ??= new TimeService());
    }

    public static set default(service: TimeService) {
        ambient.fallback = service;
    }

    /** The time of {@link TimeService.current}, or outside any model of {@link TimeService.default}. */
    public static now(): number {
        return (ambient.current ?? TimeService.default).now();
    }
}

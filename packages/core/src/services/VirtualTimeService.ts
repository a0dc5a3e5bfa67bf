import { TimeService } from './TimeService';
import { TimeUnit } from '../units';
import { InvalidValueError } from '../utils/errors';
import { nextMacrotask } from '../utils/macrotask';

interface Timer {
    id: number;
    at: number;
    callback: () => void;
}

/** Something whose pending work the virtual clock waits for before it advances. */
export interface ActivityTracker {
    /** Number of tasks still running (pushes, pulls, worker calls). */
    pendingCount(): number;
}

/** Options of a {@link VirtualTimeService}. */
export interface VirtualTimeServiceOptions {
    /** Start time, in `unit`. Default 0. */
    start?: number;
    /** Unit of the virtual timestamps. Default milliseconds. */
    unit?: TimeUnit;
}

/**
 * A time service on virtual time: `now()` only moves when you call {@link advance} (or
 * {@link runUntil}). Timers run in time order, and before each jump the service waits until the
 * graph is idle, so a simulated minute runs in milliseconds with an exact, repeatable outcome.
 * While a timer runs, this service is {@link TimeService.current}: what the timer creates is
 * stamped with virtual time. Other models in the process keep their own clocks.
 *
 * @example
 * ```ts
 * const time = new VirtualTimeService();
 * const model = await ModelBuilder.create().addService(time).from(...).to().build();
 * await time.advance(1000); // one virtual second, every timer on the way fired in order
 * ```
 */
export class VirtualTimeService extends TimeService {
    private _now: number;
    private _timers: Timer[] = [];
    private _nextId = 1;
    private _trackers: Set<ActivityTracker> = new Set();

    constructor(options: VirtualTimeServiceOptions = {}) {
        const unit = options.unit ?? TimeUnit.MILLISECOND;
        // eslint-disable-next-line prefer-const -- assigned right after super(), which must come first
        let self: VirtualTimeService;
        super({
            unit,
            clock: () => self._now,
            scheduler: {
                setTimeout: (cb, delay) => self._schedule(cb, delay),
                clearTimeout: (h) => self._cancel(h as number),
            },
        });
        // eslint-disable-next-line @typescript-eslint/no-this-alias
        self = this;
        this._now = options.start ?? 0;
        // timers run as this service's (runUntil makes it the current one), without a wrapper each
        this.scheduler = { setTimeout: (cb, delay) => self._schedule(cb, delay), clearTimeout: (h) => self._cancel(h as number) };
    }

    /** Register something (a model, a worker pool) whose pending work must finish before time moves. */
    public track(tracker: ActivityTracker): void {
        this._trackers.add(tracker);
    }

    /** Stop tracking. */
    public untrack(tracker: ActivityTracker): void {
        this._trackers.delete(tracker);
    }

    /** Number of timers waiting to run. */
    public get pendingTimers(): number {
        return this._timers.length;
    }

    private _schedule(callback: () => void, delay: number): number {
        const id = this._nextId++;
        const timer: Timer = { id, at: this._now + Math.max(0, delay), callback };
        // keep timers sorted by time, then by insertion order (stable)
        let i = this._timers.length;
        while (i > 0 && this._timers[i - 1].at > timer.at) i--;
        this._timers.splice(i, 0, timer);
        return id;
    }

    private _cancel(id: number): void {
        const i = this._timers.findIndex((t) => t.id === id);
        if (i >= 0) this._timers.splice(i, 1);
    }

    private _busy(): boolean {
        for (const t of this._trackers) if (t.pendingCount() > 0) return true;
        return false;
    }

    /** Resolve when no tracked work is pending and every microtask and immediate has run. */
    public async whenIdle(): Promise<void> {
        // a macrotask turn lets every chained promise settle; repeat while work is pending
        do {
            await nextMacrotask();
        } while (this._busy());
    }

    /** Set the time directly (only forwards). Timers due on the way do not run: use advance for that. */
    public setTime(time: number): void {
        if (time < this._now) throw new InvalidValueError(`Virtual time cannot go back (${time} < ${this._now})`);
        this._now = time;
    }

    /**
     * Move time forward by `duration` (in `unit`, default this service's unit), running every
     * timer that falls due on the way, in order, each after the graph went idle.
     * With `{ idle: false }` it does not wait for the graph between timers: use it to test a
     * producer against a consumer that is blocked on purpose (it would never go idle).
     */
    public async advance(duration: number, unit?: TimeUnit, options: { idle?: boolean } = {}): Promise<void> {
        const d = this.toUnit(duration, unit);
        if (!(d >= 0)) throw new InvalidValueError(`Invalid duration ${duration}`);
        await this.runUntil(this._now + d, options);
    }

    /** Run timers until the virtual time reaches `time` (absolute, in this service's unit). */
    public async runUntil(time: number, options: { idle?: boolean } = {}): Promise<void> {
        const settle = () => (options.idle === false ? nextMacrotask() : this.whenIdle());
        await settle();
        while (this._timers.length > 0 && this._timers[0].at <= time) {
            const timer = this._timers.shift()!;
            if (timer.at > this._now) this._now = timer.at;
            const previous = TimeService.enter(this);
            try {
                timer.callback();
            } finally {
                TimeService.leave(previous);
            }
            await settle();
        }
        if (time > this._now) this._now = time;
    }

    /** Run timers until none are left, or `limit` (absolute time) is reached. */
    public async runAll(limit = Number.MAX_SAFE_INTEGER): Promise<void> {
        await this.runUntil(limit);
    }
}

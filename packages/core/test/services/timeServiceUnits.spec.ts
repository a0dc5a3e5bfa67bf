import { expect } from 'chai';
import FakeTimers from '@sinonjs/fake-timers';
import Module from 'module';
import { TimeService, VirtualTimeService, TimeUnit, InvalidValueError, Scheduler } from '../../src';

/** A scheduler that only records: the test runs each callback when it likes; clearTimeout only records too. */
function manualScheduler() {
    const calls: Array<{ cb: () => void; delay: number }> = [];
    const cleared: unknown[] = [];
    const scheduler: Scheduler = {
        setTimeout: (cb, delay) => {
            calls.push({ cb, delay });
            return calls.length; // handle: 1, 2, ...
        },
        clearTimeout: (h) => {
            cleared.push(h);
        },
    };
    return { calls, cleared, scheduler };
}

describe('TimeService: clock, units and schedulers', () => {
    it('takes a clock function and its unit as upstream did, or options', () => {
        const micro = new TimeService(() => 5, TimeUnit.MICROSECOND);
        expect(micro.unit).to.equal(TimeUnit.MICROSECOND);
        expect(micro.now()).to.equal(5);
        const ms = new TimeService(() => 6);
        expect(ms.unit).to.equal(TimeUnit.MILLISECOND);
        expect(ms.now()).to.equal(6);
        const opts = new TimeService({ clock: () => 7, unit: TimeUnit.SECOND });
        expect(opts.unit).to.equal(TimeUnit.SECOND);
        expect(opts.now()).to.equal(7);
    });

    it('refuses a clock that is not a function', () => {
        expect(() => new TimeService({ clock: 5 as any })).to.throw(InvalidValueError, 'TimeService: the clock must be a function');
    });

    it('now(unit) and toUnit convert only when another unit is asked for', () => {
        const svc = new TimeService({ clock: () => 1500, unit: TimeUnit.MILLISECOND });
        expect(svc.now()).to.equal(1500);
        expect(svc.now(TimeUnit.MILLISECOND)).to.equal(1500);
        expect(svc.now(TimeUnit.SECOND)).to.equal(1.5);
        expect(svc.toUnit(5)).to.equal(5);
        expect(svc.toUnit(5, TimeUnit.MILLISECOND)).to.equal(5);
        expect(svc.toUnit(2, TimeUnit.SECOND)).to.equal(2000);
    });

    it('a given scheduler gets delays in the service unit; its timers run with the service as current', () => {
        const { calls, cleared, scheduler } = manualScheduler();
        const svc = new TimeService({ clock: () => 42, unit: TimeUnit.SECOND, scheduler });
        const other = new TimeService({ clock: () => 1 });
        const seen: Array<TimeService | undefined> = [];
        const handle = svc.setTimeout(() => seen.push(TimeService.current), 1500, TimeUnit.MILLISECOND);
        expect(handle).to.equal(1);
        expect(calls.map((c) => c.delay)).to.deep.equal([1.5]);
        other.run(() => {
            calls[0].cb();
            // the timer's service was current only while it ran
            expect(TimeService.current).to.equal(other);
        });
        expect(seen.length).to.equal(1);
        expect(seen[0]).to.equal(svc);
        expect(TimeService.current).to.equal(undefined);
        svc.clearTimeout(handle);
        expect(cleared).to.deep.equal([1]);
        // a throwing timer gives the previous current service back too
        svc.setTimeout(() => {
            throw new Error('boom');
        }, 0);
        expect(() => calls[1].cb()).to.throw('boom');
        expect(TimeService.current).to.equal(undefined);
    });

    it("the default scheduler is the host's setTimeout, in milliseconds", () => {
        const clock = FakeTimers.install({ toFake: ['setTimeout', 'clearTimeout'], now: 0 });
        try {
            const svc = new TimeService({ clock: () => 7, unit: TimeUnit.SECOND });
            const seen: Array<TimeService | undefined> = [];
            svc.setTimeout(() => seen.push(TimeService.current), 2); // 2 s
            clock.tick(1999);
            expect(seen.length).to.equal(0);
            clock.tick(1);
            expect(seen.length).to.equal(1);
            expect(seen[0]).to.equal(svc);
            expect(TimeService.current).to.equal(undefined);
            // cancelled
            const h = svc.setTimeout(() => seen.push(undefined), 500, TimeUnit.MILLISECOND);
            svc.clearTimeout(h);
            clock.tick(1000);
            expect(seen.length).to.equal(1);
            // a negative delay is no delay
            let late = 0;
            svc.setTimeout(() => late++, -5);
            clock.tick(0);
            expect(late).to.equal(1);
        } finally {
            clock.uninstall();
        }
    });

    it('refuses a delay that is not finite', () => {
        const svc = new VirtualTimeService();
        expect(() => svc.setTimeout(() => undefined, NaN)).to.throw(InvalidValueError, 'Invalid delay NaN');
        expect(() => svc.setTimeout(() => undefined, Infinity)).to.throw(InvalidValueError, 'Invalid delay Infinity');
        expect(svc.pendingTimers).to.equal(0);
    });

    it('current is the service inside run(), undefined outside', () => {
        const svc = new TimeService({ clock: () => 3 });
        expect(TimeService.current).to.equal(undefined);
        expect(svc.run(() => TimeService.current)).to.equal(svc);
        expect(svc.run(() => TimeService.currentTime())).to.equal(3);
        expect(TimeService.currentTime()).to.equal(undefined);
    });

    it('the default (outside any model) can be set, and TimeService.now() reads it', () => {
        const saved = TimeService.default;
        const fixed = new TimeService({ clock: () => 123 });
        try {
            TimeService.default = fixed;
            expect(TimeService.default).to.equal(fixed);
            expect(TimeService.now()).to.equal(123);
        } finally {
            TimeService.default = saved;
        }
        expect(TimeService.default).to.equal(saved);
    });

    it('the real-time service has nothing to wait for', async () => {
        expect(await new TimeService().whenIdle()).to.equal(undefined);
    });

    it('microtime() is a microsecond wall clock (where the optional package loads)', () => {
        try {
            require('microtime');
        } catch {
            // an optional dependency: where it did not install, the error path is what runs
            expect(() => TimeService.microtime()).to.throw(InvalidValueError, 'needs the optional package "microtime"');
            return;
        }
        const before = Date.now() * 1000;
        const svc = TimeService.microtime();
        expect(svc.unit).to.equal(TimeUnit.MICROSECOND);
        const t = svc.now();
        expect(t).to.be.at.least(before - 1000);
        expect(t).to.be.at.most(Date.now() * 1000 + 1000);
    });

    it('microtime() without the package says how to install it', () => {
        const m = Module as any;
        const load = m._load;
        m._load = function (request: string, ...rest: unknown[]) {
            if (request === 'microtime') throw new Error("Cannot find module 'microtime'");
            return load.call(this, request, ...rest);
        };
        try {
            expect(() => TimeService.microtime()).to.throw(
                InvalidValueError,
                'TimeService.microtime() needs the optional package "microtime" (npm install microtime)',
            );
        } finally {
            m._load = load;
        }
    });
});

describe('TimeService.setInterval', () => {
    it('ticks every interval on virtual time (in the unit given) until stopped', async () => {
        const time = new VirtualTimeService();
        const ticks: number[] = [];
        const stop = time.setInterval(() => ticks.push(time.now()), 1, TimeUnit.SECOND);
        await time.advance(3500);
        expect(ticks).to.deep.equal([1000, 2000, 3000]);
        stop();
        expect(time.pendingTimers).to.equal(0);
        await time.advance(2000);
        expect(ticks).to.deep.equal([1000, 2000, 3000]);
    });

    it('schedules against the start time, so a late tick does not shift the next ones', () => {
        let now = 0;
        const { calls, cleared, scheduler } = manualScheduler();
        const svc = new TimeService({ clock: () => now, scheduler });
        const ticks: number[] = [];
        const stop = svc.setInterval(() => ticks.push(now), 100);
        expect(calls.map((c) => c.delay)).to.deep.equal([100]);
        now = 100;
        calls[0].cb();
        expect(calls[1].delay).to.equal(100); // next at 200
        now = 250; // 50 late
        calls[1].cb();
        expect(calls[2].delay).to.equal(50); // next at 300
        now = 420; // later than the next slot
        calls[2].cb();
        expect(calls[3].delay).to.equal(0); // the slot at 400 is due now
        expect(ticks).to.deep.equal([100, 250, 420]);
        stop();
        expect(cleared).to.deep.equal([4]);
        // even when the scheduler cannot cancel, a stopped interval does not tick
        calls[3].cb();
        expect(ticks).to.deep.equal([100, 250, 420]);
        expect(calls.length).to.equal(4);
    });

    it('refuses an interval that is not positive', () => {
        const time = new VirtualTimeService();
        expect(() => time.setInterval(() => undefined, 0)).to.throw(InvalidValueError, 'Invalid interval 0');
        expect(() => time.setInterval(() => undefined, -1)).to.throw(InvalidValueError, 'Invalid interval -1');
        expect(() => time.setInterval(() => undefined, NaN)).to.throw(InvalidValueError, 'Invalid interval NaN');
        expect(time.pendingTimers).to.equal(0);
    });
});

describe('VirtualTimeService: timers, setTime, runAll and trackers', () => {
    it('runs timers in time order, those due at one time in the order they were set', async () => {
        const time = new VirtualTimeService({ start: 100 });
        const order: string[] = [];
        time.setTimeout(() => order.push('30'), 30);
        time.setTimeout(() => order.push('10'), 10);
        time.setTimeout(() => order.push('20a'), 20);
        time.setTimeout(() => order.push('20b'), 20);
        time.setTimeout(() => order.push('0'), 0);
        expect(time.pendingTimers).to.equal(5);
        await time.advance(30);
        expect(order).to.deep.equal(['0', '10', '20a', '20b', '30']);
        expect(time.pendingTimers).to.equal(0);
        expect(time.now()).to.equal(130);
    });

    it('clearTimeout removes exactly that timer; an unknown handle changes nothing', async () => {
        const time = new VirtualTimeService();
        const ran: string[] = [];
        const a = time.setTimeout(() => ran.push('a'), 10);
        time.setTimeout(() => ran.push('b'), 20);
        const c = time.setTimeout(() => ran.push('c'), 30);
        time.clearTimeout(12345);
        expect(time.pendingTimers).to.equal(3);
        time.clearTimeout(a); // the first in the queue
        expect(time.pendingTimers).to.equal(2);
        time.clearTimeout(c);
        expect(time.pendingTimers).to.equal(1);
        await time.advance(50);
        expect(ran).to.deep.equal(['b']);
    });

    it('setTime moves forward (or stays) without running timers, never back', async () => {
        const time = new VirtualTimeService({ start: 10 });
        let ran = 0;
        time.setTimeout(() => ran++, 40); // due at 50
        time.setTime(10);
        expect(time.now()).to.equal(10);
        time.setTime(100);
        expect(time.now()).to.equal(100);
        expect(ran).to.equal(0);
        expect(time.pendingTimers).to.equal(1);
        expect(() => time.setTime(99)).to.throw(InvalidValueError, 'Virtual time cannot go back (99 < 100)');
        expect(time.now()).to.equal(100);
        // the overdue timer runs on the next advance, and time does not go back to it
        await time.advance(0);
        expect(ran).to.equal(1);
        expect(time.now()).to.equal(100);
    });

    it('advance refuses a negative or NaN duration', async () => {
        const time = new VirtualTimeService();
        let error: unknown;
        await time.advance(-1).catch((e) => (error = e));
        expect(error).to.be.instanceOf(InvalidValueError);
        expect((error as Error).message).to.equal('Invalid duration -1');
        error = undefined;
        await time.advance(NaN).catch((e) => (error = e));
        expect((error as Error).message).to.equal('Invalid duration NaN');
    });

    it('runAll runs the timers up to its limit, and every timer without one', async () => {
        const time = new VirtualTimeService();
        const ran: number[] = [];
        time.setTimeout(() => ran.push(time.now()), 10);
        time.setTimeout(() => ran.push(time.now()), 5000);
        await time.runAll(1000);
        expect(ran).to.deep.equal([10]);
        expect(time.now()).to.equal(1000);
        expect(time.pendingTimers).to.equal(1);
        await time.runAll();
        expect(ran).to.deep.equal([10, 5000]);
        expect(time.pendingTimers).to.equal(0);
    });

    it('whenIdle waits while a tracker has pending work; untracked ones are not asked', async () => {
        const time = new VirtualTimeService();
        let asked = 0;
        let busyFor = 2; // busy on the first two questions
        const tracker = {
            pendingCount: () => {
                asked++;
                return busyFor-- > 0 ? 1 : 0;
            },
        };
        time.track(tracker);
        await time.whenIdle();
        expect(asked).to.equal(3);
        time.untrack(tracker);
        busyFor = 5;
        await time.whenIdle();
        expect(asked).to.equal(3);
    });
});

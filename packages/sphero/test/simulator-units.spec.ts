import { expect } from 'chai';
import { SeededRandom, SpheroHeading, SpheroMotionModel, SpheroOdometry, spheroHeadingToYaw } from '../src';

const RAD = Math.PI / 180;

describe('SeededRandom', () => {
    it('is mulberry32 on a hashed seed: a pinned sequence, the same for the same seed', () => {
        const r = new SeededRandom(42);
        expect([r.next(), r.next(), r.next()]).to.deep.equal([0.24572046380490065, 0.5754302670247853, 0.3558912726584822]);
        // the seed is floored before hashing
        expect(new SeededRandom(42.9).next()).to.equal(0.24572046380490065);
        expect(new SeededRandom(-3.7).next()).to.equal(0.0288066400680691);
    });

    it('gaussian is Box-Muller of two uniforms: cos first, then the spare sin, scaled and shifted', () => {
        const u = new SeededRandom(9);
        const a = u.next();
        const b = u.next();
        const r = Math.sqrt(-2 * Math.log(a));
        const z1 = r * Math.cos(2 * Math.PI * b);
        const z2 = r * Math.sin(2 * Math.PI * b);
        const g = new SeededRandom(9);
        expect(g.gaussian()).to.be.closeTo(z1, 1e-15);
        expect(g.gaussian()).to.be.closeTo(z2, 1e-15);
        const h = new SeededRandom(9);
        expect(h.gaussian(10, 2)).to.be.closeTo(10 + 2 * z1, 1e-14);
        expect(h.gaussian(-1, 3)).to.be.closeTo(-1 + 3 * z2, 1e-14);
        // the pair used two uniforms: the next draw starts a new pair from the third
        const c = u.next();
        const d = u.next();
        expect(h.gaussian()).to.be.closeTo(Math.sqrt(-2 * Math.log(c)) * Math.cos(2 * Math.PI * d), 1e-15);
    });

    it('a standard deviation of 0 returns the mean without drawing', () => {
        const g = new SeededRandom(5);
        expect(g.gaussian(3, 0)).to.equal(3);
        expect(g.next()).to.equal(new SeededRandom(5).next());
    });
});

describe('SpheroOdometry', () => {
    it('defaults: 2 % scale, 1 degree bias, 0.005 noise and velocity noise', () => {
        expect(new SpheroOdometry({}, new SeededRandom(1)).options).to.deep.equal({
            scaleError: 0.02, headingBias: 1, noise: 0.005, velocityNoise: 0.005,
        });
    });

    it('integrates a step: scaled, biased, plus one Gaussian draw per axis of std noise × √distance', () => {
        const o = new SpheroOdometry({ scaleError: 0.1, headingBias: 30, noise: 0.01 }, new SeededRandom(3));
        const ref = new SeededRandom(3);
        o.integrate(0.25, 60, 0.5); // heading 60 + bias 30 = 90: along +x
        const sigma = 0.01 * Math.sqrt(0.25);
        const nx = ref.gaussian(0, sigma);
        const ny = ref.gaussian(0, sigma);
        expect(nx).to.not.equal(0);
        expect(o.x).to.be.closeTo(0.275 + nx, 1e-15);
        expect(o.y).to.be.closeTo(0 + ny, 1e-15);
        // velocity: the noise-free increment over dt
        expect(o.vx).to.be.closeTo(0.55, 1e-15);
        expect(o.vy).to.be.closeTo(0, 1e-15);
        // backwards: the noise std uses |distance|
        o.integrate(-0.25, 60, 0.5);
        const mx = ref.gaussian(0, sigma);
        const my = ref.gaussian(0, sigma);
        expect(o.x).to.be.closeTo(nx + mx, 1e-15);
        expect(o.y).to.be.closeTo(ny + my, 1e-15);
        expect(o.vx).to.be.closeTo(-0.55, 1e-15);
    });

    it('without noise it is exact; at rest (distance 0) it draws nothing; dt 0 gives velocity 0', () => {
        const random = new SeededRandom(4);
        const o = new SpheroOdometry({ scaleError: 0, headingBias: 0, noise: 0 }, random);
        o.integrate(0.5, 0, 0.25);
        expect([o.x, o.y, o.vx, o.vy]).to.deep.equal([0, 0.5, 0, 2]);
        o.integrate(0, 0, 0);
        expect([o.x, o.y, o.vx, o.vy]).to.deep.equal([0, 0.5, 0, 0]);
        const noisy = new SpheroOdometry({ noise: 0.01 }, random);
        noisy.integrate(0, 45, 0.1); // sigma 0: no draw
        expect([noisy.x, noisy.y]).to.deep.equal([0, 0]);
        expect(random.next()).to.equal(new SeededRandom(4).next());
        noisy.integrate(0.1, 0, 0);
        expect([noisy.vx, noisy.vy]).to.deep.equal([0, 0]);
        noisy.reset();
        expect([noisy.x, noisy.y]).to.deep.equal([0, 0]);
    });

    it('driftBound: |(1+s)·e^(ib) − 1| per metre plus sigmas × noise × √(2·distance)', () => {
        // law of cosines: |(1+s)e^(ib) - 1|^2 = (1+s)^2 + 1 - 2(1+s)cos b
        const systematic = (s: number, bDeg: number) => Math.sqrt((1 + s) ** 2 + 1 - 2 * (1 + s) * Math.cos(bDeg * RAD));
        expect(SpheroOdometry.driftBound(2, { scaleError: 0.1, headingBias: 60, noise: 0 })).to.be.closeTo(2 * Math.sqrt(1.11), 1e-12);
        expect(SpheroOdometry.driftBound(-2, { scaleError: 0.1, headingBias: 60, noise: 0 })).to.be.closeTo(2 * Math.sqrt(1.11), 1e-12);
        expect(SpheroOdometry.driftBound(2, { scaleError: 0, headingBias: 0, noise: 0.01 }, 3)).to.be.closeTo(0.06, 1e-12);
        expect(SpheroOdometry.driftBound(2, { scaleError: 0, headingBias: 0, noise: 0.01 })).to.be.closeTo(0.08, 1e-12);
        expect(SpheroOdometry.driftBound(1)).to.be.closeTo(systematic(0.02, 1) + 4 * 0.005 * Math.SQRT2, 1e-12);
        expect(SpheroOdometry.driftBound(1, { headingBias: 0, noise: 0 })).to.be.closeTo(0.02, 1e-12);
        expect(SpheroOdometry.driftBound(1, { scaleError: 0, noise: 0 })).to.be.closeTo(systematic(0, 1), 1e-12);
        expect(SpheroOdometry.driftBound(1, { scaleError: 0, headingBias: 0 })).to.be.closeTo(4 * 0.005 * Math.SQRT2, 1e-12);
    });
});

describe('SpheroMotionModel', () => {
    it('defaults: 1 m/s, 2 m/s², 360 °/s', () => {
        expect(new SpheroMotionModel().options).to.deep.equal({ topSpeed: 1, maxAcceleration: 2, maxTurnRate: 360 });
    });

    it('moving: while speed, target speed or a heading turn is pending', () => {
        const m = new SpheroMotionModel();
        expect(m.moving).to.equal(false);
        m.setTarget(0.5, 0);
        expect(m.moving).to.equal(true);
        m.speed = 0.5;
        m.setTarget(0, 0);
        expect(m.moving).to.equal(true);
        m.speed = 0;
        expect(m.moving).to.equal(false);
        m.setTarget(0, 10);
        expect(m.moving).to.equal(true);
    });

    it('a step integrates mid-point speed and mid-point heading', () => {
        const m = new SpheroMotionModel();
        m.setTarget(1, 90);
        const step = m.step(0.25); // turn 90 (the limit), speed 0 -> 0.5, mean 0.25 m/s, mean heading 45
        expect(step.distance).to.be.closeTo(0.0625, 1e-15);
        expect(step.heading).to.be.closeTo(45, 1e-12);
        expect(m.x).to.be.closeTo(0.0625 * Math.SQRT1_2, 1e-15);
        expect(m.y).to.be.closeTo(0.0625 * Math.SQRT1_2, 1e-15);
        expect(m.heading).to.equal(90);
        expect(m.speed).to.equal(0.5);
        expect(m.yawRate).to.equal(360);
        expect(m.acceleration).to.equal(2);
        expect(m.lateralAcceleration).to.be.closeTo(0.25 * 2 * Math.PI, 1e-12);
    });

    it('lands exactly on its targets (no rounding residue), so it stops moving', () => {
        const m = new SpheroMotionModel({ maxAcceleration: 2 });
        m.heading = 0.7;
        m.speed = 0.7;
        m.setTarget(0.1, 0.1); // 0.7 + (0.1 - 0.7) is 0.09999999999999998 in floating point
        m.step(0.5);
        expect(m.heading).to.equal(0.1);
        expect(m.speed).to.equal(0.1);
        m.setTarget(0, 0.1);
        m.step(0.5);
        expect(m.moving).to.equal(false);
    });

    it('turns the short way, clockwise at exactly 180, and wraps negative targets', () => {
        const turn = (from: number, to: number) => {
            const m = new SpheroMotionModel();
            m.heading = from;
            m.setTarget(0, to);
            m.step(0.1); // at most 36 degrees
            return m.heading;
        };
        expect(turn(0, 270)).to.be.closeTo(324, 1e-9);
        expect(turn(0, 180)).to.be.closeTo(36, 1e-9);
        expect(turn(180, 0)).to.be.closeTo(216, 1e-9);
        expect(turn(270, 0)).to.be.closeTo(306, 1e-9);
        expect(turn(0, 90)).to.be.closeTo(36, 1e-9);
        expect(turn(10, 0)).to.equal(0);
        const m = new SpheroMotionModel();
        m.setTarget(0, -90);
        expect(m.targetHeading).to.equal(270);
        m.setTarget(0, 450);
        expect(m.targetHeading).to.equal(90);
    });
});

describe('SpheroHeading (edges)', () => {
    it('wrapDegrees returns +0, never -0 or 360', () => {
        expect(Object.is(SpheroHeading.wrapDegrees(-0), 0)).to.equal(true);
        expect(Object.is(SpheroHeading.wrapDegrees(-720), 0)).to.equal(true);
        expect(SpheroHeading.wrapDegrees(-1e-14)).to.equal(0);
        expect(SpheroHeading.wrapDegrees(-90)).to.equal(270);
        expect(SpheroHeading.wrapDegrees(725)).to.equal(5);
    });

    it('wrapRadians into (-π, π]', () => {
        expect(SpheroHeading.wrapRadians(4)).to.be.closeTo(4 - 2 * Math.PI, 1e-15);
        expect(SpheroHeading.wrapRadians(-4)).to.be.closeTo(2 * Math.PI - 4, 1e-15);
        expect(SpheroHeading.wrapRadians(Math.PI)).to.equal(Math.PI);
        expect(SpheroHeading.wrapRadians(-Math.PI)).to.be.closeTo(Math.PI, 1e-15);
        expect(SpheroHeading.wrapRadians(1)).to.equal(1);
    });

    it('spheroHeadingToYaw is SpheroHeading.toYaw', () => {
        expect(spheroHeadingToYaw(0)).to.be.closeTo(Math.PI / 2, 1e-15);
        expect(spheroHeadingToYaw(135)).to.be.closeTo(-Math.PI / 4, 1e-15);
    });
});
